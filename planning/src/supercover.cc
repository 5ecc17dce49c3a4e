#include "asv/planning/supercover.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

namespace asv::planning {

OccupancyVoxels::OccupancyVoxels(int nx, int ny, int nz)
    : nx_(nx), ny_(ny), nz_(nz),
      blocked_(static_cast<std::size_t>(nx) * ny * nz, 0) {
  ASV_CHECK(nx > 0 && ny > 0 && nz > 0, "voxel grid dimensions must be positive");
}

void OccupancyVoxels::SetBlocked(int i, int j, int k, bool blocked) {
  ASV_CHECK(Inside(i, j, k), "SetBlocked outside the grid");
  blocked_[Index(i, j, k)] = blocked ? 1 : 0;
}

std::int64_t OccupancyVoxels::CountBlocked() const {
  return std::count(blocked_.begin(), blocked_.end(), std::uint8_t{1});
}

Result<OccupancyVoxels> LoadMovingAiMap(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) return Status::NotFound(fmt::format("{}: cannot open the Moving AI map", path.string()));
  return ParseMovingAiMap(in, path.string());
}

Result<OccupancyVoxels> ParseMovingAiMap(std::istream& in, const std::string& name, std::int64_t max_voxels) {
  std::string line;
  int line_no = 0;
  std::optional<OccupancyVoxels> grid;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::istringstream ss(line);
    if (!grid) {
      std::string word;
      int x = 0, y = 0, z = 0;
      if (!(ss >> word >> x >> y >> z) || word != "voxel" || x <= 0 || y <= 0 || z <= 0 ||
          static_cast<std::int64_t>(x) * y * z > max_voxels) {
        return Status::InvalidInput(fmt::format(
            "{}:{}: expected the header 'voxel X Y Z' with positive sizes, at most {} voxels in all", name,
            line_no, max_voxels));
      }
      grid.emplace(x, y, z);
      continue;
    }
    int x = 0, y = 0, z = 0;
    std::string rest;
    if (!(ss >> x >> y >> z) || (ss >> rest)) {
      return Status::InvalidInput(
          fmt::format("{}:{}: expected a blocked voxel 'x y z'", name, line_no));
    }
    if (!grid->Inside(x, y, z)) {
      return Status::InvalidInput(fmt::format("{}:{}: voxel ({}, {}, {}) outside the {}x{}x{} map",
                                              name, line_no, x, y, z, grid->nx(),
                                              grid->ny(), grid->nz()));
    }
    grid->SetBlocked(x, y, z, true);
  }
  if (!grid) return Status::InvalidInput(fmt::format("{}: empty Moving AI map", name));
  return std::move(*grid);
}

Result<MovingAiScenario> LoadMovingAiScenario(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) {
    return Status::NotFound(fmt::format("{}: cannot open the Moving AI scenario", path.string()));
  }
  MovingAiScenario out;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::istringstream ss(line);
    if (line_no == 1) {
      std::string word;
      int v = 0;
      if (!(ss >> word >> v) || word != "version") {
        return Status::InvalidInput(
            fmt::format("{}:1: expected 'version N'", path.string()));
      }
      continue;
    }
    if (out.map_name.empty()) {
      ss >> out.map_name;
      continue;
    }
    MovingAiQuery q;
    std::string rest;
    if (!(ss >> q.start.x() >> q.start.y() >> q.start.z() >> q.goal.x() >> q.goal.y() >>
          q.goal.z() >> q.optimal >> q.ratio) ||
        (ss >> rest) || !(q.optimal >= 0.0)) {
      return Status::InvalidInput(fmt::format(
          "{}:{}: expected 'sx sy sz gx gy gz optimal ratio'", path.string(), line_no));
    }
    out.queries.push_back(q);
  }
  if (out.map_name.empty()) {
    return Status::InvalidInput(fmt::format("{}: no map name", path.string()));
  }
  return out;
}

