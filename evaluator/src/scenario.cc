// Frame conversions between the part frame and the gripper frame.
#include "pushgrasp/evaluator/scenario.h"

#include <cmath>
#include <numbers>
#include <sstream>

#include "pushgrasp/evaluator/error.h"

namespace pushgrasp {
namespace {

// Throws InputError for `field` ("gripper.friction") unless `ok`: "<field> must <rule>, got <value>".
void Require(bool ok, const char* field, const char* rule, double value) {
  if (ok) return;
  std::ostringstream message;
  message << field << " must " << rule << ", got " << value;
  throw InputError(field, message.str());
}

bool Positive(double v) { return std::isfinite(v) && v > 0; }

}  // namespace

void CheckGripper(const Gripper& g) {
  Require(Positive(g.jaw_length), "gripper.jaw_length", "be a finite number > 0", g.jaw_length);
  Require(Positive(g.jaw_thickness), "gripper.jaw_thickness", "be a finite number > 0", g.jaw_thickness);
  Require(Positive(g.max_opening), "gripper.max_opening", "be a finite number > 0", g.max_opening);
  Require(std::isfinite(g.friction) && g.friction >= 0, "gripper.friction", "be a finite number >= 0", g.friction);
  // Gripper's default tip radius (1) does not follow its jaws: say the bounds, which may be far from 1.
  std::ostringstream tip_rule;
  tip_rule << "be >= 0, less than gripper.jaw_thickness (" << g.jaw_thickness << ") and at most half gripper.jaw_length ("
           << 0.5 * g.jaw_length << ")";
  Require(g.tip_radius >= 0 && g.tip_radius < g.jaw_thickness && g.tip_radius <= 0.5 * g.jaw_length,
          "gripper.tip_radius", tip_rule.str().c_str(), g.tip_radius);
  Require(std::isfinite(g.grip_force) && g.grip_force >= 0, "gripper.grip_force",
          "be a finite number >= 0 [N] (0: not given)", g.grip_force);
}

void CheckGrasp(const Grasp& grasp, const Gripper& gripper) {
  Require(std::isfinite(grasp.center.x()), "grasp.center", "be finite", grasp.center.x());
  Require(std::isfinite(grasp.center.y()), "grasp.center", "be finite", grasp.center.y());
  Require(std::isfinite(grasp.angle), "grasp.angle_deg", "be finite", grasp.angle);
  std::ostringstream rule;
  rule << "be a finite number > 0 and <= gripper.max_opening (" << gripper.max_opening << ")";
  Require(std::isfinite(grasp.opening) && grasp.opening > 0 && grasp.opening <= gripper.max_opening, "grasp.opening",
          rule.str().c_str(), grasp.opening);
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
