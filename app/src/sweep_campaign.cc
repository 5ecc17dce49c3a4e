#include "sweep_campaign.h"

#include <algorithm>
#include <charconv>
#include <set>
#include <unordered_map>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "asv/core/config.h"
#include "asv/core/io.h"
#include "asv/core/scenario_catalog.h"
#include "asv/sim/sensor_faults.h"
#include "closed_loop.h"
#include "json_text.h"
#include "mission_check.h"

namespace asv::app {

namespace fs = std::filesystem;

namespace {

std::string Trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string_view::npos) return {};
  const auto e = s.find_last_not_of(" \t");
  return std::string(s.substr(b, e - b + 1));
}

Result<std::uint64_t> ParseSeed(const std::string& text) {
  std::uint64_t v = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, v);
  if (text.empty() || ec != std::errc() || ptr != end) {
    return Status::InvalidInput(fmt::format("'{}' is not a seed (a non-negative integer below 2^64)", text));
  }
  return v;
}

std::vector<std::string> SplitOn(std::string_view text, char sep) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t p = text.find(sep, start);
    out.push_back(Trim(text.substr(start, p == std::string_view::npos ? std::string_view::npos : p - start)));
    if (p == std::string_view::npos) break;
    start = p + 1;
  }
  return out;
}

// A scenario as `asv run` takes it: the catalogue name, or the YAML path made
// absolute against the campaign file's folder.
std::string ScenarioArgument(const std::string& text, const fs::path& base_dir) {
  for (const CatalogEntry& e : ScenarioCatalog()) {
    if (e.name == text) return text;
  }
  fs::path p(text);
  if (p.is_relative()) p = base_dir / p;
  return p.lexically_normal().string();
}

struct Axes {
  std::vector<std::string> scenarios, seed_terms, perception, pose, faults;
};

Status CheckModes(const Axes& a, std::vector<std::pair<std::string, std::string>>* modes) {
  for (const std::string& per : a.perception) {
    auto p = ParsePerceptionMode(per);
    if (!p.ok()) return Status::InvalidInput("perception: " + p.status().message());
    std::vector<std::string> poses = a.pose;
    if (poses.empty()) poses.push_back(*p == PerceptionMode::kVision ? "vo" : "mocap");
    for (const std::string& pose : poses) {
      auto q = ParsePoseMode(pose);
      if (!q.ok()) return Status::InvalidInput("pose: " + q.status().message());
      if (*p == PerceptionMode::kOracle && *q == PoseMode::kVo) continue;  // vo needs vision
      modes->emplace_back(per, pose);
    }
  }
  if (modes->empty()) return Status::InvalidInput("pose: vo needs perception vision (no run left)");
  return Status::Ok();
}

// The runs of one scenario, in the order perception x pose x faults x seeds.
Status AddScenarioRuns(const std::string& text, const fs::path& base_dir, const Axes& axes,
                       const std::vector<std::pair<std::string, std::string>>& modes,
                       const std::vector<std::uint64_t>& seeds, const CampaignRunOptions& ro,
                       std::vector<CampaignRun>* runs) {
  const std::string arg = ScenarioArgument(text, base_dir);
  auto sc = ResolveScenario(arg);
  if (!sc.ok()) return Status::InvalidInput("scenarios: " + sc.status().message());
  if (const std::string problem = MissionProblem(*sc); !problem.empty()) {
    return Status::InvalidInput(fmt::format("scenarios: {}: {}", arg, problem));
  }
  ClosedLoopOptions o;
  o.scenario = *sc;
  o.max_sim_time_s = ro.max_time_s.value_or(0.0);
  const double limit_s = TimeLimitS(o);
  for (const auto& [per, pose] : modes) {
    for (const std::string& variant : axes.faults) {
      std::vector<std::string> faults;
      if (variant != "none") {
        for (const std::string& f : SplitOn(variant, '+')) {
          auto parsed = sim::ParseSensorFault(f, limit_s);
          if (!parsed.ok()) {
            return Status::InvalidInput(
                fmt::format("faults: '{}' in scenario {}: {}", variant, sc->name, parsed.status().message()));
          }
          faults.push_back(f);
        }
      }
      for (std::uint64_t seed : seeds) {
        CampaignRun r;
        r.scenario = arg;
        r.scenario_name = sc->name;
        r.seed = seed;
        r.perception = per;
        r.pose = pose;
        r.faults = faults;
        const std::string tag = variant == "none" ? "" : "-" + variant;
        r.id = SafeFileName(fmt::format("{}-{}-{}{}-s{}", sc->name, per, pose, tag, seed));
        r.cost = limit_s * (per == "vision" ? kVisionCostFactor : 1.0);
        runs->push_back(std::move(r));
        if (runs->size() > kMaxCampaignRuns) {
          return Status::InvalidInput(fmt::format("more than {} runs", kMaxCampaignRuns));
        }
      }
    }
  }
  return Status::Ok();
}

void ReadRunOptions(ConfigReader r, CampaignRunOptions* ro) {
  if (r.Has("max_time")) {
    double t = 0.0;
    r.Optional("max_time", &t);
    if (!(t > 0.0 && t <= kMaxSimTimeS)) {
      r.Error("max_time", fmt::format("expected simulated seconds in (0, {:.0f}]", kMaxSimTimeS));
    }
    ro->max_time_s = t;
  }
  r.Optional("imu", &ro->imu);
  r.Optional("stereo_cloud", &ro->stereo_cloud);
  if (r.Has("unknown_space")) {
    bool u = true;
    r.Optional("unknown_space", &u);
    ro->unknown_space = u;
  }
}

}  // namespace

