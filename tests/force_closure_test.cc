// Force closure: the wrench-space test over all contacts against Nguyen's closed forms and an
// independent support-function check; Ferrari–Canny ε against a hand-computed case; the friction a
// contact set needs. Nguyen's tests: flat parallel jaws exactly at g = μ·w, and jaw-corner contacts.
#include "pushgrasp/evaluator/force_closure.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <vector>

#include "test_parts.h"

namespace pushgrasp {
namespace {

using namespace pushgrasp::testing;

TEST(ParallelJawForceClosure, BoundaryIsExactlyGapEqualsMuTimesSeparation) {
  for (double mu : {0.1, 0.3, 0.5, 0.8, 1.7}) {
    for (double w : {0.02, 8.0, 180.0}) {
      const double limit = mu * w;
      const double a1 = 0.25 * w, b1 = 0.5 * w;  // jaw 1's contact interval
      // Jaw 2's interval above jaw 1's (gap a2 − b1) and below it (gap a1 − b2).
      // (Equality itself is tested with dyadic numbers below: b1 + g − b1 need not be g exactly.)
      for (double factor : {1 - 1e-9, 1 + 1e-9}) {
        const double g = limit * factor;
        const bool expected = factor < 1;
        EXPECT_EQ(ParallelJawForceClosure(a1, b1, b1 + g, b1 + g + 0.1 * w, w, mu), expected)
            << "mu " << mu << " w " << w << " gap factor " << factor << " (above)";
        EXPECT_EQ(ParallelJawForceClosure(a1, b1, a1 - g - 0.1 * w, a1 - g, w, mu), expected)
            << "mu " << mu << " w " << w << " gap factor " << factor << " (below)";
      }
    }
  }
}

TEST(ParallelJawForceClosure, ExactEqualityIsRejected) {
  // Dyadic numbers: g = μ·w holds exactly in floating point.
  EXPECT_FALSE(ParallelJawForceClosure(0, 1, 5, 6, 8, 0.5));   // g = 4 = 0.5·8
  EXPECT_FALSE(ParallelJawForceClosure(5, 6, 0, 1, 8, 0.5));   // g = 4 the other way
  EXPECT_TRUE(ParallelJawForceClosure(0, 1, 4.9990234375, 6, 8, 0.5));
}

TEST(ParallelJawForceClosure, OverlappingIntervalsNeedOnlyFriction) {
  for (double mu : {1e-6, 0.1, 0.5}) {
    EXPECT_TRUE(ParallelJawForceClosure(0, 10, 5, 15, 50, mu)) << mu;     // overlap
    EXPECT_TRUE(ParallelJawForceClosure(0, 10, 2, 3, 50, mu)) << mu;      // nested
    EXPECT_TRUE(ParallelJawForceClosure(3, 3, 3, 3, 50, mu)) << mu;       // same point
    EXPECT_TRUE(ParallelJawForceClosure(0, 10, 10, 20, 50, mu)) << mu;    // touching, g = 0
  }
}

TEST(ParallelJawForceClosure, FrictionlessNeverCloses) {
  EXPECT_FALSE(ParallelJawForceClosure(0, 10, 5, 15, 50, 0));
  EXPECT_FALSE(ParallelJawForceClosure(3, 3, 3, 3, 50, 0));
  EXPECT_FALSE(ParallelJawForceClosure(-100, 100, -100, 100, 1, 0));
}

TEST(ParallelJawForceClosure, AgreesWithTheGeneralConeTestForFlatJaws) {
  // Jaw 1's face at x = 0 (normal +x), jaw 2's at x = w (normal −x), intervals along y.
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> pos(-30, 30), len(0, 10), muu(0, 1.2), ww(5, 100);
  int accepted = 0, rejected = 0;
  for (int i = 0; i < 2000; ++i) {
    const double a1 = pos(rng), b1 = a1 + len(rng) * (i % 3 == 0 ? 0 : 1);
    const double a2 = pos(rng), b2 = a2 + len(rng) * (i % 5 == 0 ? 0 : 1);
    const double w = ww(rng), mu = muu(rng);
    const double g = std::max({0.0, a2 - b1, a1 - b2});
    if (std::abs(g - mu * w) < 1e-6 * w) continue;  // leave the boundary to the exact test
    ContactRegion c1{Vec2(0, a1), Vec2(0, b1), Vec2(1, 0)};
    ContactRegion c2{Vec2(w, a2), Vec2(w, b2), Vec2(-1, 0)};
    const bool flat = ParallelJawForceClosure(a1, b1, a2, b2, w, mu);
    EXPECT_EQ(flat, mu > 0 && g < mu * w) << "i " << i;
    EXPECT_EQ(TwoContactForceClosure(c1, c2, mu), flat)
        << "i " << i << " g " << g << " mu*w " << mu * w;
    (flat ? accepted : rejected)++;
  }
  EXPECT_GT(accepted, 200);
  EXPECT_GT(rejected, 200);
}

// Jaw 1's corner touches a part edge tilted by `tilt`: the contact normal is the edge's normal, not
// the jaw's. With μ = 0.3 the friction cone's half-angle is 16.7°.
TEST(TwoContactForceClosure, JawCornerUsesThePartsEdgeNormal) {
  const double mu = 0.3;
  const Vec2 jaw_normal(1, 0);
  const Vec2 tilted = Direction(Rad(25));

  // (a) Points level with each other: the segment is along x. Inside the jaw-normal cones, but 25°
  // off the tilted edge normal at jaw 1's corner: no force closure.
  {
    const ContactRegion c2{Vec2(10, 0), Vec2(10, 0), Vec2(-1, 0)};
    EXPECT_TRUE(TwoContactForceClosure({Vec2(0, 0), Vec2(0, 0), jaw_normal}, c2, mu));
    EXPECT_FALSE(TwoContactForceClosure({Vec2(0, 0), Vec2(0, 0), tilted}, c2, mu));
  }
  // (b) Both jaws' corners on two parallel part edges (a parallelogram held at its corners): the
  // segment runs along the edges' normal, at 25° to the jaws. Force closure with the edge normals;
  // with the jaws' normals the 25° would exceed the cones.
  {
    const Vec2 p1(0, 0), p2(10, 10 * std::tan(Rad(25)));
    EXPECT_TRUE(TwoContactForceClosure({p1, p1, tilted}, {p2, p2, -tilted}, mu));
    EXPECT_FALSE(TwoContactForceClosure({p1, p1, jaw_normal}, {p2, p2, -jaw_normal}, mu));
  }
  // (c) A corner on jaw 1 and a flat contact interval on jaw 2: some point of the interval must be
  // within both cones; the feasible band is y in [10·tan(25° − 16.7°), 10·tan(16.7°)] = [1.46, 3.0].
  {
    const ContactRegion corner{Vec2(0, 0), Vec2(0, 0), tilted};
    EXPECT_TRUE(TwoContactForceClosure(corner, {Vec2(10, 2), Vec2(10, 6), Vec2(-1, 0)}, mu));
    EXPECT_TRUE(TwoContactForceClosure(corner, {Vec2(10, -5), Vec2(10, 1.6), Vec2(-1, 0)}, mu));
    EXPECT_FALSE(TwoContactForceClosure(corner, {Vec2(10, -5), Vec2(10, 1.3), Vec2(-1, 0)}, mu));
    EXPECT_FALSE(TwoContactForceClosure(corner, {Vec2(10, 3.2), Vec2(10, 6), Vec2(-1, 0)}, mu));
    // ... while with the jaw's own normal, [-5, 1.3] would have been fine.
    EXPECT_TRUE(TwoContactForceClosure({Vec2(0, 0), Vec2(0, 0), jaw_normal},
                                       {Vec2(10, -5), Vec2(10, 1.3), Vec2(-1, 0)}, mu));
  }
  // (d) The cone test is strict and symmetric in the two contacts.
  {
    const ContactRegion a{Vec2(0, 0), Vec2(0, 0), tilted};
    const ContactRegion b{Vec2(10, 2), Vec2(10, 6), Vec2(-1, 0)};
    EXPECT_EQ(TwoContactForceClosure(a, b, mu), TwoContactForceClosure(b, a, mu));
    EXPECT_FALSE(TwoContactForceClosure(a, b, 0.0));
    EXPECT_FALSE(TwoContactForceClosure({Vec2(0, 0), Vec2(0, 0), jaw_normal},
                                        {Vec2(10, 0), Vec2(10, 0), -jaw_normal}, 0.0));
  }
}

TEST(TwoContactForceClosure, ConeBoundaryAtTheFrictionAngle) {
  // Two point contacts with opposite normals along x; the segment between them tilted by `a`.
  // Force closure iff a < atan(μ).
  for (double mu : {0.2, 0.5, 1.0}) {
    const double limit = std::atan(mu);
    for (double a : {limit - 1e-6, limit + 1e-6}) {
      const Vec2 p2 = 10 * Direction(a);
      EXPECT_EQ(TwoContactForceClosure({Vec2(0, 0), Vec2(0, 0), Vec2(1, 0)},
                                       {p2, p2, Vec2(-1, 0)}, mu),
                a < limit)
          << "mu " << mu << " angle " << Deg(a);
    }
  }
}


// Contacts of a flat interval [a, b] at x on a jaw face with the given normal: its two end points.
std::vector<Contact> Interval(int jaw, double x, double a, double b, const Vec2& normal) {
  if (a == b) return {{jaw, Vec2(x, a), normal}};
  return {{jaw, Vec2(x, a), normal}, {jaw, Vec2(x, b), normal}};
}

std::vector<Contact> Joined(std::vector<Contact> a, const std::vector<Contact>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

std::vector<Eigen::Vector3d> Wrenches(const std::vector<Contact>& contacts, double mu, const Vec2& reference,
                                      double length) {
  std::vector<Eigen::Vector3d> w;
  for (const Contact& c : contacts)
    for (double side : {-1.0, 1.0}) {
      const Vec2 f = c.normal + side * mu * Vec2(-c.normal.y(), c.normal.x());
      w.emplace_back(f.x(), f.y(), Cross(c.point - reference, f) / length);
    }
  return w;
}

// Independent check of force closure through the dual cone: the edge wrenches positively span R³ iff
// they have rank 3 and no direction u ≠ 0 has u·w ≤ 0 for all of them; such a u, if any, includes an
// extreme ray of that cone, which lies on two of the planes u·w_i = 0: u = ±(w_i × w_j).
bool DualConeClosure(const std::vector<Contact>& contacts, double mu) {
  if (!(mu > 0)) return false;
  const std::vector<Eigen::Vector3d> w = Wrenches(contacts, mu, contacts[0].point, 10);
  Eigen::MatrixXd m(w.size(), 3);
  for (std::size_t i = 0; i < w.size(); ++i) m.row(static_cast<Eigen::Index>(i)) = w[i].transpose();
  Eigen::FullPivLU<Eigen::MatrixXd> lu(m);
  lu.setThreshold(1e-9);
  if (lu.rank() < 3) return false;
  for (std::size_t i = 0; i < w.size(); ++i)
    for (std::size_t j = i + 1; j < w.size(); ++j) {
      const Eigen::Vector3d u = w[i].cross(w[j]);
      if (u.norm() < 1e-12) continue;
      for (double sign : {-1.0, 1.0})
        if (std::all_of(w.begin(), w.end(), [&](const auto& p) { return sign * u.dot(p) <= 1e-9 * u.norm(); }))
          return false;
    }
  return true;
}

// Not within 0.1% of the friction at which the verdict flips (where both checks are rounding-bound).
bool ClearOfTheBoundary(const std::vector<Contact>& contacts, double mu) {
  return DualConeClosure(contacts, mu * 0.999) == DualConeClosure(contacts, mu * 1.001);
}

// The smallest support of the wrench hull over many directions (Fibonacci sphere): an upper bound on ε
// that converges to it.
double MinSupport(const std::vector<Contact>& contacts, double mu, const Vec2& reference, double length) {
  const std::vector<Eigen::Vector3d> w = Wrenches(contacts, mu, reference, length);
  double lowest = std::numeric_limits<double>::infinity();
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const double z = 1 - (2 * i + 1.0) / n, r = std::sqrt(1 - z * z), phi = i * 2.399963229728653;
    const Eigen::Vector3d u(r * std::cos(phi), r * std::sin(phi), z);
    double support = -std::numeric_limits<double>::infinity();
    for (const auto& p : w) support = std::max(support, u.dot(p));
    lowest = std::min(lowest, support);
  }
  return lowest;
}

TEST(ForceClosure, AgreesWithNguyenForFlatParallelJaws) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> pos(-30, 30), len(0, 10), muu(0, 1.2), ww(5, 100);
  int accepted = 0, rejected = 0;
  for (int i = 0; i < 2000; ++i) {
    const double a1 = pos(rng), b1 = a1 + len(rng) * (i % 3 == 0 ? 0 : 1);
    const double a2 = pos(rng), b2 = a2 + len(rng) * (i % 5 == 0 ? 0 : 1);
    const double w = ww(rng), mu = muu(rng);
    const double g = std::max({0.0, a2 - b1, a1 - b2});
    if (std::abs(g - mu * w) < 1e-6 * w) continue;
    const bool nguyen = ParallelJawForceClosure(a1, b1, a2, b2, w, mu);
    EXPECT_EQ(ForceClosure(Joined(Interval(1, 0, a1, b1, {1, 0}), Interval(2, w, a2, b2, {-1, 0})), mu), nguyen)
        << "i " << i << " g " << g << " mu*w " << mu * w;
    (nguyen ? accepted : rejected)++;
  }
  EXPECT_GT(accepted, 200);
  EXPECT_GT(rejected, 200);
}

TEST(ForceClosure, AgreesWithTheTwoContactConeTestAtTiltedCorners) {
  // A corner contact with a tilted normal against a flat interval: the cases of
  // JawCornerUsesThePartsEdgeNormal, and random ones.
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> angle(-0.6, 0.6), pos(-8, 8), len(0, 6), muu(0.05, 1.0);
  int agree = 0;
  for (int i = 0; i < 2000; ++i) {
    const Vec2 n1 = Direction(angle(rng));
    const Vec2 p1(0, pos(rng));
    const double a2 = pos(rng), b2 = a2 + len(rng), mu = muu(rng);
    const ContactRegion r1{p1, p1, n1}, r2{Vec2(10, a2), Vec2(10, b2), Vec2(-1, 0)};
    const std::vector<Contact> contacts = Joined({{1, p1, n1}}, Interval(2, 10, a2, b2, {-1, 0}));
    if (!ClearOfTheBoundary(contacts, mu)) continue;
    const bool expected = TwoContactForceClosure(r1, r2, mu);
    EXPECT_EQ(ForceClosure(contacts, mu), expected) << "i " << i;
    EXPECT_EQ(DualConeClosure(contacts, mu), expected) << "i " << i;
    ++agree;
  }
  EXPECT_GT(agree, 1500);
}

TEST(ForceClosure, ThreeContactsCanCloseWhereNoPairDoes) {
  // Jaw 1's face at x = 0 touches at y = 0; jaw 2 touches at (10, 3) with its face and at (10, -3)
  // with its tip on a shoulder of the part whose edge normal is 30 degrees off the jaw's. With μ = 0.2
  // (cone half-angle 11.3 degrees) no pair is in force closure (jaw 1 to either: 16.7 and 46.7 degrees
  // off; the two on jaw 2 face 30 degrees apart along a segment at 90 degrees to them), but the three
  // together are: the face contact's torque about jaw 1's contact balances the tip's.
  const double mu = 0.2;
  const Contact a{1, Vec2(0, 0), Vec2(1, 0)};
  const Contact b{2, Vec2(10, 3), Vec2(-1, 0)};
  const Contact c{2, Vec2(10, -3), Direction(Rad(210)), true};
  auto region = [](const Contact& k) { return ContactRegion{k.point, k.point, k.normal}; };
  EXPECT_FALSE(TwoContactForceClosure(region(a), region(b), mu));
  EXPECT_FALSE(TwoContactForceClosure(region(a), region(c), mu));
  EXPECT_FALSE(ForceClosure({a, b}, mu));
  EXPECT_FALSE(ForceClosure({a, c}, mu));
  EXPECT_FALSE(TwoContactForceClosure(region(b), region(c), mu));
  EXPECT_FALSE(ForceClosure({b, c}, mu));
  EXPECT_TRUE(ForceClosure({a, b, c}, mu));
  EXPECT_TRUE(DualConeClosure({a, b, c}, mu));
  // Random contact sets: the hull test agrees with the dual-cone check away from the boundary.
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> u(-1, 1), muu(0.05, 0.8);
  std::uniform_int_distribution<int> count(2, 5);
  int closed = 0, open = 0;
  for (int i = 0; i < 400; ++i) {
    std::vector<Contact> contacts;
    for (int k = count(rng); k > 0; --k) contacts.push_back({1, Vec2(5 * u(rng), 5 * u(rng)), Direction(3.2 * u(rng))});
    const double mu_i = muu(rng);
    if (!ClearOfTheBoundary(contacts, mu_i)) continue;
    const bool expected = DualConeClosure(contacts, mu_i);
    EXPECT_EQ(ForceClosure(contacts, mu_i), expected) << "i " << i;
    // The same cones given as their edges (the close's test, whose cones may differ).
    std::vector<Contact> rays;
    for (const Contact& c : contacts)
      for (const double side : {-1.0, 1.0}) rays.push_back({c.jaw, c.point, Rotate(c.normal, side * std::atan(mu_i))});
    EXPECT_EQ(RaysResistEveryWrench(rays), expected) << "i " << i;
    (expected ? closed : open)++;
  }
  EXPECT_GT(closed, 20);
  EXPECT_GT(open, 20);
}

TEST(ForceClosure, NeedsFrictionAndTwoContacts) {
  const std::vector<Contact> pinch = Joined(Interval(1, 0, -5, 5, {1, 0}), Interval(2, 20, -5, 5, {-1, 0}));
  EXPECT_TRUE(ForceClosure(pinch, 0.01));
  EXPECT_FALSE(ForceClosure(pinch, 0));
  EXPECT_FALSE(ForceClosure(pinch, -0.5));
  EXPECT_FALSE(ForceClosure(Interval(1, 0, -5, 5, {1, 0}), 1.0));  // one jaw only
  EXPECT_FALSE(ForceClosure({}, 1.0));
}

// Two contacts whose segment lies at atan(factor·μ) from contact 1's normal (a jaw tip) and along
// contact 2's normal (a face), turned by `turn` in the plane.
std::vector<Contact> TipAndFace(double mu, double factor, double turn) {
  const Vec2 p1(3, -2), d = Rotate(Vec2(1, 0), turn);
  return {{1, p1, Rotate(d, std::atan(factor * mu)), true}, {2, p1 + 40 * d, -d, false}};
}

TEST(HeldAtRest, CountsALimitingEquilibriumWithinTheToleranceOnly) {
  for (double mu : {0.2, 0.5, 0.8}) {
    for (double turn : {0.0, 0.7, -2.1}) {
      // Exactly on the cone's edge: Nguyen's strict test fails, the tolerance holds it.
      const std::vector<Contact> edge = TipAndFace(mu, 1, turn);
      EXPECT_FALSE(HeldAtRest(edge, mu, 0)) << "mu " << mu << " turn " << turn;
      EXPECT_EQ(HeldAtRest(edge, mu, 0), ForceClosure(edge, mu));
      EXPECT_TRUE(HeldAtRest(edge, mu, 0.01)) << "mu " << mu << " turn " << turn;
      // Its graded measures stay those of the true μ: no ε, no friction to spare.
      EXPECT_EQ(FerrariCannyEpsilon(edge, mu, Vec2(0, 0), 10), 0);
      EXPECT_NEAR(FrictionNeeded(edge) / mu, 1, 2 * kFrictionNeededTolerance);
      // 5% more friction needed than there is: not held at 1%, held once the tolerance covers it.
      const std::vector<Contact> outside = TipAndFace(mu, 1.05, turn);
      EXPECT_FALSE(HeldAtRest(outside, mu, 0.01)) << "mu " << mu << " turn " << turn;
      EXPECT_TRUE(HeldAtRest(outside, mu, 0.06)) << "mu " << mu << " turn " << turn;
      // Just inside: force closure at any tolerance.
      EXPECT_TRUE(HeldAtRest(TipAndFace(mu, 0.99, turn), mu, 0)) << "mu " << mu << " turn " << turn;
    }
  }
}

TEST(FerrariCannyEpsilon, AntipodalPointsByHand) {
  // Points (-1, 0) and (1, 0) with opposite normals, reference at the origin, torque length 1: the four
  // edge wrenches (1, ±μ, ∓μ) and (-1, ±μ, ±μ) form a tetrahedron whose faces all lie at μ/√(μ² + 2).
  for (double mu : {0.1, 0.5, 1.0, 2.0}) {
    const std::vector<Contact> c = {{1, Vec2(-1, 0), Vec2(1, 0)}, {2, Vec2(1, 0), Vec2(-1, 0)}};
    EXPECT_NEAR(FerrariCannyEpsilon(c, mu, Vec2(0, 0), 1), mu / std::sqrt(mu * mu + 2), 1e-12) << mu;
    const double e = FerrariCannyEpsilon(c, mu, Vec2(0, 0), 1);
    EXPECT_LE(e, MinSupport(c, mu, Vec2(0, 0), 1)) << mu;  // the sampled minimum bounds ε from above
    EXPECT_NEAR(e, MinSupport(c, mu, Vec2(0, 0), 1), 0.01) << mu;
  }
}

TEST(FerrariCannyEpsilon, ScaleInvariantAndZeroWithoutClosure) {
  const std::vector<Contact> mm = Joined(Interval(1, -30, -10, 12, {1, 0}), Interval(2, 30, -4, 20, {-1, 0}));
  std::vector<Contact> m = mm;
  for (Contact& c : m) c.point /= 1000;
  const double e_mm = FerrariCannyEpsilon(mm, 0.4, Vec2(1, 2), 25);
  EXPECT_GT(e_mm, 0.01);
  EXPECT_NEAR(FerrariCannyEpsilon(m, 0.4, Vec2(0.001, 0.002), 0.025), e_mm, 1e-12);
  EXPECT_NEAR(e_mm, MinSupport(mm, 0.4, Vec2(1, 2), 25), 0.02 * e_mm);
  // Jaw 2's interval far off jaw 1's: g = 40 > μ·w = 24.
  const std::vector<Contact> apart = Joined(Interval(1, -30, -10, 0, {1, 0}), Interval(2, 30, 40, 50, {-1, 0}));
  EXPECT_EQ(FerrariCannyEpsilon(apart, 0.4, Vec2(0, 0), 25), 0);
  EXPECT_EQ(FerrariCannyEpsilon(mm, 0, Vec2(0, 0), 25), 0);
}

TEST(FrictionNeeded, IsGapOverSeparationForParallelJaws) {
  // Nguyen: force closure iff g < μ·w, so the friction needed is g / w.
  for (double g : {0.0, 3.0, 12.5, 40.0}) {
    const double w = 50;
    const std::vector<Contact> c = Joined(Interval(1, 0, -10, 0, {1, 0}), Interval(2, w, g, g + 5, {-1, 0}));
    EXPECT_NEAR(FrictionNeeded(c), g / w, 1e-8) << g;
  }
  // All normals pointing one way: no friction suffices.
  EXPECT_EQ(FrictionNeeded(Interval(1, 0, -5, 5, {1, 0})), std::numeric_limits<double>::infinity());
}

// The algorithm FrictionNeeded used before its closed form: bisection of the wrench test to rel 1e-9.
double FrictionNeededByLongBisection(const std::vector<Contact>& contacts) {
  double hi = 1;
  while (!ForceClosure(contacts, hi)) {
    hi *= 2;
    if (hi > 1e12) return std::numeric_limits<double>::infinity();
  }
  double lo = 0;
  while (hi - lo > 1e-9 * hi && hi > 1e-12) {
    const double mid = 0.5 * (lo + hi);
    (mid > 0 && ForceClosure(contacts, mid) ? hi : lo) = mid;
  }
  return hi;
}

Contact Moved(Contact c, double angle, const Vec2& shift) {
  c.point = Rotate(c.point, angle) + shift;
  c.normal = Rotate(c.normal, angle);
  return c;
}

TEST(FrictionNeeded, ParallelJawsInAnyPoseAreGapOverSeparationAsTheWrenchTestFinds) {
  std::mt19937_64 rng(16);
  std::uniform_real_distribution<double> u(-1, 1), positive(0.05, 1);
  int gapped = 0;
  for (int i = 0; i < 200; ++i) {
    const double w = 60 * positive(rng), a1 = 20 * u(rng), a2 = 20 * u(rng);
    const double b1 = a1 + (i % 3 == 0 ? 0 : 10 * positive(rng)), b2 = a2 + (i % 4 == 0 ? 0 : 10 * positive(rng));
    const double g = std::max({0.0, a2 - b1, a1 - b2});
    gapped += g > 0;
    const double angle = 3.2 * u(rng);
    const Vec2 shift(100 * u(rng), 100 * u(rng));
    std::vector<Contact> c = Joined(Interval(1, 0, a1, b1, {1, 0}), Interval(2, w, a2, b2, {-1, 0}));
    for (Contact& k : c) k = Moved(k, angle, shift);
    const double needed = FrictionNeeded(c);
    EXPECT_NEAR(needed, g / w, 1e-12 * (1 + g / w)) << "i " << i;
    EXPECT_NEAR(needed, FrictionNeededByLongBisection(c), 1e-8 * needed + 1e-9) << "i " << i;
  }
  EXPECT_GT(gapped, 50);
}

TEST(FrictionNeeded, TwoPointContactsNeedTheConeAngleOfTheSegmentBetweenThem) {
  // Nguyen: the segment must lie strictly inside both cones, so μ must exceed the tangent of the larger
  // angle between a normal and the segment from its contact to the other.
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 200; ++i) {
    const Vec2 p1(10 * u(rng), 10 * u(rng)), p2(10 * u(rng), 10 * u(rng));
    const Vec2 d = (p2 - p1).normalized();
    const double t1 = 1.4 * u(rng), t2 = 1.4 * u(rng);
    const std::vector<Contact> c = {{1, p1, Rotate(d, t1), true}, {2, p2, Rotate(-d, t2), true}};
    const double angle = std::max(std::abs(t1), std::abs(t2));
    EXPECT_NEAR(FrictionNeeded(c), std::tan(angle), 2 * kFrictionNeededTolerance * std::tan(angle) + 1e-9) << "i " << i;
  }
}