namespace {

constexpr double kTouchEps = 1e-9;  // voxel units: a coordinate this close to an integer is on a face

// Calls f for every voxel whose closed cube contains p (1, 2, 4 or 8 voxels).
template <typename F>
bool VisitContaining(const Eigen::Vector3d& p, F&& f) {
  int lo[3], hi[3];
  for (int a = 0; a < 3; ++a) {
    const double r = std::round(p[a]);
    if (std::abs(p[a] - r) <= kTouchEps) {
      lo[a] = static_cast<int>(r) - 1;
      hi[a] = static_cast<int>(r);
    } else {
      lo[a] = hi[a] = static_cast<int>(std::floor(p[a]));
    }
  }
  for (int k = lo[2]; k <= hi[2]; ++k) {
    for (int j = lo[1]; j <= hi[1]; ++j) {
      for (int i = lo[0]; i <= hi[0]; ++i) {
        if (!f(i, j, k)) return false;
      }
    }
  }
  return true;
}

// The supercover as the union, over the sample points of the segment, of the
// voxels whose closed cube contains them. The samples are every parameter t where
// the segment crosses a grid plane (x, y or z integer) and the midpoints between
// consecutive crossings: between two crossings the segment stays inside one
// voxel's closure in every axis, so these samples see every voxel it meets.
template <typename F>
bool VisitSupercoverImpl(const Eigen::Vector3d& a, const Eigen::Vector3d& b, F&& f) {
  std::vector<double> ts = {0.0, 1.0};
  const Eigen::Vector3d d = b - a;
  for (int ax = 0; ax < 3; ++ax) {
    if (std::abs(d[ax]) < 1e-15) continue;
    const double lo = std::min(a[ax], b[ax]), hi = std::max(a[ax], b[ax]);
    for (double c = std::ceil(lo); c <= hi; c += 1.0) {
      const double t = (c - a[ax]) / d[ax];
      if (t > 0.0 && t < 1.0) ts.push_back(t);
    }
  }
  std::sort(ts.begin(), ts.end());
  for (std::size_t i = 0; i < ts.size(); ++i) {
    if (!VisitContaining(a + d * ts[i], f)) return false;
    if (i + 1 < ts.size() && ts[i + 1] - ts[i] > 1e-12) {
      if (!VisitContaining(a + d * (0.5 * (ts[i] + ts[i + 1])), f)) return false;
    }
  }
  return true;
}

}  // namespace

std::vector<Eigen::Vector3i> SupercoverVoxels(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  std::vector<Eigen::Vector3i> out;
  VisitSupercoverImpl(a, b, [&](int i, int j, int k) {
    const Eigen::Vector3i v(i, j, k);
    // Repeats are always recent (the samples are ordered along the segment).
    const std::size_t from = out.size() > 16 ? out.size() - 16 : 0;
    if (std::find(out.begin() + static_cast<std::ptrdiff_t>(from), out.end(), v) == out.end()) {
      out.push_back(v);
    }
    return true;
  });
  return out;
}

SupercoverValidityChecker::SupercoverValidityChecker(const OccupancyVoxels* voxels)
    : voxels_(voxels) {
  ASV_CHECK(voxels_ != nullptr, "SupercoverValidityChecker needs voxels");
}

Aabb SupercoverValidityChecker::Bounds() const {
  Aabb b;
  b.min = Eigen::Vector3d::Zero();
  b.max = Eigen::Vector3d(voxels_->nx(), voxels_->ny(), voxels_->nz());
  return b;
}

bool SupercoverValidityChecker::StateValid(const Eigen::Vector3d& p) const {
  return VisitContaining(p, [&](int i, int j, int k) { return !voxels_->Blocked(i, j, k); });
}

bool SupercoverValidityChecker::MotionValid(const Eigen::Vector3d& a,
                                            const Eigen::Vector3d& b) const {
  return VisitSupercoverImpl(a, b, [&](int i, int j, int k) { return !voxels_->Blocked(i, j, k); });
}

double SupercoverValidityChecker::Clearance(const Eigen::Vector3d& p) const {
  if (!StateValid(p)) return 0.0;
  double m = 1.0;
  for (int a = 0; a < 3; ++a) {
    const double f = p[a] - std::floor(p[a]);
    m = std::min({m, f, 1.0 - f});
  }
  return m;
}

}  // namespace asv::planning
