// RasterizeScenario: the known map of the paper's simulated plant tests (a
// prior map from exact scene geometry, optionally revealed within a visibility
// horizon), and the analytic truth for the mapping tests.
#include <algorithm>
#include <cmath>

#include "asv/core/scenario.h"
#include "asv/mapping/voxel_grid.h"
#include "surface.h"

namespace asv::mapping {

namespace {

bool WithinHorizon(const RasterizeOptions& o, const Eigen::Vector3d& c) {
  return o.horizon_m <= 0.0 || (c - o.horizon_center_W).norm() <= o.horizon_m;
}

}  // namespace

bool CubeTouchesSurface(const Shape& shape, const Eigen::Vector3d& c, double res) {
  // Cubes are closed: a surface lying on a face touches both cubes that share
  // it (the tolerance absorbs the rounding of cube centres such as -0.35).
  const double h = 0.5 * res * (1.0 + 1e-9);
  const double sd = shape.SignedDistance(c);
  // The inscribed ball (radius h) holds a surface point: touching for sure.
  if (std::abs(sd) <= h) return true;
  // Beyond the circumscribed ball (radius h sqrt 3): no surface point in the cube.
  if (std::abs(sd) > h * std::sqrt(3.0)) return false;
  if (shape.type == ShapeType::kPlane) {
    // The infinite plane crosses the cube when its corners lie on both sides;
    // the finite rectangle reaches the cube when the centre's in-plane
    // coordinates are within the half extents plus the cube's reach along u, v.
    const Eigen::Vector3d n = shape.normal.normalized();
    Eigen::Vector3d u, v;
    shape.PlaneAxes(&u, &v);
    const Eigen::Vector3d d = c - shape.center;
    const double reach_n = h * n.cwiseAbs().sum();
    if (std::abs(d.dot(n)) > reach_n) return false;
    return std::abs(d.dot(u)) <= 0.5 * shape.size.x() + h * u.cwiseAbs().sum() &&
           std::abs(d.dot(v)) <= 0.5 * shape.size.y() + h * v.cwiseAbs().sum();
  }
  // Solids: a sign change of the signed distance over a 3 x 3 x 3 lattice of the
  // cube (corners, edge and face midpoints) shows the surface passes through it.
  bool inside = false, outside = false;
  for (int z = -1; z <= 1; ++z) {
    for (int y = -1; y <= 1; ++y) {
      for (int x = -1; x <= 1; ++x) {
        const double s = shape.SignedDistance(c + h * Eigen::Vector3d(x, y, z));
        if (s <= 0.0) inside = true;
        if (s >= 0.0) outside = true;
        if (inside && outside) return true;
      }
    }
  }
  return false;
}

Status RasterizeOptions::Validate() const {
  if (!std::isfinite(horizon_m) || !horizon_center_W.allFinite()) {
    return Status::InvalidInput("RasterizeScenario: horizon must be finite");
  }
  if (clip_min.hasNaN() || clip_max.hasNaN()) return Status::InvalidInput("RasterizeScenario: clip box has NaN corners");
  return Status::Ok();
}

Status RasterizeScenario(const Scenario& scenario, const RasterizeOptions& options, VoxelGrid* grid) {
  if (grid == nullptr) return Status::InvalidInput("RasterizeScenario: no grid");
  ASV_RETURN_IF_ERROR(options.Validate());
  const double res = grid->resolution();
  auto for_cubes_in = [&](const Aabb& box, auto&& f) {
    Aabb b = box;
    b.min = b.min.cwiseMax(options.clip_min);
    b.max = b.max.cwiseMin(options.clip_max);
    if ((b.min.array() > b.max.array()).any()) return;
    if (options.horizon_m > 0.0) {
      b.min = b.min.cwiseMax((options.horizon_center_W.array() - options.horizon_m).matrix());
      b.max = b.max.cwiseMin((options.horizon_center_W.array() + options.horizon_m).matrix());
      if ((b.min.array() > b.max.array()).any()) return;
    }
    const Eigen::Vector3i lo = grid->CubeIndex(b.min);
    const Eigen::Vector3i hi = grid->CubeIndex(b.max);
    for (int z = lo.z(); z <= hi.z(); ++z) {
      for (int y = lo.y(); y <= hi.y(); ++y) {
        for (int x = lo.x(); x <= hi.x(); ++x) {
          const Eigen::Vector3d c = grid->CubeCenter({x, y, z});
          const bool clipped_in = (c.array() >= options.clip_min.array()).all() &&
                                  (c.array() <= options.clip_max.array()).all();
          if (clipped_in && WithinHorizon(options, c)) f(c);
        }
      }
    }
  };
  std::vector<Eigen::Vector3d> cubes;
  if (options.mark_free) {
    for_cubes_in(scenario.bounds, [&](const Eigen::Vector3d& c) {
      if (grid->StateAt(c) != CellState::kObstacle) cubes.push_back(c);
    });
    grid->SetStates(cubes, CellState::kFree);
    cubes.clear();
  }
  for (const SceneObject& obj : scenario.objects) {
    Aabb b = obj.shape.Bounds();
    b.min.array() -= res;
    b.max.array() += res;
    for_cubes_in(b, [&](const Eigen::Vector3d& c) {
      if (CubeTouchesSurface(obj.shape, c, res)) cubes.push_back(c);
    });
  }
  grid->SetStates(cubes, CellState::kObstacle);  // one distance-field update for all
  return Status::Ok();
}

}  // namespace asv::mapping
