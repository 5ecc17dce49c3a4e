#include "report_html.h"

#include <algorithm>
#include <map>
#include <set>

#include <fmt/format.h>

#include "html_svg.h"
#include "json_text.h"

namespace asv::app {

using nlohmann::json;

namespace {

constexpr char kReportCss[] =
    ".views{display:flex;flex-wrap:wrap;gap:1em}.views figure{flex:1 1 22em;margin:0}"
    ".object{fill:#c8c8c8;fill-opacity:.75;stroke:#555}.cube{fill:#e9967a;fill-opacity:.55}"
    ".bounds{fill:none;stroke:#aaa;stroke-dasharray:4 3}.flown{fill:none;stroke:#1a7f37;stroke-width:2.5}"
    ".planned{fill:none;stroke:#0969da;stroke-width:1.2;stroke-dasharray:6 3}.reaction{stroke:#fff;stroke-width:1}"
    ".start{fill:#0550ae}.target{fill:none;stroke:#000;stroke-width:2}.lane{font-size:11px;fill:#333}"
    ".bar{stroke:#fff;stroke-width:.5}.b0{fill:#9ecae1}.b1{fill:#a1d99b}.b2{fill:#fdae6b}.b3{fill:#bcbddc}"
    ".b4{fill:#fc9272}.b5{fill:#c7e9c0}.b6{fill:#fdd0a2}.b7{fill:#d9d9d9}.tick{stroke-width:2}"
    ".bartext{font-size:10px;fill:#111}.key span{display:inline-block;margin-right:1em}"
    ".ok{color:#1a7f37}.bad{color:#c00}td.ev{text-align:left;font-family:monospace;font-size:11px}";

// Largest number of events listed in the table (the timeline draws them all).
constexpr std::size_t kMaxListedEvents = 5000;

std::string FieldText(const executive::EventValue& v) {
  return std::visit([](const auto& x) -> std::string {
    using T = std::decay_t<decltype(x)>;
    if constexpr (std::is_same_v<T, std::string>) return x;
    else if constexpr (std::is_same_v<T, bool>) return x ? "true" : "false";
    else if constexpr (std::is_same_v<T, double>) return ShortNum(x);
    else return std::to_string(x);
  }, v);
}

std::string Field(const executive::Event& e, const std::string& key) {
  const auto* v = e.Find(key);
  return v ? FieldText(*v) : "";
}

std::string Summary(const executive::Event& e) {
  std::string s;
  for (const auto& [k, v] : e.fields) s += (s.empty() ? "" : ", ") + k + "=" + FieldText(v);
  return s;
}

void MetricsTable(const json& report, std::string* h) {
  *h += "<h2>Metrics (report.json)</h2><table><tr><th>field</th><th>value</th></tr>";
  for (const auto& [k, v] : report.items()) {
    if (v.is_object()) {
      for (const auto& [k2, v2] : v.items()) {
        *h += fmt::format("<tr><td>{}.{}</td><td>{}</td></tr>", HtmlEscape(k), HtmlEscape(k2),
                          HtmlEscape(v2.is_number_float() ? ShortNum(v2.get<double>()) : JsonText(v2)));
      }
    } else {
      const std::string text = v.is_string() ? v.get<std::string>()
                               : v.is_number_float() ? ShortNum(v.get<double>()) : JsonText(v);
      *h += fmt::format("<tr><td>{}</td><td>{}</td></tr>", HtmlEscape(k), HtmlEscape(text));
    }
  }
  *h += "</table>";
}

std::vector<TimeMarker> Markers(const RunRecord& rec, const executive::EventLog& log) {
  std::vector<TimeMarker> m;
  for (const Reaction& r : ReactionsOf(rec, log)) m.push_back({r.t_s, "m-" + r.kind, r.kind});
  for (const executive::Event& e : log.events()) {
    if (e.type == "user_command" || e.type == "user_command_rejected") {
      m.push_back({NsToSeconds(e.t), "m-user", e.type + " " + Field(e, "command")});
    }
  }
  return m;
}

void TimePlots(const RunRecord& rec, const executive::EventLog& log, double t_end, std::string* h) {
  TimeSeries alt{"true z", "s0", {}, {}}, speed{"true speed", "s0", {}, {}}, clear{"hull clearance", "s0", {}, {}},
      err{"|estimate - truth|", "s2", {}, {}};
  const bool aligned = rec.ticks.size() == rec.executed.size();
  for (std::size_t i = 0; i < rec.ticks.size(); ++i) {
    const TickSample& s = rec.ticks[i];
    if (aligned) {
      alt.t_s.push_back(s.t_s);
      alt.value.push_back(rec.executed[i].z());
    }
    speed.t_s.push_back(s.t_s);
    speed.value.push_back(s.speed_mps);
    clear.t_s.push_back(s.t_s);
    clear.value.push_back(s.clearance_m);
    err.t_s.push_back(s.t_s);
    err.value.push_back(s.est_error_m);
  }
  const std::vector<TimeMarker> m = Markers(rec, log);
  *h += "<h2>Over time</h2><p class=\"key\">Vertical lines: <span class=\"m-replan\">replan</span>"
        "<span class=\"m-brake\">brake</span><span class=\"m-escape\">escape</span>"
        "<span class=\"m-violation\">clearance violation</span><span class=\"m-collision\">collision</span>"
        "<span class=\"m-user\">user command</span></p>";
  *h += TimePlotSvg("Altitude (m)", {alt}, m, 0, t_end);
  *h += TimePlotSvg("Speed (m/s)", {speed}, m, 0, t_end);
  *h += TimePlotSvg("Hull clearance to the nearest visible object (m)", {clear}, m, 0, t_end);
  *h += TimePlotSvg("Estimate error: executive's position vs truth (m)", {err}, m, 0, t_end);
  if (!rec.vision) return;
  TimeSeries inl{"inliers", "s1", {}, {}}, ms{"pose step", "s2", {}, {}};
  for (const PoseFrameSample& f : rec.pose_frames) {
    inl.t_s.push_back(f.t_s);
    inl.value.push_back(f.inliers);
    ms.t_s.push_back(f.t_s);
    ms.value.push_back(f.total_ms);
  }
  *h += "<h2>Visual odometry</h2>";
  *h += TimePlotSvg("VO inliers per frame", {inl}, m, 0, t_end);
  *h += TimePlotSvg("Pose step time per frame (ms, wall clock)", {ms}, m, 0, t_end);
}

// A lane of the timeline: bars [t0, t1] with a label, and ticks at times.
struct Lane {
  std::string name;
  struct Bar {
    double t0, t1;
    std::string label, css;
  };
  std::vector<Bar> bars;
  std::vector<TimeMarker> ticks;
};

std::vector<Lane> Lanes(const executive::EventLog& log, double t_end) {
  Lane macro{"macro-actions", {}, {}}, mode{"mode", {}, {}}, react{"reactions", {}, {}}, safety{"safety", {}, {}},
      user{"user", {}, {}}, other{"goals, faults, pose", {}, {}};
  std::map<std::string, std::size_t> open_macro;  // action_id -> bar index
  std::map<std::string, int> colour;
  auto css = [&](const std::string& key) {
    const auto it = colour.emplace(key, static_cast<int>(colour.size()) % 8).first;
    return fmt::format("b{}", it->second);
  };
  for (const executive::Event& e : log.events()) {
    const double t = NsToSeconds(e.t);
    const std::string& ty = e.type;
    if (ty == "macro_start") {
      open_macro[Field(e, "action_id")] = macro.bars.size();
      macro.bars.push_back({t, t_end, Field(e, "action") + " (" + Field(e, "goal") + ")", css(Field(e, "action"))});
    } else if (ty == "macro_end") {
      const auto it = open_macro.find(Field(e, "action_id"));
      if (it != open_macro.end()) macro.bars[it->second].t1 = t;
    } else if (ty == "mode_switch") {
      if (!mode.bars.empty()) mode.bars.back().t1 = t;
      mode.bars.push_back({t, t_end, Field(e, "to"), css("mode " + Field(e, "to"))});
    } else if (ty == "replan" || ty == "brake" || ty == "escape" || ty == "task_replan") {
      react.ticks.push_back({t, ty == "task_replan" ? "m-replan" : "m-" + ty, ty});
    } else if (ty == "clearance_violation" || ty == "collision") {
      safety.ticks.push_back({t, ty == "collision" ? "m-collision" : "m-violation", ty + ": " + Summary(e)});
    } else if (ty == "user_command" || ty == "user_command_rejected") {
      user.ticks.push_back({t, "m-user", ty + ": " + Summary(e)});
    } else if (ty.rfind("goal_", 0) == 0 || ty.rfind("fault_", 0) == 0 || ty.rfind("pose_", 0) == 0 ||
               ty == "popup") {
      other.ticks.push_back({t, "m-collision", ty + ": " + Summary(e)});
    }
  }
  return {macro, mode, react, safety, user, other};
}

std::string TimelineSvg(const executive::EventLog& log, double t_end) {
  const std::vector<Lane> lanes = Lanes(log, t_end);
  constexpr double kLeft = 120, kLaneH = 24, kTop = 24;
  const double x1 = kPlotWidth - kPlotMargin, height = kTop + kLaneH * static_cast<double>(lanes.size()) + 30;
  auto X = [&](double t) { return kLeft + t / t_end * (x1 - kLeft); };
  std::string svg = fmt::format(
      "<svg class=\"timeline\" xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 {0} {1}\" width=\"{0}\" "
      "height=\"{1}\" role=\"img\"><title>Event timeline</title><text class=\"label\" x=\"{2}\" y=\"16\">Event "
      "timeline</text>", kPlotWidth, height, kPlotMargin);
  double y = kTop;
  for (const Lane& lane : lanes) {
    svg += fmt::format("<text class=\"lane\" x=\"{}\" y=\"{:.1f}\">{}</text><line class=\"grid\" x1=\"{}\" y1=\"{:.1f}\" "
                       "x2=\"{}\" y2=\"{:.1f}\"/>", kPlotMargin, y + 15, HtmlEscape(lane.name), kLeft, y + kLaneH - 1,
                       x1, y + kLaneH - 1);
    for (const Lane::Bar& b : lane.bars) {
      const double w = std::max(1.0, X(b.t1) - X(b.t0));
      svg += fmt::format("<rect class=\"bar {}\" x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{}\"><title>{} "
                         "{:.2f}-{:.2f} s</title></rect>", b.css, X(b.t0), y + 3, w, kLaneH - 6, HtmlEscape(b.label),
                         b.t0, b.t1);
      if (w > 7.0 * static_cast<double>(b.label.size())) {
        svg += fmt::format("<text class=\"bartext\" x=\"{:.1f}\" y=\"{:.1f}\">{}</text>", X(b.t0) + 3, y + 15,
                           HtmlEscape(b.label));
      }
    }
    for (const TimeMarker& m : lane.ticks) {
      svg += fmt::format("<line class=\"tick {}\" x1=\"{:.1f}\" y1=\"{:.1f}\" x2=\"{:.1f}\" y2=\"{:.1f}\"><title>{:.2f} s "
                         "{}</title></line>", m.css_class, X(m.t_s), y + 3, X(m.t_s), y + kLaneH - 3, m.t_s,
                         HtmlEscape(m.label));
    }
    y += kLaneH;
  }
  for (double t : NiceTicks(0, t_end, 6)) {
    svg += fmt::format("<text class=\"axis\" x=\"{:.1f}\" y=\"{:.1f}\" text-anchor=\"middle\">{}</text>", X(t), y + 14,
                       ShortNum(t));
  }
  return svg + fmt::format("<text class=\"axis\" x=\"{}\" y=\"{:.1f}\" text-anchor=\"end\">t (s)</text></svg>", x1,
                           y + 28);
}

void EventList(const executive::EventLog& log, std::string* h) {
  const auto& ev = log.events();
  *h += fmt::format("<details><summary>All {} events (the lines of events.jsonl)</summary><table><tr><th>t (s)</th>"
                    "<th>type</th><th>fields</th></tr>", ev.size());
  for (std::size_t i = 0; i < ev.size() && i < kMaxListedEvents; ++i) {
    *h += fmt::format("<tr><td>{:.2f}</td><td>{}</td><td class=\"ev\">{}</td></tr>", NsToSeconds(ev[i].t),
                      HtmlEscape(ev[i].type), HtmlEscape(Summary(ev[i])));
  }
  *h += "</table>";
  if (ev.size() > kMaxListedEvents) *h += fmt::format("<p>{} more in events.jsonl.</p>", ev.size() - kMaxListedEvents);
  *h += "</details>";
}

}  // namespace

std::string RunReportHtml(const Scenario& sc, const RunRecord& rec, const executive::EventLog& log, const json& report,
                          const mapping::VoxelGrid& grid) {
  std::string h = HtmlPageStart("asv run: " + sc.name, kReportCss);
  h += fmt::format("<h1>{} <small>seed {}, {} / {}</small></h1><p>{}</p><p class=\"{}\">{}: Te {:.2f} s, Lp {:.2f} m, "
                   "Nr {}, brakes {}, escapes {}, collisions {}, clearance violations {}.</p>",
                   HtmlEscape(sc.name), rec.seed, HtmlEscape(rec.perception), HtmlEscape(rec.pose),
                   HtmlEscape(sc.description), rec.success ? "ok" : "bad", HtmlEscape(rec.status), rec.te_s, rec.lp_m,
                   rec.stats.nr, rec.stats.n_brake, rec.stats.n_escape, rec.collisions, rec.clearance_violations);
  h += "<h2>Map</h2><p class=\"key\"><span style=\"color:#777\">grey: the scenario's objects</span>"
       "<span style=\"color:#e9967a\">salmon: the map's obstacle cubes at the end</span>"
       "<span style=\"color:#0969da\">dashed blue: planned paths</span><span style=\"color:#1a7f37\">green: flown"
       "</span><span class=\"m-replan\">replan</span><span class=\"m-brake\">brake</span><span class=\"m-escape\">"
       "escape</span><span class=\"m-violation\">clearance violation</span><span class=\"m-collision\">collision"
       "</span><span style=\"color:#0550ae\">blue dot: start</span><span>cross: target</span></p>";
  h += "<div class=\"views\"><figure>" + MapViewSvg(MapView::kTop, sc, rec, log, grid) + "</figure><figure>" +
       MapViewSvg(MapView::kSide, sc, rec, log, grid) + "</figure></div>";
  double t_end = std::max(rec.te_s, 1e-3);
  if (!rec.ticks.empty()) t_end = std::max(t_end, rec.ticks.back().t_s);
  TimePlots(rec, log, t_end, &h);
  h += "<h2>Events</h2>" + TimelineSvg(log, t_end);
  EventList(log, &h);
  MetricsTable(report, &h);
  return h + "</body></html>\n";
}

}  // namespace asv::app
