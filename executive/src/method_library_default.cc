// The default method library: the text of executive/methods.yaml, kept here so
// the binary needs no data file (method_library_test checks the two are equal;
// after editing methods.yaml, paste it here).
#include <string_view>

#include "asv/executive/method_library.h"

namespace asv::executive {

std::string_view MethodLibrary::DefaultText() {
  return R"asv_yaml(# The default method library of the task planner (paper section 1.1).
# A method achieves `goal` when `context` (a conjunction of belief literals over
# landed, airborne, docked, suspended, teleop; "true" when empty) holds, by
# executing `body` in order: sub-goals ({goal: G}) are expanded recursively,
# macro-actions ({action: A}) go to the plan supervisor. Optional per step:
# target: goal | home (the pose the step flies to), mode: normal | cautious.
# Methods of one goal are tried in the order written; when a macro-action of a
# method fails, the planner selects the next applicable method from the current
# state (the failed one is excluded for that goal instance).
methods:
  - name: take_off_from_ground
    goal: TakeOff
    context: "landed"
    body: [{action: take_off}]
  - name: already_airborne
    goal: TakeOff
    context: "airborne & !docked"
    body: []
  - name: leave_surface
    goal: TakeOff
    context: "docked"
    body: [{action: undock}]

  - name: land_from_flight
    goal: Land
    context: "airborne & !docked"
    body: [{action: land}]
  - name: land_from_surface
    goal: Land
    context: "docked"
    body: [{action: undock}, {action: land}]
  - name: already_landed
    goal: Land
    context: "landed"
    body: []

  - name: hover_in_place
    goal: Hover
    context: "airborne & !docked"
    body: [{action: hover}]
  - name: hover_after_take_off
    goal: Hover
    context: "true"
    body: [{goal: TakeOff}, {action: hover}]

  - name: fly_to
    goal: GoTo
    context: "true"
    body: [{goal: TakeOff}, {action: move_to}]
  # Alternative after a failed flight: stabilise, let the map settle, and fly
  # again slowly with a longer planning budget.
  - name: fly_to_cautiously
    goal: GoTo
    context: "true"
    body: [{goal: TakeOff}, {action: hover}, {action: move_to, mode: cautious}]

  - name: inspect_point
    goal: Inspect
    context: "true"
    body: [{goal: GoTo}, {action: observe}]

  - name: visual_scan
    goal: VisualInspect
    context: "true"
    body: [{goal: TakeOff}, {action: approach}, {action: scan}]
  - name: visual_scan_cautiously
    goal: VisualInspect
    context: "true"
    body: [{goal: TakeOff}, {action: hover}, {action: approach, mode: cautious}, {action: scan}]

  - name: contact_slide
    goal: PhysicalInspect
    context: "true"
    body: [{goal: TakeOff}, {action: approach}, {action: dock}, {action: slide}, {action: undock}]
  - name: contact_slide_cautiously
    goal: PhysicalInspect
    context: "true"
    body: [{goal: TakeOff}, {action: hover}, {action: approach, mode: cautious}, {action: dock},
           {action: slide}, {action: undock}]

  - name: fly_home
    goal: ReturnHome
    context: "true"
    body: [{goal: TakeOff}, {action: move_to, target: home}]
  - name: fly_home_cautiously
    goal: ReturnHome
    context: "true"
    body: [{goal: TakeOff}, {action: hover}, {action: move_to, target: home, mode: cautious}]
)asv_yaml";
}

}  // namespace asv::executive
