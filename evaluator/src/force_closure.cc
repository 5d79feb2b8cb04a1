// Force closure in the planar wrench space, its Ferrari–Canny quality, and Nguyen's two-contact tests.
#include "pushgrasp/evaluator/force_closure.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace pushgrasp {
namespace {

using Wrench = Eigen::Vector3d;  // (fx, fy, τ / torque_length)

// Contacts with one normal on one line (an edge flush on a jaw face) add nothing between their two
// extreme points, since the wrenches are affine along the line: keep the extremes only, so that the
// hull below stays small.
std::vector<Contact> Extremes(const std::vector<Contact>& contacts, double tolerance) {
  // Each line's extremes in `out` itself, lo then hi (one allocation), then the his apart from
  // their los kept.
  std::vector<Contact> out;
  out.reserve(2 * contacts.size());
  for (const Contact& c : contacts) {
    const Vec2 t(-c.normal.y(), c.normal.x());
    auto same = [&](const Contact& lo) {
      return (lo.normal - c.normal).norm() <= 1e-9 && std::abs(c.normal.dot(lo.point - c.point)) <= tolerance;
    };
    std::size_t line = 0;
    while (line < out.size() && !same(out[line])) line += 2;
    if (line == out.size()) {
      out.push_back(c);
      out.push_back(c);
      continue;
    }
    Contact &lo = out[line], &hi = out[line + 1];
    if (t.dot(c.point) < t.dot(lo.point)) lo = c;
    if (t.dot(c.point) > t.dot(hi.point)) hi = c;
  }
  std::size_t kept = 0;
  for (std::size_t line = 0; line < out.size(); line += 2) {
    const Contact lo = out[line], hi = out[line + 1];
    out[kept++] = lo;
    if ((hi.point - lo.point).norm() > tolerance) out[kept++] = hi;
  }
  out.resize(kept);
  return out;
}

// Each contact's two friction-cone edges as wrenches, into `w` (its storage reused).
void EdgeWrenches(const std::vector<Contact>& contacts, double mu, const Vec2& reference, double torque_length,
                  std::vector<Wrench>* w) {
  w->resize(2 * contacts.size());
  Wrench* out = w->data();
  for (const Contact& c : contacts) {
    const Vec2 t(-c.normal.y(), c.normal.x());
    const Vec2 r = c.point - reference;
    for (const double side : {-1.0, 1.0}) {
      const Vec2 f = c.normal + side * mu * t;
      *out++ = Wrench(f.x(), f.y(), Cross(r, f) / torque_length);
    }
  }
}

// Distance from the origin to the boundary of the points' convex hull, 0 unless the origin is strictly
// inside. Every supporting plane through three of the points is a facet's plane; the hull has few
// points (two per contact), so the enumeration is cheap and has no degenerate cases to handle.
double OriginDepth(const std::vector<Wrench>& w) {
  double scale = 0;
  for (const Wrench& p : w) scale = std::max(scale, p.norm());
  if (!(scale > 0)) return 0;
  const double side_tolerance = 1e-12 * scale;
  double depth = std::numeric_limits<double>::infinity();
  bool facet = false;
  const std::size_t n = w.size();
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j)
      for (std::size_t k = j + 1; k < n; ++k) {
        Wrench normal = (w[j] - w[i]).cross(w[k] - w[i]);
        const double length = normal.norm();
        if (!(length > 1e-12 * scale * scale)) continue;  // collinear
        normal /= length;
        const double offset = normal.dot(w[i]);
        bool below = true, above = true;
        for (const Wrench& p : w) {
          const double s = normal.dot(p) - offset;
          below = below && s <= side_tolerance;
          above = above && s >= -side_tolerance;
          if (!below && !above) break;  // points on both sides: not a supporting plane
        }
        // A supporting plane with the hull on one side; its outward normal points away from the hull.
        if (below) depth = std::min(depth, offset), facet = true;
        if (above) depth = std::min(depth, -offset), facet = true;
      }
  return facet ? std::max(0.0, depth) : 0.0;
}

