// Oracle perception (the paper's simulated plant tests, section 2: "we assumed a
// known map associated with a visibility horizon"): the ground-truth geometry of
// the scenario, cut into map cubes, is revealed to the mapping as the vehicle
// comes within the visibility horizon of it. Output is the centres of the cubes
// to set as obstacles (mapping's VoxelGrid::SetStates), so sim need not link the
// mapping module. Surfaces are sampled at half a cube so every cube a surface
// touches is found. Cubes farther than `bounds_margin_m` outside the scenario's
// bounds (e.g. the ground under a plant whose bounds start at 1 m) are left out:
// the planner never goes there. Pop-up objects (popup_ttc_s >= 0) stay hidden
// until Reveal() is called for them; then they are revealed whole.
// Frames: world W, metres. Deterministic (no randomness). Not thread-safe.
#pragma once

#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>

#include "asv/core/scenario.h"

namespace asv::sim {

struct OraclePerceptionOptions {
  double resolution_m = 0.10;  // the map's cube edge
  // <= 0: everything is revealed at the first update. Defaults to the scenario's.
  double visibility_horizon_m = 0.0;
  double bounds_margin_m = 0.5;
  // Reveal in batches: an update that finds the vehicle less than this far from
  // the last revealing update returns nothing; a revealing update reveals within
  // the horizon plus this distance, so every cube within the horizon of the
  // vehicle is always revealed (a superset by at most this margin). Fewer, larger
  // map updates: each SetStates costs a distance-field wavefront. 0: every update.
  double update_step_m = 0.0;
  Status Validate() const;
};

class OraclePerception {
 public:
  OraclePerception(const Scenario& scenario, const OraclePerceptionOptions& options);

  // Cube centres (W) newly within the horizon of the vehicle at p_W, each cube
  // returned once over the run; hidden pop-up objects are skipped.
  std::vector<Eigen::Vector3d> Update(const Eigen::Vector3d& p_W);
  // Makes pop-up object `index` (into scenario.objects) visible; its cubes are
  // returned whole (regardless of the horizon).
  std::vector<Eigen::Vector3d> Reveal(int object_index);

  std::size_t total_cubes() const { return cubes_.size(); }
  std::size_t revealed_cubes() const { return revealed_count_; }

 private:
  struct Cube {
    Eigen::Vector3d center;
    int object = 0;
    bool revealed = false;
  };
  std::vector<Cube> cubes_;
  // Coarse buckets of cube indices (bucket edge kBucketM) to visit only cubes near the horizon.
  std::unordered_map<std::int64_t, std::vector<std::size_t>> buckets_;
  std::vector<bool> object_visible_;
  OraclePerceptionOptions options_;
  std::size_t revealed_count_ = 0;
  bool first_ = true;
  Eigen::Vector3d last_reveal_W_ = Eigen::Vector3d::Zero();
};

}  // namespace asv::sim
