#include "sweep_merge.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <tuple>

#include <fmt/format.h>

#include "asv/core/io.h"
#include "sweep_runner.h"

namespace asv::app {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

// report.json's wall-clock fields (closed_loop_report.h, ReportJson).
const std::vector<std::string>& WallClockMetrics() {
  static const std::vector<std::string> kNames = {"realtime_factor", "tm_s", "tp_s", "tpp_s",
                                                  "tr_s", "vo_ms_median", "vo_ms_p95", "wall_s"};
  return kNames;
}

}  // namespace

const std::vector<std::string>& DistributionMetrics() {
  static const std::vector<std::string> kNames = {"te_s", "lp_m", "nr", "ate_rmse_m"};
  return kNames;
}

namespace {

struct FoundRun {
  std::string id;
  fs::path dir;
  std::optional<json> report;  // nullopt: no complete report
  std::string status;
};

std::optional<json> ReadJson(const fs::path& file) {
  auto text = ReadFile(file, std::uintmax_t{256} << 20);
  if (!text.ok()) return std::nullopt;
  auto j = json::parse(*text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return std::nullopt;
  return j;
}

// Every run of one sweep folder: its run folders with a report.json, and the
// runs its campaign.json lists without one.
Status CollectFolder(const fs::path& dir, std::map<std::string, FoundRun>* runs) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return Status::InvalidInput(dir.string() + ": not a sweep folder (no such folder)");
  auto add = [&](FoundRun r) -> Status {
    auto [it, fresh] = runs->emplace(r.id, r);
    if (!fresh && it->second.dir != r.dir) {
      // A run listed by a campaign.json but found elsewhere is that run.
      if (!it->second.report && it->second.status == "no report") {
        it->second = r;
      } else if (r.report || r.status != "no report") {
        return Status::InvalidInput(fmt::format("run {} is in both {} and {}", r.id, it->second.dir.parent_path().string(),
                                                r.dir.parent_path().string()));
      }
    }
    return Status::Ok();
  };
  std::vector<fs::path> subdirs;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.empty() || name[0] == '.' || !e.is_directory()) continue;
    if (fs::exists(e.path() / "report.json")) subdirs.push_back(e.path());
  }
  std::sort(subdirs.begin(), subdirs.end());
  for (const fs::path& p : subdirs) {
    FoundRun r{p.filename().string(), p, std::nullopt, "no report"};
    auto j = ReadJson(p / "report.json");
    if (j && j->contains("status") && (*j)["status"].is_string()) {
      r.status = (*j)["status"].get<std::string>();
      if (RunIsComplete(p)) r.report = std::move(j);
    }
    ASV_RETURN_IF_ERROR(add(std::move(r)));
  }
  if (auto campaign = ReadJson(dir / "campaign.json"); campaign && (*campaign)["runs"].is_array()) {
    for (const auto& c : (*campaign)["runs"]) {
      if (!c.is_object() || !c.contains("id") || !c["id"].is_string()) continue;
      const std::string id = c["id"].get<std::string>();
      if (!runs->count(id)) runs->emplace(id, FoundRun{id, dir / id, std::nullopt, "no report"});
    }
  }
  return Status::Ok();
}

using GroupKey = std::tuple<std::string, std::string, std::string, std::string>;

GroupKey KeyOf(const json& r) {
  const std::string mode = ReportMode(r);
  const auto space = mode.find(' ');
  return {r.value("scenario", ""), r.value("perception", ""), r.value("pose", ""),
          space == std::string::npos ? "none" : mode.substr(space + 1)};
}

json GroupJson(const GroupKey& key, const std::vector<const FoundRun*>& runs) {
  json g = {{"scenario", std::get<0>(key)},
            {"perception", std::get<1>(key)},
            {"pose", std::get<2>(key)},
            {"faults", std::get<3>(key)}};
  int successes = 0, collision_runs = 0;
  long collisions = 0;
  std::map<std::string, std::vector<double>> values;
  json ids = json::array();
  for (const FoundRun* r : runs) {
    const json& rep = *r->report;
    ids.push_back(r->id);
    if (rep.value("success", false)) ++successes;
    const long c = rep.contains("collisions") && rep["collisions"].is_number() ? rep["collisions"].get<long>() : 0;
    collisions += c;
    if (c > 0) ++collision_runs;
    for (const auto& [k, v] : rep.items()) {
      if (k != "seed" && v.is_number()) values[k].push_back(v.get<double>());
    }
  }
  json metrics = json::object();
  for (const auto& [k, v] : values) metrics[k] = MetricStats(v);
  json dist = json::object();
  for (const std::string& k : DistributionMetrics()) {
    if (values.count(k)) dist[k] = values[k];
  }
  g["runs"] = runs.size();
  g["successes"] = successes;
  g["collision_runs"] = collision_runs;
  g["collisions"] = collisions;
  g["run_ids"] = ids;
  g["metrics"] = metrics;
  g["values"] = dist;
  return g;
}

}  // namespace

