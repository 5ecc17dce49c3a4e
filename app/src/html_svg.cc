#include "html_svg.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "asv/core/statistics.h"

namespace asv::app {

namespace {

constexpr char kStyle[] =
    "body{font-family:sans-serif;margin:1em;max-width:60em}table{border-collapse:collapse;margin:.5em 0}"
    "td,th{border:1px solid #bbb;padding:.2em .5em;text-align:right}td:first-child,th:first-child{text-align:left}"
    "svg{max-width:100%;height:auto;display:block}.box{fill:#9cf;stroke:#036}.median{stroke:#036;stroke-width:2}"
    ".whisker{stroke:#036}.dot{fill:#c30}.axis{font-size:11px;fill:#555}.label{font-size:12px}"
    ".grid{stroke:#ddd;stroke-width:1}.frame{fill:none;stroke:#999}.series{fill:none;stroke-width:1.5}"
    ".s0{stroke:#1a7f37}.s1{stroke:#0550ae}.s2{stroke:#bc4c00}.marker{stroke-width:1;opacity:.6}"
    ".m-replan{stroke:#e69500;fill:#e69500;color:#e69500}.m-brake{stroke:#d00;fill:#d00;color:#d00}.m-escape{stroke:#8250df;fill:#8250df;color:#8250df}"
    ".m-violation{stroke:#bf3989;fill:#bf3989;color:#bf3989}.m-collision{stroke:#000;fill:#000;color:#000}.m-user{stroke:#0a0;fill:#0a0;color:#0a0}"
    "details{margin:.3em 0}";

std::string Coord(double v) { return fmt::format("{:.1f}", v); }

}  // namespace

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

std::string ShortNum(double x) { return fmt::format("{:.4g}", x); }

std::string HtmlPageStart(const std::string& title, std::string_view extra_css) {
  return fmt::format("<!DOCTYPE html><html lang=\"en\"><head><meta charset=\"utf-8\">"
                     "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">"
                     "<title>{}</title><style>{}{}</style></head><body>",
                     HtmlEscape(title), kStyle, extra_css);
}

BoxStats BoxOf(const std::vector<double>& v) {
  return {*std::min_element(v.begin(), v.end()), Percentile(v, 0.25), Percentile(v, 0.5), Percentile(v, 0.75),
          *std::max_element(v.begin(), v.end())};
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
  svg += fmt::format("<text class=\"axis\" x=\"{:.2f}\" y=\"{:.1f}\">{}</text>", x0, y + 12, ShortNum(lo));
  svg += fmt::format("<text class=\"axis\" x=\"{:.2f}\" y=\"{:.1f}\" text-anchor=\"end\">{}</text></svg>", x1, y + 12,
                     ShortNum(hi));
  return svg;
}

std::vector<double> NiceTicks(double lo, double hi, int n) {
  const double raw = (hi - lo) / std::max(1, n);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = 10 * mag;
  for (double f : {1.0, 2.0, 5.0}) {
    if (f * mag >= raw) {
      step = f * mag;
      break;
    }
  }
  std::vector<double> ticks;
  for (double v = std::ceil(lo / step - 1e-9) * step; v <= hi + 1e-9 * step; v += step) {
    ticks.push_back(std::abs(v) < 1e-12 * step ? 0.0 : v);
  }
  return ticks;
}

std::vector<std::size_t> DecimatedIndices(const std::vector<double>& v, std::size_t max_points) {
  std::vector<std::size_t> idx;
  const std::size_t n = v.size();
  if (n <= max_points) {
    for (std::size_t i = 0; i < n; ++i) idx.push_back(i);
    return idx;
  }
  const std::size_t buckets = std::max<std::size_t>(1, (max_points - 2) / 2);
  idx.push_back(0);
  for (std::size_t b = 0; b < buckets; ++b) {
    const std::size_t i0 = 1 + b * (n - 2) / buckets, i1 = 1 + (b + 1) * (n - 2) / buckets;
    if (i0 >= i1) continue;
    std::size_t lo = i0, hi = i0;
    for (std::size_t i = i0; i < i1; ++i) {
      // NaN never wins a comparison: a bucket of NaN keeps its first index (a break).
      if (v[i] < v[lo] || std::isnan(v[lo])) lo = i;
      if (v[i] > v[hi] || std::isnan(v[hi])) hi = i;
    }
    idx.push_back(std::min(lo, hi));
    if (lo != hi) idx.push_back(std::max(lo, hi));
  }
  idx.push_back(n - 1);
  return idx;
}

std::string TimePlotSvg(const std::string& title, const std::vector<TimeSeries>& series,
                        const std::vector<TimeMarker>& markers, double t_min, double t_max) {
  double lo = 0, hi = 0;
  bool any = false;
  for (const TimeSeries& s : series) {
    for (double v : s.value) {
      if (!std::isfinite(v)) continue;
      lo = any ? std::min(lo, v) : v;
      hi = any ? std::max(hi, v) : v;
      any = true;
    }
  }
  if (hi - lo <= 0) hi = lo + 1;
  const double x0 = kTimePlotLeft, x1 = kPlotWidth - kPlotMargin, y0 = kTimePlotTop, y1 = y0 + kTimePlotHeight;
  auto X = [&](double t) { return x0 + (t - t_min) / (t_max - t_min) * (x1 - x0); };
  auto Y = [&](double v) { return y1 - (v - lo) / (hi - lo) * (y1 - y0); };
  const double height = y1 + 34;
  std::string svg = fmt::format(
      "<svg class=\"timeplot\" xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 {} {}\" width=\"{}\" height=\"{}\" "
      "role=\"img\"><title>{}</title><text class=\"label\" x=\"{}\" y=\"16\">{}</text>",
      kPlotWidth, height, kPlotWidth, height, HtmlEscape(title), kPlotMargin, HtmlEscape(title));
  for (double v : NiceTicks(lo, hi, 5)) {
    svg += fmt::format("<line class=\"grid\" x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\"/><text class=\"axis\" x=\"{}\" "
                       "y=\"{}\" text-anchor=\"end\">{}</text>",
                       x0, Coord(Y(v)), x1, Coord(Y(v)), x0 - 4, Coord(Y(v) + 4), ShortNum(v));
  }
  for (double t : NiceTicks(t_min, t_max, 6)) {
    svg += fmt::format("<text class=\"axis\" x=\"{}\" y=\"{}\" text-anchor=\"middle\">{}</text>", Coord(X(t)), y1 + 14,
                       ShortNum(t));
  }
  svg += fmt::format("<text class=\"axis\" x=\"{}\" y=\"{}\" text-anchor=\"end\">t (s)</text>", x1, y1 + 28);
  svg += fmt::format("<rect class=\"frame\" x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\"/>", x0, y0, x1 - x0, y1 - y0);
  for (const TimeMarker& m : markers) {
    svg += fmt::format("<line class=\"marker {}\" x1=\"{}\" y1=\"{}\" x2=\"{}\" y2=\"{}\"><title>{}</title></line>",
                       m.css_class, Coord(X(m.t_s)), y0, Coord(X(m.t_s)), y1, HtmlEscape(m.label));
  }
  // The legend after the title (about 6.5 units per character of the 12 px label font).
  double legend_x = std::max(x0 + 120, kPlotMargin + 6.5 * static_cast<double>(title.size()) + 24);
  for (const TimeSeries& s : series) {
    std::string d;
    bool pen_down = false;
    for (std::size_t i : DecimatedIndices(s.value, kMaxSeriesPoints)) {
      if (!std::isfinite(s.value[i])) {
        pen_down = false;
        continue;
      }
      d += fmt::format("{}{} {}", pen_down ? " L" : " M", Coord(X(s.t_s[i])), Coord(Y(s.value[i])));
      pen_down = true;
    }
    if (!d.empty()) svg += fmt::format("<path class=\"series {}\" d=\"{}\"/>", s.css_class, d.substr(1));
    svg += fmt::format("<line class=\"series {}\" x1=\"{}\" y1=\"12\" x2=\"{}\" y2=\"12\"/><text class=\"axis\" "
                       "x=\"{}\" y=\"16\">{}</text>",
                       s.css_class, legend_x, legend_x + 16, legend_x + 20, HtmlEscape(s.name));
    legend_x += 30 + 7 * static_cast<double>(s.name.size());
  }
  return svg + "</svg>";
}

}  // namespace asv::app
