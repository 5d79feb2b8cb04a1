// Outcomes decided by the geometry of the pre-grasp pose alone.
#include "pushgrasp/evaluator/pregrasp.h"

#include <algorithm>

namespace pushgrasp {

namespace {
Polygon Box(double x0, double x1, double y0, double y1) { return {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}; }
}  // namespace

std::vector<Polygon> PiecesInGripperFrame(const Part& part, const Grasp& grasp, const PoseError& error) {
  const Pose2 pose = PartPose(part.centroid, grasp, error);
  std::vector<Polygon> placed;
  placed.reserve(part.pieces.size());
  for (const Polygon& piece : part.pieces) placed.push_back(Transformed(piece, pose.theta, Vec2(pose.x, pose.y)));
  return placed;
}

std::optional<Outcome> PreGraspOutcome(const std::vector<Polygon>& pieces, const Gripper& gripper,
                                       double opening) {
  const double h = 0.5 * gripper.jaw_length, o = 0.5 * opening, t = gripper.jaw_thickness;
  const Polygon jaw1 = Box(-o - t, -o, -h, h), jaw2 = Box(o, o + t, -h, h), between = Box(-o, o, -h, h);
  for (const Polygon& piece : pieces)
    if (ConvexOverlap(piece, jaw1, 0) || ConvexOverlap(piece, jaw2, 0)) return Outcome::kJawLandsOnPart;
  if (std::none_of(pieces.begin(), pieces.end(), [&](const Polygon& p) { return ConvexOverlap(p, between, 0); }))
    return Outcome::kMissed;
  return std::nullopt;
}

std::optional<Outcome> PreGraspOutcome(const Part& part, const Gripper& gripper, const Grasp& grasp,
                                       const PoseError& error) {
  return PreGraspOutcome(PiecesInGripperFrame(part, grasp, error), gripper, grasp.opening);
}

}  // namespace pushgrasp
