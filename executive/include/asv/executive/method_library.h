// The method library of the PRS-like task planner (paper section 1.1), as data.
// Each method achieves one goal when its context condition holds, by a body of
// sub-goals and macro-actions. The library is YAML (executive/methods.yaml; the
// same text is compiled in as the default) and is validated on load: unknown
// keys, unknown goals, unknown macro-actions, unknown belief atoms, goals that
// a body needs but no method achieves, and cycles in the goal graph are errors
// naming the file, line and item.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "asv/core/status.h"
#include "asv/executive/beliefs.h"

namespace asv::executive {

// Goals the executive knows how to bind arguments for (user commands and
// mission tasks post these).
enum class GoalKind {
  kTakeOff,
  kLand,
  kHover,
  kGoTo,             // GoTo(p): reach pose p
  kInspect,          // Inspect(p): reach p facing the target and observe it
  kVisualInspect,    // VisualInspect(surface): approach at standoff, scan in steps
  kPhysicalInspect,  // PhysicalInspect(line): approach, dock, slide in contact, undock
  kReturnHome,
};

// Macro-actions the plan supervisor executes (each becomes micro-actions).
enum class MacroKind {
  kTakeOff,   // climb to the take-off height, then hover
  kLand,      // descend to the ground
  kHover,     // hold the current pose for a while
  kMoveTo,    // free flight to the step's target along a planned path
  kObserve,   // hold the pose facing the target and observe it
  kApproach,  // fly to the standoff pose in front of the surface / line start
  kDock,      // move into contact with the surface
  kSlide,     // slide along the line in contact
  kUndock,    // leave the surface back to the standoff distance
  kScan,      // raster scan of the surface at standoff, in scan steps
};

// Where a step's target pose comes from when the step is expanded.
enum class TargetSource { kGoal, kHome };
// kCautious: the plan supervisor flies at the minimum speed with a longer
// planning budget (used by alternative methods after a failure).
enum class StepMode { kNormal, kCautious };

std::string_view GoalName(GoalKind g);
std::string_view MacroName(MacroKind m);
std::optional<GoalKind> GoalFromName(std::string_view name);
std::optional<MacroKind> MacroFromName(std::string_view name);

struct MethodStep {
  bool is_goal = false;  // true: sub-goal `goal`; false: macro-action `action`
  GoalKind goal = GoalKind::kHover;
  MacroKind action = MacroKind::kHover;
  TargetSource target = TargetSource::kGoal;
  StepMode mode = StepMode::kNormal;
};

struct Method {
  std::string name;
  GoalKind goal = GoalKind::kHover;
  Condition context;
  std::vector<MethodStep> body;
  int line = 0;  // line in the library file, for messages
};

class MethodLibrary {
 public:
  // Parses and validates a library; `name` stands for the file in messages.
  static Result<MethodLibrary> Parse(const std::string& yaml_text, const std::string& name);
  static Result<MethodLibrary> Load(const std::string& path);
  // The compiled-in default library (the text of executive/methods.yaml).
  static const MethodLibrary& Default();
  static std::string_view DefaultText();

  // Methods for `goal` in library order (the order of preference).
  std::vector<const Method*> MethodsFor(GoalKind goal) const;
  const std::vector<Method>& methods() const { return methods_; }

 private:
  std::vector<Method> methods_;
};

}  // namespace asv::executive
