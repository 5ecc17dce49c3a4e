// OMPL's planners (RRTConnect, RRT*, Informed RRT*, BIT*) as solveRRT, on the
// same ValidityChecker as ours: OMPL's StateValidityChecker and MotionValidator
// call it, so the comparison in `asv bench plan` measures the planners and not
// the collision checking. The objective is path length.
//
// Determinism: OMPL draws from its own process-wide seeded generator
// (ompl::RNG); it cannot be seeded per planner, so OMPL runs are not repeatable
// from our seed (ours are). OMPL's log level is raised to warnings (its info
// messages would go to stdout, which carries our JSON).
#include <cmath>
#include <memory>

#include <fmt/format.h>
#include <ompl/base/MotionValidator.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/rrt/InformedRRTstar.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>

#include "asv/planning/rrt.h"

namespace asv::planning {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;

Eigen::Vector3d ToEigen(const ob::State* s) {
  const auto* r = s->as<ob::RealVectorStateSpace::StateType>();
  return {r->values[0], r->values[1], r->values[2]};
}

class CheckerMotionValidator final : public ob::MotionValidator {
 public:
  CheckerMotionValidator(const ob::SpaceInformationPtr& si, const ValidityChecker* checker)
      : ob::MotionValidator(si), checker_(checker) {}
  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    return checker_->MotionValid(ToEigen(s1), ToEigen(s2));
  }
  // The last valid state by stepping at the checker's resolution (used by few
  // planners; not on the hot path of the four we wrap).
  bool checkMotion(const ob::State* s1, const ob::State* s2,
                   std::pair<ob::State*, double>& last_valid) const override {
    const Eigen::Vector3d a = ToEigen(s1), b = ToEigen(s2);
    const double len = (b - a).norm();
    const int n = std::max(1, static_cast<int>(std::ceil(len / checker_->Resolution())));
    double good = 0.0;
    for (int i = 1; i <= n; ++i) {
      const double t = static_cast<double>(i) / n;
      if (!checker_->MotionValid(a + (b - a) * good, a + (b - a) * t)) {
        if (last_valid.first != nullptr) si_->getStateSpace()->interpolate(s1, s2, good, last_valid.first);
        last_valid.second = good;
        return false;
      }
      good = t;
    }
    return true;
  }

 private:
  const ValidityChecker* checker_;
};

class OmplSolver final : public RrtSolver {
 public:
  OmplSolver(PlannerType type, const ValidityChecker* checker, const RrtOptions& options)
      : type_(type), checker_(checker), options_(options) {
    ASV_CHECK(type != PlannerType::kRrtConnect, "MakeOmplSolver wraps OMPL planners only");
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    auto space = std::make_shared<ob::RealVectorStateSpace>(3);
    const Aabb b = checker_->Bounds();
    ob::RealVectorBounds bounds(3);
    for (int i = 0; i < 3; ++i) {
      bounds.setLow(i, b.min[i]);
      bounds.setHigh(i, b.max[i]);
    }
    space->setBounds(bounds);
    si_ = std::make_shared<ob::SpaceInformation>(space);
    const ValidityChecker* c = checker_;
    si_->setStateValidityChecker([c](const ob::State* s) { return c->StateValid(ToEigen(s)); });
    si_->setMotionValidator(std::make_shared<CheckerMotionValidator>(si_, checker_));
    si_->setup();
    range_ = options_.range_m > 0.0 ? options_.range_m : 0.2 * (b.max - b.min).norm();
  }

  bool Anytime() const override { return type_ != PlannerType::kOmplRrtConnect; }
  PlannerType type() const override { return type_; }

  SolveResult Solve(const Eigen::Vector3d& start, const Eigen::Vector3d& goal,
                    const StopCondition& stop, std::uint64_t /*seed: see the file comment*/) override {
    SolveResult out;
    out.status = CheckEndpoints(*checker_, start, goal, &out.message);
    if (out.status != SolveStatus::kExact) return out;
    auto pdef = std::make_shared<ob::ProblemDefinition>(si_);
    ob::ScopedState<ob::RealVectorStateSpace> s(si_->getStateSpace()), g(si_->getStateSpace());
    for (int i = 0; i < 3; ++i) {
      s[i] = start[i];
      g[i] = goal[i];
    }
    pdef->setStartAndGoalStates(s, g);
    pdef->setOptimizationObjective(std::make_shared<ob::PathLengthOptimizationObjective>(si_));
    ob::PlannerPtr planner = MakePlanner();
    planner->setProblemDefinition(pdef);
    planner->setup();
    const ob::PlannerStatus st =
        planner->solve(ob::PlannerTerminationCondition([&stop] { return stop.Expired(); }));
    out.points.clear();
    if (st == ob::PlannerStatus::EXACT_SOLUTION || st == ob::PlannerStatus::APPROXIMATE_SOLUTION) {
      const auto& path = static_cast<const og::PathGeometric&>(*pdef->getSolutionPath());
      for (std::size_t i = 0; i < path.getStateCount(); ++i) {
        out.points.push_back(ToEigen(path.getState(i)));
      }
    }
    if (st == ob::PlannerStatus::EXACT_SOLUTION && !out.points.empty()) {
      out.status = SolveStatus::kExact;
      out.points.back() = goal;  // the goal state itself, without round-off
      out.distance_to_goal = 0.0;
      return out;
    }
    if (out.points.empty()) out.points = {start};
    out.status = SolveStatus::kPartial;
    out.distance_to_goal = (out.points.back() - goal).norm();
    out.message = fmt::format("{} stopped without reaching the goal ({}); the path ends {:.3f} from it",
                              PlannerTypeName(type_), st.asString(), out.distance_to_goal);
    return out;
  }

 private:
  ob::PlannerPtr MakePlanner() const {
    switch (type_) {
      case PlannerType::kOmplRrtConnect: {
        auto p = std::make_shared<og::RRTConnect>(si_);
        p->setRange(range_);
        return p;
      }
      case PlannerType::kOmplRrtStar: {
        auto p = std::make_shared<og::RRTstar>(si_);
        p->setRange(range_);
        return p;
      }
      case PlannerType::kOmplInformedRrtStar: {
        auto p = std::make_shared<og::InformedRRTstar>(si_);
        p->setRange(range_);
        return p;
      }
      case PlannerType::kOmplBitStar:
        return std::make_shared<og::BITstar>(si_);
      case PlannerType::kRrtConnect:
        break;
    }
    ASV_CHECK(false, "not an OMPL planner");
    return nullptr;
  }

  PlannerType type_;
  const ValidityChecker* checker_;
  RrtOptions options_;
  ob::SpaceInformationPtr si_;
  double range_ = 1.0;
};

}  // namespace

std::unique_ptr<RrtSolver> MakeOmplSolver(PlannerType type, const ValidityChecker* checker,
                                          const RrtOptions& options) {
  ASV_CHECK(options.Validate().ok(), options.Validate().message());
  return std::make_unique<OmplSolver>(type, checker, options);
}

}  // namespace asv::planning
