// The lift check and the tip pinches (lift.h; docs/physics.md, "The lift").
#include "pushgrasp/evaluator/lift.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

namespace pushgrasp {
namespace {

}  // namespace

double PartMass(const Part& part) {
  const MassProperties& m = part.mass_properties;
  if (!m.Given()) return 0;
  if (m.mass > 0) return m.mass;
  return m.density * part.area * m.thickness * std::pow(m.metres_per_unit, 3);
}

Success SuccessIn(const Scene& scene) {
  return scene.options().success.value_or(LiftKnown(scene.part()) ? Success::kLift : Success::kForceClosure);
}

double PatchMeanRadius(double a, double b) {
  a = std::abs(a), b = std::abs(b);
  const double d = std::hypot(a, b);
  if (a == 0 || b == 0) return d / 4;  // a segment (or a point)
  return (d + a * a / (2 * b) * std::log((b + d) / a) + b * b / (2 * a) * std::log((a + d) / b)) / 6;
}

LiftCheck CheckLift(const std::vector<Contact>& contacts, const Vec2& center_of_mass, double mu, double mass,
                    double thickness, double grip_force) {
  LiftCheck check;
  // Each jaw's patch: its contacts' span along the face (y) and their mean place across it (x).
  double low[2] = {INFINITY, INFINITY}, high[2] = {-INFINITY, -INFINITY}, x[2] = {0, 0};
  int count[2] = {0, 0};
  for (const Contact& c : contacts) {
    const int j = c.jaw == 1 ? 0 : 1;
    low[j] = std::min(low[j], c.point.y());
    high[j] = std::max(high[j], c.point.y());
    x[j] += c.point.x();
    ++count[j];
  }
  if (count[0] == 0 || count[1] == 0) return check;  // not held by both jaws
  const Vec2 c1(x[0] / count[0], 0.5 * (low[0] + high[0])), c2(x[1] / count[1], 0.5 * (low[1] + high[1]));
  const double length = (c2 - c1).norm();
  if (!(length > 0)) return check;
  const Vec2 along = (c2 - c1) / length, r = center_of_mass - c1;
  const double s = r.dot(along);  // the centre of mass's place along the grip line, from jaw 1's patch
  check.com_distance = std::abs(along.x() * r.y() - along.y() * r.x());
  check.weight = mass * kGravity;
  check.moment = check.weight * check.com_distance;
  // Along the faces: the shares whose moments about the other patch balance the weight's.
  check.shear[0] = check.weight * (length - s) / length;
  check.shear[1] = check.weight * s / length;
  check.friction = mu * grip_force;
  bool shear_held = true;
  for (int j = 0; j < 2; ++j) {
    const double f = std::abs(check.shear[j]);
    if (!(f <= check.friction)) {
      shear_held = false;
      continue;
    }
    const double share = check.friction > 0 ? f / check.friction : 0;
    check.torsion_capacity +=
        check.friction * PatchMeanRadius(high[j] - low[j], thickness) * std::sqrt(std::max(0.0, 1 - share * share));
  }
  check.held = shear_held && check.moment <= check.torsion_capacity;
  return check;
}

bool TipPinch(const std::vector<Contact>& contacts, const Vec2& center_of_mass, double jaw_length) {
  if (!(std::abs(center_of_mass.y()) > 0.5 * jaw_length)) return false;
  for (int jaw : {1, 2}) {
    bool any = false, all_tip = true;
    for (const Contact& c : contacts)
      if (c.jaw == jaw) any = true, all_tip = all_tip && c.tip;
    if (any && all_tip) return true;
  }
  return false;
}

bool SampleLift::Counts(Success success) const {
  return force_closure && (success == Success::kForceClosure || held.value_or(false));
}

SampleLift CheckSample(const Scene& scene, const SimulationResult& result, const PartVariation& variation) {
  SampleLift lift;
  if (result.outcome != Outcome::kForceClosure || result.phases.empty()) return lift;
  lift.force_closure = true;
  const Part& part = scene.part();
  const Pose2& pose = result.phases.back().part_pose;
  const Vec2 com = variation.VariesBody() ? variation.center_of_mass : part.centroid;
  const Vec2 com_final = Rotate(com, pose.theta) + Vec2(pose.x, pose.y);
  lift.tip_pinch = TipPinch(result.contacts, com_final, scene.gripper().jaw_length);
  if (LiftKnown(part)) {
    const double mu = variation.VariesFriction() ? variation.friction : scene.gripper().friction;
    lift.held = CheckLift(result.contacts, com_final, mu, PartMass(part), part.mass_properties.thickness,
                          scene.gripper().grip_force)
                    .held;
  }
  return lift;
}

}  // namespace pushgrasp