TEST(FrictionNeeded, AgreesWithTheLongBisectionOnRandomContactSets) {
  // Tilted tip contacts next to flat intervals, and arbitrary sets: the bisection from a bracket.
  std::mt19937_64 rng(18);
  std::uniform_real_distribution<double> u(-1, 1);
  std::uniform_int_distribution<int> count(2, 4);
  int finite = 0, frictionless = 0;
  for (int i = 0; i < 300; ++i) {
    std::vector<Contact> c;
    if (i % 2 == 0) {
      const double w = 20 + 30 * std::abs(u(rng));
      c = Interval(1, 0, -10 * std::abs(u(rng)), 10 * std::abs(u(rng)), {1, 0});
      c.push_back({2, Vec2(w, 15 * u(rng)), Direction(std::numbers::pi + 0.8 * u(rng)), true});
    } else {
      for (int k = count(rng); k > 0; --k) c.push_back({1, Vec2(5 * u(rng), 5 * u(rng)), Direction(3.2 * u(rng))});
    }
    const double expected = FrictionNeededByLongBisection(c), needed = FrictionNeeded(c);
    if (std::isinf(expected)) {
      EXPECT_EQ(needed, expected) << "i " << i;
      continue;
    }
    ++finite;
    EXPECT_NEAR(needed, expected, 2 * kFrictionNeededTolerance * expected + 1e-9) << "i " << i;
    // 0 means closing at kNoFrictionNeeded already (four contacts can close without friction).
    EXPECT_TRUE(ForceClosure(c, std::max(needed, kNoFrictionNeeded) * (1 + 1e-9))) << "i " << i;
    if (needed == 0) ++frictionless;
  }
  EXPECT_GT(finite, 100);
  EXPECT_GT(frictionless, 0);  // the shortcut was exercised
}

