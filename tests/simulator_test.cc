// The quasi-static push-grasp simulator: outcomes from scenes built for them, the jaw gap after
// closing, force closure of a centred rectangle, invariance, determinism and step-size convergence.
#include "pushgrasp/evaluator/simulator.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "pushgrasp/evaluator/outcome.h"
#include "pushgrasp/evaluator/part.h"
#include "pushgrasp/evaluator/pregrasp.h"
#include "pushgrasp/evaluator/scenario.h"
#include "test_parts.h"

namespace pushgrasp {
namespace {

using namespace pushgrasp::testing;

Grasp MakeGrasp(Vec2 center, double angle, double opening) {
  Grasp g;
  g.center = center;
  g.angle = angle;
  g.opening = opening;
  return g;
}

std::string Name(Outcome o) { return std::string(ToString(o)); }

std::string Summary(const SimulationResult& r) {
  std::ostringstream os;
  os << "outcome " << Name(r.outcome) << ", steps " << r.steps << ", separation " << r.jaw_separation;
  for (const PhaseRecord& p : r.phases) {
    os << "; " << p.name << ": pose (" << p.part_pose.x << ", " << p.part_pose.y << ", "
       << Deg(p.part_pose.theta) << "°) jaws " << p.jaw1_x << " " << p.jaw2_x;
  }
  os << "; " << r.contacts.size() << " contacts";
  return os.str();
}

// Empty if a held outcome (force closure or not) is geometrically consistent: both phases ran,
// each jaw has a contact, and every contact lies on its jaw's face or tip (within the jaw's length) and on
// the part's outline at its final pose; else what is wrong.
std::string HeldInconsistency(const SimulationResult& r, const Polygon& vertices, const Gripper& g) {
  if (r.outcome != Outcome::kForceClosure && r.outcome != Outcome::kNoForceClosure) return {};
  if (r.phases.size() != 2) return "held but " + std::to_string(r.phases.size()) + " phases";
  const double tol = 0.005 * OwnDiameter(vertices);
  const PhaseRecord& close = r.phases[1];
  const Polygon placed = InGripperFrame(vertices, close.part_pose);
  bool on[3] = {false, false, false};
  std::ostringstream os;
  for (const Contact& c : r.contacts) {
    if (c.jaw != 1 && c.jaw != 2) {
      os << "contact on jaw " << c.jaw << "; ";
      continue;
    }
    on[c.jaw] = true;
    const double face = c.jaw == 1 ? close.jaw1_x : close.jaw2_x;
    // A tip contact lies on the jaw's end (its rounded tip or the end face behind it): behind the
    // face line by at most the jaw's thickness.
    const double behind = (c.jaw == 1 ? face - c.point.x() : c.point.x() - face);
    const bool off_face = c.tip ? behind < -tol || behind > g.jaw_thickness + tol : std::abs(c.point.x() - face) > tol;
    if (off_face || std::abs(c.point.y()) > g.jaw_length / 2 + tol ||
        BoundaryDistance(placed, c.point) > tol) {
      os << "contact on jaw " << c.jaw << " at (" << c.point.x() << ", " << c.point.y()
         << ") is " << BoundaryDistance(placed, c.point) << " from the outline, jaw face at x "
         << face << "; ";
    }
  }
  if (!on[1] || !on[2]) os << "held without a contact on " << (on[1] ? "jaw 2" : "jaw 1") << "; ";
  if (std::abs(close.jaw2_x - close.jaw1_x - r.jaw_separation) > tol)
    os << "jaw_separation " << r.jaw_separation << " but jaws at " << close.jaw1_x << ", "
       << close.jaw2_x << "; ";
  return os.str();
}

// ---------------------------------------------------------------------------------------------
// Plain pieces.

TEST(Outcome, NamesRoundTrip) {
  const std::vector<std::pair<Outcome, std::string>> names = {
      {Outcome::kForceClosure, "force_closure"},     {Outcome::kJawLandsOnPart, "jaw_lands_on_part"},
      {Outcome::kMissed, "missed"},                  {Outcome::kPushedOut, "pushed_out"},
      {Outcome::kNoForceClosure, "no_force_closure"}, {Outcome::kNotSettled, "not_settled"}};
  ASSERT_EQ(names.size(), kAllOutcomes.size());
  for (const auto& [o, n] : names) {
    EXPECT_EQ(ToString(o), n);
    ASSERT_TRUE(OutcomeFromString(n).has_value()) << n;
    EXPECT_EQ(*OutcomeFromString(n), o);
  }
  EXPECT_FALSE(OutcomeFromString("success").has_value());
  EXPECT_FALSE(OutcomeFromString("").has_value());
}

TEST(SimulationOptions, ValidateNamesTheFieldAndItsDeclaredRange) {
  EXPECT_FALSE(SimulationOptions{}.Validate());
  const auto error = [](auto change) {
    SimulationOptions o;
    change(o);
    return o.Validate();
  };
  EXPECT_EQ(error([](auto& o) { o.step_scale = 0; }).message(), "step_scale must be a finite number > 0, got 0");
  EXPECT_EQ(error([](auto& o) { o.max_steps = 0; }).field, "max_steps");
  EXPECT_EQ(error([](auto& o) { o.settle_travel = -1; }).field, "settle_travel");
  EXPECT_EQ(error([](auto& o) { o.stick_margin = 1; }).message(), "stick_margin must be a finite number in [0, 1), got 1");
  EXPECT_EQ(error([](auto& o) { o.window_scale = 0; }).field, "window_scale");
  EXPECT_EQ(error([](auto& o) { o.collision_tolerance = 0.02; }).message(),
            "collision_tolerance must be a finite number in [0, 0.01], got 0.02");
}

TEST(PartPose, NominalAndErrorFollowTheConventions) {
  const Vec2 centroid(50, 20);
  const Grasp g = MakeGrasp(Vec2(30, 25), 0.6, 150);
  // Nominal: theta = −angle and p_gripper = R(theta)(p − center).
  const Pose2 nominal = PartPose(centroid, g, PoseError{});
  EXPECT_NEAR(nominal.theta, -0.6, 1e-12);
  const Vec2 some(7, -3);
  const Vec2 expected_some = Rotate(some - g.center, -0.6);
  EXPECT_NEAR(Rotate(some, nominal.theta).x() + nominal.x, expected_some.x(), 1e-12);
  EXPECT_NEAR(Rotate(some, nominal.theta).y() + nominal.y, expected_some.y(), 1e-12);
  // The error turns about the centroid and then translates in the gripper frame.
  const PoseError e{1.5, -4, 0.3};
  const Pose2 p = PartPose(centroid, g, e);
  EXPECT_NEAR(p.theta, -0.6 + 0.3, 1e-12);
  const Vec2 c_nominal = Rotate(centroid, nominal.theta) + Vec2(nominal.x, nominal.y);
  const Vec2 c_moved = Rotate(centroid, p.theta) + Vec2(p.x, p.y);
  EXPECT_NEAR((c_moved - c_nominal - Vec2(1.5, -4)).norm(), 0, 1e-12);
}

// ---------------------------------------------------------------------------------------------
// Each outcome from a scene built for it. The part is the 100 x 40 rectangle, centroid (50, 20).

class OutcomeScenes : public ::testing::Test {
 protected:
  Part rect_ = MakePart("rectangle", RectanglePolygon());
  const Vec2 c_{50, 20};
};

TEST_F(OutcomeScenes, JawLandsOnPart) {
  const Scene scene(rect_, StandardGripper(), TestSimulationOptions());
  // Closing along the 100 long side with the jaws 80 apart: both jaws come down on the part.
  SimulationResult r = RunOnce(scene, MakeGrasp(c_, 0, 80), {});
  EXPECT_EQ(r.outcome, Outcome::kJawLandsOnPart) << Summary(r);
  // 104 apart clears the part at the nominal pose, but not when it is turned by 20°
  // (its extent along the axis is then 100 cos 20° + 40 sin 20° = 107.6).
  r = RunOnce(scene, MakeGrasp(c_, 0, 104), {});
  EXPECT_NE(r.outcome, Outcome::kJawLandsOnPart) << Summary(r);
  r = RunOnce(scene, MakeGrasp(c_, 0, 104), PoseError{0, 0, Rad(20)});
  EXPECT_EQ(r.outcome, Outcome::kJawLandsOnPart) << Summary(r);
  // Shifted along the axis by 30: jaw 2 lands on it although the opening exceeds the width.
  r = RunOnce(scene, MakeGrasp(c_, 0, 150), PoseError{30, 0, 0});
  EXPECT_EQ(r.outcome, Outcome::kJawLandsOnPart) << Summary(r);
}

TEST_F(OutcomeScenes, Missed) {
  const Scene scene(rect_, StandardGripper(), TestSimulationOptions());
  // Grasp centre 150 above the centroid, jaws 60 long: the part is nowhere between them.
  SimulationResult r = RunOnce(scene, MakeGrasp(c_ + Vec2(0, 150), 0, 180), {});
  EXPECT_EQ(r.outcome, Outcome::kMissed) << Summary(r);
  // The same through the pose error across the axis.
  r = RunOnce(scene, MakeGrasp(c_, 0, 180), PoseError{0, -150, 0});
  EXPECT_EQ(r.outcome, Outcome::kMissed) << Summary(r);
  // ... and along the axis: the part lies entirely behind jaw 1.
  r = RunOnce(scene, MakeGrasp(c_ + Vec2(300, 0), 0, 180), {});
  EXPECT_EQ(r.outcome, Outcome::kMissed) << Summary(r);
}

TEST_F(OutcomeScenes, PushedOutPastShortJaws) {
  // Frictionless jaws 20 long that overlap only the top 5 of the rectangle's left edge. The push
  // acts 15 to 20 above the centroid: the part turns clockwise, jaw 1's corner then presses on the
  // tilted edge, whose normal points down, and the part slides down and out of the jaws' reach.
  Gripper g = StandardGripper(0.0);
  g.jaw_length = 20;
  g.max_opening = 220;
  const Scene scene(rect_, g, TestSimulationOptions());
  SimulationResult r = RunOnce(scene, MakeGrasp(Vec2(50, 45), 0, 200), {});
  EXPECT_EQ(r.outcome, Outcome::kPushedOut) << Summary(r);
  // Mirror image: the bottom 5 of the edge, the part slides up and out.
  r = RunOnce(scene, MakeGrasp(Vec2(50, -5), 0, 200), {});
  EXPECT_EQ(r.outcome, Outcome::kPushedOut) << Summary(r);
}

TEST_F(OutcomeScenes, NotSettledUnderATinyStepBudget) {
  SimulationOptions options = TestSimulationOptions();
  options.max_steps = 3;
  const Scene scene(rect_, StandardGripper(), options);
  SimulationResult r = RunOnce(scene, MakeGrasp(c_, kPi / 2, 150), PoseError{0, 3, Rad(12)});
  EXPECT_EQ(r.outcome, Outcome::kNotSettled) << Summary(r);
  EXPECT_LE(r.steps, 3) << Summary(r);
  // With the ordinary budget the same grasp settles.
  const Scene normal(rect_, StandardGripper(), TestSimulationOptions());
  r = RunOnce(normal, MakeGrasp(c_, kPi / 2, 150), PoseError{0, 3, Rad(12)});
  EXPECT_NE(r.outcome, Outcome::kNotSettled) << Summary(r);
  EXPECT_GT(r.steps, 3) << Summary(r);
}

TEST_F(OutcomeScenes, ForceClosureAcrossTheShortWidth) {
  const Scene scene(rect_, StandardGripper(0.5), TestSimulationOptions());
  SimulationResult r = RunOnce(scene, MakeGrasp(c_, kPi / 2, 60), {});
  ASSERT_EQ(r.outcome, Outcome::kForceClosure) << Summary(r);
  ASSERT_EQ(r.phases.size(), 2u);
  EXPECT_EQ(r.phases[0].name, "push");
  EXPECT_EQ(r.phases[1].name, "close");
  EXPECT_NEAR(r.jaw_separation, 40, 0.005 * rect_.diameter) << Summary(r);
  bool on1 = false, on2 = false;
  for (const Contact& k : r.contacts) {
    EXPECT_NEAR(k.normal.norm(), 1, 1e-9);
    if (k.jaw == 1) {
      on1 = true;
      EXPECT_NEAR(k.normal.x(), 1, 1e-3);
      EXPECT_NEAR(k.point.x(), r.phases[1].jaw1_x, 0.005 * rect_.diameter);
    } else {
      on2 = true;
      EXPECT_EQ(k.jaw, 2);
      EXPECT_NEAR(k.normal.x(), -1, 1e-3);
      EXPECT_NEAR(k.point.x(), r.phases[1].jaw2_x, 0.005 * rect_.diameter);
    }
    EXPECT_LE(std::abs(k.point.y()), 30 + 1e-6) << "contact off the 60 long jaw";
  }
  EXPECT_TRUE(on1 && on2) << Summary(r);
  // Closing along the long side works too when the opening allows it.
  r = RunOnce(scene, MakeGrasp(c_, 0, 150), {});
  EXPECT_EQ(r.outcome, Outcome::kForceClosure) << Summary(r);
  EXPECT_NEAR(r.jaw_separation, 100, 0.005 * rect_.diameter) << Summary(r);
}

TEST_F(OutcomeScenes, NoForceClosureWithFrictionlessJaws) {
  const Scene scene(rect_, StandardGripper(0.0), TestSimulationOptions());
  SimulationResult r = RunOnce(scene, MakeGrasp(c_, kPi / 2, 60), {});
  EXPECT_EQ(r.outcome, Outcome::kNoForceClosure) << Summary(r);
  EXPECT_NEAR(r.jaw_separation, 40, 0.005 * rect_.diameter) << Summary(r);
  // Closing 30° off the long axis, or 1° off the long diagonal (21.8°, where both the push and the
  // squeeze start next to an unstable balance): the part is turned to a width minimum and held,
  // never in force closure.
  r = RunOnce(scene, MakeGrasp(c_, Rad(30), 180), {});
  EXPECT_EQ(r.outcome, Outcome::kNoForceClosure) << Summary(r);
  r = RunOnce(scene, MakeGrasp(c_, std::atan2(40, 100) + Rad(1), 180), {});
  EXPECT_EQ(r.outcome, Outcome::kNoForceClosure) << Summary(r);
  const Part tri = MakePart("triangle", TrianglePolygon());
  const Scene tscene(tri, StandardGripper(0.0), TestSimulationOptions());
  r = RunOnce(tscene, MakeGrasp(tri.centroid, 0.4, 150), {});
  EXPECT_EQ(r.outcome, Outcome::kNoForceClosure) << Summary(r);
}

TEST_F(OutcomeScenes, CentredRectangleWithFrictionSucceeds) {
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> dy(-10, 10), dth(-Rad(15), Rad(15));
  for (double mu : {0.1, 0.3, 0.5, 1.0}) {
    const Scene scene(rect_, StandardGripper(mu), TestSimulationOptions());
    Simulator sim(scene);
    for (int i = 0; i < 12; ++i) {
      const PoseError e = i == 0 ? PoseError{} : PoseError{0, dy(rng), dth(rng)};
      SimulationResult r;
      sim.Run(MakeGrasp(c_, kPi / 2, 150), e, &r);
      EXPECT_EQ(r.outcome, Outcome::kForceClosure)
          << "mu " << mu << " error (" << e.dx << ", " << e.dy << ", " << Deg(e.dtheta)
          << "°): " << Summary(r);
    }
  }
}

TEST(Simulator, FrictionlessNeverSucceeds) {
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  std::normal_distribution<double> normal(0, 1);
  for (const auto& [name, vertices] : AllTestPolygons()) {
    const Part part = MakePart(name, vertices);
    const double d = part.diameter;
    Gripper g;
    g.jaw_length = 1.5 * d;
    g.jaw_thickness = 0.1 * d;
    g.max_opening = 2.5 * d;  // jaws 2 diameters apart never land on the part
    g.friction = 0;
    const Scene scene(part, g, TestSimulationOptions());
    Simulator sim(scene);
    int held = 0;
    const int n = 30;
    for (int i = 0; i < n; ++i) {
      const PoseError e{0, 0.1 * d * normal(rng), angle(rng)};
      SimulationResult r;
      const Outcome o = sim.Run(MakeGrasp(part.centroid, 0.3, 2 * d), e, &r);
      EXPECT_NE(o, Outcome::kForceClosure) << name << ": " << Summary(r);
      held += o == Outcome::kNoForceClosure;
    }
    EXPECT_GE(held, n / 2) << name << ": most of these should be held (without force closure)";
  }
}

// ---------------------------------------------------------------------------------------------
// The step budget is jaw travel: max_steps default steps, or 16 times as many of the reference's 16
// times shorter steps. A run that needs more ends not_settled exactly at its budget; one that needs
// fewer is unchanged by a larger budget.
TEST(Simulator, TheReferenceGetsTheDefaultsTravelAsItsStepBudget) {
  const Polygon square = {{0, 0}, {40, 0}, {40, 40}, {0, 40}};
  const Part part = MakePart("square", square);
  const Gripper g = LongJawGripper(OwnDiameter(square), 0.5);
  const Grasp grasp = CentredGrasp(part, 0, 3.0);
  const PoseError error{0, 0, Rad(20)};  // the push turns the square by 20° before it rests
  for (const Accuracy accuracy : {Accuracy::kDefault, Accuracy::kReference}) {
    SimulationOptions unlimited = TestSimulationOptions();
    unlimited.accuracy = accuracy;
    SimulationResult full;
    Simulator(Scene(part, g, unlimited)).Run(grasp, error, &full);
    ASSERT_EQ(full.outcome, Outcome::kForceClosure) << ToString(accuracy);
    const int per_default_step = accuracy == Accuracy::kReference ? 16 : 1;
    SimulationOptions short_budget = unlimited;
    short_budget.max_steps = full.steps / per_default_step / 2;  // half the travel it needs
    SimulationResult cut;
    Simulator(Scene(part, g, short_budget)).Run(grasp, error, &cut);
    EXPECT_EQ(cut.outcome, Outcome::kNotSettled) << ToString(accuracy);
    EXPECT_EQ(cut.steps, short_budget.max_steps * per_default_step) << ToString(accuracy);
    SimulationOptions enough = unlimited;
    enough.max_steps = full.steps / per_default_step + 1;  // just the travel it needs
    SimulationResult same;
    Simulator(Scene(part, g, enough)).Run(grasp, error, &same);
    EXPECT_EQ(same.outcome, Outcome::kForceClosure) << ToString(accuracy);
    EXPECT_EQ(same.steps, full.steps) << ToString(accuracy);
  }
}

// After closing, the jaws are exactly the part's width apart: Box2D's skin and the scaling do not
// leak into the reported geometry.

TEST(Simulator, JawSeparationIsTheWidthAlongTheClosingAxis) {
  int successes = 0, checked = 0;
  std::vector<std::string> failures;
  for (const auto& [name, vertices] : AllTestPolygons()) {
    const Part part = MakePart(name, vertices);
    const double d = OwnDiameter(vertices);
    for (double opening : {1.3, 3.0}) {
      Gripper g = LongJawGripper(d, 0.5);
      const Scene scene(part, g, TestSimulationOptions());
      Simulator sim(scene);
      for (int k = 0; k < 12; ++k) {
        const double theta0 = Rad(30.0 * k + 11);
        SimulationResult r;
        sim.Run(CentredGrasp(part, 0, opening), PoseError{0, 0.02 * d * (k % 3 - 1), theta0}, &r);
        if (r.outcome != Outcome::kForceClosure && r.outcome != Outcome::kNoForceClosure) continue;
        successes += r.outcome == Outcome::kForceClosure;
        ++checked;
        ASSERT_EQ(r.phases.size(), 2u) << Summary(r);
        const PhaseRecord& close = r.phases[1];
        const Polygon placed = InGripperFrame(vertices, close.part_pose);
        double xmin = 1e300, xmax = -1e300;
        for (const Vec2& v : placed) xmin = std::min(xmin, v.x()), xmax = std::max(xmax, v.x());
        const double width = OwnWidth(vertices, SqueezePsi(close.part_pose.theta));
        char buf[320];
        std::snprintf(buf, sizeof buf,
                      "%s opening %.1fD start %.1f°: %s, separation %.4f, width %.4f (%+.3f%% of D),"
                      " jaw1 %.4f vs min x %.4f, jaw2 %.4f vs max x %.4f",
                      name.c_str(), opening, Deg(theta0), Name(r.outcome).c_str(),
                      r.jaw_separation, width, 100 * (r.jaw_separation - width) / d, close.jaw1_x,
                      xmin, close.jaw2_x, xmax);
        if (std::abs(r.jaw_separation - width) > 0.005 * d ||
            std::abs(close.jaw1_x - xmin) > 0.005 * d || std::abs(close.jaw2_x - xmax) > 0.005 * d ||
            std::abs(close.jaw2_x - close.jaw1_x - r.jaw_separation) > 1e-9 * d) {
          failures.push_back(buf);
        }
        // Every contact lies on the part's outline and on its jaw's face, normal into the part.
        for (const Contact& c : r.contacts) {
          const double jaw_x = c.jaw == 1 ? close.jaw1_x : close.jaw2_x;
          if (BoundaryDistance(placed, c.point) > 0.005 * d || std::abs(c.point.x() - jaw_x) > 0.005 * d ||
              std::abs(c.normal.norm() - 1) > 1e-6 || (c.jaw == 1 ? c.normal.x() <= 0 : c.normal.x() >= 0)) {
            std::snprintf(buf, sizeof buf,
                          "%s opening %.1fD start %.1f°: contact on jaw %d at (%.4f, %.4f) normal (%.3f, "
                          "%.3f): %.4f from the outline, jaw face at x %.4f",
                          name.c_str(), opening, Deg(theta0), c.jaw, c.point.x(), c.point.y(),
                          c.normal.x(), c.normal.y(), BoundaryDistance(placed, c.point), jaw_x);
            failures.push_back(buf);
          }
        }
      }
    }
  }
  std::printf("[ jaw separation ] %d held grasps checked (%d in force closure)\n", checked, successes);
  EXPECT_GE(successes, 40);
  std::string all;
  for (size_t i = 0; i < failures.size() && i < 60; ++i) all += "  " + failures[i] + "\n";
  EXPECT_TRUE(failures.empty()) << failures.size() << " mismatches:\n" << all;
}

// A 40 x 40 square whose sides are serrated by `notches` V-notches each, `depth` deep: its tips
// still lie on the square's sides, so it rests, is squeezed and held like the square itself.
Polygon SerratedSquare(int notches, double depth) {
  const Vec2 corners[4] = {{0, 0}, {40, 0}, {40, 40}, {0, 40}};
  Polygon p;
  for (int side = 0; side < 4; ++side) {
    const Vec2 a = corners[side], b = corners[(side + 1) % 4];
    const Vec2 along = (b - a) / (2.0 * notches), inward(-along.y(), along.x());
    for (int k = 0; k < 2 * notches; ++k) p.push_back(a + k * along + (k % 2 == 1 ? depth / along.norm() : 0.0) * inward);
  }
  return p;
}

// A part of many convex pieces keeps only the pieces near a jaw as Box2D fixtures (simulator.cc):
// no piece may reach a jaw unseen, so the serrated square ends edge-flush on the jaws, as far apart
// as the square is wide, with every contact on its outline, and as the plain square does.
TEST(Simulator, ManyPiecePartIsHeldLikeItsPlainShape) {
  const Polygon serrated = SerratedSquare(12, 0.6);
  const Part part = MakePart("serrated", serrated), square = MakePart("square", Polygon{{0, 0}, {40, 0}, {40, 40}, {0, 40}});
  ASSERT_GT(part.pieces.size(), 30u) << "the test needs a part of many pieces";
  const Gripper g = StandardGripper();
  const Scene scene(part, g, TestSimulationOptions()), square_scene(square, g, TestSimulationOptions());
  Simulator sim(scene), square_sim(square_scene);
  int held = 0;
  for (int k = 0; k < 8; ++k) {
    const PoseError error{0, 2.0 * (k % 3 - 1), Rad(5.0 * k - 17)};
    SimulationResult r, plain;
    sim.Run(MakeGrasp(part.centroid, 0, 80), error, &r);
    square_sim.Run(MakeGrasp(square.centroid, 0, 80), error, &plain);
    SCOPED_TRACE("error (0, " + std::to_string(error.dy) + ", " + std::to_string(Deg(error.dtheta)) + "°): " + Summary(r));
    EXPECT_EQ(r.outcome, plain.outcome) << Summary(plain);
    if (r.outcome != Outcome::kForceClosure) continue;
    ++held;
    EXPECT_EQ(HeldInconsistency(r, serrated, g), "");
    EXPECT_NEAR(r.jaw_separation, 40, 0.2);
    const double theta = Deg(r.phases.back().part_pose.theta);
    EXPECT_NEAR(theta - 90 * std::round(theta / 90), 0, 0.5);
  }
  EXPECT_GE(held, 6);
}

// Parts of more than two pieces keep as Box2D fixtures only the pieces near a jaw, parts of one or
// two every piece (simulator.cc). An L with a small notch in an inner edge, which no flat jaw
// touches (culled: more than two pieces), is pushed and closed as the plain L (two pieces, every
// fixture), from starts all round, among them starts where a vertex comes to rest on jaw 1 whose
// every piece began far from it and had to be made a fixture as it swung in.
TEST(Simulator, SmallCulledPartIsHeldAsWithEveryFixture) {
  const Polygon plain = LShapePolygon();
  Polygon notched = plain;  // a V-notch 1 deep in the inner edge (25, 25)–(25, 70)
  notched.insert(notched.begin() + 4, {Vec2(25, 45), Vec2(24, 47), Vec2(25, 49)});
  const Part culled = MakePart("notched_l", notched), whole = MakePart("l_shape", plain);
  ASSERT_GT(culled.pieces.size(), 2u) << "the notched L must be culled";
  ASSERT_LE(whole.pieces.size(), 2u) << "the plain L must keep every fixture";
  const double d = OwnDiameter(plain);
  const Gripper g = LongJawGripper(d, 0.5);
  const Scene culled_scene(culled, g, TestSimulationOptions()), whole_scene(whole, g, TestSimulationOptions());
  Simulator culled_sim(culled_scene), whole_sim(whole_scene);
  const Vec2 c = OwnCentroid(plain);
  const CircleFunction r = [&](double psi) { return OwnRadius(plain, c, psi); };
  const std::vector<double> maxima = LocalMaxima(r);
  int compared = 0, swung_in = 0;
  for (int k = 0; k < 36; ++k) {
    const double theta0 = Rad(10.0 * k + 3.7);
    double min_arm = 0;
    TheoryPushTheta(plain, c, theta0, &min_arm);
    // Starts near a maximum of the radius function, or whose descent passes a tiny torque arm, may
    // go either way (see PushFunction): a notch 1 deep may tip them.
    if (DistanceToNearest(PushPsi(theta0), maxima) < Rad(5) || min_arm < 0.0025 * d) continue;
    SimulationResult a, b;
    culled_sim.Run(CentredGrasp(culled, 0, 3), PoseError{0, 0, theta0}, &a);
    whole_sim.Run(CentredGrasp(whole, 0, 3), PoseError{0, 0, theta0}, &b);
    SCOPED_TRACE("start " + std::to_string(Deg(theta0)) + "°: culled " + Summary(a) + "; every fixture " + Summary(b));
    ++compared;
    ASSERT_EQ(a.outcome, b.outcome);
    ASSERT_EQ(a.phases.size(), b.phases.size());
    for (size_t p = 0; p < a.phases.size(); ++p)
      EXPECT_NEAR(Deg(AngleDiff(a.phases[p].part_pose.theta, b.phases[p].part_pose.theta)), 0, 0.5) << a.phases[p].name;
    EXPECT_NEAR(a.jaw_separation, b.jaw_separation, 0.005 * d);
    if (a.phases.empty()) continue;
    // Did a vertex end the push on jaw 1 whose every piece started over 0.05·d (ten times the
    // culling's slack) from jaw 1, which starts touching the part?
    const PhaseRecord& push = a.phases[0];
    const Polygon placed = InGripperFrame(notched, push.part_pose);
    auto start_x = [&](const Vec2& v) { return std::cos(theta0) * v.x() - std::sin(theta0) * v.y(); };
    double part_x0 = 1e300;
    for (const Vec2& v : notched) part_x0 = std::min(part_x0, start_x(v));
    bool far_vertex_on_jaw = false;
    for (size_t i = 0; i < notched.size(); ++i) {
      if (placed[i].x() - push.jaw1_x > 0.005 * d) continue;
      bool all_far = true, held = false;
      for (const Polygon& piece : culled.pieces) {
        bool holds = false;
        double piece_x0 = 1e300;
        for (const Vec2& v : piece) {
          holds = holds || (v - notched[i]).norm() < 1e-9;
          piece_x0 = std::min(piece_x0, start_x(v));
        }
        held = held || holds;
        if (holds && piece_x0 - part_x0 <= 0.05 * d) all_far = false;
      }
      far_vertex_on_jaw = far_vertex_on_jaw || (held && all_far);
    }
    swung_in += far_vertex_on_jaw;
  }
  std::printf("[ culled L ] %d starts compared, %d rested on a vertex whose pieces began far from jaw 1\n", compared, swung_in);
  EXPECT_GE(compared, 20);
  EXPECT_GE(swung_in, 3);
}

// The simulator's pre-grasp checks skip the pieces that cannot change their answer (simulator.cc):
// on a part of many pieces, at poses where a jaw lands on it, where it is missed and where neither,
// they decide as PreGraspOutcome does over every piece.
TEST(Simulator, ManyPiecePreGraspChecksMatchTheWholePart) {
  const Part part = MakePart("serrated", SerratedSquare(12, 0.6));
  ASSERT_GT(part.pieces.size(), 30u) << "the test needs a part of many pieces";
  const Gripper g = StandardGripper();
  const Scene scene(part, g, TestSimulationOptions());
  Simulator sim(scene);
  int landed = 0, missed = 0, neither = 0;
  for (const double opening : {38.0, 70.0})
    for (const double dx : {-15.0, 0.0, 15.0})
      for (const double dy : {-60.0, -45.0, 0.0, 45.0})
        for (const double turn : {0.0, 25.0}) {
          const Grasp grasp = MakeGrasp(part.centroid, 0, opening);
          const PoseError error{dx, dy, Rad(turn)};
          const std::optional<Outcome> expected = PreGraspOutcome(part, g, grasp, error);
          const Outcome got = sim.Run(grasp, error);
          SCOPED_TRACE("opening " + std::to_string(opening) + ", error (" + std::to_string(dx) + ", " +
                       std::to_string(dy) + ", " + std::to_string(turn) + "°)");
          if (expected) {
            EXPECT_EQ(got, *expected);
          } else {
            EXPECT_NE(got, Outcome::kJawLandsOnPart);
            EXPECT_NE(got, Outcome::kMissed);
          }
          landed += expected == Outcome::kJawLandsOnPart;
          missed += expected == Outcome::kMissed;
          neither += !expected.has_value();
        }
  EXPECT_GT(landed, 0);
  EXPECT_GT(missed, 0);
  EXPECT_GT(neither, 0);
}

// ---------------------------------------------------------------------------------------------
// Determinism and thread safety.

bool SameResult(const SimulationResult& a, const SimulationResult& b) {
  if (a.outcome != b.outcome || a.steps != b.steps || a.phases.size() != b.phases.size() ||
      a.jaw_separation != b.jaw_separation || a.contacts.size() != b.contacts.size())
    return false;
  for (size_t i = 0; i < a.phases.size(); ++i) {
    const auto &p = a.phases[i], &q = b.phases[i];
    if (p.part_pose.x != q.part_pose.x || p.part_pose.y != q.part_pose.y ||
        p.part_pose.theta != q.part_pose.theta || p.jaw1_x != q.jaw1_x || p.jaw2_x != q.jaw2_x)
      return false;
  }
  return true;
}

TEST(Simulator, DeterministicAndIndependentOfEarlierRunsAndThreads) {
  const Part part = MakePart("tape_dispenser", TapeDispenserPolygon());
  const Scene scene(part, StandardGripper(), TestSimulationOptions());
  const Grasp grasp = MakeGrasp(Vec2(75, 30), 0, 180);
  std::mt19937_64 rng(99);
  std::normal_distribution<double> n(0, 1);
  std::vector<PoseError> errors;
  for (int i = 0; i < 24; ++i) errors.push_back({0, 15 * n(rng), Rad(15) * n(rng)});

  std::vector<SimulationResult> serial(errors.size());
  {
    Simulator sim(scene);
    for (size_t i = 0; i < errors.size(); ++i) sim.Run(grasp, errors[i], &serial[i]);
  }
  // Fresh simulators, reverse order.
  for (size_t i = errors.size(); i-- > 0;) {
    const SimulationResult again = RunOnce(scene, grasp, errors[i]);
    EXPECT_TRUE(SameResult(again, serial[i])) << "sample " << i << ": " << Summary(again) << " vs "
                                              << Summary(serial[i]);
  }
  // One scene, a simulator per thread, interleaved samples.
  std::vector<SimulationResult> threaded(errors.size());
  std::vector<std::thread> threads;
  for (int t = 0; t < 3; ++t) {
    threads.emplace_back([&, t] {
      Simulator sim(scene);
      for (size_t i = t; i < errors.size(); i += 3) sim.Run(grasp, errors[i], &threaded[i]);
    });
  }
  for (auto& th : threads) th.join();
  for (size_t i = 0; i < errors.size(); ++i) {
    EXPECT_TRUE(SameResult(threaded[i], serial[i])) << "sample " << i;
    // Run's return value is the detail's outcome.
    Simulator sim(scene);
    EXPECT_EQ(sim.Run(grasp, errors[i]), serial[i].outcome) << "sample " << i;
  }
}

// ---------------------------------------------------------------------------------------------
// Invariance: moving and rotating the part and the grasp together changes no outcome; a mirrored
// part with a mirrored grasp and error gives the same outcome.

struct ScenarioSpec {
  std::string name;
  Polygon vertices;
  Gripper gripper;
  Grasp grasp;
};

std::vector<ScenarioSpec> InvarianceScenarios() {
  std::vector<ScenarioSpec> s;
  s.push_back({"tape_dispenser", TapeDispenserPolygon(), StandardGripper(0.5),
               MakeGrasp(Vec2(75, 30), 0, 180)});
  Gripper lg = StandardGripper(0.4);
  lg.jaw_length = 50;
  lg.max_opening = 150;
  s.push_back({"l_shape", LShapePolygon(), lg, MakeGrasp(Vec2(35, 30), 0.6, 130)});
  return s;
}

std::vector<PoseError> SampleErrors(std::mt19937_64& rng, int n, double position_std,
                                    double orientation_std) {
  std::normal_distribution<double> normal(0, 1);
  std::vector<PoseError> errors;
  for (int i = 0; i < n; ++i) {
    const double dy = position_std * normal(rng);
    const double dth = orientation_std * normal(rng);
    errors.push_back({0, dy, dth});
  }
  return errors;
}

TEST(Simulator, RigidMotionOfPartAndGraspChangesNoOutcome) {
  const double alpha = 1.1;
  const Vec2 offset(37.5, -212.25);
  std::mt19937_64 rng(4242);
  for (const ScenarioSpec& spec : InvarianceScenarios()) {
    const Part part = MakePart(spec.name, spec.vertices);
    const Part moved = MakePart(spec.name + "_moved", Transformed(spec.vertices, alpha, offset));
    const Scene scene(part, spec.gripper, TestSimulationOptions());
    const Scene moved_scene(moved, spec.gripper, TestSimulationOptions());
    Simulator sim(scene), moved_sim(moved_scene);
    Grasp moved_grasp = spec.grasp;
    moved_grasp.center = Rotate(spec.grasp.center, alpha) + offset;
    moved_grasp.angle = spec.grasp.angle + alpha;
    const double d = part.diameter;
    int differ = 0, pose_differ = 0;
    std::string report;
    std::vector<int> counts(kAllOutcomes.size());
    for (const PoseError& e : SampleErrors(rng, 50, 0.1 * d, Rad(15))) {
      SimulationResult a, b;
      sim.Run(spec.grasp, e, &a);
      moved_sim.Run(moved_grasp, e, &b);
      counts[static_cast<int>(a.outcome)]++;
      const std::string bad = HeldInconsistency(a, spec.vertices, spec.gripper);
      EXPECT_TRUE(bad.empty()) << spec.name << ": " << bad << "\n  " << Summary(a);
      char buf[256];
      std::snprintf(buf, sizeof buf, "  error (%.3f, %.3f, %.3f°): %s vs %s\n", e.dx, e.dy,
                    Deg(e.dtheta), Name(a.outcome).c_str(), Name(b.outcome).c_str());
      if (a.outcome != b.outcome) {
        ++differ;
        report += buf;
        continue;
      }
      // Same part pose relative to the gripper: theta differs by exactly −alpha.
      if (a.phases.size() == b.phases.size() && !a.phases.empty()) {
        const double dth = AngleDiff(b.phases.back().part_pose.theta, a.phases.back().part_pose.theta - alpha);
        if (std::abs(dth) > Rad(1.0) || std::abs(a.jaw_separation - b.jaw_separation) > 0.005 * d) {
          ++pose_differ;
          std::snprintf(buf, sizeof buf, "  error (%.3f, %.3f, %.3f°): final theta off by %.3f°, separation %.4f vs %.4f\n",
                        e.dx, e.dy, Deg(e.dtheta), Deg(dth), a.jaw_separation, b.jaw_separation);
          report += buf;
        }
      } else if (a.phases.size() != b.phases.size()) {
        ++pose_differ;
        report += buf;
      }
    }
    std::printf("[ invariance ] %-15s outcomes:", spec.name.c_str());
    for (size_t i = 0; i < counts.size(); ++i)
      if (counts[i]) std::printf(" %s %d", Name(kAllOutcomes[i]).c_str(), counts[i]);
    std::printf("\n");
    EXPECT_EQ(differ, 0) << spec.name << ":\n" << report;
    EXPECT_EQ(pose_differ, 0) << spec.name << ":\n" << report;
  }
}

TEST(Simulator, MirroredPartGivesMirroredOutcomes) {
  std::mt19937_64 rng(777);
  for (const ScenarioSpec& spec : InvarianceScenarios()) {
    Polygon mirrored;
    for (const Vec2& v : spec.vertices) mirrored.push_back(Vec2(v.x(), -v.y()));  // clockwise now
    const Part part = MakePart(spec.name, spec.vertices);
    const Part mpart = MakePart(spec.name + "_mirrored", mirrored);
    const Scene scene(part, spec.gripper, TestSimulationOptions());
    const Scene mscene(mpart, spec.gripper, TestSimulationOptions());
    Simulator sim(scene), msim(mscene);
    Grasp mgrasp = spec.grasp;
    mgrasp.center = Vec2(spec.grasp.center.x(), -spec.grasp.center.y());
    mgrasp.angle = -spec.grasp.angle;
    const double d = part.diameter;
    int differ = 0;
    std::string report;
    const int n = 200;
    // The bundled scenarios' orientation uncertainty: wider, more samples end with a jaw's tip on
    // the part, where outcomes are chaotic (they flip with every halving of the step as well).
    for (const PoseError& e : SampleErrors(rng, n, 0.1 * d, Rad(10))) {
      SimulationResult a, b;
      sim.Run(spec.grasp, e, &a);
      msim.Run(mgrasp, PoseError{e.dx, -e.dy, -e.dtheta}, &b);
      bool bad = a.outcome != b.outcome;
      if (!bad && a.phases.size() == 2 && b.phases.size() == 2) {
        // Mirrored across the closing axis: theta → −theta, y → −y.
        bad = std::abs(AngleDiff(b.phases[1].part_pose.theta, -a.phases[1].part_pose.theta)) > Rad(1.0) ||
              std::abs(a.jaw_separation - b.jaw_separation) > 0.005 * d;
      }
      if (bad) {
        ++differ;
        char buf[96];
        std::snprintf(buf, sizeof buf, "  error (%.3f, %.3f, %.3f°):\n", e.dx, e.dy, Deg(e.dtheta));
        report += buf + ("    original: " + Summary(a) + "\n    mirrored: " + Summary(b) + "\n");
      }
    }
    std::printf("[ mirror ] %-15s %d of %d samples differ\n", spec.name.c_str(), differ, n);
    // The mirrored outline is decomposed into different convex pieces, i.e. discretised
    // differently, so it is held to the same standard as a change of step: at most 1% of samples.
    if (differ > 0) std::printf("%s", report.c_str());
    EXPECT_LE(differ, n / 100) << spec.name << ": see the samples above";
  }
}

// ---------------------------------------------------------------------------------------------
// Step-size convergence: halving every step changes the outcome of at most 1% of the samples and
// the quality by less than 0.01.

TEST(Simulator, HalvingTheStepChangesAtMostOnePercentOfOutcomes) {
  std::mt19937_64 rng(20240611);
  std::vector<ScenarioSpec> specs = InvarianceScenarios();
  for (const ScenarioSpec& spec : specs) {
    const Part part = MakePart(spec.name, spec.vertices);
    SimulationOptions coarse = TestSimulationOptions(), fine = TestSimulationOptions();
    coarse.step_scale = 1.0;
    fine.step_scale = 0.5;
    const Scene cs(part, spec.gripper, coarse), fs(part, spec.gripper, fine);
    Simulator csim(cs), fsim(fs);
    const int n = 2000;
    int differ = 0, success_c = 0, success_f = 0, inconsistent = 0;
    std::vector<int> counts(kAllOutcomes.size());
    std::string report;
    for (const PoseError& e : SampleErrors(rng, n, 0.1 * part.diameter, Rad(15))) {
      SimulationResult a, b;
      csim.Run(spec.grasp, e, &a);
      fsim.Run(spec.grasp, e, &b);
      counts[static_cast<int>(a.outcome)]++;
      for (const SimulationResult* x : {&a, &b}) {
        const std::string bad = HeldInconsistency(*x, spec.vertices, spec.gripper);
        if (!bad.empty() && ++inconsistent <= 10)
          ADD_FAILURE() << spec.name << " error (" << e.dx << ", " << e.dy << ", " << Deg(e.dtheta)
                        << "°), step " << (x == &a ? "1.0" : "0.5") << ": " << bad << "\n  "
                        << Summary(*x);
      }
      success_c += a.outcome == Outcome::kForceClosure;
      success_f += b.outcome == Outcome::kForceClosure;
      if (a.outcome != b.outcome) {
        ++differ;
        char buf[96];
        std::snprintf(buf, sizeof buf, "  error (%.3f, %.3f, %.3f°):\n", e.dx, e.dy, Deg(e.dtheta));
        report += buf + ("    step 1.0: " + Summary(a) + "\n    step 0.5: " + Summary(b) + "\n");
      }
    }
    std::printf("[ step size ] %-15s %d samples: quality %.3f (step 1.0) vs %.3f (step 0.5), %d "
                "outcomes differ; outcomes at step 1.0:",
                spec.name.c_str(), n, double(success_c) / n, double(success_f) / n, differ);
    for (size_t i = 0; i < counts.size(); ++i)
      if (counts[i]) std::printf(" %s %d", Name(kAllOutcomes[i]).c_str(), counts[i]);
    std::printf("\n");
    if (differ > 0) std::printf("%s", report.c_str());
    EXPECT_LE(differ, n / 100) << spec.name << ": see the samples above";
    // docs/design.md ("Convergence"): halving the step moves the quality by less than 0.01 (2,000 common samples).
    EXPECT_LT(std::abs(success_c - success_f), 0.01 * n) << spec.name;
    EXPECT_EQ(inconsistent, 0) << spec.name << ": held outcomes with inconsistent contacts";
    EXPECT_EQ(counts[static_cast<int>(Outcome::kNotSettled)], 0) << spec.name;
  }
}

}  // namespace
}  // namespace pushgrasp
