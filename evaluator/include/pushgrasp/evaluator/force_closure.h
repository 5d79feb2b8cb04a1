// Nguyen's two-contact force-closure test for a parallel-jaw grasp.
#pragma once

#include <vector>

#include "pushgrasp/evaluator/geometry.h"

namespace pushgrasp {

// One contact between a jaw and the part: a point, or a segment where an edge lies flush on the jaw.
struct ContactRegion {
  Vec2 a{0, 0}, b{0, 0};  // end points (equal for a point contact)
  Vec2 normal{1, 0};      // unit, from the jaw into the part
};

// Flat parallel jaws: contact intervals [a1,b1] and [a2,b2] along the jaw face, jaw separation w.
// Gap g = max(0, a2 − b1, a1 − b2); force closure iff μ > 0 and g < μ·w.
bool ParallelJawForceClosure(double a1, double b1, double a2, double b2, double w, double mu);

// General two-contact test: some point of `c1` and some point of `c2` are joined by a segment that
// lies strictly inside both friction cones (half-angle atan μ). Used when a jaw's corner touches the
// part, where the contact normal is the part's edge normal.
bool TwoContactForceClosure(const ContactRegion& c1, const ContactRegion& c2, double mu);

}  // namespace pushgrasp
