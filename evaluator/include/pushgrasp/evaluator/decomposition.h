// Convex decomposition of a simple polygon into pieces Box2D accepts.
#pragma once

#include <cstddef>
#include <vector>

#include "pushgrasp/evaluator/geometry.h"

namespace pushgrasp {

// Above this many vertices (after dropping collinear ones) the optimal partition takes too long:
// measured on gear-like outlines (loaded 2-core machine) 0.06 s at 40 vertices, 0.16 s at 64, 0.48 s
// at 100, 1.45 s at 140, ~20 s at 200; the approximate one takes under 1 ms up to 200 and 0.04 s at
// 1000, for about twice the pieces. The bundled parts (at most 40 vertices) stay below the limit.
// Re-measured (bench/RESULTS.md, "The partition threshold"): up to 64 vertices the optimal partition's
// fewer pieces make each push-grasp 3–21% cheaper, which repays its extra set-up (37 ms at 64
// vertices) within about 2,000 samples.
inline constexpr size_t kOptimalPartitionLimit = 64;
// Above this many vertices Greene's approximate partition (O(n log n)) replaces Hertel–Mehlhorn's:
// CGAL's Hertel–Mehlhorn walks every edge around each reflex vertex of a constrained, not Delaunay,
// triangulation, whose vertices on a round outline have high degree, so its time grows
// quadratically (a wavy 50,000-vertex circle: 4.3 s, against Greene's 0.23 s for 8% more pieces; at
// 10,000 vertices 0.22 s against 0.05 s). Below it every part keeps the pieces it always had.
inline constexpr size_t kGreenePartitionFrom = 10000;

// Splits a simple counter-clockwise polygon into convex counter-clockwise pieces of at most
// `max_vertices` (>= 4) vertices each whose areas add up to the polygon's. Up to
// kOptimalPartitionLimit vertices: CGAL's optimal convex partition, then a fan split of pieces that
// have too many vertices; above it: CGAL's approximate partition (Hertel–Mehlhorn, or Greene's from
// kGreenePartitionFrom vertices), then a split into strips across each piece, which share no corner.
// Near-linear above the limit.
std::vector<Polygon> ConvexDecomposition(const Polygon& polygon, int max_vertices = 8);

}  // namespace pushgrasp
