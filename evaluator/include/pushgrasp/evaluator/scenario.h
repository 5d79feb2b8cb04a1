// Plain inputs of a push-grasp: gripper, grasp, pose error, uncertainty. Lengths in the user's unit,
// angles in radians.
#pragma once

#include <string>

#include "pushgrasp/evaluator/geometry.h"

namespace pushgrasp {

struct Gripper {
  double jaw_length = 60;    // along the jaw face
  double jaw_thickness = 10;  // along the closing axis
  double max_opening = 200;   // largest distance between the jaw faces
  double friction = 0.5;      // jaw-part Coulomb coefficient μ ≥ 0
  double tip_radius = 1;      // radius of the rounded edge where a jaw's face meets its tip end
  // gripper.grip_force: the squeeze the jaws hold the part with at the end [N]; 0: not given. Only the
  // lift check uses it (lift.h: the normal force on each jaw). The planar simulation does not: its
  // quasi-static verdict does not depend on the squeeze's size, and jaw 2's force limit there is a
  // numerical setting (docs/physics.md, "The lift").
  double grip_force = 0;
};

// A scenario file's gripper.tip_radius when it gives none: it follows the jaws' size, so that a scaled
// scenario stays valid (1 for the usual 10 mm jaws, as Gripper's default).
inline double DefaultTipRadius(double jaw_thickness) { return jaw_thickness / 10; }

// A pre-grasp pose in the part frame (docs/design.md, "Frames and conventions").
struct Grasp {
  Vec2 center{0, 0};   // gripper origin, in the part frame
  double angle = 0;    // direction of the closing axis in the part frame [rad]
  double opening = 0;  // distance between the jaw faces before closing
};

// Throw InputError with the field ("gripper.friction", "grasp.opening") for values no simulation can
// take: a jaw_length, jaw_thickness or max_opening not finite and > 0, a friction not finite and >= 0,
// a tip_radius not in [0, jaw_thickness) or above half the jaw_length; a grasp with a non-finite
// center or angle, or an opening not in (0, max_opening].
void CheckGripper(const Gripper& gripper);
void CheckGrasp(const Grasp& grasp, const Gripper& gripper);

// Pose of the part in the gripper frame: p_gripper = R(theta)·p_part + (x, y).
struct Pose2 {
  double x = 0, y = 0;
  double theta = 0;  // [rad]
};

// Error of the part's pose from nominal: translation in the gripper frame, rotation about the centroid.
struct PoseError {
  double dx = 0;      // along the closing axis
  double dy = 0;      // across the closing axis
  double dtheta = 0;  // [rad]
};

// Zero-mean independent Gaussian pose uncertainty (standard deviations).
struct Uncertainty {
  double position_std = 0;     // across the closing axis (δy)
  double orientation_std = 0;  // [rad] (δθ)
  double along_axis_std = 0;   // along the closing axis (δx)
  // The position error is the same along and across the closing axis (a camera's): δx then has
  // std position_std and along_axis_std is ignored.
  bool isotropic = false;
  double AlongAxisStd() const { return isotropic ? position_std : along_axis_std; }

  // Beyond the pose (docs/uncertainty.md), each off by default, drawn per sample (variation.h).
  bool friction_uniform = false;  // μ ~ U[friction_low, friction_high] instead of the gripper's μ
  double friction_low = 0, friction_high = 0;
  double friction_std = 0;  // μ ~ N(gripper's μ, std²) truncated at 0 (not with friction_uniform)
  double shape_std = 0;     // each vertex moved by a Gaussian of this std per coordinate [length]
  double shape_bound = 0;   // each vertex moved uniformly within a disc of this radius [length]
  double com_offset_std = 0;  // centre of mass off the area centroid, this std per coordinate [length]
  bool VariesShape() const { return shape_std > 0 || shape_bound > 0; }
  bool VariesFriction() const { return friction_uniform || friction_std > 0; }
  bool VariesBody() const { return VariesShape() || com_offset_std > 0; }
};

// The part's pose in the gripper frame for `grasp` with `error` applied about the centroid.
Pose2 PartPose(const Vec2& centroid, const Grasp& grasp, const PoseError& error);

}  // namespace pushgrasp