json MetricStats(const std::vector<double>& v) {
  double sum = 0.0;
  for (double x : v) sum += x;
  const double mean = sum / static_cast<double>(v.size());
  double ss = 0.0;
  for (double x : v) ss += (x - mean) * (x - mean);
  const double sd = v.size() > 1 ? std::sqrt(ss / static_cast<double>(v.size() - 1)) : 0.0;
  return {{"n", v.size()},
          {"mean", mean},
          {"std", sd},
          {"min", *std::min_element(v.begin(), v.end())},
          {"max", *std::max_element(v.begin(), v.end())}};
}

std::string ReportMode(const json& r) {
  std::string mode = r.value("perception", "?") + "/" + r.value("pose", "?");
  if (r.contains("faults") && r["faults"].is_array() && !r["faults"].empty()) {
    std::string f;
    for (const auto& x : r["faults"]) {
      if (!f.empty()) f += "+";
      f += fmt::format("{}:{}:{}", x.value("kind", "?"), x.value("start_s", 0.0), x.value("duration_s", 0.0));
    }
    mode += " " + f;
  }
  return mode;
}

Result<json> MergeSweepFolders(const std::vector<fs::path>& dirs) {
  std::map<std::string, FoundRun> runs;
  for (const fs::path& d : dirs) ASV_RETURN_IF_ERROR(CollectFolder(d, &runs));
  std::map<GroupKey, std::vector<const FoundRun*>> groups;
  json failing = json::array();
  int complete = 0;
  for (const auto& [id, r] : runs) {
    if (r.report) {
      ++complete;
      groups[KeyOf(*r.report)].push_back(&r);
    }
    if (!r.report || !r.report->value("success", false)) {
      failing.push_back({{"id", id},
                         {"scenario", r.report ? r.report->value("scenario", "") : ""},
                         {"mode", r.report ? ReportMode(*r.report) : ""},
                         {"status", r.status}});
    }
  }
  if (complete == 0) {
    std::string names;
    for (const fs::path& d : dirs) names += (names.empty() ? "" : ", ") + d.string();
    return Status::InvalidInput(names + ": no complete run report (DIR/<run-id>/report.json) to merge");
  }
  json out = {{"runs", runs.size()}, {"complete", complete}, {"wall_clock_metrics", WallClockMetrics()}};
  json gs = json::array();
  for (const auto& [key, members] : groups) gs.push_back(GroupJson(key, members));
  out["groups"] = gs;
  out["failing_runs"] = failing;
  return out;
}

std::string SummaryMarkdown(const json& s) {
  const auto& wall = WallClockMetrics();
  auto mode = [](const json& g) {
    std::string m = g["perception"].get<std::string>() + "/" + g["pose"].get<std::string>();
    if (g["faults"] != "none") m += " " + g["faults"].get<std::string>();
    return m;
  };
  std::string md = fmt::format("# Campaign summary\n\n{} runs, {} with a complete report, {} not successful.\n\n",
                               s["runs"].get<int>(), s["complete"].get<int>(), s["failing_runs"].size());
  md += "## Success and collisions\n\n| scenario | mode | runs | successes | runs with a collision | collisions |\n";
  md += "|---|---|---|---|---|---|\n";
  for (const json& g : s["groups"]) {
    md += fmt::format("| {} | {} | {} | {} | {} | {} |\n", g["scenario"].get<std::string>(), mode(g),
                      g["runs"].get<int>(), g["successes"].get<int>(), g["collision_runs"].get<int>(),
                      g["collisions"].get<long>());
  }
  for (const json& g : s["groups"]) {
    md += fmt::format("\n## {} {}\n\n| metric | n | mean | STD | max | min |\n|---|---|---|---|---|---|\n",
                      g["scenario"].get<std::string>(), mode(g));
    for (const auto& [name, st] : g["metrics"].items()) {
      const bool wc = std::find(wall.begin(), wall.end(), name) != wall.end();
      md += fmt::format("| {}{} | {} | {:.4g} | {:.4g} | {:.4g} | {:.4g} |\n", name, wc ? " (wall clock)" : "",
                        st["n"].get<int>(), st["mean"].get<double>(), st["std"].get<double>(),
                        st["max"].get<double>(), st["min"].get<double>());
    }
  }
  md += "\n## Runs that did not succeed\n\n";
  if (s["failing_runs"].empty()) return md + "None.\n";
  md += "| run | scenario | mode | status |\n|---|---|---|---|\n";
  for (const json& f : s["failing_runs"]) {
    md += fmt::format("| {} | {} | {} | {} |\n", f["id"].get<std::string>(), f["scenario"].get<std::string>(),
                      f["mode"].get<std::string>(), f["status"].get<std::string>());
  }
  return md;
}

}  // namespace asv::app
