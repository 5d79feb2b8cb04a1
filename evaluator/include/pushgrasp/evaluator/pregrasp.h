// Outcomes decided by the geometry of the pre-grasp pose alone, before anything moves.
#pragma once

#include <optional>
#include <vector>

#include "pushgrasp/evaluator/outcome.h"
#include "pushgrasp/evaluator/part.h"
#include "pushgrasp/evaluator/scenario.h"

namespace pushgrasp {

// The part's convex pieces placed in the gripper frame for `grasp` with `error` applied.
std::vector<Polygon> PiecesInGripperFrame(const Part& part, const Grasp& grasp, const PoseError& error = {});

// kJawLandsOnPart if a jaw, lowered at the pre-grasp opening, would overlap the part; kMissed if no
// part of the part lies between the jaw faces within the jaws' length; nothing if the push can start.
std::optional<Outcome> PreGraspOutcome(const std::vector<Polygon>& pieces_in_gripper_frame,
                                       const Gripper& gripper, double opening);
std::optional<Outcome> PreGraspOutcome(const Part& part, const Gripper& gripper, const Grasp& grasp,
                                       const PoseError& error = {});

}  // namespace pushgrasp
