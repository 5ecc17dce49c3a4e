// `asv plan SCENARIO --from x,y,z,yaw --to x,y,z,yaw [--timeout S] [--threshold C]
//  [--planner NAME] [--seed N] [--mode M] [--forbid-unknown] [--length-only]`:
// one Refine_RRT query (section 1.2, Algorithm 1) on the scenario's map built from
// its geometry (the whole map known, 0.1 m cubes): the rasterised VoxelGrid, or for
// scenes too large for it (the plant) exact distances (planning/scenario_map.h). JSON on stdout: status (exact /
// partial / invalid_start / invalid_goal), the path (yaw in degrees), the cost of
// equation (1) and each term, the segment constraints cst = (ms, md, et), time to
// first solution and total time (wall-clock seconds).
// Exit codes: 0 exact, 1 partial (the goal was not reached; the closest path is
// printed), 2 bad input (unknown scenario, malformed pose, invalid start or goal).
#include <cstdio>
#include <limits>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "asv/core/pose.h"
#include "asv/core/scenario_catalog.h"
#include "asv/planning/refine_rrt.h"
#include "asv/planning/scenario_map.h"
#include "asv/planning/segment_constraints.h"
#include "command.h"
#include "json_text.h"

namespace asv::app {
namespace {

struct PlanArgs {
  std::string scenario, from, to;
  double timeout_s = 1.0;
  double threshold = -std::numeric_limits<double>::infinity();
  std::string planner = "rrtconnect";
  std::uint64_t seed = 1;
  std::string mode = "free_flight";
  bool forbid_unknown = false;
  bool length_only = false;
  double resolution_m = 0.10;
  std::string map_kind = "auto";
  double max_pitch_deg = 90.0;
  double max_yaw_change_deg = 180.0;
};

nlohmann::json PathJson(const Path& path) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& w : path) {
    a.push_back({{"x", w.p.x()}, {"y", w.p.y()}, {"z", w.p.z()}, {"yaw_deg", RadToDeg(w.yaw_rad)}});
  }
  return a;
}

