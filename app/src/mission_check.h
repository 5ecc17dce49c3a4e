// The pre-flight check of a mission (asv run, asv sweep's runs): a mission
// that no flight can fly, whatever the map shows, is bad input (exit 2,
// ClosedLoopOptions::Validate), not a run that fails.
#pragma once

#include <string>

#include "asv/core/scenario.h"

namespace asv::app {

// A start whose hull (the body's box at the start yaw) is inside an object by
// more than 5 mm (a landed start touches the floor), or an Inspect / GoTo
// target outside the bounds, inside an object or nearer one than the hull's
// bounding sphere (kVehicleRadiusM: no pose of the hull there is free), named
// with the object and the distance; empty when fine. Cost: one hull distance
// and one signed distance per object.
std::string MissionProblem(const Scenario& sc);

}  // namespace asv::app
