// solveRRT of Algorithm 1 (section 1.2): one RRT-family solve from q_init to
// q_goal, behind one interface. Implementations: our RRT-Connect on the
// validity checker's distance-certified motion checks (RrtConnectSolver, the
// default) and OMPL's RRTConnect, RRT*, InformedRRT* and BIT* through the same
// checker (MakeOmplSolver, ompl_solvers.cc; OMPL stays out of this header).
// Positions in the checker's frame (world, metres; voxel units for Moving AI).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "asv/core/random.h"
#include "asv/core/status.h"
#include "asv/planning/stop_condition.h"
#include "asv/planning/validity.h"

namespace asv::planning {

enum class SolveStatus {
  kExact,         // the path reaches the goal
  kPartial,       // stopped before reaching it: the path ends as close as we got
  kInvalidStart,  // the start is outside the bounds or not valid
  kInvalidGoal,   // the goal is outside the bounds or not valid
};
const char* SolveStatusName(SolveStatus s);

struct SolveResult {
  SolveStatus status = SolveStatus::kPartial;
  std::vector<Eigen::Vector3d> points;  // start first; empty for invalid start/goal
  double distance_to_goal = 0.0;        // of the last point, metres
  std::string message;
};

enum class PlannerType { kRrtConnect, kOmplRrtConnect, kOmplRrtStar, kOmplInformedRrtStar, kOmplBitStar };
const char* PlannerTypeName(PlannerType t);
// "rrtconnect" (ours), "ompl-rrtconnect", "ompl-rrtstar", "ompl-informedrrtstar", "ompl-bitstar".
Result<PlannerType> ParsePlannerType(const std::string& name);

struct RrtOptions {
  // Maximum extension of one tree step, metres; <= 0: 0.2 x the diagonal of the
  // bounds (OMPL's default range).
  double range_m = 0.0;
  // Try the straight segment start-goal before growing trees.
  bool try_direct = true;
  // Upper bound on tree nodes (memory bound); the solve stops partial beyond it.
  int max_nodes = 200000;
  Status Validate() const;
};

class RrtSolver {
 public:
  virtual ~RrtSolver() = default;
  // One solve; stops exact as soon as a path exists (our RRT-Connect) or when
  // `stop` says so (OMPL's asymptotically optimal planners keep improving until
  // then). `seed` makes it repeatable.
  virtual SolveResult Solve(const Eigen::Vector3d& start, const Eigen::Vector3d& goal,
                            const StopCondition& stop, std::uint64_t seed) = 0;
  // True when Solve keeps optimising until the stop condition (RRT*, BIT*):
  // Refine_RRT then gives it the whole budget instead of restarting it.
  virtual bool Anytime() const = 0;
  virtual PlannerType type() const = 0;
};

// Our RRT-Connect (Kuffner and LaValle) on `checker`, which must outlive it.
// Enforces the checker's pitch limit per edge and its yaw-change limit at every
// tree vertex and at the junction of the two trees.
std::unique_ptr<RrtSolver> MakeRrtConnectSolver(const ValidityChecker* checker,
                                                const RrtOptions& options = {});
// An OMPL planner on a 3D real vector space over checker->Bounds(), with a state
// validity checker and a motion validator that call `checker`, optimising path
// length. Precondition: type != kRrtConnect.
std::unique_ptr<RrtSolver> MakeOmplSolver(PlannerType type, const ValidityChecker* checker,
                                          const RrtOptions& options = {});
std::unique_ptr<RrtSolver> MakeSolver(PlannerType type, const ValidityChecker* checker,
                                      const RrtOptions& options = {});

// Checks that start and goal are valid; the status of a solve that cannot start.
// kExact means both are fine.
SolveStatus CheckEndpoints(const ValidityChecker& checker, const Eigen::Vector3d& start,
                           const Eigen::Vector3d& goal, std::string* message);

// The yaw-change limit along a polyline (between consecutive segments).
bool YawLimitOk(const ValidityChecker& checker, const std::vector<Eigen::Vector3d>& pts);

}  // namespace asv::planning
