// report.html of `asv run` (app/src/report_html.h) and the shared SVG pieces
// (app/src/html_svg.h), checked on analytic inputs: a known box, a straight
// flown path, a row of map cubes, a linear time series.
#include <cmath>
#include <random>
#include <regex>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "asv/mapping/voxel_grid.h"
#include "html_svg.h"
#include "report_html.h"

namespace asv::app {
namespace {

// Every match of `re`'s first group in `text`.
std::vector<std::string> All(const std::string& text, const std::string& re) {
  std::vector<std::string> out;
  const std::regex r(re);
  for (auto it = std::sregex_iterator(text.begin(), text.end(), r); it != std::sregex_iterator(); ++it) {
    out.push_back((*it)[1]);
  }
  return out;
}

// The (x, y) pairs of an SVG path's d attribute ("M x y L x y ...").
std::vector<std::pair<double, double>> PathPoints(const std::string& d) {
  std::vector<std::pair<double, double>> pts;
  const std::regex r("[ML]\\s*([-0-9.]+) ([-0-9.]+)");
  for (auto it = std::sregex_iterator(d.begin(), d.end(), r); it != std::sregex_iterator(); ++it) {
    pts.emplace_back(std::stod((*it)[1]), std::stod((*it)[2]));
  }
  return pts;
}

TEST(HtmlSvg, NiceTicksAreRoundStepsThatCoverTheRange) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> lo_d(-1000, 1000), span_d(-3, 4);
  for (int i = 0; i < 500; ++i) {
    const double lo = lo_d(rng), hi = lo + std::pow(10.0, span_d(rng));
    const auto t = NiceTicks(lo, hi, 5);
    ASSERT_GE(t.size(), 2u) << lo << " " << hi;
    ASSERT_LE(t.size(), 12u);
    const double step = t[1] - t[0];
    const double mant = step / std::pow(10.0, std::floor(std::log10(step) + 1e-9));
    EXPECT_TRUE(std::abs(mant - 1) < 1e-6 || std::abs(mant - 2) < 1e-6 || std::abs(mant - 5) < 1e-6) << step;
    EXPECT_GE(t.front(), lo - 1e-9 * step);
    EXPECT_LT(t.front() - lo, step * (1 + 1e-9));  // the first tick is within a step of lo
    EXPECT_LE(t.back(), hi + 1e-9 * step);
    EXPECT_LT(hi - t.back(), step * (1 + 1e-9));
  }
  // 0.3 to 9 m in about 5 steps: step 2 (with 4 steps it would be 5, one value only).
  EXPECT_EQ(NiceTicks(0.3, 9.0, 5), (std::vector<double>{2, 4, 6, 8}));
}

TEST(HtmlSvg, DecimationKeepsEveryBucketsExtremesAndTheGlobalOnes) {
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0, 1);
  std::vector<double> v(50000);
  for (double& x : v) x = n(rng);
  v[31337] = 40;   // one spike
  v[12345] = -40;  // one dip
  const auto idx = DecimatedIndices(v, 1000);
  EXPECT_LE(idx.size(), 1000u);
  EXPECT_EQ(idx.front(), 0u);
  EXPECT_EQ(idx.back(), v.size() - 1);
  for (std::size_t i = 1; i < idx.size(); ++i) EXPECT_LT(idx[i - 1], idx[i]);
  EXPECT_NE(std::find(idx.begin(), idx.end(), 31337u), idx.end());
  EXPECT_NE(std::find(idx.begin(), idx.end(), 12345u), idx.end());
  EXPECT_EQ(DecimatedIndices({1, 2, 3}, 1000).size(), 3u);
}

TEST(HtmlSvg, TimePlotMapsTheSeriesOntoThePlotAreaAndBreaksAtNonFiniteValues) {
  // v = t on [0, 10]: the first point is the lower-left corner, the last the
  // upper-right; an infinite value in the middle splits the path in two.
  TimeSeries s{"v", "s0", {}, {}};
  for (int i = 0; i <= 10; ++i) {
    s.t_s.push_back(i);
    s.value.push_back(i == 5 ? INFINITY : i);
  }
  const std::string svg = TimePlotSvg("v <t>", {s}, {{2.5, "m-brake", "brake"}}, 0, 10);
  const auto d = All(svg, "<path class=\"series s0\" d=\"([^\"]*)\"");
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(All(d[0], "(M)").size(), 2u);
  const auto pts = PathPoints(d[0]);
  ASSERT_EQ(pts.size(), 10u);
  const double x0 = kTimePlotLeft, x1 = kPlotWidth - kPlotMargin, y0 = kTimePlotTop, y1 = y0 + kTimePlotHeight;
  EXPECT_NEAR(pts.front().first, x0, 0.06);
  EXPECT_NEAR(pts.front().second, y1, 0.06);
  EXPECT_NEAR(pts.back().first, x1, 0.06);
  EXPECT_NEAR(pts.back().second, y0, 0.06);
  const auto mx = All(svg, "<line class=\"marker m-brake\" x1=\"([-0-9.]+)\"");
  ASSERT_EQ(mx.size(), 1u);
  EXPECT_NEAR(std::stod(mx[0]), x0 + 0.25 * (x1 - x0), 0.06);
  EXPECT_NE(svg.find("v &lt;t&gt;"), std::string::npos);
  EXPECT_NE(svg.find("viewBox="), std::string::npos);
}

