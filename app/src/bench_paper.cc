#include "bench_paper.h"

#include <cmath>
#include <limits>
#include <optional>

#include <fmt/format.h>

#include "sweep_merge.h"

namespace asv::app {

using nlohmann::json;

namespace {

constexpr double kNone = std::numeric_limits<double>::quiet_NaN();
// The sum of two report fields, per run (Table 3's Tp).
constexpr char kTpInspection[] = "tm_s+tpp_s";

struct PaperRow {
  const char* metric;
  const char* field;
  std::vector<std::vector<double>> paper;  // [column][stat]; kNone: no figure
};
struct PaperTable {
  const char* id;
  const char* title;
  std::vector<std::pair<const char*, const char*>> columns;  // (name, scenario)
  std::vector<const char*> stats;                           // MetricStats keys
  std::vector<PaperRow> rows;
};

// The paper's Tables 1-3 (section 2). The brakes and escapes rows are the
// text's "we never experienced brake or escape" (Tables 1 and 2).
const std::vector<PaperTable>& PaperTables() {
  static const std::vector<PaperTable> kTables = {
      {"table1",
       "Table 1. Planning and execution results (in seconds) in the real scenario",
       {{"Test 1", "indoor-test1"}, {"Test 2", "indoor-test2"}},
       {"mean", "std", "max", "min"},
       {{"Tp", "tp_s", {{0.075, 0.014, 0.08, 0.04}, {0.017, 0.002, 0.03, 0.01}}},
        {"Tr", "tr_s", {{0.614, 0.41, 1.20, 0.01}, {0.067, 0.04, 0.11, 0.005}}},
        {"Te", "te_s", {{60.5, 10.12, 75, 42}, {49.9, 8.18, 60, 40}}},
        {"Lp", "lp_m", {{14.4, 1.54, 18, 12}, {13.18, 1.11, 15, 11}}},
        {"Nr", "nr", {{kNone, kNone, kNone, kNone}, {kNone, kNone, kNone, kNone}}},
        {"brakes", "n_brake", {{0, 0, 0, 0}, {0, 0, 0, 0}}},
        {"escapes", "n_escape", {{0, 0, 0, 0}, {0, 0, 0, 0}}}}},
      {"table2",
       "Table 2. Planning and execution results (time in seconds, length in meters)",
       {{"LL", "plant-LL"}, {"LH", "plant-LH"}, {"HL", "plant-HL"}, {"HH", "plant-HH"}},
       {"mean", "std"},
       {{"Tp", "tp_s", {{0.21, 0.11}, {0.39, 0.03}, {0.25, 0.10}, {0.31, 0.14}}},
        {"Tr", "tr_s", {{0.12, 0.03}, {0.07, 0.01}, {0.20, 0.04}, {0.23, 0.03}}},
        {"Te", "te_s", {{308.39, 3.1}, {211.88, 2.4}, {718.57, 5.2}, {720.45, 7.6}}},
        {"Lp", "lp_m", {{79.09, 13.76}, {78.04, 9.63}, {86.79, 12.65}, {85.24, 13.12}}},
        {"Nr", "nr", {{0.9, 0.21}, {0.3, 0.12}, {3.4, 1.71}, {2.5, 1.10}}},
        {"brakes", "n_brake", {{0, 0}, {0, 0}, {0, 0}, {0, 0}}},
        {"escapes", "n_escape", {{0, 0}, {0, 0}, {0, 0}, {0, 0}}}}},
      {"table3",
       "Table 3. Physical inspection and visual inspection",
       {{"Physical Inspection", "wall-pi"}, {"Visual Inspection", "wall-vi"}},
       {"mean", "std", "max", "min"},
       {{"Tp", kTpInspection, {{0.798, 0.012, 0.019, 0.009}, {0.734, 0.47, 1.25, 0.42}}},
        {"Tm", "tm_s", {{0.324, 0.17, 1.07, 0.12}, {0.329, 0.22, 0.57, 0.3}}},
        {"Tpp", "tpp_s", {{0.473, 0.27, 0.71, 0.14}, {0.405, 0.07, 0.49, 0.39}}}}},
  };
  return kTables;
}

std::optional<double> FieldOf(const json& report, const std::string& field) {
  if (field == kTpInspection) {
    const auto a = FieldOf(report, "tm_s"), b = FieldOf(report, "tpp_s");
    if (!a || !b) return std::nullopt;
    return *a + *b;
  }
  if (!report.contains(field) || !report[field].is_number()) return std::nullopt;
  return report[field].get<double>();
}

json Figure(double x) { return std::isfinite(x) ? json(x) : json(nullptr); }

json TableJson(const PaperTable& t, const std::map<std::string, std::vector<json>>& reports) {
  json cols = json::array();
  std::vector<std::vector<const json*>> ok(t.columns.size());
  for (std::size_t c = 0; c < t.columns.size(); ++c) {
    const auto it = reports.find(t.columns[c].second);
    int runs = 0;
    if (it != reports.end()) {
      for (const json& r : it->second) {
        ++runs;
        if (r.value("success", false)) ok[c].push_back(&r);
      }
    }
    cols.push_back({{"name", t.columns[c].first}, {"scenario", t.columns[c].second}, {"runs", runs},
                    {"successes", ok[c].size()}});
  }
  json rows = json::array();
  for (const PaperRow& row : t.rows) {
    json cells = json::array();
    for (std::size_t c = 0; c < t.columns.size(); ++c) {
      std::vector<double> v;
      for (const json* r : ok[c]) {
        if (auto x = FieldOf(*r, row.field)) v.push_back(*x);
      }
      const json st = v.empty() ? json(nullptr) : MetricStats(v);
      json per_stat = json::array();
      for (std::size_t s = 0; s < t.stats.size(); ++s) {
        per_stat.push_back({{"ours", st.is_null() ? json(nullptr) : st[t.stats[s]]}, {"paper", Figure(row.paper[c][s])}});
      }
      cells.push_back(per_stat);
    }
    rows.push_back({{"metric", row.metric}, {"field", row.field}, {"cells", cells}});
  }
  return {{"id", t.id}, {"title", t.title}, {"columns", cols}, {"stats", t.stats}, {"rows", rows}};
}

// The mean of `metric` in column `col` of table `id`: ours or the paper's.
std::optional<double> MeanOf(const json& tables, const std::string& id, const std::string& col,
                             const std::string& metric, const char* who) {
  for (const json& t : tables) {
    if (t["id"] != id) continue;
    std::size_t c = 0;
    while (c < t["columns"].size() && t["columns"][c]["name"] != col) ++c;
    for (const json& r : t["rows"]) {
      if (r["metric"] != metric || c >= t["columns"].size()) continue;
      const json& x = r["cells"][c][0][who];  // stat 0 is the mean
      if (x.is_number()) return x.get<double>();
    }
  }
  return std::nullopt;
}

std::string Num(const std::optional<double>& x) { return x ? fmt::format("{:.4g}", *x) : "n/a"; }

// "A > B" for each comparison (metric, column A, column B) of table `id`: held
// when every one holds; null when a figure is missing.
struct Greater {
  std::string metric, a, b;
};
json GreaterTrend(const json& tables, const std::string& claim, const std::string& id,
                  const std::vector<Greater>& comparisons) {
  json out = {{"claim", claim}};
  for (const char* who : {"ours", "paper"}) {
    std::optional<bool> held = true;
    std::string text;
    for (const Greater& g : comparisons) {
      const auto x = MeanOf(tables, id, g.a, g.metric, who), y = MeanOf(tables, id, g.b, g.metric, who);
      text += fmt::format("{}{}({}) {} {} {}({}) {}", text.empty() ? "" : "; ", g.metric, g.a, Num(x),
                          x && y && *x > *y ? ">" : "vs", g.metric, g.b, Num(y));
      if (!x || !y) held = std::nullopt;
      else if (held && !(*x > *y)) held = false;
    }
    out[who] = text;
    out[std::string(who) == "ours" ? "held" : "held_in_paper"] = held ? json(*held) : json(nullptr);
  }
  return out;
}

json TrSmallTrend(const json& tables) {
  constexpr double kSmall = 0.05;
  json out = {{"claim", fmt::format("Tr is small against Te: mean Tr below {:.0f} % of mean Te in every column of "
                                    "Tables 1 and 2", 100 * kSmall)}};
  for (const char* who : {"ours", "paper"}) {
    std::optional<bool> held = true;
    std::string text;
    for (const auto& [id, cols] : std::vector<std::pair<std::string, std::vector<std::string>>>{
             {"table1", {"Test 1", "Test 2"}}, {"table2", {"LL", "LH", "HL", "HH"}}}) {
      for (const std::string& c : cols) {
        const auto tr = MeanOf(tables, id, c, "Tr", who), te = MeanOf(tables, id, c, "Te", who);
        if (!tr || !te || *te <= 0) {
          held = std::nullopt;
          text += fmt::format("{}{} n/a", text.empty() ? "" : "; ", c);
          continue;
        }
        text += fmt::format("{}{} {:.3g} %", text.empty() ? "" : "; ", c, 100 * *tr / *te);
        if (held && *tr / *te >= kSmall) held = false;
      }
    }
    out[who] = "Tr / Te: " + text;
    out[std::string(who) == "ours" ? "held" : "held_in_paper"] = held ? json(*held) : json(nullptr);
  }
  return out;
}

json NoReactionTrend(const std::string& claim, const std::vector<std::string>& scenarios,
                     const std::map<std::string, std::vector<json>>& reports) {
  int runs = 0, brakes = 0, escapes = 0;
  for (const std::string& s : scenarios) {
    const auto it = reports.find(s);
    if (it == reports.end()) continue;
    for (const json& r : it->second) {
      ++runs;
      brakes += static_cast<int>(FieldOf(r, "n_brake").value_or(0));
      escapes += static_cast<int>(FieldOf(r, "n_escape").value_or(0));
    }
  }
  return {{"claim", claim},
          {"held", runs == 0 ? json(nullptr) : json(brakes == 0 && escapes == 0)},
          {"ours", fmt::format("{} brake(s), {} escape(s) in {} run(s)", brakes, escapes, runs)},
          {"held_in_paper", true},
          {"paper", "\"we never experienced brakes or escapes\""}};
}

std::string Cell(const json& c) {
  auto f = [](const json& x) { return x.is_number() ? fmt::format("{:.4g}", x.get<double>()) : std::string("-"); };
  return f(c["ours"]) + " (" + f(c["paper"]) + ")";
}

std::string HeldText(const json& h) { return h.is_null() ? "not checked" : h.get<bool>() ? "held" : "NOT held"; }

}  // namespace

Result<std::vector<std::uint64_t>> ParsePaperSeeds(const std::string& text) {
  const bool count = !text.empty() && text.find_first_not_of("0123456789") == std::string::npos;
  if (count) {
    const unsigned long n = text.size() <= 4 ? std::stoul(text) : 0;
    if (n < 1 || n > 1000) return Status::InvalidInput("--seeds " + text + ": a count must be in [1, 1000]");
    std::vector<std::uint64_t> seeds;
    for (std::uint64_t s = 1; s <= n; ++s) seeds.push_back(s);
    return seeds;
  }
  auto seeds = ParseSeedTerms(text);
  if (!seeds.ok()) return Status::InvalidInput("--seeds " + text + ": " + seeds.status().message());
  return seeds;
}

Result<Campaign> PaperCampaign(const PaperCampaignOptions& o) {
  if (o.perception != "oracle" && o.perception != "vision") {
    return Status::InvalidInput("--perception " + o.perception + ": must be oracle or vision");
  }
  if (o.seeds.empty()) return Status::InvalidInput("--seeds: no seed");
  std::string seeds;
  for (std::uint64_t s : o.seeds) seeds += (seeds.empty() ? "" : ", ") + std::to_string(s);
  const std::string pose = o.perception == "vision" ? "vo" : "mocap";
  Campaign all;
  all.file = "asv bench paper";
  for (const std::string& text :
       {fmt::format("scenarios: [indoor-test1, indoor-test2, wall-pi, wall-vi]\nseeds: [{}]\nperception: {}\npose: {}\n",
                    seeds, o.perception, pose),
        fmt::format("scenarios: [plant-LL, plant-LH, plant-HL, plant-HH]\nseeds: [{}]\nperception: oracle\n"
                    "pose: mocap\n", seeds)}) {
    auto part = ParseCampaign(text, "asv bench paper", ".");
    if (!part.ok()) return part.status();
    all.runs.insert(all.runs.end(), part->runs.begin(), part->runs.end());
  }
  return all;
}

json PaperResults(const std::map<std::string, std::vector<json>>& reports) {
  json tables = json::array();
  for (const PaperTable& t : PaperTables()) tables.push_back(TableJson(t, reports));
  json trends = json::array();
  trends.push_back(GreaterTrend(tables, "A short visibility horizon (15 m) causes more replanning than a long one "
                                "(25 m): Nr(LL) > Nr(LH) and Nr(HL) > Nr(HH)", "table2",
                                {{"Nr", "LL", "LH"}, {"Nr", "HL", "HH"}}));
  trends.push_back(GreaterTrend(tables, "A short visibility horizon causes longer executions: Te(LL) > Te(LH) and "
                                "Te(HL) > Te(HH)", "table2", {{"Te", "LL", "LH"}, {"Te", "HL", "HH"}}));
  trends.push_back(TrSmallTrend(tables));
  trends.push_back(NoReactionTrend("No brakes or escapes in the plant runs (Table 2)",
                                   {"plant-LL", "plant-LH", "plant-HL", "plant-HH"}, reports));
  trends.push_back(GreaterTrend(tables, "Test 1 (more complex) needs more replanning time and a longer execution than "
                                "Test 2: Tr(Test 1) > Tr(Test 2) and Te(Test 1) > Te(Test 2)", "table1",
                                {{"Tr", "Test 1", "Test 2"}, {"Te", "Test 1", "Test 2"}}));
  trends.push_back(NoReactionTrend("No brakes or escapes in the indoor tests (Table 1)",
                                   {"indoor-test1", "indoor-test2"}, reports));
  return {{"tables", tables}, {"trends", trends}};
}

std::string PaperMarkdown(const json& res, const std::vector<std::string>& context,
                          const std::map<std::string, std::string>& failing) {
  std::string md = "# The paper's Tables 1-3 reproduced (`asv bench paper`)\n\n";
  for (const std::string& line : context) md += line + "\n";
  md += "\nEach cell: ours (the paper's). Statistics over each column's successful runs; STD is the sample standard "
        "deviation. Tp, Tr, Tm, Tpp are wall-clock seconds on this machine (the paper's: an Intel Core Duo 1.4 GHz); "
        "Te is simulated seconds; Lp metres. Table 3's Tp is Tm + Tpp per run. The brakes and escapes rows' paper "
        "figures are the text's \"never\".\n";
  for (const json& t : res["tables"]) {
    md += "\n## " + t["title"].get<std::string>() + "\n\n|  |";
    std::string rule = "|---|";
    for (const json& c : t["columns"]) {
      for (const json& s : t["stats"]) {
        const std::string st = s.get<std::string>() == "std" ? "STD" : s.get<std::string>();
        md += " " + c["name"].get<std::string>() + " " + std::string(1, static_cast<char>(std::toupper(st[0]))) +
              st.substr(1) + " |";
        rule += "---:|";
      }
    }
    md += "\n" + rule + "\n";
    for (const json& r : t["rows"]) {
      md += "| " + r["metric"].get<std::string>() + " |";
      for (const json& col : r["cells"]) {
        for (const json& cell : col) md += " " + Cell(cell) + " |";
      }
      md += "\n";
    }
    md += "\nRuns (successful / flown):";
    for (const json& c : t["columns"]) {
      md += fmt::format(" {} ({}) {} / {};", c["name"].get<std::string>(), c["scenario"].get<std::string>(),
                        c["successes"].get<int>(), c["runs"].get<int>());
    }
    md.back() = '\n';
  }
  md += "\n## The paper's trends, checked\n\n";
  for (const json& tr : res["trends"]) {
    md += fmt::format("- **{}**: {}. Ours: {}. Paper: {} ({}).\n", HeldText(tr["held"]), tr["claim"].get<std::string>(),
                      tr["ours"].get<std::string>(), tr["paper"].get<std::string>(), HeldText(tr["held_in_paper"]));
  }
  if (!failing.empty()) {
    md += "\n## Runs that did not succeed\n\n| run | status |\n|---|---|\n";
    for (const auto& [id, status] : failing) md += "| " + id + " | " + status + " |\n";
  }
  return md;
}

}  // namespace asv::app