// The force-closure test as first written, every pair's plane tried in turn where the library's stops
// as soon as its answer is certain: the same wrenches (about the contacts' own centre, over their
// spread) and tolerances (1e-10 of the largest wrench). For contacts with no two on one line of one
// normal, which it would merge.
bool ClosesByEveryPair(const std::vector<Contact>& contacts, double mu) {
  Vec2 center(0, 0);
  for (const Contact& c : contacts) center += c.point;
  center /= static_cast<double>(contacts.size());
  double spread = 0;
  for (const Contact& c : contacts) spread = std::max(spread, (c.point - center).norm());
  const std::vector<Eigen::Vector3d> w = Wrenches(contacts, mu, center, spread);
  double scale = 0;
  for (const auto& p : w) scale = std::max(scale, p.norm());
  bool tried = false;
  for (std::size_t i = 0; i < w.size(); ++i)
    for (std::size_t j = i + 1; j < w.size(); ++j) {
      Eigen::Vector3d normal = w[i].cross(w[j]);
      const double length = normal.norm();
      if (!(length > 1e-12 * scale * scale)) continue;
      normal /= length;
      tried = true;
      bool below = true, above = true;
      for (const auto& p : w) {
        below = below && normal.dot(p) <= 1e-10 * scale;
        above = above && normal.dot(p) >= -1e-10 * scale;
      }
      if (below || above) return false;
    }
  return tried;
}

