// The symmetry group of a part's outline about its centroid: the rotations and reflections that map
// the outline onto itself. The candidate generator uses it to drop grasps that are the same grasp of
// a symmetric part.
//
// Why reflections count: the gripper is symmetric under reflection across its closing axis (both jaws
// are rectangles centred on it, and the pose error's δy and δθ are zero-mean Gaussians), so a grasp
// and its mirror image on a mirror-symmetric part succeed equally often. A 180° turn of the gripper,
// by contrast, swaps which jaw pushes, so it is not a symmetry by itself: angles θ and θ + 180° are
// different push-grasps unless the part itself has a 180° rotation or a reflection relating them.
#pragma once

#include <vector>

#include "pushgrasp/evaluator/geometry.h"
#include "pushgrasp/evaluator/scenario.h"

namespace pushgrasp {

// p → centroid + M·(p − centroid), with M a rotation by `angle` or a reflection across the line
// through the centroid at direction `angle`.
struct Symmetry {
  bool reflection = false;
  double angle = 0;  // rotation angle in [0, 2π), or the reflection axis' direction in [0, π) [rad]

  Vec2 ApplyToPoint(const Vec2& p, const Vec2& centroid) const;
  double ApplyToDirection(double direction) const;  // [rad], not normalised
  // The same grasp of the part after the part is mapped onto itself: center and closing axis mapped.
  Grasp ApplyToGrasp(const Grasp& grasp, const Vec2& centroid) const;
};

// Every symmetry of `outline` (counter-clockwise) about `centroid`: each maps every vertex to within
// `tolerance` (a length) of the matching vertex, in order (reversed for reflections), after dropping
// vertices within `tolerance` of the line through their neighbours. The identity comes first, then the
// other rotations by increasing angle, then the reflections by increasing axis angle.
std::vector<Symmetry> FindSymmetries(const Polygon& outline, const Vec2& centroid, double tolerance);

}  // namespace pushgrasp
