// Validation of a part's outline and the quantities derived from it.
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
}  // namespace

Part MakePart(std::string name, Polygon outline) {
  const size_t n = outline.size();
  if (n < 3) {
    throw InputError("a polygon needs at least 3 vertices, got " + std::to_string(n));
  }
  for (size_t i = 0; i < n; ++i) {
    if (!std::isfinite(outline[i].x()) || !std::isfinite(outline[i].y())) {
      throw InputError("vertex " + std::to_string(i) + " is not a finite number");
    }
    if (std::abs(outline[i].x()) > kMaxCoordinate || std::abs(outline[i].y()) > kMaxCoordinate) {
      std::ostringstream msg;
      msg << "vertex " << i << " (" << outline[i].x() << ", " << outline[i].y() << ") is out of range: coordinates "
          << "must be at most " << kMaxCoordinate << " in magnitude";
      throw InputError(msg.str());
    }
  }
  if (const auto duplicate = FindDuplicateVertices(outline)) {
    const auto [i, j] = *duplicate;
    std::ostringstream msg;
    msg << "vertices " << i << " and " << j << " are the same point (" << outline[i].x() << ", "
        << outline[i].y() << "); every vertex must be distinct";
    throw InputError(msg.str());
  }
  const double scale = Diameter(outline);
  // All vertices on one line: say so, rather than name the overlapping edges that follow from it.
  double widest = 0;
  for (const Vec2& p : outline) widest = std::max(widest, std::abs(Cross(outline[1] - outline[0], p - outline[0])));
  if (widest <= 1e-12 * scale * scale) {
    throw InputError("the polygon has zero area (its vertices are collinear)");
  }
  if (auto crossing = FindSelfIntersection(outline)) {
    const auto [i, j] = *crossing;
    std::ostringstream msg;
    msg << "the polygon crosses itself: edge " << i << " (vertex " << i << " to " << (i + 1) % n
        << ") meets edge " << j << " (vertex " << j << " to " << (j + 1) % n
        << "); vertices must go once around a simple outline";
    throw InputError(msg.str());
  }
  const double area = SignedArea(outline);
  if (std::abs(area) <= 1e-12 * scale * scale) throw InputError("the polygon has zero area");
  if (area < 0) std::reverse(outline.begin(), outline.end());  // accept clockwise, store CCW

  Part part;
  part.name = std::move(name);
  part.outline = std::move(outline);
  part.hull = ConvexHull(part.outline);
  part.pieces = ConvexDecomposition(part.outline);
  part.centroid = Centroid(part.outline);
  part.area = std::abs(area);
  part.mean_radius = MeanRadius(part.outline, part.centroid);
  part.diameter = scale;
  return part;
}

}  // namespace pushgrasp
