// Convex decomposition through CGAL's convex partitions: they only add diagonals between existing
// vertices, so the pieces tile the polygon exactly. Up to kOptimalPartitionLimit vertices the optimal
// partition (Greene's dynamic programme, fewest pieces, but ~O(n⁴) time); above it Hertel–Mehlhorn's
// approximation (at most 4× the fewest pieces), and from kGreenePartitionFrom vertices Greene's
// approximation (the same bound, O(n log n)).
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

// A convex polygon with too many vertices, cut into strips across it: its outline is split at
// vertex 0 and vertex n/2 into two chains, and each strip takes the next few vertices of both. Unlike
// a fan the strips share no corner (each vertex is in at most two), so their boxes barely overlap in
// Box2D's broad phase, and each strip is as wide as the polygon: no slivers but at the two ends.
void SplitStrips(const Polygon& convex, int max_vertices, std::vector<Polygon>* out) {
  const size_t n = convex.size();
  if (n <= static_cast<size_t>(max_vertices)) {
    out->push_back(convex);
    return;
  }
  // Chain one runs forward from vertex 0 to `half`, chain two backward from vertex n (= 0) to `half`;
  // strip t ends at the t-th of `strips` even steps along both, each step at most `per_side` vertices.
  const size_t half = n / 2, per_side = static_cast<size_t>(max_vertices) / 2 - 1;
  const size_t strips = (n - half + per_side - 1) / per_side;
  for (size_t t = 1, i = 0, j = n; t <= strips; ++t) {
    const size_t next_i = (t * half + strips / 2) / strips, next_j = n - (t * (n - half) + strips / 2) / strips;
    Polygon piece;
    for (size_t k = i; k <= next_i; ++k) piece.push_back(convex[k]);
    for (size_t k = next_j; k <= j; ++k)
      if (k % n != i && k != next_i) piece.push_back(convex[k % n]);  // the chains' shared ends once
    out->push_back(piece);
    i = next_i;
    j = next_j;
  }
}
}  // namespace

std::vector<Polygon> ConvexDecomposition(const Polygon& polygon, int max_vertices) {
  const Polygon clean = WithoutCollinearVertices(polygon);
  // Small outlines keep the optimal partition and the fan split they always had (same pieces, same
  // results); large ones get the fast partition and the strip split.
  const bool large = clean.size() > kOptimalPartitionLimit;
  std::vector<Polygon> pieces;
  auto split = [&](const Polygon& convex) {
    if (large) SplitStrips(convex, max_vertices, &pieces);
    else SplitFan(convex, max_vertices, &pieces);
  };
  if (IsConvex(clean)) {
    split(clean);
    return pieces;
  }
  CgalPolygon input;
  for (const Vec2& p : clean) input.push_back(Traits::Point_2(p.x(), p.y()));
  std::list<CgalPolygon> partition;
  if (!large) {
    CGAL::optimal_convex_partition_2(input.vertices_begin(), input.vertices_end(), std::back_inserter(partition), Traits());
    // Greene's programme can draw a diagonal through a vertex that lies on it (collinear vertices),
    // leaving a piece that is not convex; the triangulation-based approximation has no such case.
    if (!std::all_of(partition.begin(), partition.end(), [](const CgalPolygon& part) { return part.is_convex(); }))
      partition.clear();
  }
  if (partition.empty() && clean.size() >= kGreenePartitionFrom)
    CGAL::greene_approx_convex_partition_2(input.vertices_begin(), input.vertices_end(), std::back_inserter(partition), Traits());
  if (partition.empty())
    CGAL::approx_convex_partition_2(input.vertices_begin(), input.vertices_end(), std::back_inserter(partition), Traits());
  for (const CgalPolygon& part : partition) {
    Polygon piece;
    for (auto v = part.vertices_begin(); v != part.vertices_end(); ++v) piece.emplace_back(v->x(), v->y());
    split(WithoutCollinearVertices(piece));
  }
  // Near-duplicate vertices (ulps apart) can leave a piece of zero or negative area: it tiles nothing.
  std::erase_if(pieces, [](const Polygon& piece) { return SignedArea(piece) <= 0; });
  return pieces;
}

}  // namespace pushgrasp
