// A flat part: its validated outline and what the simulator and the planner need to know of it.
#pragma once

#include <string>
#include <vector>

#include "pushgrasp/evaluator/geometry.h"

namespace pushgrasp {

struct Part {
  std::string name;
  Polygon outline;              // counter-clockwise, in the part frame (the user's coordinates)
  Polygon hull;                 // convex hull of the outline, counter-clockwise
  std::vector<Polygon> pieces;  // convex decomposition of the outline, each ≤ 8 vertices
  Vec2 centroid{0, 0};          // area centroid: the reference point for rotations
  double area = 0;
  double mean_radius = 0;  // ρ̄ = (1/A)∫|r − c| dA, sets the limit surface
  double diameter = 0;     // largest vertex-to-vertex distance
};

// Validates the outline and builds the part. Clockwise outlines are reversed. Throws InputError for
// fewer than 3 vertices, non-finite numbers, repeated vertices, zero area or self-intersection (naming
// the two edges by their vertex indices in the order given).
Part MakePart(std::string name, Polygon outline);

}  // namespace pushgrasp
