// summary.html of `asv sweep merge`: one self-contained page (no script, no
// network: inline CSS and generated SVG) with the success table, box plots of
// the distributions (Te, Lp, Nr, ATE where present) per scenario and mode, the
// metrics tables and links to each run's report.html. The box plots are
// html_svg.h's.
#pragma once

#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "html_svg.h"

namespace asv::app {

// The page for a summary (sweep_merge.h, with each group's `values`);
// `run_links` maps a run id to its folder, relative to the summary folder.
std::string SummaryHtml(const nlohmann::json& summary, const std::map<std::string, std::string>& run_links);

}  // namespace asv::app
