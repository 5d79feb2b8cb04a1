// Frame conversions between the part frame and the gripper frame.
#include "pushgrasp/evaluator/scenario.h"

#include <cmath>
#include <numbers>

namespace pushgrasp {

Pose2 PartPose(const Vec2& centroid, const Grasp& grasp, const PoseError& error) {
  // Nominal: the grasp center maps to the gripper origin and the closing axis to +x.
  const double theta0 = -grasp.angle;
  const Vec2 centroid_nominal = Rotate(centroid - grasp.center, theta0);
  // Beyond two turns (only ever a user's huge angle) reduce to one: the simulator hands it to floats.
  double theta = theta0 + error.dtheta;
  if (std::abs(theta) > 4 * std::numbers::pi) theta = std::remainder(theta, 2 * std::numbers::pi);
  // The error turns the part about its centroid, then moves the centroid.
  const Vec2 centroid_actual = centroid_nominal + Vec2(error.dx, error.dy);
  const Vec2 t = centroid_actual - Rotate(centroid, theta);
  return {t.x(), t.y(), theta};
}

}  // namespace pushgrasp
