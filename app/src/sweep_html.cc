#include "sweep_html.h"

#include <algorithm>

#include <fmt/format.h>


namespace asv::app {

using nlohmann::json;

namespace {

std::string Mode(const json& g) {
  std::string m = g["perception"].get<std::string>() + "/" + g["pose"].get<std::string>();
  if (g["faults"] != "none") m += " " + g["faults"].get<std::string>();
  return m;
}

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
                        st["n"].get<int>(), ShortNum(st["mean"].get<double>()), ShortNum(st["std"].get<double>()),
                        ShortNum(st["max"].get<double>()), ShortNum(st["min"].get<double>()));
    }
    *h += "</table><p>Runs:";
    for (const json& id : g["run_ids"]) {
      const std::string name = id.get<std::string>();
      const auto it = links.find(name);
      *h += it == links.end() ? " " + HtmlEscape(name)
                              : fmt::format(" <a href=\"{}/report.html\">{}</a>", HtmlEscape(it->second),
                                            HtmlEscape(name));
    }
    *h += "</p></details>";
  }
}

}  // namespace

std::string SummaryHtml(const json& s, const std::map<std::string, std::string>& run_links) {
  std::string h = HtmlPageStart("Campaign summary", "");
  h += fmt::format("<h1>Campaign summary</h1><p>{} runs, {} with a complete report, {} not "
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
