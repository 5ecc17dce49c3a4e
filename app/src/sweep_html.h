// summary.html of `asv sweep merge`: one self-contained page (no script, no
// network: inline CSS and generated SVG) with the success table, box plots of
// the distributions (Te, Lp, Nr, ATE where present) per scenario and mode, the
// metrics tables and links to each run's folder.
//
// A box plot row: the box from the first to the third quartile, a line at the
// median, whiskers to the minimum and maximum, one dot per run; quartiles are
// Percentile's (linear interpolation, asv/core/statistics.h). The x axis spans
// the smallest to the largest value over the plot's rows (widened by 1 when all
// values are equal) and is labelled at its two ends.
#pragma once

#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace asv::app {

struct BoxStats {
  double min = 0, q1 = 0, median = 0, q3 = 0, max = 0;
};
// Precondition: `v` is not empty.
BoxStats BoxOf(const std::vector<double>& v);

// &, <, >, " and ' as HTML entities.
std::string HtmlEscape(std::string_view text);

// Geometry of the plots (SVG user units).
inline constexpr double kPlotWidth = 640, kPlotLabelWidth = 220, kPlotRowHeight = 26, kPlotMargin = 10;

// One <svg> with a row per (label, values); rows without values are labelled
// "no data". Every drawn box is <rect class="box">, every median <line class="median">.
std::string BoxPlotSvg(const std::string& title, const std::vector<std::pair<std::string, std::vector<double>>>& rows);

// The page for a summary (sweep_merge.h, with each group's `values`);
// `run_links` maps a run id to its folder, relative to the summary folder.
std::string SummaryHtml(const nlohmann::json& summary, const std::map<std::string, std::string>& run_links);

}  // namespace asv::app
