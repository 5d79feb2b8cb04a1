// Convex decomposition of a simple polygon into pieces Box2D accepts.
#pragma once

#include <vector>

#include "pushgrasp/evaluator/geometry.h"

namespace pushgrasp {

// Splits a simple counter-clockwise polygon into convex counter-clockwise pieces of at most
// `max_vertices` vertices each whose areas add up to the polygon's (CGAL's optimal convex partition,
// then a fan split of pieces that have too many vertices).
std::vector<Polygon> ConvexDecomposition(const Polygon& polygon, int max_vertices = 8);

}  // namespace pushgrasp
