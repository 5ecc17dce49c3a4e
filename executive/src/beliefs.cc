#include "asv/executive/beliefs.h"

#include <array>

#include "asv/core/check.h"

namespace asv::executive {

namespace {

constexpr std::array<std::string_view, 5> kAtoms = {"landed", "airborne", "docked", "suspended",
                                                    "teleop"};

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

}  // namespace

bool Beliefs::IsKnownAtom(std::string_view name) {
  for (auto a : kAtoms) {
    if (a == name) return true;
  }
  return false;
}

bool Beliefs::Atom(std::string_view name) const {
  if (name == "landed") return landed;
  if (name == "airborne") return !landed;
  if (name == "docked") return docked;
  if (name == "suspended") return suspended;
  if (name == "teleop") return teleop;
  ASV_CHECK(false, "unknown belief atom '" + std::string(name) + "'");
  return false;
}

bool Condition::Holds(const Beliefs& b) const {
  for (const auto& l : literals) {
    if (b.Atom(l.atom) == l.negated) return false;
  }
  return true;
}

std::string Condition::ToString() const {
  if (literals.empty()) return "true";
  std::string s;
  for (size_t i = 0; i < literals.size(); ++i) {
    if (i) s += " & ";
    if (literals[i].negated) s += "!";
    s += literals[i].atom;
  }
  return s;
}

Result<Condition> Condition::Parse(std::string_view text) {
  Condition c;
  text = Trim(text);
  if (text.empty() || text == "true") return c;
  while (true) {
    const size_t amp = text.find('&');
    std::string_view part = Trim(text.substr(0, amp));
    Literal lit;
    if (!part.empty() && part.front() == '!') {
      lit.negated = true;
      part = Trim(part.substr(1));
    }
    if (part.empty()) return Status::InvalidInput("empty literal in condition '" + std::string(text) + "'");
    if (!Beliefs::IsKnownAtom(part)) {
      return Status::InvalidInput("unknown belief '" + std::string(part) +
                                  "' (known: landed, airborne, docked, suspended, teleop)");
    }
    lit.atom = std::string(part);
    c.literals.push_back(lit);
    if (amp == std::string_view::npos) break;
    text = text.substr(amp + 1);
  }
  return c;
}

}  // namespace asv::executive
