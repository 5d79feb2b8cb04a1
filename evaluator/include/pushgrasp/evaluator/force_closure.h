// Force closure of the final contacts: the planar wrench-space test over any number of contacts, the
// Ferrari–Canny quality ε, the friction a contact set needs, and Nguyen's two-contact tests (the
// special case, kept because their closed forms are what the theory tests check against).
#pragma once

#include <limits>
#include <vector>

#include "pushgrasp/evaluator/geometry.h"

namespace pushgrasp {

// One point contact between a jaw and the part.
struct Contact {
  int jaw = 1;         // 1 pushes, 2 closes
  Vec2 point{0, 0};    // gripper frame
  Vec2 normal{1, 0};   // unit, from the jaw into the part
  bool tip = false;    // on a jaw's tip (its rounded end), not its flat face
};

// Force closure: the origin lies strictly inside the convex hull of the contacts' friction-cone edge
// wrenches (fx, fy, τ), i.e. the contact forces can resist every planar wrench. False for μ <= 0 or
// fewer than two contacts. Independent of the reference point and the torque scale.
bool ForceClosure(const std::vector<Contact>& contacts, double mu);

// Force closure by cones given as their edges: forces along the rays (each a point and a unit
// direction, `normal`) can resist every planar wrench, their wrenches positively spanning it (for
// cones whose half-angles differ, as where a contact's cone is narrowed).
bool RaysResistEveryWrench(const std::vector<Contact>& rays);

// The success test of a part at rest under the squeeze: force closure at μ·(1 + friction_tolerance).
// At rest with two contacts the contact forces lie along the segment between them, so rest puts that
// segment inside or on both cones; on a cone's edge (a limiting equilibrium, where a slip decayed) a
// disturbance slides the part further, to where it needs less friction: it is held. The tolerance lets
// the strict test count such a grasp (0: the strict test).
bool HeldAtRest(const std::vector<Contact>& contacts, double mu, double friction_tolerance);

// Ferrari–Canny ε (L1 version): the radius of the largest origin-centred ball inside the convex hull
// of the cone-edge wrenches, each edge with unit normal force (f = n ± μ·t), torque about `reference`
// divided by `torque_length` so that ε is unitless. 0 when the contacts are not in force closure.
double FerrariCannyEpsilon(const std::vector<Contact>& contacts, double mu, const Vec2& reference,
                           double torque_length);

// The smallest μ at which the contacts are in force closure; +infinity if no friction coefficient would
// do (e.g. all normals on one side). Exact (g / w) for flat parallel jaws, otherwise by bisection to a
// relative accuracy kFrictionNeededTolerance (friction_margin is printed to 6 digits at most). Contacts
// that close at kNoFrictionNeeded need none: 0, as the closed form says of flat jaws whose intervals
// overlap (the bisection would otherwise halve for forty steps towards a rounding-level value).
inline constexpr double kFrictionNeededTolerance = 1e-6;
inline constexpr double kNoFrictionNeeded = 1e-9;
double FrictionNeeded(const std::vector<Contact>& contacts);

// FrictionNeeded's search over any force-closure test `closes(μ)`, monotone in μ: bracketed by
// doubling or halving from 1, then bisected to kFrictionNeededTolerance; 0 where it closes at
// kNoFrictionNeeded, +infinity where it does not close at 1e12.
template <typename Closes>
double LeastClosingFriction(const Closes& closes) {
  double lo = 0.5, hi = 1;
  if (closes(hi)) {
    if (closes(kNoFrictionNeeded)) return 0;
    while (closes(lo)) {
      hi = lo, lo *= 0.5;
      if (lo < 1e-12) return hi;
    }
  } else {
    do {
      lo = hi, hi *= 2;
      if (hi > 1e12) return std::numeric_limits<double>::infinity();
    } while (!closes(hi));
  }
  while (hi - lo > kFrictionNeededTolerance * hi) {
    const double mid = 0.5 * (lo + hi);
    (closes(mid) ? hi : lo) = mid;
  }
  return hi;
}

// One contact between a jaw and the part: a point, or a segment where an edge lies flush on the jaw.
struct ContactRegion {
  Vec2 a{0, 0}, b{0, 0};  // end points (equal for a point contact)
  Vec2 normal{1, 0};      // unit, from the jaw into the part
};

// Flat parallel jaws: contact intervals [a1,b1] and [a2,b2] along the jaw face, jaw separation w.
// Gap g = max(0, a2 − b1, a1 − b2); force closure iff μ > 0 and g < μ·w.
bool ParallelJawForceClosure(double a1, double b1, double a2, double b2, double w, double mu);

// General two-contact test: some point of `c1` and some point of `c2` are joined by a segment that
// lies strictly inside both friction cones (half-angle atan μ).
bool TwoContactForceClosure(const ContactRegion& c1, const ContactRegion& c2, double mu);

}  // namespace pushgrasp
