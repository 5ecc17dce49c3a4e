#include "asv/executive/command_script.h"

#include <cmath>
#include <cstdlib>
#include <sstream>

#include <fmt/format.h>

#include "asv/core/io.h"

namespace asv::executive {

namespace {

std::vector<std::string> Split(std::string_view text) {
  std::vector<std::string> out;
  std::istringstream in{std::string(text)};
  std::string w;
  while (in >> w) out.push_back(w);
  return out;
}

bool ToDouble(const std::string& s, double* out) {
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end == s.c_str() || *end != '\0' || !std::isfinite(v)) return false;
  *out = v;
  return true;
}

struct Form {
  std::string_view word;
  CommandKind kind;
  int nargs;
  std::string_view usage;
};

constexpr Form kForms[] = {
    {"takeoff", CommandKind::kTakeOff, 0, "takeoff"},
    {"land", CommandKind::kLand, 0, "land"},
    {"hover", CommandKind::kHover, 0, "hover"},
    {"home", CommandKind::kHome, 0, "home"},
    {"goto", CommandKind::kGoTo, 4, "goto x y z yaw_deg"},
    {"inspect", CommandKind::kInspect, 4, "inspect x y z yaw_deg"},
    {"vinspect", CommandKind::kVisualInspect, 8, "vinspect cx cy cz nx ny nz width_m height_m"},
    {"pinspect", CommandKind::kPhysicalInspect, 6, "pinspect x0 y0 z0 x1 y1 z1"},
    {"suspend", CommandKind::kSuspend, 0, "suspend"},
    {"resume", CommandKind::kResume, 0, "resume"},
    {"abort", CommandKind::kAbort, 0, "abort"},
    {"speed", CommandKind::kSpeed, 2, "speed vmin_mps vmax_mps"},
};

constexpr std::string_view kKnown =
    "takeoff, land, hover, home, goto, inspect, vinspect, pinspect, suspend, resume, abort, "
    "teleop on|off, teleop vel, speed";

}  // namespace

Result<UserCommand> ParseCommand(std::string_view text) {
  const std::vector<std::string> w = Split(text);
  if (w.empty()) return Status::InvalidInput("empty command");
  UserCommand c;
  c.text = std::string(text);
  std::vector<std::string> args(w.begin() + 1, w.end());
  std::string usage;
  int nargs = -1;
  if (w[0] == "teleop") {
    if (args.size() == 1 && args[0] == "on") {
      c.kind = CommandKind::kTeleopOn;
      return c;
    }
    if (args.size() == 1 && args[0] == "off") {
      c.kind = CommandKind::kTeleopOff;
      return c;
    }
    if (!args.empty() && args[0] == "vel") {
      c.kind = CommandKind::kTeleopVel;
      args.erase(args.begin());
      nargs = 4;
      usage = "teleop vel vx vy vz yaw_rate_deg_s";
    } else {
      return Status::InvalidInput("expected 'teleop on', 'teleop off' or 'teleop vel vx vy vz yaw_rate_deg_s'");
    }
  } else {
    for (const Form& f : kForms) {
      if (f.word == w[0]) {
        c.kind = f.kind;
        nargs = f.nargs;
        usage = f.usage;
      }
    }
    if (nargs < 0) return Status::InvalidInput(fmt::format("unknown command '{}' (known: {})", w[0], kKnown));
  }
  if (static_cast<int>(args.size()) != nargs) {
    return Status::InvalidInput(fmt::format("'{}' takes {} argument{}, got {} (usage: {})", w[0], nargs,
                                            nargs == 1 ? "" : "s", args.size(), usage));
  }
  for (const auto& a : args) {
    double v;
    if (!ToDouble(a, &v)) return Status::InvalidInput(fmt::format("'{}' is not a number (usage: {})", a, usage));
    c.values.push_back(v);
  }
  if (c.kind == CommandKind::kSpeed && !(c.values[0] > 0 && c.values[1] >= c.values[0])) {
    return Status::InvalidInput("speed needs 0 < vmin <= vmax");
  }
  if (c.kind == CommandKind::kVisualInspect) {
    if (std::hypot(c.values[3], c.values[4], c.values[5]) < 1e-9) return Status::InvalidInput("vinspect: the normal is zero");
    if (!(c.values[6] > 0 && c.values[7] > 0)) return Status::InvalidInput("vinspect: width and height must be positive");
  }
  if (c.kind == CommandKind::kPhysicalInspect &&
      std::hypot(c.values[3] - c.values[0], c.values[4] - c.values[1], c.values[5] - c.values[2]) < 1e-6) {
    return Status::InvalidInput("pinspect: the line has zero length");
  }
  return c;
}

Result<std::vector<UserCommand>> ParseCommandScript(std::string_view text, const std::string& name) {
  std::vector<UserCommand> out;
  std::istringstream in{std::string(text)};
  std::string line;
  int n = 0;
  double last_t = 0.0;
  while (std::getline(in, line)) {
    ++n;
    const size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream ls(line);
    std::string ts;
    ls >> ts;
    double t;
    if (!ToDouble(ts, &t) || t < 0) {
      return Status::InvalidInput(fmt::format("{}:{}: expected '<sim-time-s> <command> [args]'; '{}' is not a time in seconds >= 0",
                                              name, n, ts));
    }
    if (t < last_t) {
      return Status::InvalidInput(fmt::format("{}:{}: time {} s is before the previous command's {} s", name, n, t, last_t));
    }
    last_t = t;
    std::string rest;
    std::getline(ls, rest);
    auto c = ParseCommand(rest);
    if (!c.ok()) return Status::InvalidInput(fmt::format("{}:{}: {}", name, n, c.status().message()));
    c->t = SecondsToNs(t);
    c->line = n;
    const size_t s = rest.find_first_not_of(" \t");
    c->text = s == std::string::npos ? rest : rest.substr(s);
    out.push_back(*c);
  }
  return out;
}

Result<std::vector<UserCommand>> LoadCommandScript(const std::string& path) {
  auto text = ReadFile(path);
  if (!text.ok()) return text.status();
  return ParseCommandScript(*text, path);
}

}  // namespace asv::executive
