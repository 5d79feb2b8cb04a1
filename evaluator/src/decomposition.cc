// Convex decomposition through CGAL's optimal convex partition (Greene's dynamic programme): it only
// adds diagonals between existing vertices, so the pieces tile the polygon exactly.
#include "pushgrasp/evaluator/decomposition.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Partition_traits_2.h>
#include <CGAL/partition_2.h>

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
}  // namespace

std::vector<Polygon> ConvexDecomposition(const Polygon& polygon, int max_vertices) {
  const Polygon clean = WithoutCollinearVertices(polygon);
  std::vector<Polygon> pieces;
  if (IsConvex(clean)) {
    SplitFan(clean, max_vertices, &pieces);
    return pieces;
  }
  CgalPolygon input;
  for (const Vec2& p : clean) input.push_back(Traits::Point_2(p.x(), p.y()));
  std::list<CgalPolygon> partition;
  CGAL::optimal_convex_partition_2(input.vertices_begin(), input.vertices_end(),
                                   std::back_inserter(partition), Traits());
  for (const CgalPolygon& part : partition) {
    Polygon piece;
    for (auto v = part.vertices_begin(); v != part.vertices_end(); ++v) piece.emplace_back(v->x(), v->y());
    SplitFan(WithoutCollinearVertices(piece), max_vertices, &pieces);
  }
  return pieces;
}

}  // namespace pushgrasp
