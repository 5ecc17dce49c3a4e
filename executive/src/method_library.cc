#include "asv/executive/method_library.h"

#include <algorithm>
#include <array>
#include <functional>
#include <map>
#include <set>
#include <utility>

#include <fmt/format.h>

#include "asv/core/config.h"
#include "asv/core/io.h"

namespace asv::executive {

namespace {

constexpr std::array<std::pair<GoalKind, std::string_view>, 8> kGoals = {{
    {GoalKind::kTakeOff, "TakeOff"},
    {GoalKind::kLand, "Land"},
    {GoalKind::kHover, "Hover"},
    {GoalKind::kGoTo, "GoTo"},
    {GoalKind::kInspect, "Inspect"},
    {GoalKind::kVisualInspect, "VisualInspect"},
    {GoalKind::kPhysicalInspect, "PhysicalInspect"},
    {GoalKind::kReturnHome, "ReturnHome"},
}};

constexpr std::array<std::pair<MacroKind, std::string_view>, 10> kMacros = {{
    {MacroKind::kTakeOff, "take_off"},
    {MacroKind::kLand, "land"},
    {MacroKind::kHover, "hover"},
    {MacroKind::kMoveTo, "move_to"},
    {MacroKind::kObserve, "observe"},
    {MacroKind::kApproach, "approach"},
    {MacroKind::kDock, "dock"},
    {MacroKind::kSlide, "slide"},
    {MacroKind::kUndock, "undock"},
    {MacroKind::kScan, "scan"},
}};

std::string GoalList() {
  std::string s;
  for (const auto& g : kGoals) s += (s.empty() ? "" : ", ") + std::string(g.second);
  return s;
}
std::string MacroList() {
  std::string s;
  for (const auto& m : kMacros) s += (s.empty() ? "" : ", ") + std::string(m.second);
  return s;
}

}  // namespace

std::string_view GoalName(GoalKind g) {
  for (const auto& e : kGoals) {
    if (e.first == g) return e.second;
  }
  return "?";
}
std::string_view MacroName(MacroKind m) {
  for (const auto& e : kMacros) {
    if (e.first == m) return e.second;
  }
  return "?";
}
std::optional<GoalKind> GoalFromName(std::string_view name) {
  for (const auto& e : kGoals) {
    if (e.second == name) return e.first;
  }
  return std::nullopt;
}
std::optional<MacroKind> MacroFromName(std::string_view name) {
  for (const auto& e : kMacros) {
    if (e.second == name) return e.first;
  }
  return std::nullopt;
}

Result<MethodLibrary> MethodLibrary::Parse(const std::string& yaml_text, const std::string& name) {
  auto doc = ConfigDocument::Parse(yaml_text, name);
  if (!doc.ok()) return doc.status();
  ConfigReader root = doc->Root();
  MethodLibrary lib;
  std::set<std::string> names;
  if (!root.Has("methods")) root.Error("methods", "missing required key");
  for (ConfigReader m : root.Sequence("methods")) {
    Method method;
    method.line = m.line();
    m.Required("name", &method.name);
    if (!method.name.empty() && !names.insert(method.name).second) {
      m.Error("name", "duplicate method name '" + method.name + "'");
    }
    std::string goal;
    m.Required("goal", &goal);
    if (!goal.empty()) {
      auto g = GoalFromName(goal);
      if (!g) m.Error("goal", "unknown goal '" + goal + "' (known: " + GoalList() + ")");
      else method.goal = *g;
    }
    std::string context = "true";
    m.Optional("context", &context);
    auto cond = Condition::Parse(context);
    if (!cond.ok()) m.Error("context", cond.status().message());
    else method.context = *cond;
    if (!m.Has("body")) m.Error("body", "missing required key (use [] for a method with nothing to do)");
    for (ConfigReader s : m.Sequence("body")) {
      MethodStep step;
      const bool has_goal = s.Has("goal"), has_action = s.Has("action");
      if (has_goal == has_action) {
        s.Error(has_goal ? "goal" : "action", "a step has exactly one of 'goal' or 'action'");
      }
      std::string text;
      if (has_goal) {
        s.Required("goal", &text);
        auto g = GoalFromName(text);
        if (!g) s.Error("goal", "unknown goal '" + text + "' (known: " + GoalList() + ")");
        else step.goal = *g;
        step.is_goal = true;
      } else if (has_action) {
        s.Required("action", &text);
        auto a = MacroFromName(text);
        if (!a) s.Error("action", "unknown macro-action '" + text + "' (known: " + MacroList() + ")");
        else step.action = *a;
      }
      std::string target = "goal";
      s.Optional("target", &target);
      if (target == "home") step.target = TargetSource::kHome;
      else if (target != "goal") s.Error("target", "expected goal or home; got '" + target + "'");
      std::string mode = "normal";
      s.Optional("mode", &mode);
      if (mode == "cautious") step.mode = StepMode::kCautious;
      else if (mode != "normal") s.Error("mode", "expected normal or cautious; got '" + mode + "'");
      method.body.push_back(step);
    }
    lib.methods_.push_back(std::move(method));
  }
  ASV_RETURN_IF_ERROR(doc->Finish());

  // Every goal a body needs, and every goal the user can post, has a method.
  std::set<GoalKind> achieved;
  for (const auto& m : lib.methods_) achieved.insert(m.goal);
  for (const auto& g : kGoals) {
    if (!achieved.count(g.first)) {
      return Status::InvalidInput(fmt::format("{}: no method achieves goal {}", name, g.second));
    }
  }
  // Cycles in the goal graph (goal -> sub-goals of any of its methods) would
  // make expansion unbounded: reject them, naming the cycle.
  std::map<GoalKind, std::set<GoalKind>> edges;
  for (const auto& m : lib.methods_) {
    for (const auto& s : m.body) {
      if (s.is_goal) edges[m.goal].insert(s.goal);
    }
  }
  enum Color { kWhite, kGrey, kBlack };
  std::map<GoalKind, Color> color;
  std::vector<GoalKind> stack;
  std::string cycle;
  std::function<bool(GoalKind)> dfs = [&](GoalKind g) {
    color[g] = kGrey;
    stack.push_back(g);
    for (GoalKind n : edges[g]) {
      if (color[n] == kGrey) {
        auto it = std::find(stack.begin(), stack.end(), n);
        for (; it != stack.end(); ++it) cycle += std::string(GoalName(*it)) + " -> ";
        cycle += GoalName(n);
        return true;
      }
      if (color[n] == kWhite && dfs(n)) return true;
    }
    stack.pop_back();
    color[g] = kBlack;
    return false;
  };
  for (const auto& g : kGoals) {
    if (color[g.first] == kWhite && dfs(g.first)) {
      return Status::InvalidInput(fmt::format("{}: cycle in the goal graph: {}", name, cycle));
    }
  }
  return lib;
}

Result<MethodLibrary> MethodLibrary::Load(const std::string& path) {
  auto text = ReadFile(path);
  if (!text.ok()) return text.status();
  return Parse(*text, path);
}

const MethodLibrary& MethodLibrary::Default() {
  static const MethodLibrary kDefault = [] {
    auto lib = Parse(std::string(DefaultText()), "executive/methods.yaml (built in)");
    ASV_CHECK(lib.ok(), "the built-in method library is invalid: " + lib.status().message());
    return *lib;
  }();
  return kDefault;
}

std::vector<const Method*> MethodLibrary::MethodsFor(GoalKind goal) const {
  std::vector<const Method*> out;
  for (const auto& m : methods_) {
    if (m.goal == goal) out.push_back(&m);
  }
  return out;
}

}  // namespace asv::executive
