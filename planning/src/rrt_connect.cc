// Our RRT-Connect (Kuffner and LaValle 2000) for solveRRT of Algorithm 1: two
// trees, one from the start and one from the goal, alternately extended towards a
// uniform sample and greedily connected to each other. Collision checks are the
// validity checker's motion checks (sphere tracing on the grid's distance field
// for ClearanceValidityChecker), which keeps a solve in open space to a few
// hundred distance lookups.
#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "asv/planning/rrt.h"

namespace asv::planning {

const char* SolveStatusName(SolveStatus s) {
  switch (s) {
    case SolveStatus::kExact: return "exact";
    case SolveStatus::kPartial: return "partial";
    case SolveStatus::kInvalidStart: return "invalid_start";
    case SolveStatus::kInvalidGoal: return "invalid_goal";
  }
  return "partial";
}

const char* PlannerTypeName(PlannerType t) {
  switch (t) {
    case PlannerType::kRrtConnect: return "rrtconnect";
    case PlannerType::kOmplRrtConnect: return "ompl-rrtconnect";
    case PlannerType::kOmplRrtStar: return "ompl-rrtstar";
    case PlannerType::kOmplInformedRrtStar: return "ompl-informedrrtstar";
    case PlannerType::kOmplBitStar: return "ompl-bitstar";
  }
  return "rrtconnect";
}

Result<PlannerType> ParsePlannerType(const std::string& name) {
  for (PlannerType t : {PlannerType::kRrtConnect, PlannerType::kOmplRrtConnect,
                        PlannerType::kOmplRrtStar, PlannerType::kOmplInformedRrtStar,
                        PlannerType::kOmplBitStar}) {
    if (name == PlannerTypeName(t)) return t;
  }
  return Status::InvalidInput(fmt::format(
      "unknown planner '{}' (rrtconnect, ompl-rrtconnect, ompl-rrtstar, ompl-informedrrtstar, "
      "ompl-bitstar)",
      name));
}

SolveStatus CheckEndpoints(const ValidityChecker& checker, const Eigen::Vector3d& start,
                           const Eigen::Vector3d& goal, std::string* message) {
  const Aabb b = checker.Bounds();
  auto where = [](const Eigen::Vector3d& p) {
    return fmt::format("({:.3f}, {:.3f}, {:.3f})", p.x(), p.y(), p.z());
  };
  if (!b.Contains(start)) {
    if (message) *message = "start " + where(start) + " is outside the search space";
    return SolveStatus::kInvalidStart;
  }
  if (!checker.StateValid(start)) {
    if (message) *message = "start " + where(start) + " is inside or too close to an obstacle";
    return SolveStatus::kInvalidStart;
  }
  if (!b.Contains(goal)) {
    if (message) *message = "goal " + where(goal) + " is outside the search space";
    return SolveStatus::kInvalidGoal;
  }
  if (!checker.StateValid(goal)) {
    if (message) *message = "goal " + where(goal) + " is inside or too close to an obstacle";
    return SolveStatus::kInvalidGoal;
  }
  return SolveStatus::kExact;
}

bool YawLimitOk(const ValidityChecker& checker, const std::vector<Eigen::Vector3d>& pts) {
  const double max_yaw = checker.MaxYawChange();
  if (max_yaw >= 3.141592653589793) return true;
  for (std::size_t i = 1; i + 1 < pts.size(); ++i) {
    if (YawChange(pts[i - 1], pts[i], pts[i + 1]) > max_yaw + 1e-9) return false;
  }
  return true;
}

namespace {

struct Tree {
  std::vector<Eigen::Vector3d> pos;
  std::vector<int> parent;
  int Nearest(const Eigen::Vector3d& q) const {
    int best = 0;
    double best_d = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < pos.size(); ++i) {
      const double d = (pos[i] - q).squaredNorm();
      if (d < best_d) {
        best_d = d;
        best = static_cast<int>(i);
      }
    }
    return best;
  }
  void Add(const Eigen::Vector3d& p, int par) {
    pos.push_back(p);
    parent.push_back(par);
  }
  // Root-to-node order.
  std::vector<Eigen::Vector3d> Branch(int i) const {
    std::vector<Eigen::Vector3d> out;
    for (; i >= 0; i = parent[i]) out.push_back(pos[i]);
    std::reverse(out.begin(), out.end());
    return out;
  }
};

enum class ExtendResult { kTrapped, kAdvanced, kReached };

class RrtConnectSolver final : public RrtSolver {
 public:
  RrtConnectSolver(const ValidityChecker* checker, const RrtOptions& options)
      : checker_(checker), options_(options) {
    ASV_CHECK(checker_ != nullptr, "RRT-Connect needs a validity checker");
    const Aabb b = checker_->Bounds();
    range_ = options_.range_m > 0.0 ? options_.range_m : 0.2 * (b.max - b.min).norm();
    max_yaw_ = checker_->MaxYawChange();
  }

  bool Anytime() const override { return false; }
  PlannerType type() const override { return PlannerType::kRrtConnect; }

