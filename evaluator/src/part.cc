// Validation of a part's outline and holes and the quantities derived from them.
#include "pushgrasp/evaluator/part.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "pushgrasp/evaluator/decomposition.h"
#include "pushgrasp/evaluator/error.h"

namespace pushgrasp {
namespace {

// Largest coordinate magnitude of a vertex (any unit): areas and moments multiply coordinates up to
// three times, and stay far from overflow.
constexpr double kMaxCoordinate = 1e15;
// Smallest diameter (any unit): keeps the products of lengths in the zero-area, orientation and
// convexity tests far from underflow (a part 1e-156 across made them zero or subnormal, and the
// decomposition crashed on an outline it could not partition).
constexpr double kMinDiameter = 1e-15;
// Smallest magnitude of a nonzero coordinate: with it, the differences of coordinates are 1e-116 or
// more, and their products far from subnormal (an outline 1.6e-15 across with vertices 1e-309 apart
// passed the checks above in doubles that the decomposition's exact predicates contradicted, and it
// crashed).
constexpr double kMinNonzeroCoordinate = 1e-100;

// Checks one simple polygon and returns it counter-clockwise.
Polygon ValidatePolygon(Polygon polygon) {
  const size_t n = polygon.size();
  if (n < 3) {
    throw InputError("a polygon needs at least 3 vertices, got " + std::to_string(n));
  }
  for (size_t i = 0; i < n; ++i) {
    if (!std::isfinite(polygon[i].x()) || !std::isfinite(polygon[i].y())) {
      throw InputError("vertex " + std::to_string(i) + " is not a finite number");
    }
    if (std::abs(polygon[i].x()) > kMaxCoordinate || std::abs(polygon[i].y()) > kMaxCoordinate) {
      std::ostringstream msg;
      msg << "vertex " << i << " (" << polygon[i].x() << ", " << polygon[i].y() << ") is out of range: coordinates "
          << "must be at most " << kMaxCoordinate << " in magnitude";
      throw InputError(msg.str());
    }
  }
  if (const auto duplicate = FindDuplicateVertices(polygon)) {
    const auto [i, j] = *duplicate;
    std::ostringstream msg;
    msg << "vertices " << i << " and " << j << " are the same point (" << polygon[i].x() << ", "
        << polygon[i].y() << "); every vertex must be distinct";
    throw InputError(msg.str());
  }
  const double scale = Diameter(polygon);
  if (!(scale >= kMinDiameter)) {
    std::ostringstream msg;
    msg << "the polygon is too small: its diameter " << scale << " must be at least " << kMinDiameter;
    throw InputError(msg.str());
  }
  for (size_t i = 0; i < n; ++i) {
    for (const double c : {polygon[i].x(), polygon[i].y()})
      if (c != 0 && std::abs(c) < kMinNonzeroCoordinate) {
        std::ostringstream msg;
        msg << "vertex " << i << " (" << polygon[i].x() << ", " << polygon[i].y() << ") has a coordinate too small "
            << "to compute with: a nonzero coordinate must be at least " << kMinNonzeroCoordinate << " in magnitude";
        throw InputError(msg.str());
      }
  }
  // All vertices on one line: say so, rather than name the overlapping edges that follow from it.
  double widest = 0;
  for (const Vec2& p : polygon) widest = std::max(widest, std::abs(Cross(polygon[1] - polygon[0], p - polygon[0])));
  if (widest <= 1e-12 * scale * scale) {
    throw InputError("the polygon has zero area (its vertices are collinear)");
  }
  if (auto crossing = FindSelfIntersection(polygon)) {
    const auto [i, j] = *crossing;
    std::ostringstream msg;
    msg << "the polygon crosses itself: edge " << i << " (vertex " << i << " to " << (i + 1) % n
        << ") meets edge " << j << " (vertex " << j << " to " << (j + 1) % n
        << "); vertices must go once around a simple outline";
    throw InputError(msg.str());
  }
  const double area = SignedArea(polygon);
  if (std::abs(area) <= 1e-12 * scale * scale) throw InputError("the polygon has zero area");
  if (area < 0) std::reverse(polygon.begin(), polygon.end());  // accept clockwise, store CCW
  return polygon;
}

// Even-odd rule; points on the boundary count as outside.
bool StrictlyInside(const Polygon& polygon, const Vec2& p) {
  bool inside = false;
  for (size_t i = 0, n = polygon.size(), j = n - 1; i < n; j = i++) {
    const Vec2 &a = polygon[i], &b = polygon[j];
    if (Cross(b - a, p - a) == 0 && (p - a).dot(p - b) <= 0) return false;  // on the edge
    if ((a.y() > p.y()) != (b.y() > p.y()) && p.x() < a.x() + (p.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y()))
      inside = !inside;
  }
  return inside;
}

// True if an edge of `a` touches or crosses an edge of `b`.
bool EdgesMeet(const Polygon& a, const Polygon& b) {
  const auto side = [](const Vec2& p, const Vec2& q, const Vec2& r) {
    const double v = Cross(q - p, r - p);
    return (v > 0) - (v < 0);
  };
  for (size_t i = 0; i < a.size(); ++i) {
    const Vec2 &p1 = a[i], &p2 = a[(i + 1) % a.size()];
    for (size_t j = 0; j < b.size(); ++j) {
      const Vec2 &q1 = b[j], &q2 = b[(j + 1) % b.size()];
      const int o1 = side(p1, p2, q1), o2 = side(p1, p2, q2), o3 = side(q1, q2, p1), o4 = side(q1, q2, p2);
      if (o1 * o2 <= 0 && o3 * o4 <= 0 && !(o1 == 0 && o2 == 0)) return true;  // collinear: caught by containment
    }
  }
  return false;
}

}  // namespace

bool DropRepeatedClosingVertex(Polygon* polygon) {
  if (polygon->size() < 2 || polygon->front() != polygon->back()) return false;
  polygon->pop_back();
  return true;
}

Part MakePart(std::string name, Polygon outline, std::vector<Polygon> holes) {
  outline = ValidatePolygon(std::move(outline));
  for (size_t h = 0; h < holes.size(); ++h) {
    const std::string label = "hole " + std::to_string(h) + ": ";
    try {
      holes[h] = ValidatePolygon(std::move(holes[h]));
    } catch (const InputError& e) {
      throw InputError(label + e.what());
    }
    const bool inside = std::all_of(holes[h].begin(), holes[h].end(), [&](const Vec2& p) { return StrictlyInside(outline, p); });
    if (!inside || EdgesMeet(holes[h], outline)) {
      std::ostringstream msg;
      msg << label << "must lie strictly inside the outline (its vertex 0 is (" << holes[h][0].x() << ", "
          << holes[h][0].y() << "))";
      throw InputError(msg.str());
    }
    for (size_t k = 0; k < h; ++k) {
      if (EdgesMeet(holes[h], holes[k]) || StrictlyInside(holes[k], holes[h][0]) || StrictlyInside(holes[h], holes[k][0]))
        throw InputError(label + "overlaps hole " + std::to_string(k) + "; holes must be apart");
    }
  }

  Part part;
  part.name = std::move(name);
  part.outline = std::move(outline);
  part.holes = std::move(holes);
  part.hull = ConvexHull(part.outline);
  part.pieces = ConvexDecomposition(part.outline);
  part.centroid = CentroidWithHoles(part.outline, part.holes);
  part.area = AreaWithHoles(part.outline, part.holes);
  part.mean_radius = MeanRadiusWithHoles(part.outline, part.holes, part.centroid);
  part.diameter = Diameter(part.outline);
  return part;
}

}  // namespace pushgrasp
