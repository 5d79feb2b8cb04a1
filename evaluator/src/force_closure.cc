// Nguyen's force-closure test for two frictional contacts.
#include "pushgrasp/evaluator/force_closure.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace pushgrasp {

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
