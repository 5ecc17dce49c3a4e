// report.html's map views (report_html.h): top (x-y) and side (x-z) as SVG.
#include <algorithm>
#include <cmath>
#include <map>

#include <fmt/format.h>

#include "asv/core/geometry.h"
#include "asv/mapping/voxel_grid.h"
#include "html_svg.h"
#include "report_html.h"

namespace asv::app {

namespace {

constexpr double kMapMargin = 34;  // user units around the drawn area (axis labels)

// The view's 2-D coordinates of a world point, and its out-of-view axis.
Eigen::Vector2d Project(MapView v, const Eigen::Vector3d& p) {
  return v == MapView::kTop ? Eigen::Vector2d(p.x(), p.y()) : Eigen::Vector2d(p.x(), p.z());
}
Eigen::Vector3d ViewAxis(MapView v) { return v == MapView::kTop ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitY(); }

// World rectangle [lo, hi] of the view to SVG user units (y up on the page).
struct ViewFrame {
  Eigen::Vector2d lo, hi;
  double scale = 1;  // user units per metre
  double width() const { return (hi.x() - lo.x()) * scale + 2 * kMapMargin; }
  double height() const { return (hi.y() - lo.y()) * scale + 2 * kMapMargin; }
  double X(double x) const { return kMapMargin + (x - lo.x()) * scale; }
  double Y(double y) const { return kMapMargin + (hi.y() - y) * scale; }
  std::string Pt(const Eigen::Vector2d& p) const { return fmt::format("{:.1f} {:.1f}", X(p.x()), Y(p.y())); }
};

ViewFrame FrameOf(MapView v, const Scenario& sc, const RunRecord& rec) {
  ViewFrame f;
  f.lo = Project(v, sc.bounds.min);
  f.hi = Project(v, sc.bounds.max);
  auto grow = [&](const Eigen::Vector3d& p) {
    f.lo = f.lo.cwiseMin(Project(v, p));
    f.hi = f.hi.cwiseMax(Project(v, p));
  };
  for (const Eigen::Vector3d& p : rec.executed) grow(p);
  for (const Path& path : rec.stats.planned_paths) {
    for (const Waypoint& w : path) grow(w.p);
  }
  const Eigen::Vector2d size = (f.hi - f.lo).cwiseMax(Eigen::Vector2d(1e-3, 1e-3));
  f.hi = f.lo + size;
  f.scale = (kMapPx - 2 * kMapMargin) / std::max(size.x(), size.y());
  return f;
}

std::string Polygon(const ViewFrame& f, const std::vector<Eigen::Vector2d>& pts, bool closed) {
  std::string d;
  for (std::size_t i = 0; i < pts.size(); ++i) d += (i == 0 ? "M" : " L") + f.Pt(pts[i]);
  return closed ? d + " Z" : d;
}

// The outline of one object in the view; empty when a plane faces the view.
std::string ObjectPath(MapView v, const ViewFrame& f, const Shape& s) {
  if (s.type == ShapeType::kPlane) {
    if (std::abs(s.normal.normalized().dot(ViewAxis(v))) > 0.9) return "";
    Eigen::Vector3d u, w;
    s.PlaneAxes(&u, &w);
    const Eigen::Vector3d a = 0.5 * s.size.x() * u, b = 0.5 * s.size.y() * w;
    return Polygon(f, {Project(v, s.center - a - b), Project(v, s.center + a - b), Project(v, s.center + a + b),
                       Project(v, s.center - a + b)}, true);
  }
  if (s.type == ShapeType::kCylinder && (v == MapView::kTop ? s.axis == 2 : s.axis == 1)) {
    const Eigen::Vector2d c = Project(v, s.center);
    const double r = s.radius * f.scale;
    return fmt::format("M{:.1f} {:.1f} a{:.1f} {:.1f} 0 1 0 {:.1f} 0 a{:.1f} {:.1f} 0 1 0 {:.1f} 0 Z", f.X(c.x()) - r,
                       f.Y(c.y()), r, r, 2 * r, r, r, -2 * r);
  }
  if (s.type == ShapeType::kBox && v == MapView::kTop) {
    const double c = std::cos(s.yaw_rad), sn = std::sin(s.yaw_rad), hx = s.size.x() / 2, hy = s.size.y() / 2;
    std::vector<Eigen::Vector2d> pts;
    for (const auto& [sx, sy] : std::vector<std::pair<double, double>>{{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}) {
      pts.emplace_back(s.center.x() + c * sx * hx - sn * sy * hy, s.center.y() + sn * sx * hx + c * sy * hy);
    }
    return Polygon(f, pts, true);
  }
  const Aabb b = s.Bounds();
  const Eigen::Vector2d lo = Project(v, b.min), hi = Project(v, b.max);
  return Polygon(f, {lo, {hi.x(), lo.y()}, hi, {lo.x(), hi.y()}}, true);
}

// The map's obstacle cubes inside the bounds' height and off the plane objects
// (a floor or a wall seen face-on would cover the view), projected and merged into
// runs along x per row: rectangles in world units (lo, hi); *n_runs is their
// number, and none is returned when it is above kMaxMapRects.
std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> CubeRuns(MapView v, const Scenario& sc,
                                                                  const mapping::VoxelGrid& grid, std::size_t* n_runs) {
  std::vector<const Shape*> planes;
  for (const SceneObject& o : sc.objects) {
    if (o.shape.type == ShapeType::kPlane) planes.push_back(&o.shape);
  }
  std::map<int, std::map<int, Eigen::Vector2d>> rows;  // row index -> x index -> projected centre
  grid.ForEachCube([&](const mapping::CubeInfo& c) {
    if (c.state != mapping::CellState::kObstacle) return;
    if (c.center.z() < sc.bounds.min.z() || c.center.z() > sc.bounds.max.z()) return;
    for (const Shape* p : planes) {
      if (p->SignedDistance(c.center) < grid.resolution()) return;
    }
    rows[v == MapView::kTop ? c.index.y() : c.index.z()][c.index.x()] = Project(v, c.center);
  });
  const double h = grid.resolution() / 2;
  std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> runs;
  for (const auto& [row, cells] : rows) {
    auto it = cells.begin();
    while (it != cells.end()) {
      auto last = it;
      while (std::next(last) != cells.end() && std::next(last)->first == last->first + 1) ++last;
      runs.emplace_back(it->second - Eigen::Vector2d(h, h), last->second + Eigen::Vector2d(h, h));
      it = std::next(last);
    }
  }
  *n_runs = runs.size();
  if (runs.size() > kMaxMapRects) runs.clear();
  return runs;
}

std::string Axes(MapView v, const ViewFrame& f) {
  std::string svg;
  for (double x : NiceTicks(f.lo.x(), f.hi.x(), 6)) {
    svg += fmt::format("<line class=\"grid\" x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{0:.1f}\" y2=\"{2:.1f}\"/>"
                       "<text class=\"axis\" x=\"{0:.1f}\" y=\"{3:.1f}\" text-anchor=\"middle\">{4}</text>",
                       f.X(x), f.Y(f.hi.y()), f.Y(f.lo.y()), f.Y(f.lo.y()) + 13, ShortNum(x));
  }
  for (double y : NiceTicks(f.lo.y(), f.hi.y(), 6)) {
    svg += fmt::format("<line class=\"grid\" x1=\"{0:.1f}\" y1=\"{1:.1f}\" x2=\"{2:.1f}\" y2=\"{1:.1f}\"/>"
                       "<text class=\"axis\" x=\"{3:.1f}\" y=\"{4:.1f}\" text-anchor=\"end\">{5}</text>",
                       f.X(f.lo.x()), f.Y(y), f.X(f.hi.x()), f.X(f.lo.x()) - 3, f.Y(y) + 4, ShortNum(y));
  }
  return svg + fmt::format("<text class=\"axis\" x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"end\">x (m), {} (m)</text>",
                           f.X(f.hi.x()), f.Y(f.lo.y()) + 26, v == MapView::kTop ? "y" : "z");
}

}  // namespace

std::vector<Reaction> ReactionsOf(const RunRecord& rec, const executive::EventLog& log) {
  static const std::map<std::string, std::string> kKinds = {{"replan", "replan"},
                                                            {"brake", "brake"},
                                                            {"escape", "escape"},
                                                            {"clearance_violation", "violation"},
                                                            {"collision", "collision"}};
  std::vector<Reaction> out;
  for (const executive::Event& e : log.events()) {
    const auto k = kKinds.find(e.type);
    if (k == kKinds.end() || rec.executed.empty()) continue;
    const double t = NsToSeconds(e.t);
    std::size_t i = 0;
    if (rec.ticks.size() == rec.executed.size()) {
      const auto it = std::upper_bound(rec.ticks.begin(), rec.ticks.end(), t + 1e-9,
                                       [](double x, const TickSample& s) { return x < s.t_s; });
      i = it == rec.ticks.begin() ? 0 : static_cast<std::size_t>(it - rec.ticks.begin()) - 1;
    }
    out.push_back({t, k->second, rec.executed[i]});
  }
  return out;
}

std::string MapViewSvg(MapView v, const Scenario& sc, const RunRecord& rec, const executive::EventLog& log,
                       const mapping::VoxelGrid& grid) {
  const ViewFrame f = FrameOf(v, sc, rec);
  const std::string name = v == MapView::kTop ? "Top view (x-y)" : "Side view (x-z)";
  std::string svg = fmt::format(
      "<svg class=\"mapview\" xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 {0:.1f} {1:.1f}\" width=\"{0:.1f}\" "
      "height=\"{1:.1f}\" role=\"img\"><title>{2}</title><text class=\"label\" x=\"4\" y=\"14\">{2}</text>",
      f.width(), f.height(), name);
  svg += Axes(v, f);
  const Eigen::Vector2d blo = Project(v, sc.bounds.min), bhi = Project(v, sc.bounds.max);
  svg += fmt::format("<path class=\"bounds\" d=\"{}\"/>",
                     Polygon(f, {blo, {bhi.x(), blo.y()}, bhi, {blo.x(), bhi.y()}}, true));
  std::size_t n_runs = 0;
  for (const auto& [lo, hi] : CubeRuns(v, sc, grid, &n_runs)) {
    svg += fmt::format("<rect class=\"cube\" x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\"/>", f.X(lo.x()),
                       f.Y(hi.y()), (hi.x() - lo.x()) * f.scale, (hi.y() - lo.y()) * f.scale);
  }
  if (n_runs > kMaxMapRects) {
    svg += fmt::format("<text class=\"axis\" x=\"{:.1f}\" y=\"14\" text-anchor=\"end\">map cubes left out ({} runs)"
                       "</text>", f.width() - 4, n_runs);
  }
  for (const SceneObject& o : sc.objects) {
    const std::string d = ObjectPath(v, f, o.shape);
    if (!d.empty()) svg += fmt::format("<path class=\"object\" d=\"{}\"><title>{}</title></path>", d, HtmlEscape(o.name));
  }
  if (!rec.executed.empty()) {
    const std::size_t stride = std::max<std::size_t>(1, rec.executed.size() / 2000);
    std::vector<Eigen::Vector2d> pts;
    for (std::size_t i = 0; i < rec.executed.size(); i += stride) pts.push_back(Project(v, rec.executed[i]));
    pts.push_back(Project(v, rec.executed.back()));
    svg += fmt::format("<path class=\"flown\" d=\"{}\"/>", Polygon(f, pts, false));
  }
  // The planned paths over the flown one (dashed), so neither hides the other.
  for (const Path& path : rec.stats.planned_paths) {
    std::vector<Eigen::Vector2d> pts;
    for (const Waypoint& w : path) pts.push_back(Project(v, w.p));
    if (pts.size() >= 2) svg += fmt::format("<path class=\"planned\" d=\"{}\"/>", Polygon(f, pts, false));
  }
  for (const Reaction& r : ReactionsOf(rec, log)) {
    const Eigen::Vector2d p = Project(v, r.p_W);
    svg += fmt::format("<circle class=\"reaction m-{}\" cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"4\"><title>{} at {:.2f} s"
                       "</title></circle>", r.kind, f.X(p.x()), f.Y(p.y()), r.kind, r.t_s);
  }
  const Eigen::Vector2d s = Project(v, sc.mission.start.p);
  svg += fmt::format("<circle class=\"start\" cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"5\"><title>start</title></circle>",
                     f.X(s.x()), f.Y(s.y()));
  if (sc.mission.task == TaskKind::kInspect || sc.mission.task == TaskKind::kGoTo) {
    const Eigen::Vector2d g = Project(v, sc.mission.target.p);
    svg += fmt::format("<path class=\"target\" d=\"M{0:.1f} {1:.1f} l12 12 m0 -12 l-12 12\"><title>target</title>"
                       "</path>", f.X(g.x()) - 6, f.Y(g.y()) - 6);
  }
  return svg + "</svg>";
}

}  // namespace asv::app
