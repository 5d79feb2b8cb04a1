// A rotation with its angle's cosine and sine taken once, for the many points of one pose: Rotate's
// arithmetic, so the same bits.
#pragma once

#include <cmath>

#include "pushgrasp/evaluator/geometry.h"

namespace pushgrasp {

struct Turn {
  explicit Turn(double angle) : c(std::cos(angle)), s(std::sin(angle)) {}
  Vec2 operator()(const Vec2& p) const { return {c * p.x() - s * p.y(), s * p.x() + c * p.y()}; }
  double c, s;
};

}  // namespace pushgrasp