int RunPlan(const PlanArgs& args) {
  auto sc = ResolveScenario(args.scenario);
  if (!sc.ok()) return ReportStatus("plan", sc.status());
  auto from = ParseWaypoint(args.from);
  if (!from.ok()) return ReportStatus("plan", Status::InvalidInput("--from: " + from.status().message()));
  auto to = ParseWaypoint(args.to);
  if (!to.ok()) return ReportStatus("plan", Status::InvalidInput("--to: " + to.status().message()));
  auto planner_type = planning::ParsePlannerType(args.planner);
  if (!planner_type.ok()) return ReportStatus("plan", planner_type.status());
  auto mode = planning::ParseOperativeMode(args.mode);
  if (!mode.ok()) return ReportStatus("plan", mode.status());
  if (!(args.timeout_s > 0.0)) return ReportStatus("plan", Status::InvalidInput("--timeout must be > 0"));

  planning::ValidityOptions vo;
  vo.mode = *mode;
  vo.unknown = args.forbid_unknown ? planning::UnknownPolicy::kForbid
                                   : planning::UnknownPolicy::kAllowWithCost;
  vo.max_pitch_rad = DegToRad(args.max_pitch_deg);
  vo.max_yaw_change_rad = DegToRad(args.max_yaw_change_deg);
  if (Status st = vo.Validate(); !st.ok()) return ReportStatus("plan", st);
  planning::ScenarioMapOptions mo;
  mo.resolution_m = args.resolution_m;
  if (args.map_kind == "grid") {
    mo.kind = planning::ScenarioMapKind::kVoxelGrid;
  } else if (args.map_kind == "geometry") {
    mo.kind = planning::ScenarioMapKind::kGeometry;
  } else if (args.map_kind != "auto") {
    return ReportStatus("plan", Status::InvalidInput("--map must be auto, grid or geometry"));
  }
  auto map = planning::BuildScenarioMap(*sc, mo);
  if (!map.ok()) return ReportStatus("plan", map.status());
  planning::ClearanceValidityChecker checker(map->map.get(), sc->bounds, vo);
  planning::CostOptions co;
  if (args.length_only) co.weights = planning::CostWeights::LengthOnly();
  co.required_clearance_m = vo.RequiredClearance();
  planning::CostModel cost(map->map.get(), co);
  auto solver = planning::MakeSolver(*planner_type, &checker);
  planning::RefineOptions ro;
  ro.seed = args.seed;
  planning::StopCondition stop = planning::StopCondition::Timeout(args.timeout_s);
  stop.WithCostThreshold(args.threshold);
  const planning::RefineResult r = planning::RefineRrt(*solver, checker, cost, *from, *to, stop, ro);
  const planning::RefineSummary& s = r.summary;

  nlohmann::json j;
  j["scenario"] = sc->name;
  j["planner"] = planning::PlannerTypeName(*planner_type);
  j["seed"] = args.seed;
  j["mode"] = planning::OperativeModeName(*mode);
  j["status"] = planning::SolveStatusName(s.status);
  j["message"] = s.message;
  j["termination"] = planning::StopReasonName(s.termination);
  j["solves"] = s.solves;
  j["time_to_first_solution_s"] = s.time_to_first_solution_s >= 0.0
                                      ? nlohmann::json(s.time_to_first_solution_s)
                                      : nlohmann::json(nullptr);
  j["total_time_s"] = s.total_time_s;
  j["map"] = planning::ScenarioMapKindName(map->kind);
  j["map_build_s"] = map->build_time_s;
  j["required_clearance_m"] = vo.RequiredClearance();
  j["path"] = PathJson(r.path);
  j["cost"] = {{"total", s.cost.total},       {"length", s.cost.length},
               {"angular", s.cost.angular},   {"waypoints", s.cost.waypoints},
               {"obstacle", s.cost.obstacle}, {"unknown", s.cost.unknown}};
  j["weights"] = {{"length", co.weights.length},     {"angular", co.weights.angular},
                  {"waypoints", co.weights.waypoints}, {"obstacle", co.weights.obstacle},
                  {"unknown", co.weights.unknown}};
  nlohmann::json cs = nlohmann::json::array();
  if (s.usable()) {
    planning::ConstraintOptions cto;
    cto.speed_min_mps = sc->mission.speed_min_mps;
    cto.speed_max_mps = sc->mission.speed_max_mps;
    if (Status st = cto.Validate(); !st.ok()) return ReportStatus("plan", st);
    for (const auto& c : planning::ComputeSegmentConstraints(r.path, checker, cto)) {
      cs.push_back({{"max_speed_mps", c.max_speed_mps},
                    {"min_distance_m", c.min_distance_m},
                    {"tracking_error_m", c.tracking_error_m},
                    {"min_obstacle_m", c.min_obstacle_m},
                    {"lowered", c.lowered}});
    }
  }
  j["segment_constraints"] = cs;
  const std::string text = JsonText(j, 2) + "\n";
  std::fwrite(text.data(), 1, text.size(), stdout);
  switch (s.status) {
    case planning::SolveStatus::kExact: return 0;
    case planning::SolveStatus::kPartial: return 1;
    default:
      return ReportStatus("plan", Status::InvalidInput(args.scenario + ": " + s.message));
  }
}

}  // namespace

void AddPlanCommand(CLI::App& root, CommandTable& table) {
  CLI::App* sub = root.add_subcommand("plan", "One planning query on a scenario's map (JSON)");
  auto a = std::make_shared<PlanArgs>();
  sub->add_option("scenario", a->scenario, "scenario name or YAML path")->required();
  sub->add_option("--from", a->from, "start x,y,z,yaw_deg")->required();
  sub->add_option("--to", a->to, "goal x,y,z,yaw_deg")->required();
  sub->add_option("--timeout", a->timeout_s, "planning time budget, s (at most 3600)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 3600.0));
  sub->add_option("--threshold", a->threshold, "stop once the path cost is below this");
  sub->add_option("--planner", a->planner,
                  "rrtconnect | ompl-rrtconnect | ompl-rrtstar | ompl-informedrrtstar | ompl-bitstar")
      ->capture_default_str();
  sub->add_option("--seed", a->seed, "random seed")->capture_default_str();
  sub->add_option("--mode", a->mode, "operative mode: free_flight | approach | contact")
      ->capture_default_str();
  sub->add_flag("--forbid-unknown", a->forbid_unknown, "unknown cubes are invalid (default: cost)");
  sub->add_flag("--length-only", a->length_only, "cost = path length (other weights 0)");
  sub->add_option("--resolution", a->resolution_m, "map cube size, m")
      ->capture_default_str()
      ->check(CLI::Range(0.01, 10.0));
  sub->add_option("--map", a->map_kind,
                  "auto | grid (rasterised VoxelGrid) | geometry (exact distances); auto uses the "
                  "grid up to 2e7 cubes")
      ->capture_default_str();
  sub->add_option("--max-pitch-deg", a->max_pitch_deg, "maximum segment pitch, degrees")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 90.0));
  sub->add_option("--max-yaw-change-deg", a->max_yaw_change_deg,
                  "maximum heading change between segments, degrees")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 360.0));
  table.Add(sub, [a] { return RunPlan(*a); });
}

}  // namespace asv::app
