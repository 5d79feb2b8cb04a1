// Convex decomposition of a simple polygon into pieces Box2D accepts.
#pragma once

#include <cstddef>
#include <vector>

#include "pushgrasp/evaluator/geometry.h"

namespace pushgrasp {

// Above this many vertices (after dropping collinear ones) the optimal partition takes too long
// (0.5 s at 100 vertices, 20 s at 200): the approximate one takes its place.
inline constexpr size_t kOptimalPartitionLimit = 64;

// Splits a simple counter-clockwise polygon into convex counter-clockwise pieces of at most
// `max_vertices` (>= 4) vertices each whose areas add up to the polygon's. Up to
// kOptimalPartitionLimit vertices: CGAL's optimal convex partition, then a fan split of pieces that
// have too many vertices; above it: CGAL's approximate partition (Hertel–Mehlhorn), then a balanced
// split whose pieces share no corner. Near-linear above the limit.
std::vector<Polygon> ConvexDecomposition(const Polygon& polygon, int max_vertices = 8);

}  // namespace pushgrasp
