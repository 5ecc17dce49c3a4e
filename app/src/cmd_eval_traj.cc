// `asv eval traj`: trajectory metrics (ARCHITECTURE.md command-line
// contract). ATE after Umeyama alignment and RPE, computed as the evo tool does
// (datasets/include/asv/datasets/trajectory_metrics.h), as JSON on stdout.
#include <cstdio>
#include <filesystem>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "asv/core/io.h"
#include "asv/datasets/trajectory.h"
#include "asv/datasets/trajectory_metrics.h"
#include "command.h"
#include "json_text.h"

namespace asv::app {

namespace {

namespace ds = asv::datasets;

struct EvalTrajArgs {
  std::string gt, est;
  std::string format = "auto";
  std::string align = "se3";
  double rpe_delta = 1.0;
  std::string rpe_unit = "frames";
  bool rpe_pairs_from_reference = false;
  double max_time_diff_s = 0.01;
};

// "auto": a .csv file is EuRoC; otherwise the first pose line decides
// (8 values: TUM, 12 values: KITTI).
Result<ds::TrajectoryFormat> DetectFormat(const std::filesystem::path& path) {
  if (path.extension() == ".csv") return ds::TrajectoryFormat::kEuroc;
  auto text = ReadFile(path);
  if (!text.ok()) {
    std::error_code ec;
    if (!std::filesystem::exists(path, ec)) return Status::NotFound(fmt::format("{}: file not found", path.string()));
    return text.status();
  }
  std::size_t pos = 0;
  int line_no = 0;
  while (pos < text->size()) {
    std::size_t end = text->find('\n', pos);
    if (end == std::string::npos) end = text->size();
    ++line_no;
    const std::string line = text->substr(pos, end - pos);
    pos = end + 1;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    int fields = 0;
    bool in_field = false;
    for (char c : line) {
      const bool blank = c == ' ' || c == '\t' || c == '\r';
      if (!blank && !in_field) ++fields;
      in_field = !blank;
    }
    if (fields == 8) return ds::TrajectoryFormat::kTum;
    if (fields == 12) return ds::TrajectoryFormat::kKitti;
    return Status::InvalidInput(fmt::format(
        "{}:{}: cannot tell the format from {} values (TUM has 8, KITTI 12); give --format", path.string(),
        line_no, fields));
  }
  return Status::InvalidInput(fmt::format("{}: no poses in the file", path.string()));
}

nlohmann::ordered_json StatsJson(const ds::ErrorStats& s) {
  return {{"rmse", s.rmse}, {"mean", s.mean}, {"median", s.median}, {"std", s.std},
          {"max", s.max},   {"min", s.min},   {"n", s.n}};
}

int RunEvalTraj(const EvalTrajArgs& a) {
  const char* kCmd = "eval traj";
  auto align = ds::ParseAlignment(a.align);
  if (!align.ok()) return ReportStatus(kCmd, align.status());
  auto unit = ds::ParseRpeUnit(a.rpe_unit);
  if (!unit.ok()) return ReportStatus(kCmd, unit.status());
  ds::TrajectoryEvalOptions options;
  options.alignment = *align;
  options.max_time_diff_s = a.max_time_diff_s;
  options.rpe.delta = a.rpe_delta;
  options.rpe.unit = *unit;
  options.rpe.pairs_from_reference = a.rpe_pairs_from_reference;
  if (Status s = options.Validate(); !s.ok()) return ReportStatus(kCmd, s);

  ds::Trajectory traj[2];
  ds::TrajectoryFormat formats[2];
  const std::string* paths[2] = {&a.gt, &a.est};
  for (int i = 0; i < 2; ++i) {
    Result<ds::TrajectoryFormat> f =
        a.format == "auto" ? DetectFormat(*paths[i]) : ds::ParseTrajectoryFormat(a.format);
    if (!f.ok()) return ReportStatus(kCmd, f.status());
    formats[i] = *f;
    auto t = ds::ReadTrajectory(*paths[i], *f);
    if (!t.ok()) return ReportStatus(kCmd, t.status());
    traj[i] = std::move(*t);
  }
  auto ev = ds::EvaluateTrajectory(traj[0], traj[1], options);
  if (!ev.ok()) {
    return ReportStatus(kCmd, Status(ev.status().code(), fmt::format("{} vs {}: {}", a.gt, a.est,
                                                                     ev.status().message())));
  }
  if (!ev->has_rpe) {
    return ReportStatus(kCmd, Status(ev->rpe_status.code(), fmt::format("{} vs {}: {}", a.gt, a.est,
                                                                        ev->rpe_status.message())));
  }
  nlohmann::ordered_json rot = nlohmann::ordered_json::array();
  for (int r = 0; r < 3; ++r) rot.push_back({ev->T_ref_est.R(r, 0), ev->T_ref_est.R(r, 1), ev->T_ref_est.R(r, 2)});
  nlohmann::ordered_json out = {
      {"gt", a.gt},
      {"est", a.est},
      {"format", {{"gt", ds::TrajectoryFormatName(formats[0])}, {"est", ds::TrajectoryFormatName(formats[1])}}},
      {"n_gt", ev->n_ref},
      {"n_est", ev->n_est},
      {"n_matched", ev->n_matched},
      {"duplicate_stamps_dropped",
       {{"gt", traj[0].duplicate_stamps_dropped}, {"est", traj[1].duplicate_stamps_dropped}}},
      {"max_time_diff_s", a.max_time_diff_s},
      {"alignment", ds::AlignmentName(ev->alignment)},
      {"scale", ev->T_ref_est.scale},
      {"T_gt_est", {{"rotation", rot}, {"translation", {ev->T_ref_est.t.x(), ev->T_ref_est.t.y(), ev->T_ref_est.t.z()}}}},
      {"gt_path_length_m", ev->ref_path_length_m},
      {"ate", StatsJson(ev->ate_m)},
  };
  nlohmann::ordered_json rpe = StatsJson(ev->rpe.trans_m);
  rpe["delta"] = a.rpe_delta;
  rpe["unit"] = a.rpe_unit;
  rpe["pairs_from"] = a.rpe_pairs_from_reference ? "gt" : "est";
  rpe["rot_deg"] = StatsJson(ev->rpe.rot_deg);
  rpe["trans_pct"] = StatsJson(ev->rpe.trans_pct);
  out["rpe"] = rpe;
  std::printf("%s\n", JsonText(out, 2).c_str());
  return 0;
}

}  // namespace

void AddEvalTrajCommand(CLI::App& root, CommandTable& table) {
  CLI::App* eval = FindOrAddSubcommand(root, "eval", "Evaluate results against ground truth");
  CLI::App* sub = eval->add_subcommand(
      "traj", "Trajectory metrics (ATE after Umeyama alignment, RPE) as JSON, computed as the evo tool does");
  auto args = std::make_shared<EvalTrajArgs>();
  sub->add_option("--gt", args->gt, "Reference trajectory file")->required();
  sub->add_option("--est", args->est, "Estimated trajectory file")->required();
  sub->add_option("--format", args->format,
                  "tum | kitti | euroc, for both files; auto (default): .csv is EuRoC, else 8 values a line "
                  "is TUM, 12 is KITTI")
      ->check(CLI::IsMember({"auto", "tum", "kitti", "euroc"}));
  sub->add_option("--align", args->align, "Alignment of the estimate: se3 (default), sim3 or none")
      ->check(CLI::IsMember({"se3", "sim3", "none"}));
  sub->add_option("--rpe-delta", args->rpe_delta, "RPE pair distance (default 1)");
  sub->add_option("--rpe-unit", args->rpe_unit, "RPE delta unit: frames (default) or m (path length)")
      ->check(CLI::IsMember({"m", "frames"}));
  sub->add_flag("--rpe-pairs-from-gt", args->rpe_pairs_from_reference,
                "Choose RPE pairs along the reference instead of the estimate (evo's default)");
  sub->add_option("--max-time-diff", args->max_time_diff_s,
                  "Largest time difference of associated poses, seconds (default 0.01)");
  table.Add(sub, [args] { return RunEvalTraj(*args); });
}

}  // namespace asv::app
