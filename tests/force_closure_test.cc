// Nguyen's force-closure test: flat parallel jaws exactly at g = μ·w, and jaw-corner contacts.
#include "pushgrasp/evaluator/force_closure.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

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

}  // namespace
}  // namespace pushgrasp
