// Plane geometry of polygonal parts: area, centroid, hull, support, radius and diameter functions.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <optional>
#include <utility>
#include <vector>

namespace pushgrasp {

using Vec2 = Eigen::Vector2d;
using Polygon = std::vector<Vec2>;  // vertices in order, first not repeated at the end

inline Vec2 Rotate(const Vec2& p, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return {c * p.x() - s * p.y(), s * p.x() + c * p.y()};
}
inline double Cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }
inline Vec2 Direction(double angle) { return {std::cos(angle), std::sin(angle)}; }

// Positive for counter-clockwise polygons.
double SignedArea(const Polygon& polygon);
// Area centroid (uniform density) of a simple polygon of non-zero area.
Vec2 Centroid(const Polygon& polygon);
// (1/A)∫|r − c| dA over the polygon: the mean distance of its area from `center` (exact, closed form).
double MeanRadius(const Polygon& polygon, const Vec2& center);
// The same three for a region: `outline` minus `holes` (simple polygons inside it, disjoint), every
// polygon counter-clockwise. Without holes they equal SignedArea, Centroid and MeanRadius exactly.
double AreaWithHoles(const Polygon& outline, const std::vector<Polygon>& holes);
Vec2 CentroidWithHoles(const Polygon& outline, const std::vector<Polygon>& holes);
double MeanRadiusWithHoles(const Polygon& outline, const std::vector<Polygon>& holes, const Vec2& center);
// Convex hull, counter-clockwise, without collinear points.
Polygon ConvexHull(const Polygon& points);
bool IsConvex(const Polygon& polygon);  // counter-clockwise, no reflex vertex

// A pair of edges (edge i joins vertex i and i+1), smaller index first, that touch or cross where
// they should not (non-adjacent edges anywhere, adjacent ones folding back), if any. O(n log n): a
// sweep line, confirmed by CGAL's exact simplicity test. Assumes no repeated vertex.
std::optional<std::pair<int, int>> FindSelfIntersection(const Polygon& polygon);
// The smallest pair (i, j), i < j, of vertices at the same point, if any. O(n log n).
std::optional<std::pair<int, int>> FindDuplicateVertices(const Polygon& polygon);

// max over the polygon of p·direction.
double Support(const Polygon& polygon, const Vec2& direction);
// Extent of the polygon along `direction` (unit): its width between two parallel lines normal to it.
double Width(const Polygon& polygon, const Vec2& direction);
// Distance from `p` to the segment from `a` to `b` (to `a` if they coincide).
double SegmentDistance(const Vec2& p, const Vec2& a, const Vec2& b);
// Largest distance between two vertices.
double Diameter(const Polygon& polygon);

// Radius function of Goldberg (1993): distance from `center` to the supporting line whose outward
// normal has angle `psi`: r(psi) = Support(polygon, Direction(psi)) − center·Direction(psi).
double RadiusFunction(const Polygon& polygon, const Vec2& center, double psi);

// The polygon rotated by `angle` about the origin, then translated by `offset`; Transform writes it
// into `out` (reusing its storage).
Polygon Transformed(const Polygon& polygon, double angle, const Vec2& offset);
void Transform(const Polygon& polygon, double angle, const Vec2& offset, Polygon* out);

// Part of a convex counter-clockwise polygon with lo <= p·axis <= hi (Sutherland–Hodgman).
Polygon ClipToSlab(const Polygon& convex, const Vec2& axis, double lo, double hi);

// Offset every edge of a convex counter-clockwise polygon inward by `distance`. Returns an empty
// polygon if it vanishes.
Polygon ShrinkConvex(const Polygon& convex, double distance);

// The outline with fewer vertices (Douglas–Peucker, on the closed outline): a subset of its vertices,
// in order, such that every dropped vertex lies within `tolerance` of the edge that replaces it, so
// the two outlines are within `tolerance` of each other. `deviation`, if given, gets the largest such
// distance; `tolerance` <= 0 keeps all. Where the outline has a feature thinner than 2·`tolerance`
// the result may cross itself, or keep fewer than 3 vertices: check it.
Polygon SimplifyOutline(const Polygon& outline, double tolerance, double* deviation = nullptr);

// True if the two convex polygons overlap with a depth of more than `tolerance` (separating axes).
bool ConvexOverlap(const Polygon& a, const Polygon& b, double tolerance);

}  // namespace pushgrasp
