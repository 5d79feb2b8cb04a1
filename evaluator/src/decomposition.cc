// Convex decomposition through CGAL's convex partitions: they only add diagonals between existing
// vertices, so the pieces tile the polygon exactly. Up to kOptimalPartitionLimit vertices the optimal
// partition (Greene's dynamic programme, fewest pieces, but ~O(n⁴) time); above it Hertel–Mehlhorn's
// approximation (at most 4× the fewest pieces, O(n log n)).
#include "pushgrasp/evaluator/decomposition.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Partition_traits_2.h>
#include <CGAL/partition_2.h>

#include <algorithm>
#include <iterator>
#include <list>

namespace pushgrasp {

namespace {
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Traits = CGAL::Partition_traits_2<Kernel>;
using CgalPolygon = Traits::Polygon_2;

// Removes vertices where the outline goes straight on: they add nothing and Box2D drops them.
Polygon WithoutCollinearVertices(const Polygon& polygon) {
  Polygon out;
  const size_t n = polygon.size();
  for (size_t i = 0; i < n; ++i) {
    const Vec2& prev = polygon[(i + n - 1) % n];
    const Vec2& next = polygon[(i + 1) % n];
    if (Cross(polygon[i] - prev, next - polygon[i]) != 0) out.push_back(polygon[i]);
  }
  return out;
}

// A convex polygon with too many vertices becomes a fan of convex pieces of at most `max_vertices`.
void SplitFan(const Polygon& convex, int max_vertices, std::vector<Polygon>* out) {
  const int n = static_cast<int>(convex.size());
  if (n <= max_vertices) {
    out->push_back(convex);
    return;
  }
  for (int start = 1; start < n - 1; start += max_vertices - 2) {
    Polygon piece{convex[0]};
    for (int k = start; k <= std::min(start + max_vertices - 2, n - 1); ++k) piece.push_back(convex[k]);
    if (piece.size() >= 3) out->push_back(piece);
  }
}
// A convex polygon (or the cap of one cut off by the chord from its last vertex to its first) with
// too many vertices: the polygon of `max_vertices` of its vertices spread evenly, and the caps it
// leaves, split the same way. Unlike a fan the pieces share no corner, so their boxes barely overlap
// in Box2D's broad phase; the pieces near the outline are small, those inside large.
void SplitBalanced(const Polygon& convex, int max_vertices, std::vector<Polygon>* out) {
  const size_t n = convex.size();
  if (n <= static_cast<size_t>(max_vertices)) {
    if (n >= 3) out->push_back(convex);
    return;
  }
  std::vector<size_t> corners;  // first and last vertex included, so a cap's chord is an edge
  for (int k = 0; k < max_vertices; ++k) corners.push_back(k * (n - 1) / (max_vertices - 1));
  Polygon core;
  for (size_t c : corners) core.push_back(convex[c]);
  out->push_back(core);
  for (size_t k = 0; k + 1 < corners.size(); ++k) {
    if (corners[k + 1] - corners[k] < 2) continue;  // no vertex between: no cap
    SplitBalanced(Polygon(convex.begin() + corners[k], convex.begin() + corners[k + 1] + 1), max_vertices, out);
  }
}
}  // namespace

std::vector<Polygon> ConvexDecomposition(const Polygon& polygon, int max_vertices) {
  const Polygon clean = WithoutCollinearVertices(polygon);
  // Small outlines keep the optimal partition and the fan split they always had (same pieces, same
  // results); large ones get the fast partition and the balanced split.
  const bool large = clean.size() > kOptimalPartitionLimit;
  std::vector<Polygon> pieces;
  auto split = [&](const Polygon& convex) {
    if (large) SplitBalanced(convex, max_vertices, &pieces);
    else SplitFan(convex, max_vertices, &pieces);
  };
  if (IsConvex(clean)) {
    split(clean);
    return pieces;
  }
  CgalPolygon input;
  for (const Vec2& p : clean) input.push_back(Traits::Point_2(p.x(), p.y()));
  std::list<CgalPolygon> partition;
  if (large)
    CGAL::approx_convex_partition_2(input.vertices_begin(), input.vertices_end(), std::back_inserter(partition), Traits());
  else
    CGAL::optimal_convex_partition_2(input.vertices_begin(), input.vertices_end(), std::back_inserter(partition), Traits());
  for (const CgalPolygon& part : partition) {
    Polygon piece;
    for (auto v = part.vertices_begin(); v != part.vertices_end(); ++v) piece.emplace_back(v->x(), v->y());
    split(WithoutCollinearVertices(piece));
  }
  return pieces;
}

}  // namespace pushgrasp
