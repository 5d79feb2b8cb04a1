// Issue 13: each phase ends on mechanics, not on slowness. Pushes started next to a watershed end on
// the theory edge, a squeeze that meets jaw 2 at a width maximum goes on to a minimum, a jaw's
// rounded tip on a tilted edge gets that edge's geometry, material behind a jaw's back face
// does not make the part `pushed_out`, a part sliding on a tip stops on its friction cone's edge, held,
// a tip pinch that still creeps when the close first stalls is followed to that edge, and a part at
// rest without closure ends `no_force_closure`.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "pushgrasp/evaluator/part.h"
#include "pushgrasp/evaluator/simulator.h"
#include "pushgrasp/scenario/config.h"
#include "test_parts.h"

namespace pushgrasp {
namespace {

using namespace pushgrasp::testing;

// Starts this far from a radius-function maximum (a vertex pointing at jaw 1): the old settle test
// stopped such pushes while the part was still turning away from the balance.
constexpr double kWatershedOffsetDeg = 0.5;

Polygon IrregularHexagon() { return {{0, 0}, {50, -8}, {85, 15}, {80, 55}, {30, 70}, {-10, 35}}; }

TEST(Fidelity, PushesStartedNextToAWatershedEndOnTheTheoryEdge) {
  const std::vector<NamedPolygon> parts = {{"rectangle", RectanglePolygon()},
                                           {"triangle", TrianglePolygon()},
                                           {"pentagon", PentagonPolygon()},
                                           {"hexagon", IrregularHexagon()}};
  int checked = 0;
  std::string failures;
  for (const auto& [name, vertices] : parts) {
    const Part part = MakePart(name, vertices);
    const Vec2 c = OwnCentroid(vertices);
    const double d = OwnDiameter(vertices);
    const Polygon& outline = vertices;  // clang 14 cannot capture a structured binding
    const CircleFunction r = [&](double psi) { return OwnRadius(outline, c, psi); };
    for (const double mu : {0.0, 0.5}) {
      const Scene scene(part, LongJawGripper(d, mu), TestSimulationOptions());
      Simulator sim(scene);
      for (const double maximum : LocalMaxima(r)) {
        for (const double side : {-1.0, 1.0}) {
          const double theta0 = ThetaFromPushPsi(maximum + side * Rad(kWatershedOffsetDeg));
          const double expected = TheoryPushTheta(vertices, c, theta0);
          SimulationResult result;
          sim.Run(CentredGrasp(part, 0, 20), PoseError{0, 0, theta0}, &result);
          ASSERT_FALSE(result.phases.empty()) << name << ": " << ToString(result.outcome);
          const PhaseRecord& push = result.phases[0];
          const double err = Deg(std::abs(AngleDiff(push.part_pose.theta, expected)));
          ++checked;
          if (err > 1.0 || push.jaw2_x - push.jaw1_x < 2 * d) {
            char line[200];
            std::snprintf(line, sizeof line, "  %s mu %.1f start %.2f°: expected %.2f°, got %.2f° (jaws %.2f D apart)\n",
                          name.c_str(), mu, Deg(std::remainder(theta0, 2 * kPi)),
                          Deg(std::remainder(expected, 2 * kPi)), Deg(std::remainder(push.part_pose.theta, 2 * kPi)),
                          (push.jaw2_x - push.jaw1_x) / d);
            failures += line;
          }
        }
      }
    }
  }
  std::printf("[ watershed ] %d pushes started %.1f° from a watershed\n", checked, kWatershedOffsetDeg);
  EXPECT_GE(checked, 40);
  EXPECT_TRUE(failures.empty()) << "pushes that stopped off the theory edge (or ran into jaw 2):\n" << failures;
}

// Frictionless jaws 1% wider than the rectangle's diagonal, the diagonal 0.5° off the closing axis:
// jaw 1 pushes a vertex (a balance it barely leaves) until the far vertex meets jaw 2, at a width
// maximum. The squeeze must go on to the width minimum theory reaches from there, not stop because
// the part turns slowly at first.
TEST(Fidelity, ASqueezeThatMeetsJaw2AtAWidthMaximumDoesNotStallThere) {
  const Polygon rect = RectanglePolygon();
  const Part part = MakePart("rectangle", rect);
  const double d = OwnDiameter(rect);
  Gripper g = LongJawGripper(d, 0.0);
  const Scene scene(part, g, TestSimulationOptions());
  Simulator sim(scene);
  const double diagonal = std::atan2(40, 100);
  for (const double side : {-1.0, 1.0}) {
    Grasp grasp = CentredGrasp(part, diagonal + side * Rad(0.5), 1.01);
    SimulationResult result;
    sim.Run(grasp, PoseError{}, &result);
    ASSERT_EQ(result.outcome, Outcome::kNoForceClosure) << ToString(result.outcome);
    ASSERT_EQ(result.phases.size(), 2u);
    const double theta0 = -grasp.angle;
    const double expected = TheorySqueezeTheta(rect, theta0);
    const double got = result.phases[1].part_pose.theta;
    EXPECT_LT(Deg(std::abs(AngleDiff(got, expected))), 1.0)
        << "side " << side << ": expected " << Deg(expected) << "°, got " << Deg(got) << "°";
    EXPECT_NEAR(result.jaw_separation, OwnWidth(rect, SqueezePsi(got)), 0.005 * d);
    EXPECT_LT(result.jaw_separation, 0.95 * d) << "still pinched across the diagonal";
  }
}

// A trapezoid whose left edge lies flush on jaw 1 and whose right edge slopes: the strip of the jaws
// begins 15 above the bottom, so jaw 2's lower tip meets the sloping edge. That contact must carry
// the edge's normal (neither jaw 2's face normal nor its end face's), lie on the part's outline and
// on the tip, and the grasp is force closure since the cone (38.7° at μ = 0.8) admits the 26.6° slope.
TEST(Fidelity, ATipContactOnATiltedEdgeGetsTheEdgesGeometry) {
  const Polygon trapezoid = {{0, 0}, {60, 0}, {30, 60}, {0, 60}};
  const Part part = MakePart("trapezoid", trapezoid);
  const Vec2 edge_normal = Vec2(60, 30).normalized();  // outward normal of the sloping edge
  for (const double step_scale : {1.0, 0.5}) {
    const Gripper g = StandardGripper(0.8);
    SimulationOptions options = TestSimulationOptions();
    options.step_scale = step_scale;
    const Scene scene(part, g, options);
    Grasp grasp;
    grasp.center = Vec2(30, 45);  // the jaws reach from y = 15 to y = 75 of the part
    grasp.angle = 0;
    grasp.opening = 100;
    SimulationResult result;
    Simulator sim(scene);
    sim.Run(grasp, PoseError{}, &result);
    ASSERT_EQ(result.outcome, Outcome::kForceClosure) << "step " << step_scale;
    ASSERT_EQ(result.phases.size(), 2u);
    const Pose2& pose = result.phases[1].part_pose;
    const Polygon placed = InGripperFrame(trapezoid, pose);
    const Vec2 expected_normal = -Rotate(edge_normal, pose.theta);  // from the jaw into the part
    int tips = 0;
    for (const Contact& c : result.contacts) {
      EXPECT_LT(BoundaryDistance(placed, c.point), 0.005 * part.diameter)
          << "jaw " << c.jaw << " contact at (" << c.point.x() << ", " << c.point.y() << ")";
      if (c.jaw != 2) continue;
      EXPECT_TRUE(c.tip) << "jaw 2 touches only with its tip";
      ++tips;
      EXPECT_LT(Deg(std::acos(std::clamp(c.normal.dot(expected_normal), -1.0, 1.0))), 0.5)
          << "step " << step_scale << ": normal (" << c.normal.x() << ", " << c.normal.y() << "), edge's ("
          << expected_normal.x() << ", " << expected_normal.y() << ")";
      // On the lower tip's circle: its centre is a tip radius inside both the face and the jaw's end.
      const Vec2 centre(result.phases[1].jaw2_x + g.tip_radius, -0.5 * g.jaw_length + g.tip_radius);
      EXPECT_NEAR((c.point - centre).norm(), g.tip_radius, 0.002 * part.diameter);
    }
    EXPECT_GE(tips, 1);
  }
}

// A U-shaped part grasped across its right arm, jaw 1 inside the cup: the left arm lies in the jaws'
// strip behind jaw 1's back face, never touched. It must not make the part `pushed_out`; the grasp
// ends as it does with the left arm cut away.
TEST(Fidelity, MaterialBehindJaw1IsNotPushedOut) {
  const Polygon cup = {{0, 0}, {70, 0}, {70, 80}, {55, 80}, {55, 15}, {15, 15}, {15, 80}, {0, 80}};
  const Polygon cut = {{15, 0}, {70, 0}, {70, 80}, {55, 80}, {55, 15}, {15, 15}};
  const Gripper g = StandardGripper(0.5);
  Grasp grasp;
  grasp.center = Vec2(62.5, 55);  // the jaws reach from y = 25 to y = 85
  grasp.angle = 0;
  grasp.opening = 30;
  SimulationResult results[2];
  for (int k = 0; k < 2; ++k) {
    const Part part = MakePart(k == 0 ? "cup" : "cut", k == 0 ? cup : cut);
    const Scene scene(part, g, TestSimulationOptions());
    Simulator sim(scene);
    for (const double dtheta : {0.0, Rad(2), Rad(-2)}) {
      SimulationResult r;
      sim.Run(grasp, PoseError{0, 0, dtheta}, &r);
      EXPECT_EQ(r.outcome, Outcome::kForceClosure) << part.name << " dtheta " << Deg(dtheta) << ": " << ToString(r.outcome);
      EXPECT_NEAR(r.jaw_separation, 15, 0.005 * part.diameter) << part.name;
      if (dtheta == 0) results[k] = r;
    }
  }
  ASSERT_EQ(results[0].phases.size(), 2u);
  ASSERT_EQ(results[1].phases.size(), 2u);
  EXPECT_NEAR(results[0].phases[1].part_pose.theta, results[1].phases[1].part_pose.theta, Rad(0.5));
}

// Why some grasps lose force closure as μ rises (docs/physics.md): the bundled L-shape pushed with
// its upright near jaw 1's lower tip. With little friction the part slides along the jaws into its
// flush alignment (a width minimum, foot on the jaws). With more, it slides on jaw 1's tip only until
// Coulomb's law stops it: at rest the tip's contact force, which lies along the line to jaw 2's
// contact, sits on the edge of its friction cone, atan μ from the normal. Force closure is then
// decided by a hair (limiting equilibrium), and the tilt at rest grows with μ.
TEST(Fidelity, SlidingOnATipStopsOnTheFrictionConesEdge) {
  const Polygon l_shape = {{0, 0}, {100, 0}, {100, 30}, {30, 30}, {30, 80}, {0, 80}};  // configs/parts/l_shape.yaml
  const Part part = MakePart("l_shape", l_shape);
  Grasp grasp;
  grasp.center = OwnCentroid(l_shape);
  grasp.angle = 0;
  grasp.opening = 160;
  const PoseError error{0, -44.69, Rad(17.76)};
  double last_tilt = 0;
  for (const double mu : {0.2, 0.5, 0.6}) {
    const Gripper g = StandardGripper(mu);
    const Scene scene(part, g, TestSimulationOptions());
    SimulationResult result;
    Simulator(scene).Run(grasp, error, &result);
    ASSERT_EQ(result.phases.size(), 2u) << "mu " << mu << ": " << ToString(result.outcome);
    const double tilt = Deg(std::remainder(result.phases[1].part_pose.theta, kPi / 2));
    if (mu < 0.3) {
      EXPECT_EQ(result.outcome, Outcome::kForceClosure) << "mu " << mu;
      EXPECT_LT(std::abs(tilt), 1.0) << "mu " << mu << ": the part should end flush";
      continue;
    }
    ASSERT_EQ(result.contacts.size(), 2u) << "mu " << mu;
    const Contact& tip = result.contacts[0].jaw == 1 ? result.contacts[0] : result.contacts[1];
    const Contact& other = result.contacts[0].jaw == 1 ? result.contacts[1] : result.contacts[0];
    EXPECT_TRUE(tip.tip) << "mu " << mu << ": jaw 1 should hold the part with its tip";
    const double off_normal = Deg(std::acos(std::clamp(tip.normal.dot((other.point - tip.point).normalized()), -1.0, 1.0)));
    EXPECT_NEAR(off_normal, Deg(std::atan(mu)), 0.1) << "mu " << mu << ": the tip's force should lie on its cone's edge";
    // A limiting equilibrium: it needs μ to within the default tolerance, and is held.
    const double needed = FrictionNeeded(result.contacts) / mu;
    EXPECT_GT(needed, 0.99) << "mu " << mu;
    EXPECT_LT(needed, 1 + SimulationOptions{}.friction_tolerance) << "mu " << mu;
    EXPECT_EQ(result.outcome, Outcome::kForceClosure) << "mu " << mu << ": a limiting equilibrium is held";
    EXPECT_GT(std::abs(tilt), last_tilt + 5) << "mu " << mu << ": more friction, less sliding, more tilt";
    last_tilt = std::abs(tilt);
  }
}

// Slowness is not rest (docs/physics.md, "When each phase ends"). Two samples whose close used to end
// at the first stall, still creeping, and so changed with window_scale: a kite (invented for
// bench/fidelity_bench.py) pinched tip against tip near the jaws' end, whose friction needed was still
// falling from 1.03·μ, and the bundled tape dispenser on three contacts that needed 1.05·μ. With two
// contacts, rest puts the segment between them inside or on both cones: the creep must be followed
// until the tip's force lies on its cone's edge, at the default windows as at 4x longer ones.
TEST(Fidelity, ATipPinchThatStillCreepsIsFollowedToItsConesEdge) {
  const Polygon kite = {{0, 0}, {70, -20}, {110, 10}, {60, 45}};
  const Gripper g = StandardGripper(0.5);
  Grasp grasp;
  grasp.center = OwnCentroid(kite);
  grasp.angle = Rad(30);
  grasp.opening = 160;
  const Scenario tape = LoadScenario(std::string(PUSHGRASP_SOURCE_DIR) + "/configs/default.yaml");
  double theta[2] = {0, 0};
  for (const double window_scale : {1.0, 4.0}) {
    SimulationOptions options = TestSimulationOptions();
    options.window_scale = window_scale;
    SimulationResult result;
    Simulator(Scene(MakePart("kite", kite), g, options)).Run(grasp, PoseError{0, -44.987, Rad(-41.461)}, &result);
    ASSERT_EQ(result.outcome, Outcome::kForceClosure) << "kite, window_scale " << window_scale;
    ASSERT_EQ(result.contacts.size(), 2u) << "window_scale " << window_scale;
    EXPECT_TRUE(result.contacts[0].tip && result.contacts[1].tip) << "pinched tip against tip";
    const double needed = FrictionNeeded(result.contacts) / g.friction;
    EXPECT_GT(needed, 1 - options.friction_tolerance) << "window_scale " << window_scale << ": on the cone's edge";
    EXPECT_LT(needed, 1 + options.friction_tolerance) << "window_scale " << window_scale;
    theta[window_scale > 1] = result.phases.back().part_pose.theta;

    SimulationResult tape_result;
    Simulator(Scene(tape.part, tape.gripper, options))
        .Run(tape.grasp, PoseError{0, -41.525, Rad(21.924)}, &tape_result);
    EXPECT_EQ(tape_result.outcome, Outcome::kForceClosure) << "tape dispenser, window_scale " << window_scale;
    EXPECT_LT(FrictionNeeded(tape_result.contacts), tape.gripper.friction * (1 + options.friction_tolerance))
        << "window_scale " << window_scale;
  }
  EXPECT_LT(Deg(std::abs(AngleDiff(theta[0], theta[1]))), 0.2) << "the same rest at either window";
}

// A part at rest that the cone test fails still ends `no_force_closure`, as soon as its friction
// needed stops falling, not `not_settled`: the bundled L-shape squeezed between frictionless jaws
// descends the width function to its minimum, its 100 mm length flush between the faces (theory:
// frictionless jaws stop only there), and rests. Theory's verdict: with μ = 0 every contact force is
// along the closing axis, so nothing resists a push along the faces: no force closure, however
// exactly flush the edges lie (with any μ > 0 a perfectly flush pair would hold).
TEST(Fidelity, APartAtRestWithoutClosureEndsNoForceClosure) {
  const Scenario l_shape = LoadScenario(std::string(PUSHGRASP_SOURCE_DIR) + "/configs/l_shape.yaml");
  Gripper g = l_shape.gripper;
  g.friction = 0;
  const Scene scene(l_shape.part, g, TestSimulationOptions());
  SimulationResult result;
  Simulator(scene).Run(l_shape.grasp, PoseError{0, 14.117, Rad(8.489)}, &result);
  ASSERT_EQ(result.outcome, Outcome::kNoForceClosure) << ToString(result.outcome);
  EXPECT_LT(result.steps, 1000) << "the close should end soon after it stalls";
  EXPECT_LT(Deg(std::abs(std::remainder(result.phases.back().part_pose.theta, kPi))), 0.1) << "flush";
  EXPECT_NEAR(result.jaw_separation, 100, 0.005 * l_shape.part.diameter) << "at the width minimum";
}

}  // namespace
}  // namespace pushgrasp
