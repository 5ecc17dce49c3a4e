#include "turn_sweep.h"

#include <algorithm>
#include <cmath>

#include "asv/core/pose.h"
#include "asv/core/vehicle_body.h"

namespace asv::executive {

namespace {

// One outline of TurnSweepUnknown: the body's box grown by `grow` on every
// side, swept from yaw_from by `turn`; a sample counts when `counts` (its
// offset from p_W) holds and it lies in an unknown cube.
template <typename Counts>
std::optional<Eigen::Vector3d> SweepOutline(const mapping::VoxelGrid& grid, const Eigen::Vector3d& p_W,
                                            double yaw_from, double turn, double grow, const Counts& counts) {
  const Eigen::Vector3d body = VehicleBodySize();
  const double hx = 0.5 * body.x() + grow, hy = 0.5 * body.y() + grow;
  const double h = 0.5 * grid.resolution();
  // Strictly inside the grown box's height (a cube touching only its top or bottom face is not in the way).
  const double half_z = 0.5 * body.z() + grow - 1e-3;
  const int nz = std::max(1, static_cast<int>(std::ceil(half_z / h)));
  const int nx = std::max(1, static_cast<int>(std::ceil(2 * hx / h)));
  const int ny = std::max(1, static_cast<int>(std::ceil(2 * hy / h)));
  const int steps = std::max(1, static_cast<int>(std::ceil(std::abs(turn) / 0.1)));
  // The outline in the body frame: the four sides, every half cube.
  auto outline = [&](int i) -> Eigen::Vector2d {
    if (i < nx) return {-hx + 2 * hx * i / nx, -hy};
    i -= nx;
    if (i < ny) return {hx, -hy + 2 * hy * i / ny};
    i -= ny;
    if (i < nx) return {hx - 2 * hx * i / nx, hy};
    i -= nx;
    return {-hx, hy - 2 * hy * i / ny};
  };
  const int n_outline = 2 * (nx + ny);
  for (int k = 1; k <= steps; ++k) {
    const double yaw = yaw_from + turn * k / steps;
    const double c = std::cos(yaw), s = std::sin(yaw);
    for (int i = 0; i < n_outline; ++i) {
      const Eigen::Vector2d b = outline(i);
      const Eigen::Vector2d d(c * b.x() - s * b.y(), s * b.x() + c * b.y());
      for (int iz = -nz; iz <= nz; ++iz) {
        const Eigen::Vector3d off(d.x(), d.y(), half_z * iz / nz);
        if (!counts(off)) continue;
        const Eigen::Vector3d q = p_W + off;
        if (grid.StateAt(q) == mapping::CellState::kUnknown) return q;
      }
    }
  }
  return std::nullopt;
}

}  // namespace

std::optional<Eigen::Vector3d> TurnSweepUnknown(const mapping::VoxelGrid& grid, const Eigen::Vector3d& p_W,
                                                double yaw_from, double yaw_to, double margin_m) {
  const double turn = WrapAngle(yaw_to - yaw_from);
  if (!(std::abs(turn) >= 1e-3)) return std::nullopt;
  const double m = std::isfinite(margin_m) ? std::clamp(margin_m, 0.0, kTurnSweepMarginMaxM) : 0.0;
  const Eigen::Vector3d half = 0.5 * VehicleBodySize();
  const double c0 = std::cos(yaw_from), s0 = std::sin(yaw_from);
  // How far an offset from p_W lies outside the body's box at yaw_from, per axis (0 inside).
  auto outside_start = [&](const Eigen::Vector3d& off) {
    const double u = c0 * off.x() + s0 * off.y(), v = -s0 * off.x() + c0 * off.y();
    return Eigen::Vector3d(std::max(0.0, std::abs(u) - half.x()), std::max(0.0, std::abs(v) - half.y()),
                           std::max(0.0, std::abs(off.z()) - half.z()));
  };
  // The hull itself: points it enters beyond the starting box.
  if (auto q = SweepOutline(grid, p_W, yaw_from, turn, 0.0, [&](const Eigen::Vector3d& off) {
        return outside_start(off).head<2>().maxCoeff() > kTurnSweepToleranceM;
      }))
    return q;
  if (!(m > 0)) return std::nullopt;
  // The hull grown by the margin: points the turn brings within the margin
  // that lay farther than it from the box at the start.
  return SweepOutline(grid, p_W, yaw_from, turn, m, [&](const Eigen::Vector3d& off) {
    return outside_start(off).norm() > m + kTurnSweepToleranceM;
  });
}

std::optional<Eigen::Vector3d> TranslationSweepUnknown(const mapping::VoxelGrid& grid, const Eigen::Vector3d& p_W,
                                                       const Eigen::Vector3d& q_W, double yaw_rad) {
  const Eigen::Vector3d body = VehicleBodySize();
  const double hx = 0.5 * body.x(), hy = 0.5 * body.y();
  const double h = 0.5 * grid.resolution();
  const double half_z = 0.5 * body.z() - 1e-3;
  const int nx = std::max(1, static_cast<int>(std::ceil(2 * hx / h)));
  const int ny = std::max(1, static_cast<int>(std::ceil(2 * hy / h)));
  const int nz = std::max(1, static_cast<int>(std::ceil(half_z / h)));
  const int steps = std::max(1, static_cast<int>(std::ceil((q_W - p_W).norm() / h)));
  const double c = std::cos(yaw_rad), s = std::sin(yaw_rad);
  const double tol = kTurnSweepToleranceM;
  for (int k = 1; k <= steps; ++k) {
    const Eigen::Vector3d centre = p_W + (q_W - p_W) * (static_cast<double>(k) / steps);
    for (int ix = 0; ix <= nx; ++ix) {
      for (int iy = 0; iy <= ny; ++iy) {
        const double bx = -hx + 2 * hx * ix / nx, by = -hy + 2 * hy * iy / ny;
        const Eigen::Vector2d d(c * bx - s * by, s * bx + c * by);
        for (int iz = -nz; iz <= nz; ++iz) {
          const Eigen::Vector3d pt = centre + Eigen::Vector3d(d.x(), d.y(), half_z * iz / nz);
          // Inside the box at the start (with the tolerance): the body's own space.
          const Eigen::Vector3d r = pt - p_W;
          const double u = c * r.x() + s * r.y(), v = -s * r.x() + c * r.y();
          if (std::abs(u) <= hx + tol && std::abs(v) <= hy + tol && std::abs(r.z()) <= half_z + tol) continue;
          if (grid.StateAt(pt) == mapping::CellState::kUnknown) return pt;
        }
      }
    }
  }
  return std::nullopt;
}

}  // namespace asv::executive
