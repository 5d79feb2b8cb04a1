// Plane geometry of polygonal parts.
#include "pushgrasp/evaluator/geometry.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_2.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <numbers>
#include <set>

#include "turn.h"

namespace pushgrasp {

namespace {
using CgalKernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using CgalPolygon = CGAL::Polygon_2<CgalKernel>;
}  // namespace

double SignedArea(const Polygon& polygon) {
  double twice = 0;
  for (size_t i = 0, n = polygon.size(); i < n; ++i) twice += Cross(polygon[i], polygon[(i + 1) % n]);
  return 0.5 * twice;
}

Vec2 Centroid(const Polygon& polygon) {
  // Relative to the first vertex, so that far-off coordinates lose no precision.
  const Vec2 origin = polygon.front();
  Vec2 sum(0, 0);
  double twice_area = 0;
  for (size_t i = 0, n = polygon.size(); i < n; ++i) {
    const Vec2 a = polygon[i] - origin, b = polygon[(i + 1) % n] - origin;
    const double c = Cross(a, b);
    twice_area += c;
    sum += c * (a + b);
  }
  return origin + sum / (3.0 * twice_area);
}

namespace {
// ∫ sec³ u du
double SecCubedIntegral(double u) {
  const double sec = 1.0 / std::cos(u), tan = std::tan(u);
  return 0.5 * (sec * tan + std::log(std::abs(sec + tan)));
}
}  // namespace

double MeanRadius(const Polygon& polygon, const Vec2& center) {
  // Sum over edges of the signed triangle (center, a, b). In polar coordinates about the center,
  // ∫∫ r · r dr dφ = ∫ R(φ)³/3 dφ with R(φ) = h / cos(φ − φ_foot) on the edge's line, h its distance.
  double integral = 0;
  for (size_t i = 0, n = polygon.size(); i < n; ++i) {
    const Vec2 a = polygon[i] - center, b = polygon[(i + 1) % n] - center;
    const Vec2 edge = b - a;
    const double len2 = edge.squaredNorm();
    if (len2 == 0) continue;
    const Vec2 foot = a - edge * (a.dot(edge) / len2);
    const double h = foot.norm();
    if (h < 1e-12 * std::sqrt(len2)) continue;  // the line passes through the center: no area
    const double foot_angle = std::atan2(foot.y(), foot.x());
    auto rel = [&](const Vec2& p) { return std::remainder(std::atan2(p.y(), p.x()) - foot_angle, 2 * std::numbers::pi); };
    integral += h * h * h / 3.0 * (SecCubedIntegral(rel(b)) - SecCubedIntegral(rel(a)));
  }
  return integral / SignedArea(polygon);
}

double AreaWithHoles(const Polygon& outline, const std::vector<Polygon>& holes) {
  double area = SignedArea(outline);
  for (const Polygon& hole : holes) area -= SignedArea(hole);
  return area;
}

Vec2 CentroidWithHoles(const Polygon& outline, const std::vector<Polygon>& holes) {
  if (holes.empty()) return Centroid(outline);
  // The area-weighted centroids: the holes' are subtracted.
  Vec2 moment = SignedArea(outline) * Centroid(outline);
  for (const Polygon& hole : holes) moment -= SignedArea(hole) * Centroid(hole);
  return moment / AreaWithHoles(outline, holes);
}

double MeanRadiusWithHoles(const Polygon& outline, const std::vector<Polygon>& holes, const Vec2& center) {
  if (holes.empty()) return MeanRadius(outline, center);
  // ∫|r − c| dA of each polygon is its mean radius times its area; the holes' are subtracted.
  double integral = MeanRadius(outline, center) * SignedArea(outline);
  for (const Polygon& hole : holes) integral -= MeanRadius(hole, center) * SignedArea(hole);
  return integral / AreaWithHoles(outline, holes);
}

Polygon ConvexHull(const Polygon& points) {
  Polygon p = points;
  std::sort(p.begin(), p.end(), [](const Vec2& a, const Vec2& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  p.erase(std::unique(p.begin(), p.end()), p.end());
  if (p.size() < 3) return p;
  Polygon hull(2 * p.size());
  size_t k = 0;
  for (size_t i = 0; i < p.size(); ++i) {  // lower hull
    while (k >= 2 && Cross(hull[k - 1] - hull[k - 2], p[i] - hull[k - 2]) <= 0) --k;
    hull[k++] = p[i];
  }
  for (size_t i = p.size() - 1, t = k + 1; i-- > 0;) {  // upper hull
    while (k >= t && Cross(hull[k - 1] - hull[k - 2], p[i] - hull[k - 2]) <= 0) --k;
    hull[k++] = p[i];
  }
  hull.resize(k - 1);
  return hull;
}

bool IsConvex(const Polygon& polygon) {
  const size_t n = polygon.size();
  if (n < 3) return false;
  for (size_t i = 0; i < n; ++i) {
    const Vec2& a = polygon[i];
    const Vec2& b = polygon[(i + 1) % n];
    const Vec2& c = polygon[(i + 2) % n];
    if (Cross(b - a, c - b) < 0) return false;
  }
  return SignedArea(polygon) > 0;
}

namespace {
int Orientation(const Vec2& a, const Vec2& b, const Vec2& c) {
  const double v = Cross(b - a, c - a);
  return (v > 0) - (v < 0);
}
bool OnSegment(const Vec2& a, const Vec2& b, const Vec2& p) {
  return std::min(a.x(), b.x()) <= p.x() && p.x() <= std::max(a.x(), b.x()) &&
         std::min(a.y(), b.y()) <= p.y() && p.y() <= std::max(a.y(), b.y());
}
bool SegmentsTouch(const Vec2& p1, const Vec2& p2, const Vec2& q1, const Vec2& q2) {
  const int o1 = Orientation(p1, p2, q1), o2 = Orientation(p1, p2, q2);
  const int o3 = Orientation(q1, q2, p1), o4 = Orientation(q1, q2, p2);
  if (o1 != o2 && o3 != o4) return true;
  return (o1 == 0 && OnSegment(p1, p2, q1)) || (o2 == 0 && OnSegment(p1, p2, q2)) ||
         (o3 == 0 && OnSegment(q1, q2, p1)) || (o4 == 0 && OnSegment(q1, q2, p2));
}
}  // namespace

namespace {
bool Adjacent(int i, int j, int n) { return j == (i + 1) % n || i == (j + 1) % n; }

bool EdgesTouch(const Polygon& polygon, int i, int j) {
  const int n = static_cast<int>(polygon.size());
  return !Adjacent(i, j, n) && SegmentsTouch(polygon[i], polygon[(i + 1) % n], polygon[j], polygon[(j + 1) % n]);
}

bool LexLess(const Vec2& a, const Vec2& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); }

// Shamos–Hoey sweep: edges enter at their lexicographically smaller end and leave at the other, and
// only edges next to each other in the vertical order are tested. O(n log n). Every pair it returns
// is checked; if it finds none the polygon is simple unless the order became inconsistent in a
// degenerate case, which the caller catches with an exact test.
std::optional<std::pair<int, int>> SweepForCrossing(const Polygon& polygon) {
  const int n = static_cast<int>(polygon.size());
  std::vector<Vec2> left(n), right(n);
  for (int i = 0; i < n; ++i) {
    left[i] = polygon[i];
    right[i] = polygon[(i + 1) % n];
    if (LexLess(right[i], left[i])) std::swap(left[i], right[i]);
  }
  // a below b: decided on the edge that starts first, by the side the other one leaves it on.
  auto below = [&](int a, int b) {
    if (a == b) return false;
    const bool a_first = !LexLess(left[b], left[a]);
    const int first = a_first ? a : b, second = a_first ? b : a;
    int side = Orientation(left[first], right[first], left[second]);
    if (side == 0) side = Orientation(left[first], right[first], right[second]);
    if (side == 0) return a < b;  // collinear: the neighbour tests find the overlap
    return a_first ? side > 0 : side < 0;
  };
  struct Event {
    Vec2 point;
    int leaves;  // 0 enters, 1 leaves: at a shared point both edges are present together
    int edge;
  };
  std::vector<Event> events;
  events.reserve(2 * n);
  for (int i = 0; i < n; ++i) {
    events.push_back({left[i], 0, i});
    events.push_back({right[i], 1, i});
  }
  std::sort(events.begin(), events.end(), [](const Event& a, const Event& b) {
    if (a.point != b.point) return LexLess(a.point, b.point);
    return a.leaves != b.leaves ? a.leaves < b.leaves : a.edge < b.edge;
  });
  std::set<int, decltype(below)> status(below);
  std::vector<std::set<int, decltype(below)>::iterator> where(n, status.end());
  auto pair_of = [](int i, int j) { return std::pair{std::min(i, j), std::max(i, j)}; };
  for (const Event& e : events) {
    if (e.leaves == 0) {
      const auto [it, inserted] = status.insert(e.edge);
      if (!inserted) return std::nullopt;  // inconsistent order: leave it to the exact test
      where[e.edge] = it;
      if (it != status.begin() && EdgesTouch(polygon, *std::prev(it), e.edge)) return pair_of(*std::prev(it), e.edge);
      if (std::next(it) != status.end() && EdgesTouch(polygon, *std::next(it), e.edge)) return pair_of(*std::next(it), e.edge);
    } else {
      const auto it = where[e.edge];
      if (it == status.end()) return std::nullopt;
      const auto next = std::next(it);
      if (it != status.begin() && next != status.end() && EdgesTouch(polygon, *std::prev(it), *next))
        return pair_of(*std::prev(it), *next);
      status.erase(it);
    }
  }
  return std::nullopt;
}

// Every pair of edges: O(n²), only where the sweep's order failed.
std::optional<std::pair<int, int>> AllPairsCrossing(const Polygon& polygon) {
  const int n = static_cast<int>(polygon.size());
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      if (EdgesTouch(polygon, i, j)) return std::pair{i, j};
  return std::nullopt;
}
}  // namespace

std::optional<std::pair<int, int>> FindSelfIntersection(const Polygon& polygon) {
  const int n = static_cast<int>(polygon.size());
  // Adjacent edges share one vertex; they intersect elsewhere only if they fold back.
  for (int i = 0; i < n; ++i) {
    const Vec2 &p = polygon[i], &shared = polygon[(i + 1) % n], &q = polygon[(i + 2) % n];
    if (Orientation(shared, p, q) == 0 && (p - shared).dot(q - shared) > 0)
      return std::pair{std::min(i, (i + 1) % n), std::max(i, (i + 1) % n)};
  }
  if (const auto crossing = SweepForCrossing(polygon)) return crossing;
  CgalPolygon exact;
  for (const Vec2& p : polygon) exact.push_back(CgalKernel::Point_2(p.x(), p.y()));
  if (exact.is_simple()) return std::nullopt;
  return AllPairsCrossing(polygon);
}

std::optional<std::pair<int, int>> FindDuplicateVertices(const Polygon& polygon) {
  std::vector<int> order(polygon.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return LexLess(polygon[a], polygon[b]); });
  // In a run of equal points the first two indices are the run's smallest: report the smallest pair.
  std::optional<std::pair<int, int>> first;
  for (size_t k = 0; k + 1 < order.size(); ++k) {
    if (polygon[order[k]] != polygon[order[k + 1]] || (k > 0 && polygon[order[k - 1]] == polygon[order[k]])) continue;
    const std::pair<int, int> pair{order[k], order[k + 1]};
    if (!first || pair < *first) first = pair;
  }
  return first;
}

double Support(const Polygon& polygon, const Vec2& direction) {
  double best = -std::numeric_limits<double>::infinity();
  for (const Vec2& p : polygon) best = std::max(best, p.dot(direction));
  return best;
}

double Width(const Polygon& polygon, const Vec2& direction) {
  return Support(polygon, direction) + Support(polygon, -direction);
}

namespace {
double AllPairsDiameter(const Polygon& points) {
  double best = 0;
  for (size_t i = 0; i < points.size(); ++i)
    for (size_t j = i + 1; j < points.size(); ++j) best = std::max(best, (points[i] - points[j]).norm());
  return best;
}
constexpr size_t kAllPairsDiameterLimit = 2000;  // up to here every pair: a few ms
}  // namespace

double Diameter(const Polygon& polygon) {
  if (polygon.size() <= kAllPairsDiameterLimit) return AllPairsDiameter(polygon);
  // The farthest pair are hull vertices; on a large hull, only its antipodal pairs (rotating calipers).
  const Polygon hull = ConvexHull(polygon);
  const size_t h = hull.size();
  if (h <= kAllPairsDiameterLimit) return AllPairsDiameter(hull);
  double best = 0;
  for (size_t i = 0, j = 1; i < h; ++i) {
    const Vec2 edge = hull[(i + 1) % h] - hull[i];
    for (size_t guard = 0; guard < h && Cross(edge, hull[(j + 1) % h] - hull[j]) > 0; ++guard) j = (j + 1) % h;
    best = std::max({best, (hull[i] - hull[j]).norm(), (hull[(i + 1) % h] - hull[j]).norm()});
  }
  return best;
}

double RadiusFunction(const Polygon& polygon, const Vec2& center, double psi) {
  const Vec2 u = Direction(psi);
  return Support(polygon, u) - center.dot(u);
}

void Transform(const Polygon& polygon, double angle, const Vec2& offset, Polygon* out) {
  const Turn turn(angle);
  out->resize(polygon.size());
  for (std::size_t i = 0; i < polygon.size(); ++i) (*out)[i] = turn(polygon[i]) + offset;
}

Polygon Transformed(const Polygon& polygon, double angle, const Vec2& offset) {
  Polygon out;
  Transform(polygon, angle, offset, &out);
  return out;
}

Polygon ClipToSlab(const Polygon& convex, const Vec2& axis, double lo, double hi) {
  auto clip = [](const Polygon& in, const Vec2& n, double limit) {  // keep p·n <= limit
    Polygon out;
    for (size_t i = 0, m = in.size(); i < m; ++i) {
      const Vec2 &a = in[i], &b = in[(i + 1) % m];
      const double da = a.dot(n) - limit, db = b.dot(n) - limit;
      if (da <= 0) out.push_back(a);
      if ((da < 0 && db > 0) || (da > 0 && db < 0)) out.push_back(a + (b - a) * (da / (da - db)));
    }
    return out;
  };
  return clip(clip(convex, axis, hi), -axis, -lo);
}

double SegmentDistance(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double length2 = ab.squaredNorm();
  const double t = length2 > 0 ? std::clamp((p - a).dot(ab) / length2, 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

Polygon SimplifyOutline(const Polygon& outline, double tolerance, double* deviation) {
  const size_t n = outline.size();
  if (deviation != nullptr) *deviation = 0;
  if (!(tolerance > 0) || n <= 3) return outline;
  // Two anchors, vertex 0 and the vertex farthest from it, split the closed outline into two chains;
  // each chain keeps its vertex farthest from the chord while that is beyond the tolerance.
  size_t far = 1;
  for (size_t i = 2; i < n; ++i)
    if ((outline[i] - outline[0]).squaredNorm() > (outline[far] - outline[0]).squaredNorm()) far = i;
  std::vector<bool> keep(n, false);
  keep[0] = keep[far] = true;
  // Ranges (first, last) of indices along the outline, last possibly n (vertex 0 again).
  std::vector<std::pair<size_t, size_t>> ranges{{0, far}, {far, n}};
  double largest = 0;  // the largest distance of a dropped vertex
  while (!ranges.empty()) {
    const auto [first, last] = ranges.back();
    ranges.pop_back();
    const Vec2& a = outline[first];
    const Vec2& b = outline[last % n];
    size_t worst = first;
    double worst_distance = -1;
    for (size_t i = first + 1; i < last; ++i) {
      const double d = SegmentDistance(outline[i], a, b);
      if (d > worst_distance) {
        worst = i;
        worst_distance = d;
      }
    }
    if (worst == first) continue;  // adjacent: nothing between
    if (worst_distance > tolerance) {
      keep[worst] = true;
      ranges.push_back({first, worst});
      ranges.push_back({worst, last});
    } else {
      largest = std::max(largest, worst_distance);
    }
  }
  Polygon out;
  for (size_t i = 0; i < n; ++i)
    if (keep[i]) out.push_back(outline[i]);
  if (deviation != nullptr) *deviation = largest;
  return out;
}

Polygon ShrinkConvex(const Polygon& convex, double distance) {
  const size_t n = convex.size();
  // Each edge's line moved inward; consecutive lines intersect at the new vertices.
  std::vector<Vec2> normals(n);
  std::vector<double> offsets(n);
  for (size_t i = 0; i < n; ++i) {
    const Vec2 e = convex[(i + 1) % n] - convex[i];
    normals[i] = Vec2(e.y(), -e.x()).normalized();  // outward for counter-clockwise
    offsets[i] = normals[i].dot(convex[i]) - distance;
  }
  Polygon out;
  for (size_t i = 0; i < n; ++i) {
    const size_t j = (i + 1) % n;
    const double det = Cross(normals[i], normals[j]);
    if (std::abs(det) < 1e-12) continue;  // parallel consecutive edges: no vertex between them
    out.emplace_back((offsets[i] * normals[j].y() - offsets[j] * normals[i].y()) / det,
                     (normals[i].x() * offsets[j] - normals[j].x() * offsets[i]) / det);
  }
  // The offset polygon is valid only if every vertex still satisfies every edge's half-plane.
  for (const Vec2& p : out)
    for (size_t i = 0; i < n; ++i)
      if (normals[i].dot(p) > offsets[i] + 1e-9 * (1 + std::abs(offsets[i]))) return {};
  if (out.size() < 3 || SignedArea(out) <= 0) return {};
  return out;
}

bool ConvexOverlap(const Polygon& a, const Polygon& b, double tolerance) {
  auto separated_along_edges_of = [&](const Polygon& p, const Polygon& q) {
    for (size_t i = 0, n = p.size(); i < n; ++i) {
      const Vec2 e = p[(i + 1) % n] - p[i];
      const Vec2 normal = Vec2(e.y(), -e.x()).normalized();
      const double p_max = normal.dot(p[i]);
      const double q_min = -Support(q, -normal);
      if (q_min >= p_max - tolerance) return true;
    }
    return false;
  };
  return !separated_along_edges_of(a, b) && !separated_along_edges_of(b, a);
}

}  // namespace pushgrasp
