// Frame conversions between the part frame and the gripper frame.
#include "pushgrasp/evaluator/scenario.h"

#include <cmath>
#include <numbers>
#include <sstream>

#include "pushgrasp/evaluator/error.h"

namespace pushgrasp {
namespace {

std::string Got(const std::string& rule, double value) {
  std::ostringstream message;
  message << rule << ", got " << value;
  return message.str();
}

}  // namespace

FieldError GripperError(const Gripper& g) {
  if (const FieldError error = CheckDeclaredRanges(g)) return error.In("gripper");
  // Gripper's default tip radius (1) does not follow its jaws: say the bounds, which may be far from 1.
  std::ostringstream tip_rule;
  tip_rule << "must be >= 0, less than gripper.jaw_thickness (" << g.jaw_thickness
           << ") and at most half gripper.jaw_length (" << 0.5 * g.jaw_length << ")";
  if (!(g.tip_radius < g.jaw_thickness && g.tip_radius <= 0.5 * g.jaw_length))
    return {"tip_radius", Got(tip_rule.str(), g.tip_radius), "gripper"};
  return {};
}

FieldError GraspError(const Grasp& grasp, const Gripper& gripper) {
  if (!std::isfinite(grasp.center.x())) return {"center", Got("must be finite", grasp.center.x()), "grasp"};
  if (!std::isfinite(grasp.center.y())) return {"center", Got("must be finite", grasp.center.y()), "grasp"};
  if (!std::isfinite(grasp.angle)) return {"angle_deg", Got("must be finite", grasp.angle), "grasp"};
  std::ostringstream rule;
  rule << "must be a finite number > 0 and <= gripper.max_opening (" << gripper.max_opening << ")";
  if (!(std::isfinite(grasp.opening) && grasp.opening > 0 && grasp.opening <= gripper.max_opening))
    return {"opening", Got(rule.str(), grasp.opening), "grasp"};
  return {};
}

void CheckGripper(const Gripper& gripper) {
  if (const FieldError error = GripperError(gripper)) throw InputError(error);
}

void CheckGrasp(const Grasp& grasp, const Gripper& gripper) {
  if (const FieldError error = GraspError(grasp, gripper)) throw InputError(error);
}

FieldError UncertaintyError(const Uncertainty& u) {
  if (const FieldError error = CheckDeclaredRanges(u)) return error.In("uncertainty");
  if (u.isotropic && u.along_axis_std > 0)
    return {"along_axis_std", "must be 0 or absent with isotropic: true (the along-axis std is then position_std)",
            "uncertainty"};
  if (u.friction_uniform && !(std::isfinite(u.friction_low) && std::isfinite(u.friction_high) && u.friction_low >= 0 &&
                              u.friction_low <= u.friction_high))
    return {"friction.range", "must be [low, high] with 0 <= low <= high", "uncertainty"};
  if (u.friction_uniform && u.friction_std > 0)
    return {"friction.std", "give uncertainty.friction.range (uniform) or .std (normal), not both", "uncertainty"};
  if (u.shape_std > 0 && u.shape_bound > 0)
    return {"shape_tolerance.bound", "give uncertainty.shape_tolerance.std (Gaussian) or .bound (within a disc), not both",
            "uncertainty"};
  return {};
}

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
