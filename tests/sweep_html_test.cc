// summary.html's generated SVG box plots and page (app/src/sweep_html.h).
#include <regex>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "sweep_html.h"

namespace asv::app {
namespace {

// The numbers of attribute `attr` of every <`tag` class="`cls`" ...> in `svg`.
std::vector<double> Attr(const std::string& svg, const std::string& tag, const std::string& cls,
                         const std::string& attr) {
  std::vector<double> out;
  const std::regex re("<" + tag + " class=\"" + cls + "\"[^>]*\\b" + attr + "=\"([-0-9.]+)\"");
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), re); it != std::sregex_iterator(); ++it) {
    out.push_back(std::stod((*it)[1]));
  }
  return out;
}

TEST(SweepHtml, BoxStatsAreTheQuartilesWithLinearInterpolation) {
  const BoxStats b = BoxOf({5, 1, 4, 2, 3});
  EXPECT_EQ(b.min, 1);
  EXPECT_EQ(b.q1, 2);
  EXPECT_EQ(b.median, 3);
  EXPECT_EQ(b.q3, 4);
  EXPECT_EQ(b.max, 5);
  const BoxStats two = BoxOf({10, 20});
  EXPECT_DOUBLE_EQ(two.q1, 12.5);
  EXPECT_DOUBLE_EQ(two.median, 15);
}

TEST(SweepHtml, EachRowIsABoxFromQ1ToQ3WithItsMedianOnOneSharedAxis) {
  // Row a spans the axis [0, 8]: its q1 2 and q3 6 land at a quarter and three
  // quarters of the plot area; row b (constant 8) is a 1-unit box at the right end.
  const std::string svg = BoxPlotSvg("Te <s>", {{"a", {0, 2, 4, 6, 8}}, {"b", {8, 8}}, {"c & d", {}}});
  const double x0 = kPlotLabelWidth, span = kPlotWidth - kPlotMargin - kPlotLabelWidth;
  const auto box_x = Attr(svg, "rect", "box", "x"), box_w = Attr(svg, "rect", "box", "width");
  ASSERT_EQ(box_x.size(), 2u);
  EXPECT_NEAR(box_x[0], x0 + 0.25 * span, 0.01);
  EXPECT_NEAR(box_w[0], 0.5 * span, 0.02);
  EXPECT_NEAR(box_x[1], x0 + span, 0.01);
  EXPECT_EQ(box_w[1], 1.0);
  const auto med = Attr(svg, "line", "median", "x1");
  ASSERT_EQ(med.size(), 2u);
  EXPECT_NEAR(med[0], x0 + 0.5 * span, 0.01);
  EXPECT_EQ(Attr(svg, "circle", "dot", "cx").size(), 7u);  // one dot per run
  EXPECT_NE(svg.find("no data"), std::string::npos);      // row c
  EXPECT_NE(svg.find("Te &lt;s&gt;"), std::string::npos);
  EXPECT_NE(svg.find("c &amp; d"), std::string::npos);
  EXPECT_EQ(svg.find("<s>"), std::string::npos);
  // All values equal: the axis is widened so the box is still drawn.
  const auto flat = Attr(BoxPlotSvg("flat", {{"x", {3, 3}}}), "rect", "box", "x");
  ASSERT_EQ(flat.size(), 1u);
  EXPECT_NEAR(flat[0], x0, 0.01);
}

TEST(SweepHtml, TheSummaryPageIsSelfContainedWithAPlotPerDistributionAndRunLinks) {
  const nlohmann::json s = nlohmann::json::parse(R"({
    "runs": 3, "complete": 3, "wall_clock_metrics": ["wall_s"],
    "groups": [{"scenario": "wall-pi", "perception": "oracle", "pose": "mocap", "faults": "none", "runs": 3,
                "successes": 2, "collision_runs": 1, "collisions": 2, "run_ids": ["r1", "r2", "r3"],
                "metrics": {"te_s": {"n": 3, "mean": 2, "std": 1, "min": 1, "max": 3}},
                "values": {"te_s": [1, 2, 3], "nr": [0, 1, 0]}}],
    "failing_runs": [{"id": "r3", "scenario": "wall-pi", "mode": "oracle/mocap", "status": "failed: <x>"}]})");
  const std::string h = SummaryHtml(s, {{"r1", "../sweep/r1"}});
  EXPECT_EQ(h.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_NE(h.find("Te: execution time (s)"), std::string::npos);
  EXPECT_NE(h.find("Nr: replanning episodes"), std::string::npos);
  EXPECT_EQ(h.find("Lp: path length"), std::string::npos);  // no values: no plot
  EXPECT_NE(h.find("<a href=\"../sweep/r1/report.html\">r1</a>"), std::string::npos);
  EXPECT_NE(h.find("failed: &lt;x&gt;"), std::string::npos);
  for (const char* remote : {"src=", "<script", "<link", "url(", "href=\"http"}) {
    EXPECT_EQ(h.find(remote), std::string::npos) << remote;
  }
}

}  // namespace
}  // namespace asv::app
