// Trajectory metrics as the evo tool computes them (`asv eval traj`):
// time association, Umeyama alignment, ATE (APE of the translation part) and RPE.
//
// - Association (evo sync.associate_trajectories): each pose of the shorter
//   trajectory is paired with the nearest time stamp of the longer one when they
//   differ by at most max_time_diff_s. Trajectories without time stamps (KITTI)
//   are paired by index and must have the same length.
// - Alignment (Umeyama 1991, "Least-squares estimation of transformation
//   parameters between two point patterns"): the similarity (R, t, s) minimising
//   sum |p_ref - (s R p_est + t)|^2 over the associated positions; s = 1 for se3.
//   The aligned estimate is T_W_B' = [s R | t] * T_W_B (rotation R R_est).
// - ATE: |p_ref_i - p_est_i'| over associated poses, metres.
// - RPE (evo metrics.RPE, consecutive pairs, pairs chosen on the estimate):
//   E = (Q_i^-1 Q_j)^-1 (P_i^-1 P_j) for reference Q and aligned estimate P;
//   translation error |t(E)| metres, rotation error angle(E) degrees.
//   Pairs with delta in frames: i = 0, d, 2d, ...; consecutive ids paired.
//   Pairs with delta in metres: walking the estimate, an id is taken each time
//   the path length accumulated since the last id (from the first pose at the
//   start) reaches delta; consecutive ids are paired.
#pragma once

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "asv/core/pose.h"
#include "asv/core/status.h"
#include "asv/datasets/trajectory.h"

namespace asv::datasets {

enum class Alignment { kNone, kSe3, kSim3 };
Result<Alignment> ParseAlignment(const std::string& name);  // "none", "se3", "sim3"
const char* AlignmentName(Alignment a);

// Index pairs (reference, estimate) of associated poses, in time order.
struct Association {
  std::vector<std::size_t> ref_index;
  std::vector<std::size_t> est_index;
  std::size_t size() const { return ref_index.size(); }
};

// InvalidInput when nothing associates or (by index) the lengths differ.
// Precondition: time stamps strictly increasing (the readers guarantee it).
Result<Association> AssociateTrajectories(const Trajectory& ref, const Trajectory& est,
                                          double max_time_diff_s);

// p_dst ~ scale * R * p_src + t.
struct Similarity3 {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  double scale = 1.0;
  Eigen::Vector3d Apply(const Eigen::Vector3d& p) const { return scale * (R * p) + t; }
};

// Umeyama alignment of src onto dst (equal sizes). InvalidInput when fewer than
// 3 points or all points coincide (no unique solution). kNone gives identity.
Result<Similarity3> UmeyamaAlignment(const std::vector<Eigen::Vector3d>& src,
                                     const std::vector<Eigen::Vector3d>& dst, Alignment mode);

// Statistics of a list of errors as evo prints them (median of an even count is
// the mean of the two middle values; std is the population deviation).
struct ErrorStats {
  double rmse = 0.0, mean = 0.0, median = 0.0, std = 0.0, min = 0.0, max = 0.0;
  std::size_t n = 0;
};
ErrorStats ComputeErrorStats(std::vector<double> errors);

enum class RpeUnit { kMeters, kFrames };
Result<RpeUnit> ParseRpeUnit(const std::string& name);  // "m" or "frames"

struct RpeOptions {
  double delta = 1.0;  // metres or frames (then a positive integer)
  RpeUnit unit = RpeUnit::kFrames;
  bool pairs_from_reference = false;  // evo's default: pairs chosen on the estimate
  Status Validate() const;
};

struct RpeResult {
  ErrorStats trans_m;
  ErrorStats rot_deg;
  // Translation error per metre of reference path between the pair, percent
  // (pairs whose reference path is shorter than 1 mm are left out).
  ErrorStats trans_pct;
  std::vector<std::pair<std::size_t, std::size_t>> pairs;  // indices into the associated lists
};

// RPE of associated, equally long pose lists (ref[i] with est[i]).
// InvalidInput when no pair reaches delta.
Result<RpeResult> ComputeRpe(const std::vector<Transform>& ref, const std::vector<Transform>& est,
                             const RpeOptions& options);

// The KITTI odometry benchmark's segment errors (devkit evaluate_odometry.cpp,
// calcSequenceErrors): for every first frame i and every segment length L, the
// last frame j is the first whose reference path length from i exceeds L; the
// error E = (P_i^-1 P_j)^-1 (Q_i^-1 Q_j) of the estimate P against the
// reference Q gives |t(E)| / L and angle(E) / L. The lengths are the
// benchmark's 100, 200, ..., 800 m when the reference path holds at least one
// 100 m segment, else 10 m (a short sequence). The devkit starts segments
// every 10th frame; here every frame starts one (more segments, same
// expectation). Poses are associated lists of equal size (ref[i] with est[i]).
struct KittiSegmentErrors {
  std::vector<double> lengths_m;  // the segment lengths used
  std::size_t segments = 0;       // segments that fit (0: none; the means are then 0)
  double t_rel_pct = 0.0;         // mean of |t(E)| / L, percent
  double r_rel_deg_per_100m = 0.0;  // mean of angle(E) / L, degrees per 100 m
};
KittiSegmentErrors ComputeKittiSegmentErrors(const std::vector<Transform>& ref, const std::vector<Transform>& est);

struct TrajectoryEvalOptions {
  Alignment alignment = Alignment::kSe3;
  double max_time_diff_s = 0.01;  // evo's default
  bool compute_rpe = true;
  RpeOptions rpe;
  Status Validate() const;
};

struct TrajectoryEvaluation {
  std::size_t n_ref = 0, n_est = 0, n_matched = 0;
  Alignment alignment = Alignment::kSe3;
  Similarity3 T_ref_est;  // the alignment applied to the estimate
  ErrorStats ate_m;
  // False when RPE was not asked for or no pose pair reached the delta (a
  // trajectory shorter than delta); rpe_status then says why. ATE is still valid.
  bool has_rpe = false;
  Status rpe_status;
  RpeResult rpe;
  double ref_path_length_m = 0.0;  // over the associated reference poses
};

// Associates, aligns the estimate to the reference, and computes ATE and RPE
// (RPE on the aligned estimate; a rigid alignment leaves it unchanged, sim3 fixes
// the estimate's scale). Fails on invalid options, no association or a failed
// alignment; an RPE without pairs only clears has_rpe.
Result<TrajectoryEvaluation> EvaluateTrajectory(const Trajectory& ref, const Trajectory& est,
                                                const TrajectoryEvalOptions& options);

}  // namespace asv::datasets