// A 10 x 10 x 5 m world: a floor plane, one 2 x 2 x 3 m box centred at (5, 5, 1.5).
struct Fixture {
  Scenario sc;
  RunRecord rec;
  executive::EventLog log;
  mapping::VoxelGrid grid{mapping::VoxelGridOptions{}};
  Fixture() {
    sc.name = "t<1>";
    sc.bounds = Aabb{Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(10, 10, 5)};
    SceneObject floor;
    floor.name = "floor";
    floor.shape.type = ShapeType::kPlane;
    floor.shape.center = Eigen::Vector3d(5, 5, 0);
    floor.shape.size = Eigen::Vector3d(10, 10, 0);
    floor.shape.normal = Eigen::Vector3d::UnitZ();
    SceneObject box;
    box.name = "box";
    box.shape.center = Eigen::Vector3d(5, 5, 1.5);
    box.shape.size = Eigen::Vector3d(2, 2, 3);
    sc.objects = {floor, box};
    sc.mission.task = TaskKind::kGoTo;
    sc.mission.start.p = Eigen::Vector3d(1, 1, 1);
    sc.mission.target.p = Eigen::Vector3d(9, 1, 4);
    // Flown: (1, 1, 1) to (9, 1, 4) in 8 s at the control rate.
    for (int i = 0; i <= 800; ++i) {
      const double a = i / 800.0;
      rec.executed.push_back(Eigen::Vector3d(1 + 8 * a, 1, 1 + 3 * a));
      rec.ticks.push_back({i * 0.01, 1.0, 1.0 - a, 0.02});
    }
    rec.te_s = 8.0;
    rec.stats.planned_paths = {{Waypoint{Eigen::Vector3d(1, 1, 1), 0}, Waypoint{Eigen::Vector3d(9, 1, 4), 0}}};
    log.Emit(SecondsToNs(4.0), "brake");
    log.Emit(SecondsToNs(6.0), "replan");
    log.Emit(SecondsToNs(1.0), "macro_start").Add("action_id", std::int64_t{1}).Add("action", std::string("move_to"));
    log.Emit(SecondsToNs(7.0), "macro_end").Add("action_id", std::int64_t{1});
    // Five obstacle cubes in a row along x (x 3.0 to 3.5, y 7.0 to 7.1, z 2.0 to 2.1).
    for (int i = 0; i < 5; ++i) grid.SetState(Eigen::Vector3d(3.05 + 0.1 * i, 7.05, 2.05), mapping::CellState::kObstacle);
    // A cube on the floor plane: left out (the floor is drawn as the object).
    grid.SetState(Eigen::Vector3d(8.05, 8.05, 0.05), mapping::CellState::kObstacle);
  }
};

TEST(ReportHtml, ReactionsSitAtTheFlownPositionOfTheirTime) {
  Fixture f;
  const auto r = ReactionsOf(f.rec, f.log);
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[0].kind, "brake");
  EXPECT_NEAR((r[0].p_W - Eigen::Vector3d(5, 1, 2.5)).norm(), 1e-9, 1e-6);
  EXPECT_EQ(r[1].kind, "replan");
  EXPECT_NEAR((r[1].p_W - Eigen::Vector3d(7, 1, 3.25)).norm(), 1e-9, 1e-6);
}

