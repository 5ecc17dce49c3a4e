#include "asv/render/default_flight.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include <Eigen/Geometry>
#include <fmt/format.h>

namespace asv::render {

namespace {

// A 2D footprint (world x, y) of an object that crosses the flight altitude:
// the loop keeps away from it in the horizontal plane.
struct Footprint {
  enum Kind { kBox, kCircle, kSegment } kind = kBox;
  Eigen::Vector2d center = Eigen::Vector2d::Zero();
  Eigen::Vector2d half = Eigen::Vector2d::Zero();  // kBox half extents (local axes)
  double yaw = 0.0;                                // kBox
  double radius = 0.0;                             // kCircle
  Eigen::Vector2d a = Eigen::Vector2d::Zero(), b = Eigen::Vector2d::Zero();  // kSegment

  double Distance(const Eigen::Vector2d& p) const {
    switch (kind) {
      case kBox: {
        const Eigen::Vector2d d = Eigen::Rotation2Dd(-yaw) * (p - center);
        const Eigen::Vector2d q = d.cwiseAbs() - half;
        return q.cwiseMax(0.0).norm() + std::min(std::max(q.x(), q.y()), 0.0);
      }
      case kCircle: return (p - center).norm() - radius;
      case kSegment: {
        const Eigen::Vector2d ab = b - a;
        const double t = std::clamp((p - a).dot(ab) / std::max(ab.squaredNorm(), 1e-12), 0.0, 1.0);
        return (p - (a + t * ab)).norm();
      }
    }
    return std::numeric_limits<double>::infinity();
  }
};

std::vector<Footprint> Footprints(const Scenario& sc, double z, double band) {
  std::vector<Footprint> out;
  for (const auto& o : sc.objects) {
    const Shape& s = o.shape;
    const Aabb bb = s.Bounds();
    if (bb.max.z() < z - band || bb.min.z() > z + band) continue;
    Footprint f;
    f.center = s.center.head<2>();
    switch (s.type) {
      case ShapeType::kBox:
        f.kind = Footprint::kBox;
        f.half = 0.5 * s.size.head<2>();
        f.yaw = s.yaw_rad;
        break;
      case ShapeType::kCylinder:
        if (s.axis == 2) {
          f.kind = Footprint::kCircle;
          f.radius = s.radius;
        } else {
          f.kind = Footprint::kBox;
          f.half = s.axis == 0 ? Eigen::Vector2d(0.5 * s.length, s.radius) : Eigen::Vector2d(s.radius, 0.5 * s.length);
        }
        break;
      case ShapeType::kPlane: {
        if (std::abs(s.normal.normalized().z()) > 0.9) continue;  // floor, ceiling: the altitude keeps clear
        Eigen::Vector3d u, v;
        s.PlaneAxes(&u, &v);
        f.kind = Footprint::kSegment;
        f.a = (s.center - 0.5 * s.size.x() * u).head<2>();
        f.b = (s.center + 0.5 * s.size.x() * u).head<2>();
        break;
      }
    }
    out.push_back(f);
  }
  return out;
}

double FootprintDistance(const std::vector<Footprint>& fs, const Eigen::Vector2d& p) {
  double d = std::numeric_limits<double>::infinity();
  for (const auto& f : fs) d = std::min(d, f.Distance(p));
  return d;
}

// Centripetal-free uniform Catmull-Rom point and tangent on a closed polygon.
Eigen::Vector2d CatmullRom(const std::vector<Eigen::Vector2d>& p, int i, double t) {
  const int n = static_cast<int>(p.size());
  const Eigen::Vector2d& p0 = p[(i - 1 + n) % n];
  const Eigen::Vector2d& p1 = p[i % n];
  const Eigen::Vector2d& p2 = p[(i + 1) % n];
  const Eigen::Vector2d& p3 = p[(i + 2) % n];
  const double t2 = t * t, t3 = t2 * t;
  return 0.5 * ((2.0 * p1) + (-p0 + p2) * t + (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3) * t2 +
                (-p0 + 3.0 * p1 - 3.0 * p2 + p3) * t3);
}

struct Loop {
  double z = 0.0;
  std::vector<Eigen::Vector2d> dense;  // closed curve samples
  std::vector<double> s;               // arc length at each dense sample (s[0] = 0); s.back() = length
  double length = 0.0;
};

// The elastic band (see the header) for one ellipse size; returns the dense loop.
Loop RelaxLoop(const Scenario& sc, double z, double radius_fraction, double target_m) {
  const Eigen::Vector3d lo = sc.bounds.min, hi = sc.bounds.max, size = sc.bounds.Size();
  const Eigen::Vector2d centre = 0.5 * (lo + hi).head<2>();
  const double extent = std::min(size.x(), size.y());
  const std::vector<Footprint> fs = Footprints(sc, z, 0.5 * target_m);
  constexpr int kN = 72;
  std::vector<Eigen::Vector2d> anchor(kN), p(kN);
  for (int i = 0; i < kN; ++i) {
    const double th = 2.0 * M_PI * i / kN;
    anchor[i] = centre + radius_fraction * Eigen::Vector2d(size.x() * std::cos(th), size.y() * std::sin(th));
    p[i] = anchor[i];
  }
  const double inset = 0.03 * extent;
  const double h = 1e-3 * extent;  // finite-difference step of the gradient
  std::vector<Eigen::Vector2d> next(kN);
  for (int it = 0; it < 800; ++it) {
    for (int i = 0; i < kN; ++i) {
      const Eigen::Vector2d lap = 0.5 * (p[(i + kN - 1) % kN] + p[(i + 1) % kN]) - p[i];
      Eigen::Vector2d step = 0.4 * lap + 0.01 * (anchor[i] - p[i]);
      const double d = FootprintDistance(fs, p[i]);
      if (d < target_m) {
        const Eigen::Vector2d g(FootprintDistance(fs, p[i] + Eigen::Vector2d(h, 0)) - FootprintDistance(fs, p[i] - Eigen::Vector2d(h, 0)),
                                FootprintDistance(fs, p[i] + Eigen::Vector2d(0, h)) - FootprintDistance(fs, p[i] - Eigen::Vector2d(0, h)));
        if (g.norm() > 1e-12) step += 0.5 * (target_m - d) * g.normalized();
      }
      next[i] = (p[i] + step).cwiseMax(lo.head<2>() + Eigen::Vector2d::Constant(inset))
                    .cwiseMin(hi.head<2>() - Eigen::Vector2d::Constant(inset));
    }
    p.swap(next);
  }
  Loop loop;
  loop.z = z;
  constexpr int kSub = 40;
  for (int i = 0; i < kN; ++i) {
    for (int k = 0; k < kSub; ++k) loop.dense.push_back(CatmullRom(p, i, static_cast<double>(k) / kSub));
  }
  loop.s.resize(loop.dense.size() + 1, 0.0);
  for (std::size_t i = 0; i < loop.dense.size(); ++i) {
    loop.s[i + 1] = loop.s[i] + (loop.dense[(i + 1) % loop.dense.size()] - loop.dense[i]).norm();
  }
  loop.length = loop.s.back();
  return loop;
}

// Position on the loop at arc length s (wrapped).
Eigen::Vector2d At(const Loop& loop, double s) {
  s = std::fmod(s, loop.length);
  if (s < 0) s += loop.length;
  const auto it = std::upper_bound(loop.s.begin(), loop.s.end(), s);
  const std::size_t i = std::min<std::size_t>(static_cast<std::size_t>(it - loop.s.begin()) - 1, loop.dense.size() - 1);
  const double seg = loop.s[i + 1] - loop.s[i];
  const double t = seg > 0 ? (s - loop.s[i]) / seg : 0.0;
  return loop.dense[i] + t * (loop.dense[(i + 1) % loop.dense.size()] - loop.dense[i]);
}

}  // namespace

Status FlightOptions::Validate() const {
  if (!(duration_s > 0 && std::isfinite(duration_s))) {
    return Status::InvalidInput(fmt::format("flight duration must be positive, got {} s", duration_s));
  }
  if (!(rate_hz > 0 && rate_hz <= 1000)) {
    return Status::InvalidInput(fmt::format("flight rate must be in (0, 1000] Hz, got {}", rate_hz));
  }
  if (!(margin_m >= 0)) return Status::InvalidInput("flight margin must be >= 0");
  if (!(speed_mps < 100)) return Status::InvalidInput("flight speed must be below 100 m/s");
  return Status::Ok();
}

Result<std::vector<FlightSample>> DefaultFlight(const Scenario& sc, const FlightOptions& o) {
  ASV_RETURN_IF_ERROR(o.Validate());
  const Eigen::Vector3d size = sc.bounds.Size();
  const double extent = std::min(size.x(), size.y());
  const double speed = o.speed_mps > 0 ? o.speed_mps : std::max(sc.mission.speed_max_mps, 0.03 * extent);
  const double target = o.margin_m + 0.04 * extent;
  // Altitude: the start's, at least 1 m above the floor of the bounds, and the
  // margin away from the floor and top.
  const double z_lo = sc.bounds.min.z() + o.margin_m + 0.1, z_hi = sc.bounds.max.z() - o.margin_m - 0.1;
  if (z_lo > z_hi) return Status::Failed("bounds are too low for a flight with the margin");
  const double z0 = std::clamp(std::max(sc.mission.start.p.z(), sc.bounds.min.z() + 1.0), z_lo, z_hi);
  // Checks every 2 cm (or 1/1000 of the loop) along the loop in 3D.
  auto clearance = [&](const Loop& loop) {
    double best = std::numeric_limits<double>::infinity();
    const double step = std::min(0.02, loop.length / 1000.0);
    for (double s = 0; s < loop.length; s += step) {
      const Eigen::Vector3d p(At(loop, s).x(), At(loop, s).y(), loop.z);
      if (!sc.bounds.Contains(p)) return -1.0;
      best = std::min(best, sc.DistanceToNearest(p));
    }
    return best;
  };
  // Altitudes from the preferred one outwards over 8 levels between the
  // limits; ellipse sizes from the middle one outwards.
  std::vector<double> levels;
  for (int k = 0; k < 8; ++k) levels.push_back(z_lo + (z_hi - z_lo) * k / 7.0);
  std::stable_sort(levels.begin(), levels.end(),
                   [&](double a, double b) { return std::abs(a - z0) < std::abs(b - z0); });
  levels.insert(levels.begin(), z0);
  std::optional<Loop> chosen;
  for (double z : levels) {
    for (double r : {0.32, 0.26, 0.38, 0.2}) {
      Loop loop = RelaxLoop(sc, z, r, target);
      if (clearance(loop) >= o.margin_m) {
        chosen = std::move(loop);
        break;
      }
    }
    if (chosen) break;
  }
  if (!chosen) {
    return Status::Failed(fmt::format("scenario {}: no default flight loop keeps {:.2f} m from every object",
                                      sc.name, o.margin_m));
  }
  const Loop& loop = *chosen;
  // Start at the loop point nearest the mission start.
  double s0 = 0.0, best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < loop.dense.size(); ++i) {
    const double d = (loop.dense[i] - sc.mission.start.p.head<2>()).norm();
    if (d < best) {
      best = d;
      s0 = loop.s[i];
    }
  }
  // Yaw along the chord over +-0.1 of the extent: the tangent, low-passed.
  const double chord = std::min(0.1 * extent, 0.1 * loop.length);
  const auto n = static_cast<std::int64_t>(std::floor(o.duration_s * o.rate_hz + 1e-9));
  std::vector<FlightSample> out;
  out.reserve(static_cast<std::size_t>(n));
  for (std::int64_t k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) / o.rate_hz;
    const double s = s0 + speed * t;
    const Eigen::Vector2d p = At(loop, s);
    const Eigen::Vector2d d = At(loop, s + chord) - At(loop, s - chord);
    FlightSample f;
    f.t = SecondsToNs(t);
    f.T_W_B = PoseFromYaw(Eigen::Vector3d(p.x(), p.y(), loop.z), std::atan2(d.y(), d.x()));
    out.push_back(f);
  }
  return out;
}

Result<std::vector<std::pair<SimTimeNs, Transform>>> DefaultFlight(const Scenario& scenario, double duration_s,
                                                                   double rate_hz) {
  FlightOptions o;
  o.duration_s = duration_s;
  o.rate_hz = rate_hz;
  auto r = DefaultFlight(scenario, o);
  if (!r.ok()) return r.status();
  std::vector<std::pair<SimTimeNs, Transform>> out;
  out.reserve(r->size());
  for (const auto& s : *r) out.emplace_back(s.t, s.T_W_B);
  return out;
}

}  // namespace asv::render
