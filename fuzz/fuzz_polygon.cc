// Any vertex list through the polygon checks and the decomposition: either InputError, or a part
// whose convex pieces (at most 8 vertices each, counter-clockwise) tile its outline's area.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "pushgrasp/evaluator/error.h"
#include "pushgrasp/evaluator/part.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace pushgrasp;
  // Byte 0 chooses the coordinates: small integers (many touching and collinear cases) or raw doubles.
  if (size < 1) return 0;
  const bool raw = data[0] & 1;
  Polygon outline;
  if (raw) {
    for (size_t i = 1; i + 16 <= size; i += 16) {
      double x, y;
      std::memcpy(&x, data + i, 8);
      std::memcpy(&y, data + i + 8, 8);
      outline.emplace_back(x, y);
    }
  } else {
    for (size_t i = 1; i + 2 <= size; i += 2) outline.emplace_back(static_cast<int8_t>(data[i]), static_cast<int8_t>(data[i + 1]));
  }
  try {
    const Part part = MakePart("fuzz", outline);
    double area = 0, largest = 0;
    for (const Vec2& p : part.outline) largest = std::max({largest, std::abs(p.x()), std::abs(p.y())});
    for (const Polygon& piece : part.pieces) {
      if (piece.size() < 3 || piece.size() > 8 || !(SignedArea(piece) > 0)) std::abort();
      // Convex up to rounding: Box2D takes the hull, so a turn of a few ulps the wrong way is harmless.
      for (size_t i = 0, m = piece.size(); i < m; ++i)
        if (Cross(piece[(i + 1) % m] - piece[i], piece[(i + 2) % m] - piece[(i + 1) % m]) < -1e-12 * largest * largest)
          std::abort();
      area += SignedArea(piece);
    }
    // Both sums round each cross product, each as large as the largest coordinate squared.
    const double tolerance = 1e-6 * part.area + 1e-12 * static_cast<double>(part.outline.size()) * largest * largest;
    if (!(std::abs(area - part.area) <= tolerance)) std::abort();
  } catch (const InputError&) {
  }
  return 0;
}