Result<std::vector<std::uint64_t>> ParseSeedTerms(std::string_view text) {
  std::vector<std::uint64_t> out;
  std::set<std::uint64_t> seen;
  for (const std::string& term : SplitOn(text, ',')) {
    const auto dash = term.find('-');
    auto lo = ParseSeed(Trim(term.substr(0, dash)));
    if (!lo.ok()) return lo.status();
    std::uint64_t hi = *lo;
    if (dash != std::string::npos) {
      auto h = ParseSeed(Trim(term.substr(dash + 1)));
      if (!h.ok()) return h.status();
      hi = *h;
      if (hi < *lo) return Status::InvalidInput(fmt::format("range '{}' ends before it starts", term));
      if (hi - *lo >= kMaxSeedRangeLength) {
        return Status::InvalidInput(fmt::format("range '{}' has more than {} seeds", term, kMaxSeedRangeLength));
      }
    }
    for (std::uint64_t s = *lo;; ++s) {
      if (!seen.insert(s).second) return Status::InvalidInput(fmt::format("seed {} is given twice", s));
      out.push_back(s);
      if (s == hi) break;
    }
  }
  return out;
}

Result<Campaign> ParseCampaign(const std::string& text, const std::string& name, const fs::path& base_dir) {
  auto doc = ConfigDocument::Parse(text, name);
  if (!doc.ok()) return doc.status();
  ConfigReader root = doc->Root();
  Axes axes;
  root.Optional("scenarios", &axes.scenarios);
  root.Optional("seeds", &axes.seed_terms);
  root.Optional("perception", &axes.perception);
  root.Optional("pose", &axes.pose);
  root.Optional("faults", &axes.faults);
  Campaign c;
  c.file = name;
  ReadRunOptions(root.Child("options"), &c.options);
  if (axes.scenarios.empty()) root.Error("scenarios", "missing: at least one scenario");
  if (axes.seed_terms.empty()) root.Error("seeds", "missing: at least one seed");
  ASV_RETURN_IF_ERROR(doc->Finish());
  auto fail = [&](const Status& s) { return Status::InvalidInput(name + ": " + s.message()); };
  std::vector<std::uint64_t> seeds;
  for (const std::string& term : axes.seed_terms) {
    auto s = ParseSeedTerms(term);
    if (!s.ok()) return fail(Status::InvalidInput("seeds: " + s.status().message()));
    seeds.insert(seeds.end(), s->begin(), s->end());
  }
  if (std::set<std::uint64_t>(seeds.begin(), seeds.end()).size() != seeds.size()) {
    return fail(Status::InvalidInput("seeds: a seed is given twice"));
  }
  if (axes.perception.empty()) axes.perception.push_back("oracle");
  if (axes.faults.empty()) axes.faults.push_back("none");
  std::vector<std::pair<std::string, std::string>> modes;
  if (Status s = CheckModes(axes, &modes); !s.ok()) return fail(s);
  for (const std::string& sc : axes.scenarios) {
    if (Status s = AddScenarioRuns(sc, base_dir, axes, modes, seeds, c.options, &c.runs); !s.ok()) return fail(s);
  }
  std::unordered_map<std::string, std::size_t> ids;
  for (std::size_t i = 0; i < c.runs.size(); ++i) {
    auto [it, fresh] = ids.emplace(c.runs[i].id, i);
    if (!fresh) {
      return fail(Status::InvalidInput(fmt::format("two runs have the id {} (scenarios {} and {})", c.runs[i].id,
                                                   c.runs[it->second].scenario, c.runs[i].scenario)));
    }
  }
  return c;
}

Result<Campaign> LoadCampaign(const fs::path& path) {
  auto text = ReadFile(path, std::uintmax_t{1} << 20);
  if (!text.ok()) return Status::InvalidInput(text.status().message());
  std::error_code ec;
  const fs::path abs = fs::absolute(path, ec);
  return ParseCampaign(*text, path.string(), (ec ? path : abs).parent_path());
}

std::vector<std::string> RunArguments(const CampaignRun& run, const CampaignRunOptions& o, const fs::path& out_dir,
                                      bool force) {
  std::vector<std::string> a = {"run",          run.scenario, "--seed", std::to_string(run.seed),
                                "--perception", run.perception, "--pose", run.pose,
                                "--out",        out_dir.string(), "--quiet"};
  if (force) a.push_back("--force");
  for (const std::string& f : run.faults) {
    a.push_back("--fault");
    a.push_back(f);
  }
  if (o.max_time_s) {
    a.push_back("--max-time");
    a.push_back(fmt::format("{}", *o.max_time_s));
  }
  if (!o.imu) a.push_back("--no-imu");
  if (!o.stereo_cloud) a.push_back("--no-stereo-cloud");
  if (o.unknown_space) {
    a.push_back("--unknown-space");
    a.push_back(*o.unknown_space ? "true" : "false");
  }
  return a;
}

std::string CampaignJson(const Campaign& c) {
  nlohmann::json runs = nlohmann::json::array();
  for (const CampaignRun& r : c.runs) {
    runs.push_back({{"id", r.id},
                    {"scenario", r.scenario_name},
                    {"seed", r.seed},
                    {"perception", r.perception},
                    {"pose", r.pose},
                    {"faults", r.faults},
                    {"cost", r.cost}});
  }
  return JsonText(nlohmann::json{{"runs", runs}}, 1) + "\n";
}

}  // namespace asv::app
