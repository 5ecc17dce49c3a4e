#include "asv/planning/validity.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

namespace asv::planning {

bool MapQuery::SegmentClear(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                            double min_distance_m) const {
  const Eigen::Vector3d d = b - a;
  const double len = d.norm();
  const double res = Resolution();
  double t = 0.0;
  while (true) {
    const Eigen::Vector3d p = len > 0.0 ? Eigen::Vector3d(a + d * (t / len)) : a;
    const double dist = DistanceToObstacle(p);
    if (dist < min_distance_m) return false;
    if (t >= len) return true;
    t = std::min(len, t + std::max(dist - min_distance_m - res, 0.5 * res));
  }
}

const char* OperativeModeName(OperativeMode m) {
  switch (m) {
    case OperativeMode::kFreeFlight: return "free_flight";
    case OperativeMode::kApproach: return "approach";
    case OperativeMode::kContact: return "contact";
  }
  return "free_flight";
}

Result<OperativeMode> ParseOperativeMode(const std::string& name) {
  if (name == "free_flight") return OperativeMode::kFreeFlight;
  if (name == "approach") return OperativeMode::kApproach;
  if (name == "contact") return OperativeMode::kContact;
  return Status::InvalidInput(
      fmt::format("unknown operative mode '{}' (free_flight, approach, contact)", name));
}

double ValidityOptions::RequiredClearance() const {
  switch (mode) {
    case OperativeMode::kFreeFlight: return vehicle_radius_m + min_distance_free_flight_m;
    case OperativeMode::kApproach: return vehicle_radius_m + min_distance_approach_m;
    case OperativeMode::kContact: return vehicle_radius_m + min_distance_contact_m;
  }
  return vehicle_radius_m;
}

Status ValidityOptions::Validate() const {
  if (!(vehicle_radius_m >= 0.0)) return Status::InvalidInput("vehicle_radius_m must be >= 0");
  if (!(min_distance_free_flight_m >= 0.0) || !(min_distance_approach_m >= 0.0) ||
      !(min_distance_contact_m >= 0.0)) {
    return Status::InvalidInput("minimum obstacle distances must be >= 0");
  }
  if (!(max_pitch_rad > 0.0 && max_pitch_rad <= std::numbers::pi / 2 + 1e-12)) {
    return Status::InvalidInput("max_pitch_rad must be in (0, pi/2]");
  }
  if (!(max_pitch_unknown_rad > 0.0 && max_pitch_unknown_rad <= std::numbers::pi / 2 + 1e-12)) {
    return Status::InvalidInput("max_pitch_unknown_rad must be in (0, pi/2]");
  }
  if (!(max_descent_unknown_rad > 0.0 && max_descent_unknown_rad <= std::numbers::pi / 2 + 1e-12)) {
    return Status::InvalidInput("max_descent_unknown_rad must be in (0, pi/2]");
  }
  if (!(unknown_probe_radius_m >= 0.0 && std::isfinite(unknown_probe_radius_m))) {
    return Status::InvalidInput("unknown_probe_radius_m must be finite and >= 0");
  }
  if (!(unknown_probe_half_height_m >= 0.0 && std::isfinite(unknown_probe_half_height_m))) {
    return Status::InvalidInput("unknown_probe_half_height_m must be finite and >= 0");
  }
  if (!(max_yaw_change_rad > 0.0 && max_yaw_change_rad <= std::numbers::pi + 1e-12)) {
    return Status::InvalidInput("max_yaw_change_rad must be in (0, pi]");
  }
  return Status::Ok();
}

namespace {
constexpr double kMinHeadingLength = 1e-3;  // metres: below, a segment has no heading
}  // namespace

double YawChange(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector2d u = (b - a).head<2>();
  const Eigen::Vector2d v = (c - b).head<2>();
  if (u.norm() < kMinHeadingLength || v.norm() < kMinHeadingLength) return 0.0;
  const double cross = u.x() * v.y() - u.y() * v.x();
  return std::abs(std::atan2(cross, u.dot(v)));
}

double SegmentPitch(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d d = b - a;
  const double h = d.head<2>().norm();
  if (h == 0.0 && d.z() == 0.0) return 0.0;
  return std::atan2(d.z(), h);
}

ClearanceValidityChecker::ClearanceValidityChecker(const MapQuery* map, const Aabb& bounds,
                                                   const ValidityOptions& options)
    : map_(map), bounds_(bounds), options_(options), required_(options.RequiredClearance()),
      sin_max_pitch_(std::sin(options.max_pitch_rad)), sin_max_pitch_unknown_(std::sin(options.max_pitch_unknown_rad)),
      sin_max_descent_unknown_(std::sin(options.max_descent_unknown_rad)) {
  ASV_CHECK(map_ != nullptr, "ClearanceValidityChecker needs a map");
  ASV_CHECK(options_.Validate().ok(), options_.Validate().message());
  // The centre line and the body's top and bottom.
  const Eigen::Vector3d up(0.0, 0.0, options_.unknown_probe_half_height_m);
  pitch_probes_ = {Eigen::Vector3d::Zero(), up, -up};
  if (options_.max_descent_unknown_rad < std::numbers::pi / 2) {
    // The body's lower half and the mode's distance below it, in layers no
    // farther apart than a cube from the centre line down, each a lattice of
    // one cube's pitch inside the reach plus a ring of 16 points on it: every
    // cube the cylinder overlaps by more than a sliver holds a probe.
    const double h = map_->Resolution();
    const double r = options_.unknown_probe_radius_m;
    const double depth = options_.unknown_probe_half_height_m + (required_ - options_.vehicle_radius_m);
    const int n = static_cast<int>(std::floor(r / h));
    const int layers = 1 + static_cast<int>(std::ceil(depth / h - 1e-9));
    for (int l = 0; l < layers; ++l) {
      const double z = layers > 1 ? -depth * l / (layers - 1) : 0.0;
      for (int y = -n; y <= n; ++y)
        for (int x = -n; x <= n; ++x)
          if (std::hypot(x * h, y * h) <= r) descent_probes_.emplace_back(x * h, y * h, z);
      for (int k = 0; k < 16; ++k) {
        const double a = k * std::numbers::pi / 8;
        descent_probes_.emplace_back(r * std::cos(a), r * std::sin(a), z);
      }
    }
  }
}

double ClearanceValidityChecker::Margin(const Eigen::Vector3d& p) const {
  if (!bounds_.Contains(p)) return -1.0;
  const double d = map_->DistanceToObstacle(p);
  if (d < required_) return -1.0;
  double margin = d - required_;
  if (options_.unknown == UnknownPolicy::kForbid) {
    if (map_->CellAt(p) == MapCell::kUnknown) return -1.0;
    const double u = map_->DistanceToUnknown(p);
    if (u < options_.vehicle_radius_m) return -1.0;
    margin = std::min(margin, u - options_.vehicle_radius_m);
  }
  return margin;
}

bool ClearanceValidityChecker::MeetsUnknown(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                            const std::vector<Eigen::Vector3d>& probes) const {
  const double step = 0.5 * map_->Resolution();
  const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / step)));
  for (int i = 0; i <= n; ++i) {
    const Eigen::Vector3d s = a + (b - a) * (static_cast<double>(i) / n);
    for (const Eigen::Vector3d& o : probes)
      if (map_->CellAt(s + o) == MapCell::kUnknown) return true;
  }
  return false;
}

