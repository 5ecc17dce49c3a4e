// `asv bench paper` (ARCHITECTURE.md): the paper's experiments (section 2,
// Tables 1-3) as a campaign of closed-loop runs, run by the sweep runner
// (sweep_runner.h: resumable, --jobs K), and the three tables in the paper's
// layout with each cell ours beside the paper's figure, plus the trends the
// paper's text reports, checked on our figures (and on the paper's own).
//
// The campaign: indoor-test1 and indoor-test2 (Table 1, "Test 1" / "Test 2"),
// plant-LL / LH / HL / HH (Table 2), wall-pi and wall-vi (Table 3, physical /
// visual inspection), each for every seed. The indoor and wall rows fly the
// chosen perception (vision: pose from VO; oracle: motion capture); the plant
// rows always fly the oracle with motion capture (the paper's simulated plant
// has a known map revealed within the visibility horizon).
//
// Statistics are over the column's successful runs (the paper reports flown
// missions); mean, STD (sample), max, min as in sweep_merge.h's MetricStats.
// Our metric for each paper row (report.json names): Tp tp_s, Tr tr_s, Te te_s,
// Lp lp_m, Nr nr, Tm tm_s, Tpp tpp_s; Table 3's Tp is tm_s + tpp_s per run (the
// paper: "planning time (Tp) divided in trajectory (Tm) and path planning
// (Tpp)"). Tp, Tr, Tm, Tpp are wall-clock seconds on the machine that ran the
// campaign; Te is simulated seconds.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "asv/core/status.h"
#include "sweep_campaign.h"

namespace asv::app {

struct PaperCampaignOptions {
  std::string perception = "oracle";  // of the indoor and wall rows: "oracle" or "vision"
  std::vector<std::uint64_t> seeds;   // not empty
};

// The runs (sweep_campaign.h ids: <scenario>-<perception>-<pose>-s<seed>).
// InvalidInput for a perception other than oracle / vision or no seeds.
Result<Campaign> PaperCampaign(const PaperCampaignOptions& o);

// `--seeds`: "N" (a count: seeds 1..N, N in [1, 1000]) or seed terms with a
// range or a list ("1-3", "2,5-6"; ParseSeedTerms). InvalidInput naming the flag.
Result<std::vector<std::uint64_t>> ParsePaperSeeds(const std::string& text);

// The tables and trends from the runs' reports (report.json objects keyed by
// scenario name; each vector in any order; absent scenarios give empty cells).
// Layout of the result (paper.json's "tables" and "trends"):
//   tables: [{id, title, columns: [{name, scenario, runs, successes}], stats:
//            [names], rows: [{metric, field, cells: [[{ours, paper}] per stat]
//            per column]}]}], ours / paper null where there is no figure;
//   trends: [{claim, held (true / false / null: not checkable), ours, paper}],
//            ours / paper: the figures the claim compares, as text.
nlohmann::json PaperResults(const std::map<std::string, std::vector<nlohmann::json>>& reports);

// paper.md: a header with `context` lines (campaign, modes, wall time), the
// three tables ("ours (paper)" per cell), extra rows (brakes, escapes,
// successes), the trends (held / not held with the figures) and `failing`
// (run id -> status) when not empty.
std::string PaperMarkdown(const nlohmann::json& results, const std::vector<std::string>& context,
                          const std::map<std::string, std::string>& failing);

}  // namespace asv::app
