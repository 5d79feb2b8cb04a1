// Tests of the lift check (lift.h, docs/physics.md "The lift") against its theory: the torsional
// friction of a uniform-pressure patch, the statics of the weight along the faces, the verdict on
// centred face grasps and on tip pinches, monotonicity in the mass and the grip force, the same
// answer in mm and in m, and the lift as the quality the ranking's arms reward.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "pushgrasp/evaluator/error.h"
#include "pushgrasp/evaluator/lift.h"
#include "pushgrasp/evaluator/quality.h"
#include "pushgrasp/planner/plan.h"
#include "pushgrasp/planner/simulator_arms.h"
#include "pushgrasp/scenario/config.h"
#include "tests/test_parts.h"

namespace pushgrasp {
namespace {

using testing::Rad;

// Mean distance from the centre of a uniform a × b rectangle, by the midpoint rule on a fine grid:
// independent of the closed form under test.
double NumericMeanRadius(double a, double b) {
  constexpr int kCells = 600;
  double sum = 0;
  for (int i = 0; i < kCells; ++i)
    for (int j = 0; j < kCells; ++j)
      sum += std::hypot(((i + 0.5) / kCells - 0.5) * a, ((j + 0.5) / kCells - 0.5) * b);
  return sum / (kCells * kCells);
}

TEST(LiftPatch, MeanRadiusOfARectangleIsItsIntegral) {
  // A square's is a·(√2 + ln(1 + √2))/6; a segment's a/4; a point's 0.
  EXPECT_NEAR(PatchMeanRadius(1, 1), (std::sqrt(2.0) + std::log(1 + std::sqrt(2.0))) / 6, 1e-12);
  EXPECT_DOUBLE_EQ(PatchMeanRadius(8, 0), 2);
  EXPECT_DOUBLE_EQ(PatchMeanRadius(0, 6), 1.5);
  EXPECT_EQ(PatchMeanRadius(0, 0), 0);
  for (const auto& [a, b] : std::vector<std::pair<double, double>>{{3, 1}, {10, 0.5}, {2, 7}})
    EXPECT_NEAR(PatchMeanRadius(a, b), NumericMeanRadius(a, b), 1e-5 * (a + b)) << a << " x " << b;
  // Symmetric in its sides, and scales with them.
  EXPECT_DOUBLE_EQ(PatchMeanRadius(3, 1), PatchMeanRadius(1, 3));
  EXPECT_NEAR(PatchMeanRadius(3000, 1000), 1000 * PatchMeanRadius(3, 1), 1e-9);
}

// Parallel jaws 100 apart (x = ±50), each touching an edge that spans y in [y0, y1] flush on its face.
std::vector<Contact> FaceContacts(double y0, double y1) {
  return {{1, {-50, y0}, {1, 0}, false}, {1, {-50, y1}, {1, 0}, false},
          {2, {50, y0}, {-1, 0}, false}, {2, {50, y1}, {-1, 0}, false}};
}

TEST(LiftCheck, MomentAgainstTheTorsionOfTwoUniformPatches) {
  // A 40-long edge flush on each face, part 10 thick: two 40 × 10 patches. Weight 2 N at (0, d),
  // μN = 0.5 · 20 = 10 N per jaw, each carrying 1 N along its face: each patch spins under at most
  // μN·ρ̄·√(1 − (1/10)²), and the two together hold W·d up to twice that.
  const double mass = 2 / kGravity, mu = 0.5, grip = 20, thickness = 10;
  const double capacity = 2 * 10 * PatchMeanRadius(40, 10) * std::sqrt(1 - 0.01);
  const double d_limit = capacity / 2;
  const LiftCheck centred = CheckLift(FaceContacts(-20, 20), {0, 0}, mu, mass, thickness, grip);
  EXPECT_TRUE(centred.held);
  EXPECT_NEAR(centred.weight, 2, 1e-12);
  EXPECT_NEAR(centred.shear[0], 1, 1e-12);
  EXPECT_NEAR(centred.shear[1], 1, 1e-12);
  EXPECT_NEAR(centred.torsion_capacity, capacity, 1e-9);
  EXPECT_TRUE(CheckLift(FaceContacts(-20, 20), {0, 0.999 * d_limit}, mu, mass, thickness, grip).held);
  const LiftCheck off = CheckLift(FaceContacts(-20, 20), {0, 1.001 * d_limit}, mu, mass, thickness, grip);
  EXPECT_FALSE(off.held);
  EXPECT_NEAR(off.com_distance, 1.001 * d_limit, 1e-9);
  EXPECT_NEAR(off.moment, 2 * 1.001 * d_limit, 1e-9);
}

TEST(LiftCheck, WeightSharesFollowTheCentreOfMassAlongTheLine) {
  // The centre of mass a quarter of the way from jaw 1: jaw 1 carries 3/4 of the weight.
  const double mass = 4 / kGravity;
  const LiftCheck c = CheckLift(FaceContacts(-20, 20), {-25, 0}, 0.5, mass, 10, 20);
  EXPECT_NEAR(c.shear[0], 3, 1e-12);
  EXPECT_NEAR(c.shear[1], 1, 1e-12);
  // The weight beyond what friction along the faces carries drops the part, however centred: 2μN < W.
  EXPECT_FALSE(CheckLift(FaceContacts(-20, 20), {0, 0}, 0.5, 20.5 / kGravity, 10, 20).held);
  EXPECT_TRUE(CheckLift(FaceContacts(-20, 20), {0, 0}, 0.5, 19.5 / kGravity, 10, 20).held);
  EXPECT_FALSE(CheckLift(FaceContacts(-20, 20), {0, 0}, 0, mass, 10, 20).held);  // frictionless jaws
}

// The rounded tips of 60-long jaws pinching a corner at y = 29 (lines along the thickness: width 0).
std::vector<Contact> TipContacts() {
  return {{1, {-5, 29}, {0.7071, 0.7071}, true}, {2, {5, 29}, {-0.7071, 0.7071}, true}};
}

TEST(LiftCheck, TipPinchWithTheCentroidOutsideDoesNotHold) {
  // 0.1 kg, centre of mass 70 past the jaws' end (y = 100): 0.98 N × 71 against two line patches of the
  // 5 thick part, each μN·5/4 at most (20 N, μ 0.5): 25 N·unit in all.
  const LiftCheck pinch = CheckLift(TipContacts(), {0, 100}, 0.5, 0.1, 5, 20);
  EXPECT_FALSE(pinch.held);
  EXPECT_NEAR(pinch.torsion_capacity, 2 * 10 * 5.0 / 4 * std::sqrt(1 - std::pow(0.1 * kGravity / 2 / 10, 2)), 1e-9);
  EXPECT_TRUE(TipPinch(TipContacts(), {0, 100}, 60));
  // The same part held on faces with its centre of mass on the line holds.
  EXPECT_TRUE(CheckLift(FaceContacts(20, 28), {0, 24}, 0.5, 0.1, 5, 20).held);
  EXPECT_FALSE(TipPinch(FaceContacts(20, 28), {0, 100}, 60));  // faces: not a tip pinch
  EXPECT_FALSE(TipPinch(TipContacts(), {0, 29}, 60));           // centre of mass between the jaws
}

TEST(LiftCheck, SameVerdictInMillimetresAndMetres) {
  // The same 100 × 40 × 8 aluminium plate in mm and in m, held off-centre: the same mass, the same
  // verdicts, the moments a thousandth of each other's, at every offset.
  Part mm = MakePart("plate", {{0, 0}, {100, 0}, {100, 40}, {0, 40}});
  mm.mass_properties = {8, 2700, 0, 0.001};
  Part m = MakePart("plate", {{0, 0}, {0.1, 0}, {0.1, 0.04}, {0, 0.04}});
  m.mass_properties = {0.008, 2700, 0, 1};
  ASSERT_NEAR(PartMass(mm), 2700 * 0.1 * 0.04 * 0.008, 1e-12);
  EXPECT_NEAR(PartMass(m), PartMass(mm), 1e-12);
  const auto scaled = [](std::vector<Contact> contacts, double s) {
    for (Contact& c : contacts) c.point *= s;
    return contacts;
  };
  for (double d : {0.0, 1.0, 3.0, 10.0, 30.0, 60.0}) {
    const LiftCheck a = CheckLift(FaceContacts(-5, 5), {0, d}, 0.4, PartMass(mm), 8, 10);
    const LiftCheck b = CheckLift(scaled(FaceContacts(-5, 5), 0.001), {0, d / 1000}, 0.4, PartMass(m), 0.008, 10);
    EXPECT_EQ(a.held, b.held) << d;
    EXPECT_NEAR(b.moment * 1000, a.moment, 1e-9 * (1 + a.moment));
    EXPECT_NEAR(b.torsion_capacity * 1000, a.torsion_capacity, 1e-9 * a.torsion_capacity);
  }
}

TEST(LiftInputs, RefusedWithTheKeyToBlame) {
  Part part = MakePart("plate", testing::RectanglePolygon());
  Gripper gripper;
  const auto field = [&](const SimulationOptions& options = {}) {
    return ValidateLift(part, gripper, options).field;
  };
  EXPECT_EQ(field(), "");  // nothing given: valid, no lift
  part.mass_properties.thickness = 5;
  EXPECT_EQ(field(), "part.thickness");  // without a density or a mass
  part.mass_properties.density = 2700;
  EXPECT_EQ(field(), "gripper.grip_force");  // without a grip force
  gripper.grip_force = 20;
  EXPECT_EQ(field(), "");
  part.mass_properties.mass = 0.1;
  EXPECT_EQ(field(), "part.mass");  // both a density and a mass
  part.mass_properties.mass = -1;
  EXPECT_EQ(field(), "part.mass");
  part.mass_properties = {0, 2700, 0, 0.001};
  EXPECT_EQ(field(), "part.thickness");  // a density without a thickness
  part.mass_properties = {};
  SimulationOptions lift;
  lift.success = Success::kLift;
  EXPECT_EQ(field(lift), "evaluation.success");  // the lift without mass properties
  EXPECT_NE(ValidateLift(part, gripper, lift).problem.find("part.thickness"), std::string::npos);
  // The Scene refuses them, naming the key.
  part.mass_properties.thickness = 5;
  try {
    Scene scene(part, gripper);
    FAIL() << "accepted a thickness without a density or a mass";
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "part.thickness");
    EXPECT_NE(std::string(e.what()).find("part.density"), std::string::npos);
  }
  gripper.grip_force = -1;
  part.mass_properties = {};
  EXPECT_THROW(Scene(part, gripper), InputError);
}

// The rectangle of test_parts.h (100 × 40), 5 thick, of mass `mass`, held with `grip` newtons.
Scene RectangleScene(double mass, double grip, std::optional<Success> success = std::nullopt) {
  Part part = MakePart("rectangle", testing::RectanglePolygon());
  if (mass > 0) part.mass_properties = {5, 0, mass, 0.001};
  Gripper gripper;
  gripper.grip_force = grip;
  SimulationOptions options = testing::TestSimulationOptions();
  options.success = success;
  return Scene(part, gripper, options);
}

// The rectangle gripped across its 40 width (closing axis along y), `offset` along its length from the
// centroid (50, 20).
Grasp AcrossTheWidth(double offset) {
  Grasp g;
  g.center = {50 + offset, 20};
  g.angle = Rad(90);
  g.opening = 80;
  return g;
}

QualityResult Evaluate(const Scene& scene, const Grasp& grasp, const Uncertainty& u, std::int64_t samples = 64) {
  QualityOptions options;
  options.samples = samples;
  return EvaluateQuality(scene, grasp, u, options, {2});
}

TEST(LiftQuality, CentredFaceGraspHoldsTheLiftAndAnOffCentreOneDoesNot) {
  // A 0.157 kg plate (the rectangle, 5 thick, steel), held with 2 N. Centred: its long edges lie flush
  // over the jaws, the centre of mass on the grip line: every sample held (1.54 N of weight, 2 μN = 2 N
  // along the faces). 25 off-centre the jaws hold 55 of the edge (they reach 30 past their centre, the
  // part ends 25 past it), whose middle is 22.5 from the centre of mass: 1.54 N × 22.5 = 35 N·mm
  // against two 55 × 5 patches' 2 · μN · ρ̄ · √(1 − (0.77/1)²) = 2 · 1 · 13.8 · 0.64 = 18 N·mm.
  const Scene scene = RectangleScene(7850 * 100 * 40 * 5 * 1e-9, 2);
  const QualityResult centred = Evaluate(scene, AcrossTheWidth(0), {});
  ASSERT_EQ(centred.successes, centred.samples);
  ASSERT_TRUE(centred.lift_known);
  EXPECT_EQ(centred.lift_successes, centred.samples);
  EXPECT_EQ(centred.lift_quality, 1);
  const QualityResult off = Evaluate(scene, AcrossTheWidth(25), {});
  ASSERT_EQ(off.successes, off.samples);  // force closure in the plane ...
  EXPECT_EQ(off.lift_successes, 0);       // ... but it turns out of the jaws when lifted
  EXPECT_EQ(off.lift_quality, 0);
  EXPECT_EQ(off.tip_pinches, 0);  // held on faces, not on the tips
}

// A 90 × 90 square turned 45° (its lower corner at the origin, the centroid at (0, 63.64)), 5 thick
// aluminium (0.109 kg, 1.07 N), gripped with friction 1.2 and 5 N.
Scene CornerScene() {
  Part part = MakePart("corner", {{0, 0}, {63.64, 63.64}, {0, 127.28}, {-63.64, 63.64}});
  part.mass_properties = {5, 2700, 0, 0.001};
  Gripper gripper;
  gripper.friction = 1.2;
  gripper.grip_force = 5;
  return Scene(part, gripper);
}

TEST(LiftQuality, FaceGraspHoldsAndTheSamePartPinchedAtItsTipsDoesNot) {
  const Scene scene = CornerScene();
  Simulator simulator(scene);
  SimulationResult result;
  // Across two parallel edges through the centroid: each edge flush on a face over the jaws' length,
  // the weight on the grip line.
  Grasp face;
  face.center = {0, 63.64};
  face.angle = Rad(135);
  face.opening = 120;
  ASSERT_EQ(simulator.Run(face, {}, &result), Outcome::kForceClosure);
  const SampleLift held = CheckSample(scene, result, {});
  EXPECT_FALSE(held.tip_pinch);
  ASSERT_TRUE(held.held.has_value());
  EXPECT_TRUE(*held.held);
  // Its lower corner between the jaws' ends, 2 lower than nominal: the jaw tips pinch the corner's
  // edges at y ≈ 29.7 while the centroid lies 37 beyond, outside the jaws: force closure in the plane,
  // but 1.07 N × 37 ≈ 40 N·mm against two tip lines' 2 · μN · 5/4 = 15 N·mm.
  Grasp corner;
  corner.center = {0, -5};
  corner.angle = 0;
  corner.opening = 120;
  ASSERT_EQ(simulator.Run(corner, {0, -2, 0}, &result), Outcome::kForceClosure);
  for (const Contact& c : result.contacts) EXPECT_TRUE(c.tip);
  const SampleLift pinch = CheckSample(scene, result, {});
  EXPECT_TRUE(pinch.tip_pinch);
  ASSERT_TRUE(pinch.held.has_value());
  EXPECT_FALSE(*pinch.held);
  EXPECT_TRUE(pinch.Counts(Success::kForceClosure));
  EXPECT_FALSE(pinch.Counts(Success::kLift));
}

TEST(LiftQuality, HeavierPartOrWeakerGripLosesLiftQualityMonotonically) {
  // Under pose uncertainty, at common random numbers: every sample's verdict can only turn from held
  // to dropped as the mass grows or the grip weakens, so lift quality falls monotonically, from all
  // held to none.
  Uncertainty u;
  u.position_std = 15;
  u.orientation_std = Rad(10);
  const Grasp grasp = AcrossTheWidth(10);
  std::int64_t previous = -1;
  std::int64_t force_closure = -1;
  for (double mass : {0.01, 0.1, 0.3, 0.6, 1.0, 3.0}) {
    const QualityResult q = Evaluate(RectangleScene(mass, 20), grasp, u);
    if (force_closure < 0) force_closure = q.successes;
    EXPECT_EQ(q.successes, force_closure);  // the plane's verdict does not depend on the mass
    if (previous >= 0) {
      EXPECT_LE(q.lift_successes, previous) << mass;
    }
    previous = q.lift_successes;
  }
  EXPECT_EQ(previous, 0);  // 3 kg: 29 N against 2μN = 20 N along the faces
  EXPECT_GT(Evaluate(RectangleScene(0.01, 20), grasp, u).lift_successes, force_closure / 2);
  previous = -1;
  for (double grip : {200.0, 50.0, 20.0, 8.0, 3.0, 1.0}) {
    const QualityResult q = Evaluate(RectangleScene(0.3, grip), grasp, u);
    if (previous >= 0) {
      EXPECT_LE(q.lift_successes, previous) << grip;
    }
    previous = q.lift_successes;
  }
  EXPECT_EQ(previous, 0);  // 1 N against 2.9 N of weight
}

TEST(LiftQuality, SameAnswerInMillimetresAndMetres) {
  // The rectangle and its gripper in m: the same outcomes and the same lift verdicts, sample by sample.
  const auto scene_in = [](double s, double metres_per_unit) {
    Polygon outline = testing::RectanglePolygon();
    for (Vec2& v : outline) v *= s;
    Part part = MakePart("rectangle", outline);
    part.mass_properties = {5 * s, 2700, 0, metres_per_unit};
    Gripper gripper;
    gripper.jaw_length *= s, gripper.jaw_thickness *= s, gripper.max_opening *= s, gripper.tip_radius *= s;
    gripper.grip_force = 2;
    return Scene(part, gripper, testing::TestSimulationOptions());
  };
  Uncertainty u;
  u.position_std = 15;
  u.orientation_std = Rad(10);
  Uncertainty u_m = u;
  u_m.position_std /= 1000;
  Grasp grasp_m = AcrossTheWidth(10);
  grasp_m.center /= 1000;
  grasp_m.opening /= 1000;
  const QualityResult mm = Evaluate(scene_in(1, 0.001), AcrossTheWidth(10), u, 200);
  const QualityResult m = Evaluate(scene_in(0.001, 1), grasp_m, u_m, 200);
  ASSERT_GT(mm.lift_successes, 0);
  ASSERT_LT(mm.lift_successes, mm.successes);  // the test tells held from dropped
  EXPECT_EQ(m.successes, mm.successes);
  EXPECT_EQ(m.lift_successes, mm.lift_successes);
}

TEST(LiftQuality, NotKnownWithoutMassPropertiesAndArmsRewardTheChosenSuccess) {
  Uncertainty u;
  u.position_std = 15;
  u.orientation_std = Rad(10);
  const Grasp grasp = AcrossTheWidth(10);
  const QualityResult plain = Evaluate(RectangleScene(0, 0), grasp, u);
  EXPECT_FALSE(plain.lift_known);
  EXPECT_TRUE(std::isnan(plain.lift_quality));
  // With mass properties the arms reward the lift by default, force closure when asked.
  const Scene lift = RectangleScene(0.3, 8);
  const Scene planar = RectangleScene(0.3, 8, Success::kForceClosure);
  EXPECT_EQ(SuccessIn(lift), Success::kLift);
  EXPECT_EQ(SuccessIn(planar), Success::kForceClosure);
  EXPECT_EQ(SuccessIn(RectangleScene(0, 0)), Success::kForceClosure);
  const QualityResult q = Evaluate(lift, grasp, u);
  ASSERT_LT(q.lift_successes, q.successes);
  const SimulatorArms lift_arms(lift, {grasp}, u, Sampler::kRandom, 1);
  const SimulatorArms planar_arms(planar, {grasp}, u, Sampler::kRandom, 1);
  std::int64_t lift_pulls = 0, planar_pulls = 0;
  for (std::int64_t j = 0; j < q.samples; ++j) lift_pulls += lift_arms.Pull(0, j), planar_pulls += planar_arms.Pull(0, j);
  EXPECT_EQ(lift_pulls, q.lift_successes);
  EXPECT_EQ(planar_pulls, q.successes);
}

TEST(LiftQuality, PlanMaximisesTheLiftWhenTheMassIsKnown) {
  // Two grasps of the 0.157 kg plate held with 2 N, both always force closure under a small error: 25
  // off centre (dropped when lifted) and centred (held). On force closure they tie; on the lift, the
  // default with mass properties, the centred one wins without a tie-break.
  Candidate off{"off", {75, 20}, 90, 80};
  Candidate centred{"centred", {50, 20}, 90, 80};
  Uncertainty u;
  u.position_std = 1;
  u.orientation_std = Rad(1);
  PlanOptions options;
  options.refine_enabled = false;
  options.rank.budget = 200;
  options.top = 2;
  options.tie_break = TieBreak::kNone;
  const double mass = 7850 * 100 * 40 * 5 * 1e-9;
  const PlanResult lift = Plan(RectangleScene(mass, 2), u, {off, centred}, options, {2});
  EXPECT_EQ(lift.best.candidate.id, "centred");
  EXPECT_EQ(lift.best.validation.lift_quality, 1);
  EXPECT_EQ(lift.best.validation.success, Success::kLift);
  for (const ValidatedGrasp& g : lift.top) {
    if (g.candidate.id != "off") continue;
    EXPECT_EQ(g.validation.mean, 1);                // force closure as often as the centred grasp ...
    EXPECT_LT(g.validation.lift_quality, 0.1);      // ... held only where the error centres it
  }
}

// The lift's keys in a scenario: read as declared, the unit into the mass, the rules between them
// reported at the key to blame.
TEST(LiftKeys, ReadFromTheScenarioAndRefusedAtTheKeyToBlame) {
  const std::string path = std::string(PUSHGRASP_SOURCE_DIR) + "/configs/default.yaml";
  const Scenario mm = LoadScenario(path, {"part.thickness=5", "part.density=2700", "gripper.grip_force=20"});
  EXPECT_EQ(mm.part.mass_properties.thickness, 5);
  EXPECT_EQ(mm.part.mass_properties.density, 2700);
  EXPECT_EQ(mm.part.mass_properties.metres_per_unit, 0.001);
  EXPECT_EQ(mm.gripper.grip_force, 20);
  EXPECT_FALSE(mm.simulation.success.has_value());  // auto: the lift, since the mass is known
  EXPECT_EQ(SuccessIn(Scene(mm.part, mm.gripper, mm.simulation)), Success::kLift);
  const Scenario plane = LoadScenario(path, {"part.thickness=5", "part.mass=0.1", "gripper.grip_force=20",
                                             "evaluation.success=force_closure"});
  EXPECT_EQ(plane.simulation.success, Success::kForceClosure);
  EXPECT_EQ(LoadScenario(path).simulation.success, std::nullopt);
  const auto message = [&](const std::vector<std::string>& sets) {
    try {
      LoadScenario(path, sets);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_THAT(message({"part.thickness=5"}), ::testing::HasSubstr("part.thickness: needs part.density"));
  EXPECT_THAT(message({"part.thickness=5", "part.density=2700"}), ::testing::HasSubstr("gripper.grip_force"));
  EXPECT_THAT(message({"part.thickness=5", "part.density=2700", "part.mass=1", "gripper.grip_force=20"}),
              ::testing::HasSubstr("part.mass: must not be given with part.density"));
  EXPECT_THAT(message({"evaluation.success=lift"}), ::testing::HasSubstr("evaluation.success: lift needs"));
  EXPECT_THAT(message({"evaluation.success=lifted"}),
              ::testing::HasSubstr("evaluation.success: must be auto, force_closure or lift, got lifted"));
  EXPECT_THAT(message({"part.density=-1"}), ::testing::HasSubstr("part.density: must be a finite number >= 0"));
  EXPECT_THAT(message({"gripper.grip_force=-2"}), ::testing::HasSubstr("gripper.grip_force: must be a finite number >= 0"));
}

}  // namespace
}  // namespace pushgrasp
