#include "asv/executive/control_manager.h"

#include <cstdio>
#include <string>

namespace asv::executive {
namespace {

using M = ControlMode;

std::string Num(double x) {
  char b[32];
  std::snprintf(b, sizeof(b), "%.3f", x);
  return b;
}

std::string Edge(ControlMode a, ControlMode b) {
  return std::string(ControlModeName(a)) + " -> " + std::string(ControlModeName(b));
}

// The automaton's edges (from, to). Brake is reachable from every flight mode;
// the contact modes are left only through undock.
constexpr std::pair<M, M> kEdges[] = {
    {M::kLanded, M::kTakeOff},
    {M::kTakeOff, M::kHover},       {M::kTakeOff, M::kLand},       {M::kTakeOff, M::kBrake},
    {M::kHover, M::kFreeFlight},    {M::kHover, M::kApproach},     {M::kHover, M::kTeleop},
    {M::kHover, M::kLand},          {M::kHover, M::kBrake},
    {M::kFreeFlight, M::kHover},    {M::kFreeFlight, M::kApproach}, {M::kFreeFlight, M::kTeleop},
    {M::kFreeFlight, M::kBrake},
    {M::kApproach, M::kDocked},     {M::kApproach, M::kHover},     {M::kApproach, M::kFreeFlight},
    {M::kApproach, M::kTeleop},     {M::kApproach, M::kBrake},
    {M::kDocked, M::kSlide},        {M::kDocked, M::kUndock},
    {M::kSlide, M::kDocked},        {M::kSlide, M::kUndock},
    {M::kUndock, M::kApproach},     {M::kUndock, M::kHover},       {M::kUndock, M::kBrake},
    {M::kBrake, M::kHover},         {M::kBrake, M::kTeleop},
    {M::kTeleop, M::kHover},        {M::kTeleop, M::kBrake},
    {M::kLand, M::kLanded},         {M::kLand, M::kHover},         {M::kLand, M::kBrake},
};

}  // namespace

Status ControlManagerOptions::Validate() const {
  for (const ModeSpec& s : specs)
    if (!(s.tracking_tolerance_m > 0) || s.speed_limit_mps < 0)
      return Status::InvalidInput("control manager: mode tolerances must be > 0 and speed limits >= 0");
  if (!(takeoff_min_height_m > 0) || !(hover_max_speed_mps > 0) || !(dock_max_distance_m > 0) ||
      !(dock_max_speed_mps > 0) || slide_min_force_N < 0 || undock_min_distance_m < 0 ||
      !(land_max_height_m > 0) || !(invariant_speed_factor >= 1))
    return Status::InvalidInput("control manager: guard thresholds out of range");
  return Status::Ok();
}

ControlManager::ControlManager(ControlManagerOptions options, ControlMode initial)
    : options_(options), mode_(initial) {
  ASV_CHECK(options_.Validate().ok(), options_.Validate().message());
}

bool ControlManager::IsEdge(ControlMode from, ControlMode to) {
  for (const auto& e : kEdges)
    if (e.first == from && e.second == to) return true;
  return false;
}

std::vector<std::pair<ControlMode, ControlMode>> ControlManager::Edges() {
  return {std::begin(kEdges), std::end(kEdges)};
}

Status ControlManager::CheckSwitch(ControlMode to, const GuardInput& in) const {
  const ControlMode from = mode_;
  if (from == to) return Status::Ok();
  if (!IsEdge(from, to)) return Status::Failed("control manager: " + Edge(from, to) + " is not a transition");
  const double speed = in.state.v_W.norm();
  const ControlManagerOptions& o = options_;
  auto refuse = [&](const std::string& why) { return Status::Failed("control manager: " + Edge(from, to) + " refused: " + why); };
  auto slow = [&](double limit) -> Status {
    if (speed > limit) return refuse("speed " + Num(speed) + " m/s > " + Num(limit) + " m/s");
    return Status::Ok();
  };
  switch (to) {
    case M::kHover:
      if (from == M::kTakeOff && in.height_above_ground_m < o.takeoff_min_height_m)
        return refuse("height " + Num(in.height_above_ground_m) + " m < " + Num(o.takeoff_min_height_m) + " m");
      if (from == M::kUndock) {
        if (in.state.in_contact) return refuse("still in contact");
        if (in.surface_distance_m < o.undock_min_distance_m)
          return refuse("surface at " + Num(in.surface_distance_m) + " m < " + Num(o.undock_min_distance_m) + " m");
      }
      if (from == M::kFreeFlight || from == M::kApproach || from == M::kLand) return Status::Ok();
      return slow(o.hover_max_speed_mps);
    case M::kApproach:
      if (from == M::kUndock) {
        if (in.state.in_contact) return refuse("still in contact");
        if (in.surface_distance_m < o.undock_min_distance_m)
          return refuse("surface at " + Num(in.surface_distance_m) + " m < " + Num(o.undock_min_distance_m) + " m");
      }
      return slow(Spec(M::kApproach).speed_limit_mps);
    case M::kDocked:
      if (from == M::kApproach) {
        if (in.surface_distance_m > o.dock_max_distance_m)
          return refuse("surface at " + Num(in.surface_distance_m) + " m > " + Num(o.dock_max_distance_m) + " m");
        return slow(o.dock_max_speed_mps);
      }
      return slow(Spec(M::kDocked).speed_limit_mps * o.invariant_speed_factor);  // from slide: stop sliding
    case M::kSlide:
      if (!in.state.in_contact) return refuse("not in contact");
      if (in.state.contact_force_W.norm() < o.slide_min_force_N)
        return refuse("contact force " + Num(in.state.contact_force_W.norm()) + " N < " + Num(o.slide_min_force_N) + " N");
      return Status::Ok();
    case M::kLand:
      if (from == M::kHover) return slow(o.hover_max_speed_mps);
      return Status::Ok();
    case M::kLanded:
      if (in.height_above_ground_m > o.land_max_height_m)
        return refuse("height " + Num(in.height_above_ground_m) + " m > " + Num(o.land_max_height_m) + " m");
      return slow(o.hover_max_speed_mps);
    case M::kFreeFlight:
      if (in.state.in_contact) return refuse("in contact");
      return Status::Ok();
    case M::kTakeOff:
    case M::kUndock:
    case M::kBrake:
    case M::kTeleop:
      return Status::Ok();
  }
  return refuse("unknown mode");
}

Status ControlManager::Switch(ControlMode to, const GuardInput& in) {
  ASV_RETURN_IF_ERROR(CheckSwitch(to, in));
  mode_ = to;
  return Status::Ok();
}

Status ControlManager::CheckInvariant(const GuardInput& in) const {
  const double speed = in.state.v_W.norm();
  const std::string name(ControlModeName(mode_));
  auto fail = [&](const std::string& why) { return Status::Failed("control manager: invariant of " + name + ": " + why); };
  if (mode_ == M::kLanded) return Status::Ok();
  if (mode_ != M::kBrake) {
    const double lim = CurrentSpec().speed_limit_mps * options_.invariant_speed_factor;
    if (speed > lim) return fail("speed " + Num(speed) + " m/s > " + Num(lim) + " m/s");
  }
  switch (mode_) {
    case M::kSlide:
      if (!in.state.in_contact) return fail("contact lost");
      break;
    case M::kHover:
    case M::kFreeFlight:
    case M::kApproach:
    case M::kTeleop:
      if (in.state.in_contact) return fail("unexpected contact");
      break;
    case M::kDocked:
      if (in.surface_distance_m > options_.dock_max_distance_m + CurrentSpec().tracking_tolerance_m)
        return fail("surface at " + Num(in.surface_distance_m) + " m, beyond docking range");
      break;
    default:
      break;
  }
  return Status::Ok();
}

}  // namespace asv::executive