// What one OriginStrictlyInside learnt for the next, on points that moved a little (the bisection's
// next μ): the pair whose plane last had every point on one side, and the tetrahedron of points that
// last held the origin deep inside. They decide only what is tried first, never a verdict.
struct PlaneHints {
  std::size_t separating_i = 0, separating_j = 1;
  std::array<std::size_t, 4> tetrahedron{0, 0, 0, 0};
};

enum class Plane { kNone, kOneSide, kCrossed };

// The plane through the origin and points i and j: none (they are parallel), or with every point on
// one side (within `tolerance`), or with points beyond it on both sides.
Plane ThroughPair(const std::vector<Wrench>& w, std::size_t i, std::size_t j, double scale, double tolerance) {
  Wrench normal = w[i].cross(w[j]);
  const double length = normal.norm();
  if (!(length > 1e-12 * scale * scale)) return Plane::kNone;
  normal /= length;
  bool below = true, above = true;
  for (const Wrench& p : w) {
    const double s = normal.dot(p);
    below = below && s <= tolerance * scale;
    above = above && s >= -tolerance * scale;
    if (!below && !above) return Plane::kCrossed;
  }
  return Plane::kOneSide;
}

// The determinants of the tetrahedron's four faces (each face's three points), signed so that they are
// the origin's barycentric coordinates times six times the signed volume: the least in magnitude when
// all four have one sign (the origin is inside), otherwise 0. A face's determinant is the distance
// from the origin to its plane times twice its area.
double OriginInside(const std::vector<Wrench>& w, const std::array<std::size_t, 4>& q) {
  const Wrench &p0 = w[q[0]], &p1 = w[q[1]], &p2 = w[q[2]], &p3 = w[q[3]];
  const Wrench c01 = p0.cross(p1), c23 = p2.cross(p3);
  const double v0 = p1.dot(c23), v1 = -p0.dot(c23), v2 = c01.dot(p3), v3 = -c01.dot(p2);
  if (v0 > 0 && v1 > 0 && v2 > 0 && v3 > 0) return std::min({v0, v1, v2, v3});
  if (v0 < 0 && v1 < 0 && v2 < 0 && v3 < 0) return -std::max({v0, v1, v2, v3});
  return 0;
}

// Whether the origin lies strictly inside the points' convex hull, i.e. they positively span R³: no
// plane through the origin has every point on one side (within `tolerance`). Such a plane, if any,
// can be turned about the origin until it holds two independent points, so the planes through the
// origin and two of the points are the only ones to try: O(n³), where the depth above is O(n⁴) — the
// bisection in FrictionNeeded asks this twenty times per contact set. Points all in one plane through
// the origin (rank < 3) are caught by that plane.
//
// The answer is false if some pair's plane has every point on one side, and otherwise whether some
// pair's plane is defined: the order in which pairs are tried cannot change it, so the pair that
// separated last is tried first. A true answer needs every pair tried, unless four of the points hold
// a ball of radius D about the origin in their tetrahedron: then every plane through the origin has a
// point farther than D on either side, so with D well above tolerance·scale each pair's plane is
// crossed, rounding and all, and the answer is whether any pair's plane is defined. A face's area is
// at most 2·scale², so face determinants of 8·tolerance·scale³ or more (OriginInside) put D at
// 2·tolerance·scale or more: twice what is needed, where their rounding is ~1e-15·scale³ and that of a
// point's side of a plane ~1e-16·scale (the scale's bounds keep scale³ clear of overflow and
// underflow). Near the friction needed the origin leaves the hull through a face on the pair that
// separated last, so the tetrahedra on that pair are the ones searched, the deepest kept for the next.
bool OriginStrictlyInside(const std::vector<Wrench>& w, double tolerance, PlaneHints* hints) {
  double scale = 0;
  for (const Wrench& p : w) scale = std::max(scale, p.norm());
  if (!(scale > 0)) return false;
  const std::size_t n = w.size();
  auto any_plane = [&] {
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 1; j < n; ++j)
        if (ThroughPair(w, i, j, scale, tolerance) != Plane::kNone) return true;
    return false;
  };
  const bool certify = n >= 4 && scale >= 1e-50 && scale <= 1e50;
  const double deep = 8 * tolerance * scale * scale * scale;
  if (certify && OriginInside(w, hints->tetrahedron) >= deep) return any_plane();
  const std::size_t a = hints->separating_i, b = hints->separating_j;
  if (b < n && ThroughPair(w, a, b, scale, tolerance) == Plane::kOneSide) return false;
  if (certify) {
    double deepest = 0;
    for (std::size_t k = 0; k < n; ++k)
      for (std::size_t l = k + 1; l < n; ++l) {
        if (k == a || k == b || l == a || l == b) continue;
        const std::array<std::size_t, 4> q{a, b, k, l};
        if (const double d = OriginInside(w, q); d > deepest) deepest = d, hints->tetrahedron = q;
      }
    if (deepest >= deep) return any_plane();
  }
  bool tried = false;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) {
      const Plane plane = ThroughPair(w, i, j, scale, tolerance);
      if (plane == Plane::kNone) continue;
      tried = true;
      if (plane == Plane::kOneSide) {
        hints->separating_i = i, hints->separating_j = j;
        return false;
      }
    }
  return tried;
}

