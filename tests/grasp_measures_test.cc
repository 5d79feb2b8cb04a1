// Graded grasp measures: Ferrari–Canny ε against hand-computed planar cases (a square held face to
// face, a three-contact grasp, zero without force closure), invariance under a change of unit, the
// friction margin, contact extents, centre-of-mass offset and push stroke on synthetic final states;
// their aggregation (order statistics, thread-count independence) over real simulations.
#include "pushgrasp/evaluator/grasp_measures.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "pushgrasp/scenario/config.h"
#include "pushgrasp/evaluator/quality.h"

namespace pushgrasp {
namespace {

constexpr double kDegree = std::numbers::pi / 180;

// The 50 x 50 square {10..60} x {20..70} (centroid (35, 45)) turned by 90° and placed so that its
// centroid sits at (0, 3) in the gripper frame, scaled by `unit` (1 for mm, 0.001 for m).
struct HeldSquare {
  explicit HeldSquare(double unit) : unit(unit) {
    Polygon outline = {{10, 20}, {60, 20}, {60, 70}, {10, 70}};
    for (Vec2& v : outline) v *= unit;
    part = MakePart("square", outline);
    result.outcome = Outcome::kForceClosure;
    const Vec2 at = Vec2(0, 3) * unit - Rotate(part.centroid, 90 * kDegree);
    result.phases.push_back({"push", {at.x(), at.y(), 90 * kDegree}, -25 * unit, 60 * unit, 10});
    result.phases.push_back({"close", {at.x(), at.y(), 90 * kDegree}, -25 * unit, 25 * unit, 20});
    grasp.opening = 80 * unit;
  }
  Vec2 P(double x, double y) const { return Vec2(x, y) * unit; }
  double unit;
  Part part;
  SimulationResult result;
  Grasp grasp;
  Gripper gripper;
};

TEST(GraspMeasures, SquareHeldFaceToFaceByHand) {
  // Both faces flush: contacts at the four corners, (∓a, 3 ± a) with a = 25 about the centroid. With
  // A = a/ρ̄ the edge wrenches are (1, ±μ, ∓μA ∓' A) and (−1, ±μ, ±μA ±' A) (normal force 1 per edge). The
  // planes y = ±μ and x = ±1 each hold four of them; the only other facets (through
  // (1, −μ, (μ+1)A), (−1, μ, (μ+1)A), (1, μ, (1−μ)A) and their images) lie at
  // (1+μ)A / √(1 + A²(1+μ²)) > 1 for the square's A = a/ρ̄ ≈ 1.31. So ε = min(μ, 1).
  for (double mu : {0.3, 0.5, 0.8, 2.0}) {
    HeldSquare s(1);
    s.gripper.friction = mu;
    s.result.contacts = {{1, s.P(-25, 28), {1, 0}}, {1, s.P(-25, -22), {1, 0}},
                         {2, s.P(25, 28), {-1, 0}}, {2, s.P(25, -22), {-1, 0}}};
    const double a = 25 / s.part.mean_radius;
    ASSERT_GT((1 + mu) * a / std::sqrt(1 + a * a * (1 + mu * mu)), std::min(mu, 1.0));
    const MeasureValues v = MeasureGrasp(s.part, s.gripper, s.grasp, s.result);
    EXPECT_NEAR(Get(v, Measure::kEpsilon), std::min(mu, 1.0), 1e-9) << mu;
    EXPECT_NEAR(Get(v, Measure::kFrictionMargin), 1, 1e-8) << mu;  // overlapping faces need no friction
    EXPECT_DOUBLE_EQ(Get(v, Measure::kJaw1Extent), 50);
    EXPECT_DOUBLE_EQ(Get(v, Measure::kJaw2Extent), 50);
    EXPECT_NEAR(Get(v, Measure::kComOffset), 0, 1e-12);
    EXPECT_DOUBLE_EQ(Get(v, Measure::kPushStroke), 15);  // from −opening/2 = −40 to −25
    EXPECT_NEAR(Get(v, Measure::kFinalX), 0, 1e-12);
    EXPECT_NEAR(Get(v, Measure::kFinalY), 3, 1e-12);
    EXPECT_NEAR(Get(v, Measure::kFinalThetaDeg), 90, 1e-12);  // grasp angle 0: turned by θ itself
  }
}

TEST(GraspMeasures, ThreeContactGraspByHand) {
  // Jaw 1 flush at (−a, ±a), jaw 2 on one point (a, 0) about the centroid. With A = a/ρ̄, B = μA the
  // wrenches are (1, μ, −B ∓ A), (1, −μ, B ∓ A), (−1, μ, B), (−1, −μ, −B). Besides y = ±μ, the facets
  // nearest the origin hold jaw 2's two wrenches and (1, μ, −B − A): normal (c, B, −μ) with
  // c = −μ(B + A/2), at distance D = μh / √(μ²h² + B² + μ²), h = B + A/2. ε = min(μ, D).
  for (double mu : {0.5, 0.8, 1.0}) {
    HeldSquare s(1);
    s.gripper.friction = mu;
    s.result.contacts = {{1, s.P(-25, 28), {1, 0}}, {1, s.P(-25, -22), {1, 0}}, {2, s.P(25, 3), {-1, 0}}};
    const double a = 25 / s.part.mean_radius, b = mu * a, h = b + a / 2;
    const double d = mu * h / std::sqrt(mu * mu * h * h + b * b + mu * mu);
    if (mu >= 0.8) {
      ASSERT_LT(d, mu);
    }  // the torque facet decides, not friction alone
    const MeasureValues v = MeasureGrasp(s.part, s.gripper, s.grasp, s.result);
    EXPECT_NEAR(Get(v, Measure::kEpsilon), std::min(mu, d), 1e-9) << mu;
    EXPECT_DOUBLE_EQ(Get(v, Measure::kJaw2Extent), 0);
    EXPECT_NEAR(Get(v, Measure::kComOffset), 0, 1e-12);  // line midway between 3 and 3: the centroid
  }
}

TEST(GraspMeasures, ZeroEpsilonAndNegativeMarginWithoutForceClosure) {
  // Jaw 2's interval 40 above jaw 1's over w = 50: friction needed g/w = 0.8 > μ = 0.5.
  HeldSquare s(1);
  s.result.contacts = {{1, s.P(-25, -10), {1, 0}}, {1, s.P(-25, 0), {1, 0}},
                       {2, s.P(25, 40), {-1, 0}}, {2, s.P(25, 50), {-1, 0}}};
  const MeasureValues v = MeasureGrasp(s.part, s.gripper, s.grasp, s.result);
  EXPECT_EQ(Get(v, Measure::kEpsilon), 0);
  EXPECT_NEAR(Get(v, Measure::kFrictionMargin), 1 - 0.8 / 0.5, 1e-8);
  // Grasp line midway between the spans' middles −5 and 45: y = 20, the centroid at 3.
  EXPECT_NEAR(Get(v, Measure::kComOffset), 17, 1e-12);
  EXPECT_NEAR(Get(v, Measure::kComOffsetDiameters), 17 / s.part.diameter, 1e-12);
  EXPECT_DOUBLE_EQ(Get(v, Measure::kJaw1Extent), 10);
  // A run that failed has no measures.
  s.result.outcome = Outcome::kNotSettled;
  for (double x : MeasureGrasp(s.part, s.gripper, s.grasp, s.result)) EXPECT_TRUE(std::isnan(x));
}

TEST(GraspMeasures, FrictionMarginIsOneMinusGapOverMuTimesSeparation) {
  for (double g : {0.0, 5.0, 12.5, 20.0}) {
    HeldSquare s(1);
    s.gripper.friction = 0.5;
    s.result.contacts = {{1, s.P(-25, -10), {1, 0}}, {1, s.P(-25, 0), {1, 0}},
                         {2, s.P(25, g), {-1, 0}}, {2, s.P(25, g + 5), {-1, 0}}};
    const MeasureValues v = MeasureGrasp(s.part, s.gripper, s.grasp, s.result);
    EXPECT_NEAR(Get(v, Measure::kFrictionMargin), 1 - (g / 50) / 0.5, 1e-8) << g;
    EXPECT_EQ(Get(v, Measure::kEpsilon) > 0, g < 25) << g;
  }
}

TEST(GraspMeasures, SameInMillimetresAndMetres) {
  HeldSquare mm(1), m(0.001);
  for (HeldSquare* s : {&mm, &m})
    s->result.contacts = {{1, s->P(-25, 28), {1, 0}}, {1, s->P(-25, -2), {1, 0}}, {2, s->P(25, 10), {-1, 0}},
                          {2, s->P(25, 5), {-1, 0}}};
  const MeasureValues a = MeasureGrasp(mm.part, mm.gripper, mm.grasp, mm.result);
  const MeasureValues b = MeasureGrasp(m.part, m.gripper, m.grasp, m.result);
  EXPECT_GT(Get(a, Measure::kEpsilon), 0.01);
  for (Measure unitless : {Measure::kEpsilon, Measure::kFrictionMargin, Measure::kComOffsetDiameters})
    EXPECT_NEAR(Get(a, unitless), Get(b, unitless), 1e-9 * std::abs(Get(a, unitless)) + 1e-12) << ToString(unitless);
  for (Measure length : {Measure::kJaw1Extent, Measure::kJaw2Extent, Measure::kComOffset, Measure::kPushStroke})
    EXPECT_NEAR(Get(a, length) * 0.001, Get(b, length), 1e-12) << ToString(length);
}

TEST(SummarizeMeasure, OrderStatisticsAndOrderIndependence) {
  std::vector<double> values;
  for (int i = 100; i >= 1; --i) values.push_back(i);
  values.push_back(NAN);  // dropped
  const MeasureSummary s = SummarizeMeasure(values);
  EXPECT_EQ(s.count, 100);
  EXPECT_DOUBLE_EQ(s.mean, 50.5);
  EXPECT_EQ(s.q05, 5);
  EXPECT_EQ(s.median, 50);
  EXPECT_EQ(s.q95, 95);
  EXPECT_TRUE(std::isnan(SummarizeMeasure({}).mean));
  std::vector<double> shuffled = {0.1, 0.7, 1e-17, 0.3, 1e17, -1e17};
  const MeasureSummary a = SummarizeMeasure(shuffled);
  std::reverse(shuffled.begin(), shuffled.end());
  EXPECT_EQ(a.mean, SummarizeMeasure(shuffled).mean);
}

Scenario Load(const std::string& name, const std::vector<std::string>& sets = {}) {
  return LoadScenario(std::string(PUSHGRASP_SOURCE_DIR) + "/configs/" + name, sets);
}

TEST(QualityMeasures, RectangleAcrossItsWidthOnRealSimulations) {
  // The 120 x 40 rectangle closed across its 40 mm width at its centroid, opening 100: the long faces
  // end flush on both jaws (extent: what the jaw's flat face covers of the 120 mm edge, the 60 mm jaw
  // less its two rounded tips), the centroid
  // on the grasp line, jaw 1 travelling (100 − 40)/2 = 30 mm to the part, then at most the settle window
  // further with it (simulation.settle_travel diameters).
  const Scenario sc = Load("rectangle.yaml", {"uncertainty.position_std=0", "uncertainty.orientation_std_deg=0"});
  const Scene scene(sc.part, sc.gripper, sc.simulation);
  QualityOptions options;
  options.samples = 4;
  options.measures = true;
  const QualityResult r = EvaluateQuality(scene, sc.grasp, sc.uncertainty, options);
  ASSERT_EQ(r.successes, 4);
  EXPECT_EQ(r.measure(Measure::kEpsilon).count, 4);
  EXPECT_GT(r.measure(Measure::kEpsilon).q05, 0.1);
  EXPECT_NEAR(r.measure(Measure::kFrictionMargin).mean, 1, 1e-6);
  EXPECT_NEAR(r.measure(Measure::kJaw1Extent).mean, sc.gripper.jaw_length - 2 * sc.gripper.tip_radius, 1.0);
  EXPECT_NEAR(r.measure(Measure::kComOffset).mean, 0, 0.5);
  EXPECT_GE(r.measure(Measure::kPushStroke).q05, 29.5);
  EXPECT_LE(r.measure(Measure::kPushStroke).q95, 30 + sc.simulation.settle_travel * sc.part.diameter + 1);
}

TEST(QualityMeasures, BitIdenticalForAnyThreadCountAndOffByDefault) {
  const Scenario sc = Load("default.yaml", {"uncertainty.position_std=30", "uncertainty.orientation_std_deg=20"});
  const Scene scene(sc.part, sc.gripper, sc.simulation);
  QualityOptions options;
  options.samples = 150;
  EXPECT_EQ(EvaluateQuality(scene, sc.grasp, sc.uncertainty, options).measure(Measure::kEpsilon).count, 0);
  options.measures = true;
  const QualityResult one = EvaluateQuality(scene, sc.grasp, sc.uncertainty, options, {.threads = 1});
  const QualityResult three = EvaluateQuality(scene, sc.grasp, sc.uncertainty, options, {.threads = 3});
  ASSERT_GT(one.successes, 10);
  for (Measure m : kAllMeasures) {
    const MeasureSummary &a = one.measure(m), &b = three.measure(m);
    EXPECT_EQ(a.count, one.successes) << ToString(m);
    EXPECT_EQ(a.mean, b.mean) << ToString(m);
    EXPECT_EQ(a.q05, b.q05) << ToString(m);
    EXPECT_EQ(a.q95, b.q95) << ToString(m);
    EXPECT_LE(a.q05, a.median);
    EXPECT_LE(a.median, a.q95);
  }
}

}  // namespace
}  // namespace pushgrasp
