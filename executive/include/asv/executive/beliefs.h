// Beliefs of the PRS-like task planner (paper section 1.1): what the executive
// holds true about the vehicle and the mission right now. Context conditions of
// the method library are conjunctions of literals over these beliefs.
// Frames: world W, metres, radians.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "asv/core/status.h"
#include "asv/core/waypoint.h"

namespace asv::executive {

struct Beliefs {
  bool landed = false;     // on the ground (motors idle)
  bool docked = false;     // in contact with a surface (PhysicalInspect)
  bool suspended = false;  // the user suspended the task
  bool teleop = false;     // the user holds manual control (sliding autonomy)
  Waypoint pose;           // current estimated body pose in W
  Waypoint home;           // where the mission started (ReturnHome)

  // Value of a named atom: landed, airborne, docked, suspended, teleop.
  // Precondition: IsKnownAtom(name).
  bool Atom(std::string_view name) const;
  static bool IsKnownAtom(std::string_view name);
};

// One literal of a context condition: an atom or its negation ("!landed").
struct Literal {
  std::string atom;
  bool negated = false;
};

// A conjunction of literals; empty is always true. Text form: "airborne & !docked"
// (also "true" or "" for the empty condition).
struct Condition {
  std::vector<Literal> literals;

  bool Holds(const Beliefs& b) const;
  std::string ToString() const;
  // Parses the text form; unknown atoms are errors naming the atom.
  static Result<Condition> Parse(std::string_view text);
};

}  // namespace asv::executive
