// The simplified collision outline (simulation.collision_tolerance): SimplifyOutline's bound, the
// scene built on it, and a squeeze that still ends where the part's width says.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <tuple>
#include <vector>

#include "pushgrasp/evaluator/error.h"
#include "pushgrasp/evaluator/geometry.h"
#include "pushgrasp/evaluator/part.h"
#include "pushgrasp/evaluator/simulation_limits.h"
#include "pushgrasp/evaluator/simulator.h"
#include "test_parts.h"

namespace pushgrasp {
namespace {

using namespace pushgrasp::testing;
using ::testing::HasSubstr;

// A `width` x `height` rectangle whose corners are rounded by `radius`, `segments` edges per arc.
Polygon RoundedRectangle(double width, double height, double radius, int segments) {
  const Vec2 centres[4] = {{width - radius, radius}, {width - radius, height - radius}, {radius, height - radius}, {radius, radius}};
  Polygon p;
  for (int corner = 0; corner < 4; ++corner) {
    const double start = kPi / 2 * (corner - 1);  // the first corner's arc runs from -90° to 0°
    for (int k = 0; k <= segments; ++k) p.push_back(centres[corner] + radius * Direction(start + kPi / 2 * k / segments));
  }
  return p;
}

// Whether `sub` is `full`'s vertices in their order (a cyclic subsequence starting anywhere).
bool IsOrderedSubset(const Polygon& sub, const Polygon& full) {
  if (sub.empty()) return false;
  const auto start = std::find(full.begin(), full.end(), sub[0]);
  if (start == full.end()) return false;
  std::size_t i = static_cast<std::size_t>(start - full.begin()), found = 0;
  for (std::size_t step = 0; step < full.size() && found < sub.size(); ++step)
    if (full[(i + step) % full.size()] == sub[found]) ++found;
  return found == sub.size();
}

TEST(SimplifyOutline, ZeroToleranceKeepsEveryVertex) {
  const Polygon p = RoundedRectangle(100, 40, 8, 20);
  double deviation = -1;
  EXPECT_EQ(SimplifyOutline(p, 0, &deviation), p);
  EXPECT_EQ(deviation, 0);
  EXPECT_EQ(SimplifyOutline(p, -1), p);
}

// Points on a square's sides and bumps smaller than the tolerance go; the corners stay, in order.
TEST(SimplifyOutline, ASquareWithPointsOnItsSidesBecomesItsCorners) {
  const Vec2 corners[4] = {{0, 0}, {50, 0}, {50, 50}, {0, 50}};
  Polygon p;
  for (int side = 0; side < 4; ++side) {
    const Vec2 a = corners[side], b = corners[(side + 1) % 4], outward(b.y() - a.y(), a.x() - b.x());
    for (int k = 0; k < 10; ++k) p.push_back(a + (b - a) * k / 10.0 + (k % 2 == 1 ? 0.0005 : 0.0) * outward.normalized());
  }
  double deviation = 0;
  const Polygon simplified = SimplifyOutline(p, 0.01, &deviation);
  EXPECT_EQ(simplified, Polygon(std::begin(corners), std::end(corners)));
  EXPECT_NEAR(deviation, 0.0005, 1e-12);
  // Below the bumps' height the bumps cannot go: every vertex stays within the tolerance.
  const Polygon finer = SimplifyOutline(p, 0.0004);
  EXPECT_GT(finer.size(), 4u);
  for (const Vec2& v : p) EXPECT_LE(BoundaryDistance(finer, v), 0.0004);
}

// On a finely sampled circle every dropped vertex lies within the tolerance of the simplified outline,
// and the kept edges are as long as the bound allows within a factor of two: a chord spanning φ lies
// R·(1 − cos(φ/2)) inside the arc, and Douglas–Peucker splits a chain only where its chord is too far.
TEST(SimplifyOutline, ACircleKeepsChordsWithinTheTolerance) {
  const double radius = 50;
  Polygon circle;
  for (int k = 0; k < 720; ++k) circle.push_back(radius * Direction(2 * kPi * k / 720));
  for (const double tolerance : {0.001, 0.05, 0.5}) {
    SCOPED_TRACE("tolerance " + std::to_string(tolerance));
    double deviation = 0;
    const Polygon simplified = SimplifyOutline(circle, tolerance, &deviation);
    EXPECT_TRUE(IsOrderedSubset(simplified, circle));
    double farthest = 0;
    for (const Vec2& v : circle) farthest = std::max(farthest, BoundaryDistance(simplified, v));
    EXPECT_LE(deviation, tolerance);
    EXPECT_NEAR(farthest, deviation, 1e-9);  // on a circle the nearest edge is the replacing one
    const double widest_span = 2 * std::acos(1 - tolerance / radius);
    const double fewest = std::ceil(2 * kPi / std::min(widest_span, kPi));
    EXPECT_GE(static_cast<double>(simplified.size()), fewest);
    EXPECT_LE(static_cast<double>(simplified.size()), std::min(720.0, 2 * fewest + 2));
  }
}

// Box2D's polygon skin in the simulation's units (b2_polygonRadius: two linear slops of 0.005).
constexpr double kSkin = 0.01;

// A piece is shrunk by the skin where Box2D takes what is left, else kept whole (grown by the skin):
// a simplified outline's long thin pieces shrink to slivers with edges Box2D would weld.
TEST(SimulatorShape, ShrinksBySkinWhereBox2dTakesTheCore) {
  bool grown = true;
  const Polygon square = SimulatorShape(Polygon{{0, 0}, {1, 0}, {1, 1}, {0, 1}}, &grown);
  EXPECT_FALSE(grown);
  ASSERT_EQ(square.size(), 4u);
  for (const Vec2& v : square) {
    EXPECT_NEAR(std::min(v.x(), 1 - v.x()), kSkin, 1e-8);  // the skin is a float
    EXPECT_NEAR(std::min(v.y(), 1 - v.y()), kSkin, 1e-8);
  }
  // 2.4 skins thick at its base: the shrunk core is a sliver 0.002 tall, whose base Box2D would weld.
  const Polygon thin{{0, 0}, {4, 0}, {4, 2.4 * kSkin}};
  ASSERT_FALSE(ShrinkConvex(thin, kSkin).empty()) << "the test needs a core that exists";
  EXPECT_EQ(SimulatorShape(thin, &grown), thin);
  EXPECT_TRUE(grown);
  // Thinner than two skins: nothing is left to shrink to.
  const Polygon thinner{{0, 0}, {4, 0}, {4, 1.5 * kSkin}};
  EXPECT_EQ(SimulatorShape(thinner, &grown), thinner);
  EXPECT_TRUE(grown);
}

Scene SceneWithTolerance(const Part& part, double tolerance) {
  SimulationOptions options;
  options.collision_tolerance = tolerance;
  return Scene(part, StandardGripper(), options);
}

TEST(CollisionOutline, OutOfRangeTolerancesAreRefusedByName) {
  const Part part = MakePart("rounded", RoundedRectangle(100, 40, 8, 50));
  for (const double bad : {-1e-6, 0.0101, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}) {
    try {
      SceneWithTolerance(part, bad);
      ADD_FAILURE() << bad << " was accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), "simulation.collision_tolerance") << bad;
      EXPECT_THAT(e.what(), HasSubstr("must be a finite number in [0, 0.01]")) << bad;
    }
  }
}

// Where the outline has a feature thinner than twice the tolerance, the simplified outline could
// cross itself or lose its area: refused, not simulated.
TEST(CollisionOutline, AToleranceWiderThanAFeatureIsRefused) {
  // A 600 x 100 block with a slot 10 wide and 95 deep: its right wall bulges 4 into the block, its left
  // wall has a bump 12 into the slot, 2 short of the right wall.
  const Part slotted = MakePart("slotted", Polygon{{0, 0}, {600, 0}, {600, 100}, {60, 100}, {64, 50}, {60, 5}, {50, 5},
                                                   {50, 45}, {62, 50}, {50, 55}, {50, 100}, {0, 100}});
  EXPECT_NO_THROW(SceneWithTolerance(slotted, 0.0001));  // 0.06: every vertex stays
  // 0.009 (5.5): the bulge goes, the bump stays, and the straightened wall crosses it.
  const Polygon simplified = SimplifyOutline(slotted.outline, 0.009 * slotted.diameter);
  ASSERT_TRUE(FindSelfIntersection(simplified).has_value());
  // A sliver 0.5 thick at 0.01 (1.0): two vertices would be left.
  const Part sliver = MakePart("sliver", Polygon{{0, 0}, {100, 0}, {100, 0.5}, {0, 0.5}});
  for (const auto& [part, tolerance, says] : {std::tuple{slotted, 0.009, "crosses itself"}, std::tuple{sliver, 0.01, "fewer than 3"}}) {
    try {
      SceneWithTolerance(part, tolerance);
      ADD_FAILURE() << part.name << ": a tolerance wider than a feature was accepted";
    } catch (const InputError& e) {
      EXPECT_EQ(e.field(), "simulation.collision_tolerance");
      EXPECT_THAT(e.what(), HasSubstr("too coarse for this outline")) << e.what();
      EXPECT_THAT(e.what(), HasSubstr(says)) << e.what();
    }
  }
}

// The scene's pieces tile the simplified outline, which lies within the tolerance of the real one;
// the outline, hull and mass properties stay the part's own.
TEST(CollisionOutline, PiecesTileTheSimplifiedOutlineWithinTheTolerance) {
  const Part part = MakePart("rounded", RoundedRectangle(100, 40, 8, 200));
  const double tolerance = 0.0002;
  const Scene scene = SceneWithTolerance(part, tolerance);
  const Polygon& simplified = scene.collision_outline();
  EXPECT_TRUE(IsOrderedSubset(simplified, part.outline));
  EXPECT_LT(simplified.size(), part.outline.size() / 5);
  EXPECT_LT(scene.part().pieces.size(), part.pieces.size());
  double farthest = 0;
  for (const Vec2& v : part.outline) farthest = std::max(farthest, BoundaryDistance(simplified, v));
  EXPECT_LE(farthest, tolerance * part.diameter);
  EXPECT_LE(scene.collision_deviation(), tolerance * part.diameter);
  EXPECT_GE(scene.collision_deviation(), farthest - 1e-12);
  double area = 0;
  for (const Polygon& piece : scene.part().pieces) {
    EXPECT_LE(piece.size(), 8u);
    EXPECT_TRUE(IsConvex(piece));
    area += SignedArea(piece);
  }
  EXPECT_NEAR(area, SignedArea(simplified), 1e-9 * SignedArea(simplified));
  EXPECT_EQ(scene.part().outline, part.outline);
  EXPECT_EQ(scene.part().centroid, part.centroid);
  EXPECT_EQ(scene.part().mean_radius, part.mean_radius);
  // Off, the jaws touch the outline itself.
  const Scene exact(part, StandardGripper());
  EXPECT_EQ(exact.collision_outline(), part.outline);
  EXPECT_EQ(exact.part().pieces.size(), part.pieces.size());
  EXPECT_EQ(exact.collision_deviation(), 0);
}

// Squeezed across its long side, a rounded 100 x 40 rectangle is held flat between the jaws, 40 apart,
// whether the jaws touch its 804-vertex outline or the outline simplified within 2e-4 diameters.
TEST(CollisionOutline, ASqueezedRoundedRectangleIsHeldAtItsWidth) {
  const Part part = MakePart("rounded", RoundedRectangle(100, 40, 8, 200));
  const Scene exact(part, StandardGripper()), simplified = SceneWithTolerance(part, 0.0002);
  Simulator exact_sim(exact), simplified_sim(simplified);
  Grasp grasp;
  grasp.center = part.centroid;
  grasp.angle = kPi / 2;  // the closing axis across the long sides
  grasp.opening = 60;
  int held = 0;
  for (int k = 0; k < 6; ++k) {
    const PoseError error{0, 1.5 * (k % 3 - 1), Rad(4.0 * k - 10)};
    SimulationResult a, b;
    exact_sim.Run(grasp, error, &a);
    simplified_sim.Run(grasp, error, &b);
    SCOPED_TRACE("sample " + std::to_string(k));
    EXPECT_EQ(a.outcome, b.outcome);
    if (b.outcome != Outcome::kForceClosure) continue;
    ++held;
    EXPECT_NEAR(b.jaw_separation, 40, 0.005 * part.diameter);
    EXPECT_NEAR(b.jaw_separation, a.jaw_separation, 0.001 * part.diameter);
    const double theta = Deg(b.phases.back().part_pose.theta) - 90;  // flat: a long side on a jaw
    EXPECT_NEAR(theta - 180 * std::round(theta / 180), 0, 0.5);
  }
  EXPECT_GE(held, 5);
}

}  // namespace
}  // namespace pushgrasp