  SolveResult Solve(const Eigen::Vector3d& start, const Eigen::Vector3d& goal,
                    const StopCondition& stop, std::uint64_t seed) override {
    SolveResult out;
    out.status = CheckEndpoints(*checker_, start, goal, &out.message);
    if (out.status != SolveStatus::kExact) return out;
    if (options_.try_direct && checker_->MotionValid(start, goal)) {
      out.points = {start, goal};
      out.distance_to_goal = 0.0;
      return out;
    }
    RandomStream rng(seed);
    const Aabb b = checker_->Bounds();
    Tree ta, tb;
    ta.Add(start, -1);
    tb.Add(goal, -1);
    Tree* a = &ta;
    Tree* bt = &tb;
    bool a_is_start = true;
    int closest = 0;  // start-tree node closest to the goal
    double closest_d = (start - goal).norm();
    auto note_start_node = [&](const Tree& t, int idx) {
      const double d = (t.pos[idx] - goal).norm();
      if (d < closest_d) {
        closest_d = d;
        closest = idx;
      }
    };
    while (!stop.Expired() &&
           static_cast<int>(ta.pos.size() + tb.pos.size()) < options_.max_nodes) {
      const Eigen::Vector3d q(rng.Uniform(b.min.x(), b.max.x()), rng.Uniform(b.min.y(), b.max.y()),
                              rng.Uniform(b.min.z(), b.max.z()));
      int na = -1;
      if (Extend(*a, q, &na) != ExtendResult::kTrapped) {
        if (a_is_start) note_start_node(*a, na);
        const Eigen::Vector3d target = a->pos[na];
        int nb = -1;
        ExtendResult r;
        do {
          r = Extend(*bt, target, &nb);
          if (r != ExtendResult::kTrapped && !a_is_start) note_start_node(*bt, nb);
        } while (r == ExtendResult::kAdvanced && !stop.Expired());
        if (r == ExtendResult::kReached) {
          // The trees meet at `target` (node na of a, nb of bt).
          const int pa = a->parent[na];
          const int pb = bt->parent[nb];
          const bool junction_ok = pa < 0 || pb < 0 ||
                                   YawChange(a->pos[pa], target, bt->pos[pb]) <= max_yaw_ + 1e-9;
          if (junction_ok) {
            std::vector<Eigen::Vector3d> first = a->Branch(na);
            std::vector<Eigen::Vector3d> second = bt->Branch(nb);
            second.pop_back();  // `target` is in both
            std::reverse(second.begin(), second.end());
            first.insert(first.end(), second.begin(), second.end());
            if (!a_is_start) std::reverse(first.begin(), first.end());
            out.points = std::move(first);
            out.distance_to_goal = 0.0;
            out.status = SolveStatus::kExact;
            return out;
          }
        }
      }
      std::swap(a, bt);
      a_is_start = !a_is_start;
    }
    out.status = SolveStatus::kPartial;
    out.points = ta.Branch(closest);
    out.distance_to_goal = closest_d;
    out.message = fmt::format("stopped before reaching the goal; the path ends {:.3f} from it",
                              closest_d);
    return out;
  }

 private:
  ExtendResult Extend(Tree& t, const Eigen::Vector3d& q, int* added) {
    const int n = t.Nearest(q);
    const Eigen::Vector3d& pn = t.pos[n];
    const Eigen::Vector3d d = q - pn;
    const double len = d.norm();
    if (len < 1e-9) {
      *added = n;
      return ExtendResult::kReached;
    }
    const bool reach = len <= range_;
    const Eigen::Vector3d qn = reach ? q : Eigen::Vector3d(pn + d * (range_ / len));
    if (t.parent[n] >= 0 && max_yaw_ < 3.141592653589793 &&
        YawChange(t.pos[t.parent[n]], pn, qn) > max_yaw_ + 1e-9) {
      return ExtendResult::kTrapped;
    }
    if (!checker_->MotionValid(pn, qn)) return ExtendResult::kTrapped;
    t.Add(qn, n);
    *added = static_cast<int>(t.pos.size()) - 1;
    return reach ? ExtendResult::kReached : ExtendResult::kAdvanced;
  }

  const ValidityChecker* checker_;
  RrtOptions options_;
  double range_ = 1.0;
  double max_yaw_ = 3.141592653589793;
};

}  // namespace

Status RrtOptions::Validate() const {
  if (!(range_m >= 0.0) || max_nodes < 2) return Status::InvalidInput("rrt: range >= 0 (0: automatic) and max_nodes >= 2");
  return Status::Ok();
}

std::unique_ptr<RrtSolver> MakeRrtConnectSolver(const ValidityChecker* checker,
                                                const RrtOptions& options) {
  ASV_CHECK(options.Validate().ok(), options.Validate().message());
  return std::make_unique<RrtConnectSolver>(checker, options);
}

std::unique_ptr<RrtSolver> MakeSolver(PlannerType type, const ValidityChecker* checker,
                                      const RrtOptions& options) {
  if (type == PlannerType::kRrtConnect) return MakeRrtConnectSolver(checker, options);
  return MakeOmplSolver(type, checker, options);
}

}  // namespace asv::planning
