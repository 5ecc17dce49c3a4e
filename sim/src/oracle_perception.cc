#include "asv/sim/oracle_perception.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <unordered_set>

#include "asv/core/check.h"

namespace asv::sim {

namespace {

constexpr double kBucketM = 4.0;  // bucket edge, metres

std::int64_t Key(const Eigen::Vector3i& i) {
  // 21 bits per axis, offset to be non-negative: +-1e6 cells.
  const std::int64_t o = 1 << 20;
  return ((i.x() + o) << 42) | ((i.y() + o) << 21) | (i.z() + o);
}

Eigen::Vector3i Floor(const Eigen::Vector3d& p, double r) {
  return Eigen::Vector3i(static_cast<int>(std::floor(p.x() / r)), static_cast<int>(std::floor(p.y() / r)),
                         static_cast<int>(std::floor(p.z() / r)));
}

// Samples points on the surface of `s` with spacing <= step (metres).
void SampleSurface(const Shape& s, double step, const std::function<void(const Eigen::Vector3d&)>& f) {
  auto grid2 = [&](const Eigen::Vector3d& c, const Eigen::Vector3d& u, const Eigen::Vector3d& v, double w, double h) {
    const int nu = std::max(1, static_cast<int>(std::ceil(w / step)));
    const int nv = std::max(1, static_cast<int>(std::ceil(h / step)));
    for (int a = 0; a <= nu; ++a) {
      for (int b = 0; b <= nv; ++b) {
        f(c + u * (w * (static_cast<double>(a) / nu - 0.5)) + v * (h * (static_cast<double>(b) / nv - 0.5)));
      }
    }
  };
  switch (s.type) {
    case ShapeType::kPlane: {
      Eigen::Vector3d u, v;
      s.PlaneAxes(&u, &v);
      grid2(s.center, u, v, s.size.x(), s.size.y());
      break;
    }
    case ShapeType::kBox: {
      const Eigen::Matrix3d R = Eigen::AngleAxisd(s.yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      for (int axis = 0; axis < 3; ++axis) {
        const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
        for (double sign : {-1.0, 1.0}) {
          const Eigen::Vector3d c = s.center + R.col(axis) * (sign * 0.5 * s.size[axis]);
          grid2(c, R.col(a1), R.col(a2), s.size[a1], s.size[a2]);
        }
      }
      break;
    }
    case ShapeType::kCylinder: {
      Eigen::Vector3d ax = Eigen::Vector3d::Unit(s.axis);
      Eigen::Vector3d u = Eigen::Vector3d::Unit((s.axis + 1) % 3), v = Eigen::Vector3d::Unit((s.axis + 2) % 3);
      const int na = std::max(8, static_cast<int>(std::ceil(2 * M_PI * s.radius / step)));
      const int nl = std::max(1, static_cast<int>(std::ceil(s.length / step)));
      for (int i = 0; i < na; ++i) {
        const double th = 2 * M_PI * i / na;
        const Eigen::Vector3d dir = std::cos(th) * u + std::sin(th) * v;
        for (int j = 0; j <= nl; ++j) {
          f(s.center + ax * (s.length * (static_cast<double>(j) / nl - 0.5)) + dir * s.radius);
        }
        // End caps: rings inward.
        const int nr = std::max(1, static_cast<int>(std::ceil(s.radius / step)));
        for (int k = 0; k < nr; ++k) {
          const double r = s.radius * k / nr;
          for (double sign : {-0.5, 0.5}) f(s.center + ax * (sign * s.length) + dir * r);
        }
      }
      break;
    }
  }
}

}  // namespace

Status OraclePerceptionOptions::Validate() const {
  if (!(resolution_m > 0)) return Status::InvalidInput("oracle resolution_m must be positive");
  if (!(bounds_margin_m >= 0)) return Status::InvalidInput("oracle bounds_margin_m must be >= 0");
  if (!(update_step_m >= 0)) return Status::InvalidInput("oracle update_step_m must be >= 0");
  return Status::Ok();
}

OraclePerception::OraclePerception(const Scenario& scenario, const OraclePerceptionOptions& options)
    : options_(options) {
  ASV_CHECK(options.Validate().ok(), options.Validate().message());
  const double r = options.resolution_m;
  Aabb keep = scenario.bounds;
  keep.min.array() -= options.bounds_margin_m;
  keep.max.array() += options.bounds_margin_m;
  std::unordered_set<std::int64_t> seen;
  object_visible_.resize(scenario.objects.size());
  for (size_t o = 0; o < scenario.objects.size(); ++o) {
    object_visible_[o] = scenario.objects[o].popup_ttc_s < 0;
    SampleSurface(scenario.objects[o].shape, 0.5 * r, [&](const Eigen::Vector3d& p) {
      if (!keep.Contains(p)) return;
      const Eigen::Vector3i idx = Floor(p, r);
      if (!seen.insert(Key(idx)).second) return;
      const Eigen::Vector3d c = (idx.cast<double>() + Eigen::Vector3d::Constant(0.5)) * r;
      cubes_.push_back(Cube{c, static_cast<int>(o), false});
      buckets_[Key(Floor(c, kBucketM))].push_back(cubes_.size() - 1);
    });
  }
}

std::vector<Eigen::Vector3d> OraclePerception::Update(const Eigen::Vector3d& p_W) {
  std::vector<Eigen::Vector3d> out;
  if (!first_ && options_.update_step_m > 0 && (p_W - last_reveal_W_).norm() < options_.update_step_m) return out;
  last_reveal_W_ = p_W;
  const double h = options_.visibility_horizon_m > 0 ? options_.visibility_horizon_m + options_.update_step_m : 0.0;
  auto take = [&](Cube& c) {
    if (c.revealed || !object_visible_[c.object]) return;
    c.revealed = true;
    ++revealed_count_;
    out.push_back(c.center);
  };
  if (h <= 0) {
    if (!first_) return out;
    for (Cube& c : cubes_) take(c);
    first_ = false;
    return out;
  }
  first_ = false;
  const Eigen::Vector3i lo = Floor(p_W - Eigen::Vector3d::Constant(h), kBucketM);
  const Eigen::Vector3i hi = Floor(p_W + Eigen::Vector3d::Constant(h), kBucketM);
  for (int x = lo.x(); x <= hi.x(); ++x) {
    for (int y = lo.y(); y <= hi.y(); ++y) {
      for (int z = lo.z(); z <= hi.z(); ++z) {
        auto it = buckets_.find(Key(Eigen::Vector3i(x, y, z)));
        if (it == buckets_.end()) continue;
        for (size_t i : it->second) {
          if ((cubes_[i].center - p_W).squaredNorm() <= h * h) take(cubes_[i]);
        }
      }
    }
  }
  return out;
}

std::vector<Eigen::Vector3d> OraclePerception::Reveal(int object_index) {
  std::vector<Eigen::Vector3d> out;
  ASV_CHECK(object_index >= 0 && object_index < static_cast<int>(object_visible_.size()), "bad object index");
  object_visible_[object_index] = true;
  for (Cube& c : cubes_) {
    if (c.object == object_index && !c.revealed) {
      c.revealed = true;
      ++revealed_count_;
      out.push_back(c.center);
    }
  }
  return out;
}

}  // namespace asv::sim