TEST(ReportHtml, TopAndSideViewsDrawTheBoxTheCubesAndThePathsWhereTheyAre) {
  Fixture f;
  for (MapView v : {MapView::kTop, MapView::kSide}) {
    const std::string svg = MapViewSvg(v, f.sc, f.rec, f.log, f.grid);
    const double scale = (kMapPx - 2 * 34) / 10.0;  // 10 m across in both views
    auto X = [&](double x) { return 34 + x * scale; };
    auto Y = [&](double y) { return 34 + ((v == MapView::kTop ? 10 : 5) - y) * scale; };
    const auto objects = All(svg, "<path class=\"object\" d=\"([^\"]*)\"");
    // The floor faces the top view (left out) and is a line in the side view.
    ASSERT_EQ(objects.size(), v == MapView::kTop ? 1u : 2u);
    const auto box = PathPoints(objects.back());
    ASSERT_EQ(box.size(), 4u);
    double bx0 = 1e9, bx1 = -1e9, by0 = 1e9, by1 = -1e9;
    for (const auto& [x, y] : box) {
      bx0 = std::min(bx0, x), bx1 = std::max(bx1, x), by0 = std::min(by0, y), by1 = std::max(by1, y);
    }
    EXPECT_NEAR(bx0, X(4), 0.06);
    EXPECT_NEAR(bx1, X(6), 0.06);
    EXPECT_NEAR(by0, Y(v == MapView::kTop ? 6 : 3), 0.06);  // top of the box in the side view: z = 3
    EXPECT_NEAR(by1, Y(v == MapView::kTop ? 4 : 0), 0.06);
    // The five cubes are one run 0.5 m long and one cube tall; the floor's cube is left out.
    const auto cube_x = All(svg, "<rect class=\"cube\" x=\"([-0-9.]+)\"");
    const auto cube_w = All(svg, "<rect class=\"cube\"[^>]*width=\"([-0-9.]+)\"");
    const auto cube_h = All(svg, "<rect class=\"cube\"[^>]*height=\"([-0-9.]+)\"");
    ASSERT_EQ(cube_x.size(), 1u);
    EXPECT_NEAR(std::stod(cube_x[0]), X(3.0), 0.06);
    EXPECT_NEAR(std::stod(cube_w[0]), 0.5 * scale, 0.11);
    EXPECT_NEAR(std::stod(cube_h[0]), 0.1 * scale, 0.11);
    // The flown path ends at the target; in the side view it climbs to z = 4.
    const auto flown = PathPoints(All(svg, "<path class=\"flown\" d=\"([^\"]*)\"").at(0));
    EXPECT_NEAR(flown.back().first, X(9), 0.06);
    EXPECT_NEAR(flown.back().second, Y(v == MapView::kTop ? 1 : 4), 0.06);
    EXPECT_EQ(All(svg, "<path class=\"planned\" d=\"([^\"]*)\"").size(), 1u);
    const auto brake_x = All(svg, "<circle class=\"reaction m-brake\" cx=\"([-0-9.]+)\"");
    ASSERT_EQ(brake_x.size(), 1u);
    EXPECT_NEAR(std::stod(brake_x[0]), X(5), 0.06);
    EXPECT_EQ(All(svg, "(<circle class=\"reaction m-replan\")").size(), 1u);
    EXPECT_EQ(All(svg, "(<path class=\"target\")").size(), 1u);
  }
}

TEST(ReportHtml, ThePageIsSelfContainedAndHoldsEverySection) {
  Fixture f;
  f.rec.vision = true;
  f.rec.pose_frames = {{0.0, 120, 30.0}, {1.0, 80, 35.0}};
  const nlohmann::json report = {{"scenario", "t<1>"}, {"te_s", 8.0}, {"stage_wall_s", {{"sim", 0.5}}}};
  const std::string h = RunReportHtml(f.sc, f.rec, f.log, report, f.grid);
  EXPECT_EQ(h.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_NE(h.find("name=\"viewport\""), std::string::npos);
  EXPECT_EQ(h.find("<script"), std::string::npos);
  EXPECT_EQ(h.find("src="), std::string::npos);
  EXPECT_EQ(h.find("href="), std::string::npos);
  EXPECT_EQ(std::regex_replace(h, std::regex("xmlns=\"http://www.w3.org/2000/svg\""), "").find("http"),
            std::string::npos);
  EXPECT_EQ(h.find("t<1>"), std::string::npos);  // escaped everywhere
  EXPECT_EQ(All(h, "(<svg class=\"mapview\")").size(), 2u);
  EXPECT_EQ(All(h, "(<svg class=\"timeplot\")").size(), 6u);  // 4 + VO inliers and step time
  EXPECT_EQ(All(h, "(<svg class=\"timeline\")").size(), 1u);
  EXPECT_NE(h.find("move_to"), std::string::npos);            // the macro-action's bar
  EXPECT_NE(h.find("<td>stage_wall_s.sim</td>"), std::string::npos);
  f.rec.vision = false;
  EXPECT_EQ(All(RunReportHtml(f.sc, f.rec, f.log, report, f.grid), "(<svg class=\"timeplot\")").size(), 4u);
}

}  // namespace
}  // namespace asv::app