bool ClearanceValidityChecker::StateValid(const Eigen::Vector3d& p) const {
  return Margin(p) >= 0.0;
}

double ClearanceValidityChecker::Clearance(const Eigen::Vector3d& p) const {
  return std::max(0.0, Margin(p));
}

bool ClearanceValidityChecker::MotionValid(const Eigen::Vector3d& a,
                                           const Eigen::Vector3d& b) const {
  // The bounds are a box, so a segment lies inside when its ends do.
  if (!bounds_.Contains(a) || !bounds_.Contains(b)) return false;
  const Eigen::Vector3d d = b - a;
  const double len = d.norm();
  if (len > 0.0 && options_.max_pitch_rad < std::numbers::pi / 2 &&
      std::abs(d.z()) > sin_max_pitch_ * len + 1e-12) {
    return false;
  }
  if (!map_->SegmentClear(a, b, required_)) return false;
  if (len > 0.0 && options_.max_pitch_unknown_rad < std::numbers::pi / 2 &&
      std::abs(d.z()) > sin_max_pitch_unknown_ * len + 1e-12 && MeetsUnknown(a, b, pitch_probes_)) {
    return false;
  }
  if (len > 0.0 && !descent_probes_.empty() && -d.z() > sin_max_descent_unknown_ * len + 1e-12 &&
      MeetsUnknown(a, b, descent_probes_)) {
    return false;
  }
  if (options_.unknown == UnknownPolicy::kForbid) {
    // Unknown space has no distance field of its own: sample at half a cube.
    const double step = 0.5 * map_->Resolution();
    const int n = std::max(1, static_cast<int>(std::ceil(len / step)));
    for (int i = 0; i <= n; ++i) {
      if (Margin(a + d * (static_cast<double>(i) / n)) < 0.0) return false;
    }
  }
  return true;
}

}  // namespace asv::planning
