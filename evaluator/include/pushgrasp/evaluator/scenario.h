// Plain inputs of a push-grasp: gripper, grasp, pose error, uncertainty. Lengths in the user's unit,
// angles in radians.
#pragma once

#include <string>

#include "pushgrasp/evaluator/error.h"
#include "pushgrasp/evaluator/fields.h"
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

// The `gripper:` section's keys (fields.h). Their ranges are the declared ones; cross-field rules
// (the tip radius against the jaws) are GripperError's.
template <typename O, typename Visit>
  requires ConfigOf<O, Gripper>
void VisitConfigKeys(O& g, Visit&& visit) {
  visit(FieldSpec{.key = "jaw_length", .unit = "length", .min = 0, .min_open = true, .doc = "jaw length along the jaw face; from 1/200 to 1000 part diameters"}, g.jaw_length);
  visit(FieldSpec{.key = "jaw_thickness", .unit = "length", .min = 0, .min_open = true, .doc = "thickness of a jaw along the closing axis; from 1/200 to 100 part diameters"},
        g.jaw_thickness);
  visit(FieldSpec{.key = "max_opening", .unit = "length", .min = 0, .min_open = true, .doc = "largest distance between the jaw faces; at most 1000 part diameters"},
        g.max_opening);
  visit(FieldSpec{.key = "friction", .min = 0, .doc = "jaw-part Coulomb friction coefficient mu"}, g.friction);
  visit(FieldSpec{.key = "tip_radius", .unit = "length", .min = 0,
                  .doc = "radius of the rounded edge where a jaw's face meets its tip; default a tenth of jaw_thickness; < jaw_thickness, <= jaw_length/2"},
        g.tip_radius);
  visit(FieldSpec{.key = "grip_force", .unit = "N", .min = 0,
                  .doc = "the squeeze the closed jaws hold the part with, for the lift check only; 0: not given; > 0 with mass properties"},
        g.grip_force);
}

// The `grasp:` section's keys: the grasp is read by hand (its defaults are the part's centroid and
// the gripper's opening, and the opening's range is the gripper's), but declared here.
template <typename O, typename Visit>
  requires ConfigOf<O, Grasp>
void VisitConfigKeys(O& g, Visit&& visit) {
  visit(FieldSpec{.key = "center", .kind = FieldKind::kPoint, .unit = "length", .doc = "gripper origin in the part frame; default the centroid"},
        g.center);
  visit(FieldSpec{.key = "angle_deg", .unit = "deg", .doc = "direction of the closing axis in the part frame"},
        MakeAccessor<double>([&g] { return DegreesOf(g.angle); }, [&g](auto deg) { g.angle = deg * kDegreeInRadians; }));
  visit(FieldSpec{.key = "opening", .unit = "length", .min = 0, .min_open = true,
                  .doc = "distance between the jaw faces before closing, <= gripper.max_opening; default max_opening"},
        g.opening);
}

// What a gripper or a grasp no simulation can take: the first field outside its declared range
// (gripper.jaw_length, ... finite and > 0, friction >= 0, tip_radius >= 0), a tip_radius not below
// jaw_thickness or above half the jaw_length; a grasp with a non-finite center or angle, or an opening
// not in (0, max_opening]. The section is "gripper" or "grasp"; empty if valid.
FieldError GripperError(const Gripper& gripper);
FieldError GraspError(const Grasp& grasp, const Gripper& gripper);
// Throw InputError(GripperError / GraspError) if there is one.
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

// The `uncertainty:` section's keys; friction, shape_tolerance and com_offset are maps of their own
// keys (docs/uncertainty.md).
template <typename O, typename Visit>
  requires ConfigOf<O, Uncertainty>
void VisitConfigKeys(O& u, Visit&& visit) {
  visit(FieldSpec{.key = "position_std", .unit = "length", .min = 0, .doc = "dy: std of the position error across the closing axis"},
        u.position_std);
  visit(FieldSpec{.key = "orientation_std_deg", .unit = "deg", .min = 0, .doc = "dtheta: std of the orientation error, about the centroid"},
        MakeAccessor<double>([&u] { return DegreesOf(u.orientation_std); },
                             [&u](auto deg) { u.orientation_std = deg * kDegreeInRadians; }));
  visit(FieldSpec{.key = "along_axis_std", .unit = "length", .min = 0,
                  .doc = "dx: std of the position error along the closing axis; 0 or absent with isotropic"},
        u.along_axis_std);
  visit(FieldSpec{.key = "isotropic", .kind = FieldKind::kBool, .doc = "the position error is the same along and across the closing axis (a camera's): dx gets position_std"},
        u.isotropic);
  visit(FieldSpec{.key = "friction.range", .kind = FieldKind::kRange, .min = 0,
                  .doc = "mu uniform in [low, high] per sample instead of gripper.friction; not with friction.std"},
        MakeAccessor<std::optional<Range>>(
            [&u] { return u.friction_uniform ? std::optional<Range>(Range{u.friction_low, u.friction_high}) : std::nullopt; },
            [&u](auto range) {
              u.friction_uniform = range.has_value();
              u.friction_low = range ? range->low : 0;
              u.friction_high = range ? range->high : 0;
            }));
  visit(FieldSpec{.key = "friction.std", .min = 0, .doc = "mu normal about gripper.friction with this std, truncated at 0"},
        u.friction_std);
  visit(FieldSpec{.key = "shape_tolerance.std", .unit = "length", .min = 0,
                  .doc = "each vertex moved by a Gaussian of this std in x and y; at most half the thinnest feature; not with .bound"},
        u.shape_std);
  visit(FieldSpec{.key = "shape_tolerance.bound", .unit = "length", .min = 0, .doc = "each vertex moved uniformly within a disc of this radius (a profile tolerance); at most half the thinnest feature"},
        u.shape_bound);
  visit(FieldSpec{.key = "com_offset.std", .unit = "length", .min = 0, .doc = "centre of mass off the area centroid, a Gaussian of this std in x and y (part frame)"},
        u.com_offset_std);
}

// The first field of `u` outside its declared range, then the rules between fields (isotropic with
// an along-axis std, both friction distributions, both shape tolerances, a range low > high); the
// section is "uncertainty"; empty if valid.
FieldError UncertaintyError(const Uncertainty& u);

// The part's pose in the gripper frame for `grasp` with `error` applied about the centroid.
Pose2 PartPose(const Vec2& centroid, const Grasp& grasp, const PoseError& error);

}  // namespace pushgrasp