// The contacts as the force-closure test sees them, with their own centre and spread as reference and
// torque length (well conditioned; force closure depends on neither). Independent of μ, so computed
// once for any number of tests.
struct SelfScaled {
  std::vector<Contact> extremes;
  Vec2 center{0, 0};
  double spread = 1;

  explicit SelfScaled(const std::vector<Contact>& contacts) {
    for (const Contact& c : contacts) center += c.point;
    center /= static_cast<double>(contacts.size());
    spread = 0;
    for (const Contact& c : contacts) spread = std::max(spread, (c.point - center).norm());
    if (!(spread > 0)) spread = 1;
    extremes = Extremes(contacts, 1e-9 * spread);
  }
  // Points this close to a plane through the origin (relative to the largest wrench) lie on it: the
  // origin is then on the hull's boundary, not strictly inside.
  static constexpr double kStrictTolerance = 1e-10;
  bool Closes(double mu) const {
    EdgeWrenches(extremes, mu, center, spread, &wrenches);
    return OriginStrictlyInside(wrenches, kStrictTolerance, &hints);
  }

 private:
  mutable std::vector<Wrench> wrenches;  // Closes' (kept: the bisection asks it many times)
  mutable PlaneHints hints;              // what its last test learnt
};

}  // namespace

bool ForceClosure(const std::vector<Contact>& contacts, double mu) {
  if (!(mu > 0) || contacts.size() < 2) return false;
  return SelfScaled(contacts).Closes(mu);
}

bool RaysResistEveryWrench(const std::vector<Contact>& rays) {
  if (rays.size() < 3) return false;  // (two rays cannot resist a force across them)
  const SelfScaled scaled(rays);
  std::vector<Wrench> w;
  w.reserve(scaled.extremes.size());
  for (const Contact& c : scaled.extremes) w.emplace_back(c.normal.x(), c.normal.y(), Cross(c.point - scaled.center, c.normal) / scaled.spread);
  PlaneHints hints;
  return OriginStrictlyInside(w, SelfScaled::kStrictTolerance, &hints);
}

bool HeldAtRest(const std::vector<Contact>& contacts, double mu, double friction_tolerance) {
  return ForceClosure(contacts, mu * (1 + friction_tolerance));
}

double FerrariCannyEpsilon(const std::vector<Contact>& contacts, double mu, const Vec2& reference,
                           double torque_length) {
  if (!ForceClosure(contacts, mu)) return 0;
  double spread = 0;
  for (const Contact& c : contacts) spread = std::max(spread, (c.point - reference).norm());
  std::vector<Wrench> w;
  EdgeWrenches(Extremes(contacts, 1e-9 * std::max(spread, torque_length)), mu, reference, torque_length, &w);
  return OriginDepth(w);
}

