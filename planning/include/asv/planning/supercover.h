// A boolean voxel map and the validity of the Moving AI 3D benchmark: a state is
// valid in a free voxel, a segment is valid when every voxel its line passes
// through (3D supercover, including the voxels it only touches at an edge or a
// corner) is free. For the benchmark's 26-connected moves between voxel centres
// this is exactly its "no corner cutting" rule (every voxel of the move's
// bounding box free). Coordinates are in voxel units: voxel (i, j, k) is the cube
// [i, i+1) x [j, j+1) x [k, k+1), its centre i + 0.5.
#pragma once

#include <cstdint>
#include <filesystem>
#include <istream>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "asv/core/status.h"
#include "asv/planning/validity.h"

namespace asv::planning {

class OccupancyVoxels {
 public:
  OccupancyVoxels(int nx, int ny, int nz);
  int nx() const { return nx_; }
  int ny() const { return ny_; }
  int nz() const { return nz_; }
  bool Inside(int i, int j, int k) const {
    return i >= 0 && j >= 0 && k >= 0 && i < nx_ && j < ny_ && k < nz_;
  }
  // Outside the grid counts as blocked.
  bool Blocked(int i, int j, int k) const {
    return !Inside(i, j, k) || blocked_[Index(i, j, k)] != 0;
  }
  void SetBlocked(int i, int j, int k, bool blocked);
  std::int64_t CountBlocked() const;

 private:
  std::size_t Index(int i, int j, int k) const {
    return (static_cast<std::size_t>(k) * ny_ + j) * nx_ + i;
  }
  int nx_, ny_, nz_;
  std::vector<std::uint8_t> blocked_;
};

// The most voxels a Moving AI map may declare (one byte each: 256 MB); the
// benchmark's largest maps are well below it. Checked before allocating.
inline constexpr std::int64_t kMaxMovingAiVoxels = std::int64_t{1} << 28;

// Parses a Moving AI .3dmap ("voxel X Y Z" then one "x y z" blocked voxel a line).
// Errors name the file and line; X * Y * Z above kMaxMovingAiVoxels is one.
Result<OccupancyVoxels> LoadMovingAiMap(const std::filesystem::path& path);
// The same from a stream of the file's text: LoadMovingAiMap opens the file and
// calls this with max_voxels = kMaxMovingAiVoxels. `name` stands for the file in
// messages; a header declaring more than `max_voxels` voxels is an error.
Result<OccupancyVoxels> ParseMovingAiMap(std::istream& in, const std::string& name,
                                         std::int64_t max_voxels = kMaxMovingAiVoxels);

struct MovingAiQuery {
  Eigen::Vector3i start, goal;
  double optimal = 0.0;  // 26-connected optimal cost
  double ratio = 0.0;    // the file's ratio column (optimal / straight line)
};
struct MovingAiScenario {
  std::string map_name;  // as written in the file (relative to the .3dscen)
  std::vector<MovingAiQuery> queries;
};
// Parses a .3dscen ("version 1", the map name, then "sx sy sz gx gy gz opt ratio").
Result<MovingAiScenario> LoadMovingAiScenario(const std::filesystem::path& path);

// Every voxel whose closed cube meets the closed segment a-b (the 3D supercover:
// voxels crossed, and voxels only touched at a face, an edge or a corner), in
// order along the segment, without repeats. Coordinates in voxel units.
std::vector<Eigen::Vector3i> SupercoverVoxels(const Eigen::Vector3d& a, const Eigen::Vector3d& b);

class SupercoverValidityChecker final : public ValidityChecker {
 public:
  // `voxels` must outlive the checker.
  explicit SupercoverValidityChecker(const OccupancyVoxels* voxels);
  Aabb Bounds() const override;
  bool StateValid(const Eigen::Vector3d& p) const override;
  bool MotionValid(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const override;
  // Distance to the boundary of the containing voxel when free, else 0 (voxel
  // units); the benchmark keeps no clearance, so this only orders states.
  double Clearance(const Eigen::Vector3d& p) const override;
  double MaxYawChange() const override { return 3.141592653589793; }
  double Resolution() const override { return 1.0; }

 private:
  const OccupancyVoxels* voxels_;
};

}  // namespace asv::planning