// FrictionNeeded's bracket and bisection over that test.
double FrictionNeededByEveryPair(const std::vector<Contact>& contacts) {
  return LeastClosingFriction([&](double mu) { return ClosesByEveryPair(contacts, mu); });
}

TEST(FrictionNeeded, IsBitForBitTheBisectionOfTheTestOfEveryPair) {
  // The library's test keeps, from one μ of the bisection to the next, the pair whose plane separated
  // and four points that held the origin well inside, and answers from them where it can: the same
  // answers, so the same friction, to the last bit. Two to six tip contacts around a part, normals
  // roughly inwards; and each test near the friction found, where the answers turn.
  std::mt19937_64 rng(19);
  std::uniform_real_distribution<double> u(-1, 1);
  std::uniform_int_distribution<int> count(2, 6);
  int needing = 0;
  for (int i = 0; i < 400; ++i) {
    std::vector<Contact> c;
    for (int k = count(rng); k > 0; --k) {
      const double at = 3.2 * u(rng);
      c.push_back({1, 10 * Direction(at), Direction(at + std::numbers::pi + 1.2 * u(rng)), true});
    }
    const double needed = FrictionNeeded(c);
    EXPECT_EQ(needed, FrictionNeededByEveryPair(c)) << "i " << i;
    if (!std::isfinite(needed) || needed == 0) continue;
    ++needing;
    // Where the answer turns, to rounding, and from 1e-15 to 1e-7 either side of it.
    double lo = needed * (1 - kFrictionNeededTolerance), hi = needed;
    for (int k = 0; k < 60; ++k) (ClosesByEveryPair(c, 0.5 * (lo + hi)) ? hi : lo) = 0.5 * (lo + hi);
    for (double d = 1e-15; d < 1e-7; d *= 2)
      for (const double mu : {lo * (1 - d), hi * (1 + d)})
        EXPECT_EQ(ForceClosure(c, mu), ClosesByEveryPair(c, mu)) << "i " << i << " mu " << mu;
  }
  EXPECT_GT(needing, 200);
}

}  // namespace
}  // namespace pushgrasp
