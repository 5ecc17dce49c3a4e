#include "sweep_html.h"

#include <algorithm>

#include <fmt/format.h>

#include "asv/core/statistics.h"

namespace asv::app {

using nlohmann::json;

namespace {

constexpr char kStyle[] =
    "body{font-family:sans-serif;margin:1em;max-width:60em}table{border-collapse:collapse;margin:.5em 0}"
    "td,th{border:1px solid #bbb;padding:.2em .5em;text-align:right}td:first-child,th:first-child{text-align:left}"
    "svg{max-width:100%;height:auto;display:block}.box{fill:#9cf;stroke:#036}.median{stroke:#036;stroke-width:2}"
    ".whisker{stroke:#036}.dot{fill:#c30}.axis{font-size:11px;fill:#555}.label{font-size:12px}"
    "details{margin:.3em 0}";

std::string Mode(const json& g) {
  std::string m = g["perception"].get<std::string>() + "/" + g["pose"].get<std::string>();
  if (g["faults"] != "none") m += " " + g["faults"].get<std::string>();
  return m;
}

std::string Num(double x) { return fmt::format("{:.4g}", x); }

void SuccessTable(const json& s, std::string* h) {
  *h += "<h2>Success and collisions</h2><table><tr><th>scenario</th><th>mode</th><th>runs</th><th>successes</th>"
        "<th>runs with a collision</th><th>collisions</th></tr>";
  for (const json& g : s["groups"]) {
    *h += fmt::format("<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
                      HtmlEscape(g["scenario"].get<std::string>()), HtmlEscape(Mode(g)), g["runs"].get<int>(),
                      g["successes"].get<int>(), g["collision_runs"].get<int>(), g["collisions"].get<long>());
  }
  *h += "</table>";
}

void GroupTables(const json& s, const std::map<std::string, std::string>& links, std::string* h) {
  *h += "<h2>Metrics per scenario and mode</h2>";
  for (const json& g : s["groups"]) {
    *h += fmt::format("<details><summary>{} {} ({} runs)</summary><table><tr><th>metric</th><th>n</th><th>mean</th>"
                      "<th>STD</th><th>max</th><th>min</th></tr>",
                      HtmlEscape(g["scenario"].get<std::string>()), HtmlEscape(Mode(g)), g["runs"].get<int>());
    for (const auto& [name, st] : g["metrics"].items()) {
      *h += fmt::format("<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>", HtmlEscape(name),
                        st["n"].get<int>(), Num(st["mean"].get<double>()), Num(st["std"].get<double>()),
                        Num(st["max"].get<double>()), Num(st["min"].get<double>()));
    }
    *h += "</table><p>Runs:";
    for (const json& id : g["run_ids"]) {
      const std::string name = id.get<std::string>();
      const auto it = links.find(name);
      *h += it == links.end() ? " " + HtmlEscape(name)
                              : fmt::format(" <a href=\"{}/report.json\">{}</a>", HtmlEscape(it->second),
                                            HtmlEscape(name));
    }
    *h += "</p></details>";
  }
}

}  // namespace

BoxStats BoxOf(const std::vector<double>& v) {
  return {*std::min_element(v.begin(), v.end()), Percentile(v, 0.25), Percentile(v, 0.5), Percentile(v, 0.75),
          *std::max_element(v.begin(), v.end())};
}

std::string HtmlEscape(std::string_view text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string BoxPlotSvg(const std::string& title, const std::vector<std::pair<std::string, std::vector<double>>>& rows) {
  double lo = 0, hi = 0;
  bool any = false;
  for (const auto& [label, v] : rows) {
    for (double x : v) {
      lo = any ? std::min(lo, x) : x;
      hi = any ? std::max(hi, x) : x;
      any = true;
    }
  }
  if (hi - lo <= 0) hi = lo + 1;
  const double x0 = kPlotLabelWidth, x1 = kPlotWidth - kPlotMargin;
  auto X = [&](double v) { return x0 + (v - lo) / (hi - lo) * (x1 - x0); };
  const double height = 2 * kPlotMargin + 20 + kPlotRowHeight * static_cast<double>(rows.size()) + 16;
  std::string svg = fmt::format(
      "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 {} {}\" width=\"{}\" height=\"{}\" role=\"img\">"
      "<title>{}</title><text class=\"label\" x=\"{}\" y=\"{}\">{}</text>",
      kPlotWidth, height, kPlotWidth, height, HtmlEscape(title), kPlotMargin, kPlotMargin + 12, HtmlEscape(title));
  double y = kPlotMargin + 20;
  for (const auto& [label, v] : rows) {
    const double mid = y + kPlotRowHeight / 2;
    svg += fmt::format("<text class=\"label\" x=\"{}\" y=\"{:.1f}\">{}</text>", kPlotMargin, mid + 4, HtmlEscape(label));
    if (v.empty()) {
      svg += fmt::format("<text class=\"axis\" x=\"{}\" y=\"{:.1f}\">no data</text>", x0, mid + 4);
    } else {
      const BoxStats b = BoxOf(v);
      svg += fmt::format("<line class=\"whisker\" x1=\"{:.2f}\" y1=\"{:.1f}\" x2=\"{:.2f}\" y2=\"{:.1f}\"/>", X(b.min),
                         mid, X(b.max), mid);
      svg += fmt::format("<rect class=\"box\" x=\"{:.2f}\" y=\"{:.1f}\" width=\"{:.2f}\" height=\"{:.1f}\"/>", X(b.q1),
                         y + 5, std::max(1.0, X(b.q3) - X(b.q1)), kPlotRowHeight - 10);
      svg += fmt::format("<line class=\"median\" x1=\"{:.2f}\" y1=\"{:.1f}\" x2=\"{:.2f}\" y2=\"{:.1f}\"/>",
                         X(b.median), y + 3, X(b.median), y + kPlotRowHeight - 3);
      for (double x : v) svg += fmt::format("<circle class=\"dot\" cx=\"{:.2f}\" cy=\"{:.1f}\" r=\"2\"/>", X(x), mid);
    }
    y += kPlotRowHeight;
  }
  svg += fmt::format("<text class=\"axis\" x=\"{:.2f}\" y=\"{:.1f}\">{}</text>", x0, y + 12, Num(lo));
  svg += fmt::format("<text class=\"axis\" x=\"{:.2f}\" y=\"{:.1f}\" text-anchor=\"end\">{}</text></svg>", x1, y + 12,
                     Num(hi));
  return svg;
}

std::string SummaryHtml(const json& s, const std::map<std::string, std::string>& run_links) {
  std::string h = "<!DOCTYPE html><html lang=\"en\"><head><meta charset=\"utf-8\">"
                  "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">"
                  "<title>Campaign summary</title><style>";
  h += kStyle;
  h += fmt::format("</style></head><body><h1>Campaign summary</h1><p>{} runs, {} with a complete report, {} not "
                   "successful.</p>",
                   s["runs"].get<int>(), s["complete"].get<int>(), s["failing_runs"].size());
  SuccessTable(s, &h);
  h += "<h2>Distributions</h2>";
  static const std::map<std::string, std::string> kTitles = {
      {"te_s", "Te: execution time (s)"}, {"lp_m", "Lp: path length (m)"}, {"nr", "Nr: replanning episodes"},
      {"ate_rmse_m", "ATE RMSE (m)"}};
  for (const auto& [metric, title] : kTitles) {
    std::vector<std::pair<std::string, std::vector<double>>> rows;
    bool any = false;
    for (const json& g : s["groups"]) {
      std::vector<double> v;
      if (g["values"].contains(metric)) v = g["values"][metric].get<std::vector<double>>();
      any = any || !v.empty();
      rows.emplace_back(g["scenario"].get<std::string>() + " " + Mode(g), v);
    }
    if (any) h += BoxPlotSvg(title, rows);
  }
  GroupTables(s, run_links, &h);
  h += "<h2>Runs that did not succeed</h2>";
  if (s["failing_runs"].empty()) h += "<p>None.</p>";
  else h += "<table><tr><th>run</th><th>scenario</th><th>mode</th><th>status</th></tr>";
  for (const json& f : s["failing_runs"]) {
    h += fmt::format("<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>", HtmlEscape(f["id"].get<std::string>()),
                     HtmlEscape(f["scenario"].get<std::string>()), HtmlEscape(f["mode"].get<std::string>()),
                     HtmlEscape(f["status"].get<std::string>()));
  }
  if (!s["failing_runs"].empty()) h += "</table>";
  return h + "</body></html>\n";
}

}  // namespace asv::app
