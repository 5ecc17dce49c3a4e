#include "asv/sim/world.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "asv/core/pose.h"
#include "asv/core/vehicle_body.h"
#include "asv/sim/hull_clearance.h"

namespace asv::sim {
namespace {

// Distance along `path` (from the point of it closest to p) until the
// vehicle's circumscribed sphere would touch `shape`, sampled every 5 cm;
// +inf when the path stays clear of it.
double DistanceAlongUntilContact(const Path& path, const Eigen::Vector3d& p, const Shape& shape) {
  if (path.size() < 2) return std::numeric_limits<double>::infinity();
  size_t best_seg = 0;
  double best_d = std::numeric_limits<double>::infinity();
  Eigen::Vector3d best_q = path[0].p;
  for (size_t i = 0; i + 1 < path.size(); ++i) {
    const Eigen::Vector3d a = path[i].p, b = path[i + 1].p;
    const double L2 = (b - a).squaredNorm();
    const double s = L2 > 0 ? std::clamp((p - a).dot(b - a) / L2, 0.0, 1.0) : 0.0;
    const Eigen::Vector3d q = a + s * (b - a);
    if ((q - p).norm() < best_d) {
      best_d = (q - p).norm();
      best_seg = i;
      best_q = q;
    }
  }
  double along = 0.0;
  Eigen::Vector3d cur = best_q;
  constexpr double kStep = 0.05;  // m
  for (size_t i = best_seg; i + 1 < path.size(); ++i) {
    const Eigen::Vector3d b = path[i + 1].p;
    const double L = (b - cur).norm();
    const int n = std::max(1, static_cast<int>(std::ceil(L / kStep)));
    for (int k = 1; k <= n; ++k) {
      const Eigen::Vector3d q = cur + (b - cur) * (static_cast<double>(k) / n);
      if (shape.SignedDistance(q) < kVehicleRadiusM) return along + L * k / n;
    }
    along += L;
    cur = b;
  }
  return std::numeric_limits<double>::infinity();
}

}  // namespace

Status WorldOptions::Validate() const {
  ASV_RETURN_IF_ERROR(vehicle.Validate());
  if (imu) {
    ASV_RETURN_IF_ERROR(imu_model.Validate());
    const auto period = static_cast<SimTimeNs>(std::llround(1e9 / imu_model.noise.rate_hz));
    if (period % vehicle.step_ns != 0) {
      return Status::InvalidInput("sim: the IMU period must be a whole number of simulation steps");
    }
  }
  if (!(popup_speed_min_mps > 0)) return Status::InvalidInput("sim: pop-up speed floor must be > 0");
  if (!(clearance_hysteresis_m >= 0)) return Status::InvalidInput("sim: clearance hysteresis must be >= 0");
  return Status::Ok();
}

World::World(const Scenario* scenario, const WorldOptions& options, const Transform& start, bool landed)
    : scenario_(scenario), options_(options), vehicle_(scenario, options.vehicle, start, landed) {
  ASV_CHECK(options_.Validate().ok(), options_.Validate().message());
  const size_t n = scenario_->objects.size();
  visible_.resize(n);
  for (size_t i = 0; i < n; ++i) visible_[i] = scenario_->objects[i].popup_ttc_s < 0;
  popup_touching_.assign(n, false);
  violating_.assign(n, false);
  if (options_.imu) {
    imu_.emplace(options_.imu_model, vehicle_.TrueState());
    next_imu_t_ = vehicle_.time() + imu_->period_ns();
  }
}

std::vector<PopupReveal> World::RevealPopups(const Path& path) {
  std::vector<PopupReveal> out;
  const VehicleState& s = truth();
  const Eigen::Vector3d p = s.T_W_B.translation();
  for (size_t i = 0; i < scenario_->objects.size(); ++i) {
    if (visible_[i]) continue;
    const double d = DistanceAlongUntilContact(path, p, scenario_->objects[i].shape);
    const double v = std::max(s.v_W.norm(), options_.popup_speed_min_mps);
    if (d / v <= scenario_->objects[i].popup_ttc_s) {
      visible_[i] = true;
      out.push_back(PopupReveal{i, d, d / v});
    }
  }
  return out;
}

double World::HullClearanceTo(std::size_t object) const {
  const VehicleState& s = truth();
  return HullClearance(scenario_->objects[object].shape, options_.vehicle.vehicle.size_m, s.T_W_B.translation(),
                       YawOf(s.T_W_B));
}

WorldObservation World::Observe(SimTimeNs t, double required_clearance_m) {
  WorldObservation obs;
  const VehicleState& s = truth();
  const Eigen::Vector3d p = s.T_W_B.translation();
  const double yaw = YawOf(s.T_W_B);
  const auto& objects = scenario_->objects;
  const Eigen::Vector3d& size = options_.vehicle.vehicle.size_m;

  // Contacts with pop-up objects, then the contact model's new collisions.
  for (size_t i = 0; i < objects.size(); ++i) {
    if (objects[i].popup_ttc_s < 0) continue;
    Eigen::Vector3d n, deepest;
    const bool touching = SimVehicle::Penetration(objects[i].shape, size, p, yaw, &n, &deepest) > 0;
    if (touching && !popup_touching_[i]) {
      ++popup_collisions_;
      obs.collisions.push_back(CollisionEvent{t, deepest, objects[i].name, s.mode, s.v_W.norm()});
    }
    popup_touching_[i] = touching;
  }
  const auto& vc = vehicle_.Collisions();
  for (; vehicle_collisions_seen_ < vc.size(); ++vehicle_collisions_seen_) {
    obs.collisions.push_back(vc[vehicle_collisions_seen_]);
  }

  // Clearance. The hull lies within its circumscribed sphere, so the centre's
  // distance minus that radius bounds an object's hull clearance from below:
  // objects are visited nearest first and the exact distance is computed only
  // where the bound could matter (the minimum, or the requirement).
  const double r_circ = 0.5 * size.norm();
  std::vector<std::pair<double, size_t>> centre;  // (centre distance, object)
  double centre_min = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < objects.size(); ++i) {
    if (!visible_[i]) continue;
    const double d = objects[i].shape.SignedDistance(p);
    centre_min = std::min(centre_min, d);
    centre.emplace_back(d, i);
  }
  min_centre_clearance_ = std::min(min_centre_clearance_, centre_min - kVehicleRadiusM);
  std::sort(centre.begin(), centre.end());
  const bool required = required_clearance_m >= 0;
  const double watch = required ? required_clearance_m + options_.clearance_hysteresis_m : -1.0;
  for (const auto& [d, i] : centre) {
    const double lower = d - r_circ;
    if (lower >= obs.clearance_m && lower >= watch && !violating_[i]) continue;
    const double c = HullClearanceTo(i);
    obs.clearance_m = std::min(obs.clearance_m, c);
    if (!required) continue;
    if (!violating_[i] && c < required_clearance_m) {
      violating_[i] = true;
      ++n_violations_;
      obs.violations.push_back(ClearanceViolation{t, i, c, required_clearance_m});
    } else if (violating_[i] && c >= watch) {
      violating_[i] = false;
    }
  }
  // Objects not visited are beyond the watch distance (none of them is in an
  // episode); no requirement ends every episode.
  if (!required) std::fill(violating_.begin(), violating_.end(), false);
  min_clearance_ = std::min(min_clearance_, obs.clearance_m);
  if (required) min_free_flight_clearance_ = std::min(min_free_flight_clearance_, obs.clearance_m);
  return obs;
}

void World::StepTo(SimTimeNs t) {
  if (imu_) {
    for (; next_imu_t_ <= t; next_imu_t_ += imu_->period_ns()) {
      vehicle_.StepTo(next_imu_t_);
      imu_buffer_.push_back(imu_->Sample(vehicle_.TrueState()));
    }
  }
  vehicle_.StepTo(t);
}

std::vector<ImuSample> World::TakeImu(SimTimeNs t) {
  const auto end = std::find_if(imu_buffer_.begin(), imu_buffer_.end(), [t](const ImuSample& s) { return s.t > t; });
  std::vector<ImuSample> out(imu_buffer_.begin(), end);
  imu_buffer_.erase(imu_buffer_.begin(), end);
  return out;
}

}  // namespace asv::sim
