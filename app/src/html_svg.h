// The pieces of the generated HTML pages (report.html of `asv run`,
// summary.html of `asv sweep merge`): escaping, the page frame, and plots
// drawn as inline SVG (no script, no network). Every <svg> has a viewBox and
// scales to its container's width (CSS max-width:100%; height:auto), so a page
// reads on a laptop and on a phone.
//
// Box plot row: the box from the first to the third quartile, a line at the
// median, whiskers to the minimum and maximum, one dot per run; quartiles are
// Percentile's (linear interpolation, asv/core/statistics.h). The x axis spans
// the smallest to the largest value over the plot's rows (widened by 1 when all
// values are equal) and is labelled at its two ends.
//
// Time plot: one or more series against one time axis (s), the y axis from
// the finite values' range (widened by 1 when flat), round tick values on both
// axes; non-finite values break the line; vertical markers at event times.
#pragma once

#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace asv::app {

// &, <, >, " and ' as HTML entities.
std::string HtmlEscape(std::string_view text);

// A number for a label: 4 significant digits ("{:.4g}").
std::string ShortNum(double x);

// "<!DOCTYPE html>...<body>" with the charset, the viewport meta, `title`
// (escaped) and the shared style followed by `extra_css`; close with
// "</body></html>\n".
std::string HtmlPageStart(const std::string& title, std::string_view extra_css);

struct BoxStats {
  double min = 0, q1 = 0, median = 0, q3 = 0, max = 0;
};
// Precondition: `v` is not empty.
BoxStats BoxOf(const std::vector<double>& v);

// Geometry of the plots (SVG user units).
inline constexpr double kPlotWidth = 640, kPlotLabelWidth = 220, kPlotRowHeight = 26, kPlotMargin = 10;

// One <svg> with a row per (label, values); rows without values are labelled
// "no data". Every drawn box is <rect class="box">, every median <line class="median">.
std::string BoxPlotSvg(const std::string& title, const std::vector<std::pair<std::string, std::vector<double>>>& rows);

// Round axis values covering [lo, hi]: about `n` steps of 1, 2 or 5 x 10^k
// (the smallest such step >= (hi - lo) / n, so under 2.5 (hi - lo) / n: with
// n >= 5 at least two values). Precondition: lo < hi (finite), n >= 1.
std::vector<double> NiceTicks(double lo, double hi, int n);

// Time-plot geometry: the plot area spans x in [kTimePlotLeft, kPlotWidth -
// kPlotMargin] and y in [kTimePlotTop, kTimePlotTop + kTimePlotHeight].
inline constexpr double kTimePlotLeft = 60, kTimePlotTop = 26, kTimePlotHeight = 150;
// A series is drawn with at most this many points (per-bucket minimum and
// maximum kept, so spikes and dips survive).
inline constexpr std::size_t kMaxSeriesPoints = 1200;

struct TimeSeries {
  std::string name;       // legend text
  std::string css_class;  // stroke colour class of the <path class="series ...">
  std::vector<double> t_s, value;  // same length; t ascending
};
struct TimeMarker {
  double t_s = 0;
  std::string css_class;  // e.g. "m-replan"
  std::string label;      // <title> of the marker line
};

// One <svg class="timeplot"> of the series (each a <path class="series CLS">)
// over [t_min, t_max] s, with the markers as <line class="marker CLS">.
// Precondition: t_min < t_max.
std::string TimePlotSvg(const std::string& title, const std::vector<TimeSeries>& series,
                        const std::vector<TimeMarker>& markers, double t_min, double t_max);

// The indices of (t, v) kept for drawing at most `max_points` (>= 4) points:
// all of them when they fit, else the first and last and, per bucket of equal
// index width, the minimum and the maximum, in index order.
std::vector<std::size_t> DecimatedIndices(const std::vector<double>& v, std::size_t max_points);

}  // namespace asv::app
