// The close's corner cases of issue 29 (docs/physics.md, "When each phase ends", "The verdict"), each
// from a start that reproduced it, held to the theory answer. They run on both engines
// (PUSHGRASP_TEST_ENGINE, tests/CMakeLists.txt): the event engine hands its push's end to Box2D's close.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <sstream>
#include <string>

#include "pushgrasp/evaluator/force_closure.h"
#include "pushgrasp/evaluator/grasp_measures.h"
#include "pushgrasp/evaluator/outcome.h"
#include "pushgrasp/evaluator/part.h"
#include "pushgrasp/evaluator/scenario.h"
#include "pushgrasp/evaluator/simulator.h"
#include "test_parts.h"

namespace pushgrasp {
namespace {

using namespace pushgrasp::testing;

std::string Describe(const SimulationResult& r) {
  std::ostringstream os;
  os << ToString(r.outcome) << " after " << r.steps << " steps";
  for (const PhaseRecord& p : r.phases)
    os << "; " << p.name << ": (" << p.part_pose.x << ", " << p.part_pose.y << ", " << Deg(p.part_pose.theta)
       << "°) jaws " << p.jaw1_x << " " << p.jaw2_x;
  for (const Contact& c : r.contacts)
    os << "\n  jaw " << c.jaw << (c.tip ? " tip" : " face") << " at (" << c.point.x() << ", " << c.point.y()
       << ") normal (" << c.normal.x() << ", " << c.normal.y() << ")";
  return os.str();
}

// 1. A frictionless bar flush on both jaws, overhanging both of their ends.
//
// Theory. With μ = 0 every contact force lies along its normal. The bar's two long edges lie flush on
// the parallel jaw faces, so every normal is ±x: the squeeze is in equilibrium when the two jaws' lines
// of force can be collinear, i.e. their contact intervals along the faces overlap, and here each spans
// the whole jaw (the bar overhangs both ends). So the close comes to rest: a width minimum, reached
// long before the step budget. Rest is not force closure: forces all along x resist no force along
// the faces (the bar slides out along them at the slightest push), whatever the squeeze. The theory
// answer is no_force_closure, settled. Before the fix this start ended not_settled: the edge rested
// on the jaws' tip circles, which the frictionless equilibrium test did not count as face contacts.
TEST(CornerCases, FrictionlessBarFlushOnBothJawsEndsAtRestWithoutForceClosure) {
  const Part bar = MakePart("thin_bar", {{0, 0}, {150, 0}, {150, 12}, {0, 12}});
  Gripper g = StandardGripper(0.0);
  g.tip_radius = 0;  // modelled as its least radius, three skins
  const Scene scene(bar, g, TestSimulationOptions());
  Grasp grasp;
  grasp.center = bar.centroid;
  grasp.angle = kPi / 2;
  grasp.opening = 60;
  // Found by evaluate at 15 mm / 20°, μ = 0 (sample 77 of seed 1): the push lays the bar flush on jaw 1.
  const SimulationResult r = RunOnce(scene, grasp, PoseError{0, -14.768367251647591, Rad(-3.9301512851129683)});
  EXPECT_EQ(r.outcome, Outcome::kNoForceClosure) << Describe(r);
  EXPECT_LT(r.steps, scene.options().max_steps / 10) << Describe(r);
  ASSERT_EQ(r.phases.size(), 2u) << Describe(r);
  // At rest flush: the bar's edges along the faces, the jaws its thickness apart.
  EXPECT_NEAR(std::abs(AngleDiff(r.phases[1].part_pose.theta, -kPi / 2)), 0, Rad(0.2)) << Describe(r);
  EXPECT_NEAR(r.jaw_separation, 12, 0.005 * bar.diameter) << Describe(r);
}


// The bundled default scenario (configs/default.yaml): the tape dispenser across its body.
struct DefaultScenario {
  Part part = MakePart("tape_dispenser", TapeDispenserPolygon());
  Gripper gripper = StandardGripper(0.5);
  Grasp grasp = [] {
    Grasp g;
    g.center = Vec2(75, 30);
    g.angle = 0;
    g.opening = 180;
    return g;
  }();
};

// 2. A creep that crosses the held bound is followed to the cone's edge.
//
// Theory. With two contacts the part at rest has its two contact forces equal, opposite and along the
// segment between them, so rest puts that segment inside or on both cones: the friction the grasp
// needs is at most μ, and a part whose need is still above μ is sliding. Coulomb sliding on a tip
// turns the part to where it needs less friction, so the need falls towards μ and the slip stops when
// it reaches μ (a limiting equilibrium) or the grasp is strictly inside the cones. Either way the part
// comes to rest needing at most μ: friction_margin = 1 − FrictionNeeded/μ ≥ 0. The verdict's tolerance
// (μ·1.01) is for the residual of that rest, not a place to stop: before the fix this start (the
// default scenario at 0.3·d / 30°, sample 621 of seed 1: jaw 1's tip against jaw 2's tip) ended at the
// first look past μ·1.01, still creeping, with margin −0.00998, 0.22° short of where
// window_scale 16 comes to rest.
TEST(CornerCases, ACreepPastTheHeldBoundIsFollowedToTheConesEdge) {
  const DefaultScenario d;
  const PoseError error{0, -39.800752395678195, Rad(22.987753198071232)};
  const Scene scene(d.part, d.gripper, TestSimulationOptions());
  SimulationResult r = RunOnce(scene, d.grasp, error);
  ASSERT_EQ(r.outcome, Outcome::kForceClosure) << Describe(r);
  const double margin = Get(MeasureGrasp(d.part, d.gripper, d.grasp, r), Measure::kFrictionMargin);
  EXPECT_GE(margin, 0) << Describe(r);
  // Where the converged close rests: 16× longer windows and 16× stricter tolerances.
  SimulationOptions fine = TestSimulationOptions();
  fine.window_scale = 16;
  const SimulationResult converged = RunOnce(Scene(d.part, d.gripper, fine), d.grasp, error);
  ASSERT_EQ(converged.outcome, Outcome::kForceClosure) << Describe(converged);
  EXPECT_NEAR(Deg(AngleDiff(r.phases.back().part_pose.theta, converged.phases.back().part_pose.theta)), 0, 0.05)
      << Describe(r) << "\nconverged: " << Describe(converged);
}

// Every success of the default scenario at 0.3·d / 30° has a friction margin ≥ 0 (theory as above).
// Before the fix, 4 of these 1,000 samples (seed 1) had margins −0.0099 to −0.0100.
TEST(CornerCases, EverySuccessHasANonNegativeFrictionMargin) {
  const DefaultScenario d;
  const Scene scene(d.part, d.gripper, TestSimulationOptions());
  Simulator sim(scene);
  std::mt19937_64 rng(29);
  std::normal_distribution<double> dy(0, 0.3 * d.part.diameter), dtheta(0, Rad(30));
  int successes = 0;
  for (int i = 0; i < 300; ++i) {
    const PoseError e{0, dy(rng), dtheta(rng)};
    SimulationResult r;
    if (sim.Run(d.grasp, e, &r) != Outcome::kForceClosure) continue;
    ++successes;
    const double margin = Get(MeasureGrasp(d.part, d.gripper, d.grasp, r), Measure::kFrictionMargin);
    EXPECT_GE(margin, 0) << "error (0, " << e.dy << ", " << Deg(e.dtheta) << "°): " << Describe(r);
  }
  EXPECT_GT(successes, 100);
}

// 3. A part's edge on a jaw's rounded tip is a tip contact, whatever fixture Box2D reports it from.
//
// Theory (geometry). The jaw's flat face has one normal, the face's; a normal tilted from it belongs
// to the rounded tip (radius r, centre c), at the arc's point c + r·n with that normal n. Box2D also
// reports the corner of the jaw's body polygon where the face meets the cut inside the tip's circle
// (touched through the solver's overlap) with the part edge's tilted normal, at the face's end
// where the arc begins; before the fix that contact was labelled "face". This start (the default
// scenario at 0.3·d / 30°, sample 57 of seed 1) rests jaw 1's lower tip on an edge tilted 16.4°.
TEST(CornerCases, AnEdgeOnAJawTipIsATipContactOnTheArc) {
  const DefaultScenario d;
  const Scene scene(d.part, d.gripper, TestSimulationOptions());
  const SimulationResult r = RunOnce(scene, d.grasp, PoseError{0, -21.965129060223674, Rad(-18.113534224253993)});
  ASSERT_EQ(r.outcome, Outcome::kForceClosure) << Describe(r);
  const double radius = d.gripper.tip_radius;  // 1 mm, above its least model (three skins)
  const double face_end = 0.5 * d.gripper.jaw_length - radius;
  const double tolerance = 0.005 * d.part.diameter;
  int tilted = 0;
  for (const Contact& c : r.contacts) {
    const double face_x = c.jaw == 1 ? r.phases.back().jaw1_x : r.phases.back().jaw2_x;
    const double inward = c.jaw == 1 ? 1.0 : -1.0;  // the face's normal's x, jaw into part
    const double tilt = std::atan2(std::abs(c.normal.y()), inward * c.normal.x());
    if (!c.tip) {
      // On the flat face: on its line, within its length, with (to a flush edge's tilt) its normal.
      EXPECT_LT(tilt, Rad(0.5)) << Describe(r);
      EXPECT_NEAR(c.point.x(), face_x, tolerance) << Describe(r);
      EXPECT_LE(std::abs(c.point.y()), face_end + 1e-9) << Describe(r);
      continue;
    }
    if (tilt < Rad(0.5) || tilt > Rad(89.5)) continue;  // a tip's crest or its end face
    ++tilted;
    // On the tip's circle.
    const Vec2 center(face_x - inward * radius, c.point.y() > 0 ? face_end : -face_end);
    EXPECT_NEAR((c.point - center).norm(), radius, tolerance) << Describe(r);
  }
  EXPECT_GT(tilted, 0) << "the start no longer puts an edge on a tip: " << Describe(r);
}

}  // namespace
}  // namespace pushgrasp
