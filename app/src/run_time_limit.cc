// The simulated time limit of a closed-loop run (closed_loop.h).
#include <algorithm>

#include "asv/core/time.h"
#include "closed_loop.h"

namespace asv::app {

double TimeLimitS(const ClosedLoopOptions& o) {
  if (o.max_sim_time_s > 0) return std::min(o.max_sim_time_s, kMaxSimTimeS);
  const MissionSpec& m = o.scenario.mission;
  double dist = (m.target.p - m.start.p).norm();
  if (m.task == TaskKind::kVisualInspect || m.task == TaskKind::kPhysicalInspect) {
    dist = (m.surface_center - m.start.p).norm() + (m.line_end - m.line_start).norm() +
           2 * (m.surface_width_m + 1) * (m.surface_height_m + 1) / std::max(0.1, m.scan_step_m);
  }
  double max_t = 120.0 + 4.0 * dist / m.speed_max_mps;
  if (!o.commands.empty()) max_t += NsToSeconds(o.commands.back().t);
  return std::min(max_t, kMaxSimTimeS);
}

}  // namespace asv::app