namespace {

// The closed form for flat parallel jaws: every normal is ±n and the contacts of each sign lie on one
// line across n (a jaw face). Then force closure holds iff g < μ·w (ParallelJawForceClosure), so the
// friction needed is g / w. Returns NaN when the contacts are not of this kind.
double ParallelFrictionNeeded(const std::vector<Contact>& contacts, double spread) {
  const Vec2 n = contacts.front().normal, t(-n.y(), n.x());
  const double line_tolerance = 1e-9 * spread;
  double offset[2] = {NAN, NAN}, low[2] = {INFINITY, INFINITY}, high[2] = {-INFINITY, -INFINITY};
  for (const Contact& c : contacts) {
    const int side = (c.normal - n).norm() <= 1e-9 ? 0 : (c.normal + n).norm() <= 1e-9 ? 1 : -1;
    if (side < 0) return NAN;
    const double across = n.dot(c.point);
    if (std::isnan(offset[side])) offset[side] = across;
    if (std::abs(across - offset[side]) > line_tolerance) return NAN;
    low[side] = std::min(low[side], t.dot(c.point));
    high[side] = std::max(high[side], t.dot(c.point));
  }
  const double w = offset[1] - offset[0];  // face 0's normal points into the part, towards face 1
  if (std::isnan(w) || !(w > line_tolerance)) return std::numeric_limits<double>::infinity();
  return std::max({0.0, low[1] - high[0], low[0] - high[1]}) / w;
}

}  // namespace

double FrictionNeeded(const std::vector<Contact>& contacts) {
  if (contacts.size() < 2) return std::numeric_limits<double>::infinity();
  const SelfScaled scaled(contacts);
  if (const double closed = ParallelFrictionNeeded(contacts, scaled.spread); !std::isnan(closed)) return closed;
  // Force closure is monotone in μ: a wider cone's edges span the narrower one's.
  return LeastClosingFriction([&](double mu) { return scaled.Closes(mu); });
}

bool ParallelJawForceClosure(double a1, double b1, double a2, double b2, double w, double mu) {
  const double gap = std::max({0.0, a2 - b1, a1 - b2});
  return mu > 0 && gap < mu * w;
}

bool TwoContactForceClosure(const ContactRegion& c1, const ContactRegion& c2, double mu) {
  if (!(mu > 0)) return false;
  // Points p1 = c1.a + s·e1 and p2 = c2.a + t·e2 for (s, t) in the unit square. The segment p1→p2 must
  // lie strictly inside cone 1 and p2→p1 strictly inside cone 2: four inequalities, each linear in
  // (s, t): k0 + ks·s + kt·t > 0. Clip the square by their closed half-planes; strict feasibility holds
  // iff the clipped polygon's vertex average satisfies all four strictly.
  const double half_angle = std::atan(mu);
  const Vec2 d0 = c2.a - c1.a, e1 = c1.b - c1.a, e2 = c2.b - c2.a;
  struct Linear { double k0, ks, kt; };
  std::array<Linear, 4> constraints;
  int k = 0;
  auto add_cone = [&](const Vec2& normal, double sign) {  // sign·d inside the cone around `normal`
    const Vec2 lo = Rotate(normal, -half_angle), hi = Rotate(normal, half_angle);
    // Cross(lo, v) > 0 and Cross(v, hi) > 0 with v = sign·(d0 − s·e1 + t·e2).
    constraints[k++] = {sign * Cross(lo, d0), -sign * Cross(lo, e1), sign * Cross(lo, e2)};
    constraints[k++] = {-sign * Cross(hi, d0), sign * Cross(hi, e1), -sign * Cross(hi, e2)};
  };
  add_cone(c1.normal, 1.0);
  add_cone(c2.normal, -1.0);

  std::vector<Vec2> region{{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  for (const Linear& c : constraints) {
    std::vector<Vec2> next;
    for (size_t i = 0, n = region.size(); i < n; ++i) {
      const Vec2 &a = region[i], &b = region[(i + 1) % n];
      const double va = c.k0 + c.ks * a.x() + c.kt * a.y();
      const double vb = c.k0 + c.ks * b.x() + c.kt * b.y();
      if (va >= 0) next.push_back(a);
      if ((va > 0 && vb < 0) || (va < 0 && vb > 0)) next.push_back(a + (b - a) * (va / (va - vb)));
    }
    region.swap(next);
    if (region.empty()) return false;
  }
  Vec2 mean(0, 0);
  for (const Vec2& p : region) mean += p;
  mean /= static_cast<double>(region.size());
  return std::all_of(constraints.begin(), constraints.end(),
                     [&](const Linear& c) { return c.k0 + c.ks * mean.x() + c.kt * mean.y() > 0; });
}

}  // namespace pushgrasp
