// The simulator against the theory of pushing (Goldberg 1993) and squeezing with frictionless jaws.
// Every expected orientation is computed here from the part's vertices, never from the simulator.
#include <gtest/gtest.h>

#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "pushgrasp/evaluator/part.h"
#include "pushgrasp/evaluator/simulator.h"
#include "test_parts.h"

namespace pushgrasp {
namespace {

using namespace pushgrasp::testing;

constexpr double kTolerance = 1.0;        // [deg] orientation after the phase vs theory
constexpr double kAmbiguous = 5.0;        // [deg] starts this close to a local maximum are skipped
constexpr double kStartOffsetDeg = 3.7;   // keeps start angles off the parts' special directions
// A descent that passes a torque arm (the pushed contact's lateral offset from the centroid, i.e.
// |dr/dψ|) under 0.25% of the diameter is as ambiguous as a start near a maximum: the part then
// creeps by a fraction of a degree per diameter of push (ω/v ≈ r_y / (ρ̄² + |r|²) for a sticking
// contact), which the settle test (0.05° over 0.05 diameters) cannot tell from rest. Such starts
// are near-degenerate (e.g. the L-shape's centroid is 0.1 beyond the end of its 25 long right
// edge); they are skipped and listed. Set to 0 to see them.
constexpr double kMinArm = 0.0025;        // [diameters]
// Jaws 20 diameters apart: a sticking contact turns the part more slowly than a frictionless one
// (ω per unit push ∝ r_y / (ρ̄² + |r|²) instead of r_y / (ρ̄² + r_y²)), and turning the tape
// dispenser by 100° at μ = 0.8 takes about 7 diameters of push. The part must not reach jaw 2.
constexpr double kPushOpening = 20;       // [diameters]

// Start orientations spread over 360° (more for the gear, whose maxima are dense).
int StartCount(const std::string& name) { return name == "gear" ? 144 : 72; }
double StartTheta(int k, int n) { return Rad(360.0 * k / n + kStartOffsetDeg); }

struct Failure {
  std::string part;
  double start_deg, expected_deg, got_deg;
  std::string outcome, note;
};

std::string Describe(const std::vector<Failure>& failures, size_t limit = 60) {
  std::ostringstream os;
  for (size_t i = 0; i < failures.size() && i < limit; ++i) {
    const Failure& f = failures[i];
    char line[256];
    std::snprintf(line, sizeof line, "  %-15s start %8.2f°  expected %8.2f°  got %8.2f°  (%+.2f°)  %s %s\n",
                  f.part.c_str(), f.start_deg, f.expected_deg, f.got_deg,
                  Deg(AngleDiff(Rad(f.got_deg), Rad(f.expected_deg))), f.outcome.c_str(),
                  f.note.c_str());
    os << line;
  }
  if (failures.size() > limit) os << "  ... and " << failures.size() - limit << " more\n";
  return os.str();
}

class PushFunction : public ::testing::TestWithParam<double> {};

// Jaw 1 pushing along +x ends with the part at the local minimum of its radius function reached by
// descending from the start: an edge flush with the jaw, the centroid's foot inside that edge. Holds
// for any friction at the jaw (Mason's voting theorem).
TEST_P(PushFunction, EndsAtTheRadiusFunctionsLocalMinimum) {
  const double mu = GetParam();
  std::vector<Failure> failures, contact_failures;
  std::string skipped_thin;
  int total = 0;
  for (const auto& [name, vertices] : AllTestPolygons()) {
    const Part part = MakePart(name, vertices);
    const Vec2 c = OwnCentroid(vertices);
    const double d = OwnDiameter(vertices);
    const Scene scene(part, LongJawGripper(d, mu), TestSimulationOptions());
    Simulator sim(scene);
    const Grasp grasp = CentredGrasp(part, 0, kPushOpening);
    const Polygon& outline = vertices;  // clang 14 cannot capture a structured binding
    const CircleFunction r = [&](double psi) { return OwnRadius(outline, c, psi); };
    const std::vector<double> maxima = LocalMaxima(r);
    int checked = 0;
    double worst = 0;
    const int n = StartCount(name);
    for (int k = 0; k < n; ++k) {
      const double theta0 = StartTheta(k, n);  // grasp.angle = 0: nominal theta is 0
      if (DistanceToNearest(PushPsi(theta0), maxima) < Rad(kAmbiguous)) continue;
      double min_arm = 0;
      const double expected = TheoryPushTheta(vertices, c, theta0, &min_arm);
      if (min_arm < kMinArm * d) {
        char buf[160];
        std::snprintf(buf, sizeof buf, "  %s start %.2f°: torque arm down to %.3f%% of D on the way to %.2f°\n",
                      name.c_str(), Deg(theta0), 100 * min_arm / d, Deg(std::remainder(expected, 2 * kPi)));
        skipped_thin += buf;
        continue;
      }
      SimulationResult result;
      sim.Run(grasp, PoseError{0, 0, theta0}, &result);
      ++checked;
      if (result.phases.empty() || result.phases[0].name != "push") {
        failures.push_back({name, Deg(theta0), Deg(expected), 0, std::string(ToString(result.outcome)),
                            "(no push phase recorded)"});
        continue;
      }
      const PhaseRecord& push = result.phases[0];
      const double got = push.part_pose.theta;
      const double err = Deg(std::abs(AngleDiff(got, expected)));
      worst = std::max(worst, err);
      if (err > kTolerance) {
        failures.push_back({name, Deg(theta0), Deg(std::remainder(expected, 2 * kPi)),
                            Deg(std::remainder(got, 2 * kPi)), std::string(ToString(result.outcome)),
                            ""});
      }
      // The pushing jaw's face touches the part's leftmost point (no skin, no gap), and the push
      // ended by settling, not by running into jaw 2.
      const Polygon placed = InGripperFrame(vertices, push.part_pose);
      double xmin = 1e300, xmax = -1e300;
      for (const Vec2& v : placed) xmin = std::min(xmin, v.x()), xmax = std::max(xmax, v.x());
      if (xmax > push.jaw2_x - 0.01 * d) {
        char note[160];
        std::snprintf(note, sizeof note,
                      "the push did not settle before the part reached jaw 2 (jaw 1 at x = %.1f "
                      "diameters, %d steps)", push.jaw1_x / d, result.steps);
        contact_failures.push_back({name, Deg(theta0), Deg(expected), Deg(got),
                                    std::string(ToString(result.outcome)), note});
      }
      if (std::abs(xmin - push.jaw1_x) > 0.005 * d) {
        char note[128];
        std::snprintf(note, sizeof note, "jaw1_x %.4f but part's min x %.4f (gap %.3f%% of diameter)",
                      push.jaw1_x, xmin, 100 * (xmin - push.jaw1_x) / d);
        contact_failures.push_back({name, Deg(theta0), Deg(expected), Deg(got),
                                    std::string(ToString(result.outcome)), note});
      }
    }
    std::printf("[ push mu=%.1f ] %-15s checked %2d of %2d starts, worst error %.3f°\n", mu,
                name.c_str(), checked, n, worst);
    EXPECT_GE(checked, 20) << name;
    total += checked;
  }
  std::printf("[ push mu=%.1f ] %d cases checked, %zu off by more than %.1f°\n", mu, total,
              failures.size(), kTolerance);
  if (!skipped_thin.empty())
    std::printf("[ push mu=%.1f ] skipped (torque arm under %.2f%% of D on the way):\n%s", mu,
                100 * kMinArm, skipped_thin.c_str());
  EXPECT_TRUE(failures.empty()) << failures.size() << " of " << total
                                << " pushes did not end at the radius function's local minimum "
                                   "(mu = " << mu << "):\n"
                                << Describe(failures);
  EXPECT_TRUE(contact_failures.empty())
      << contact_failures.size() << " pushes end with jaw 1 off the part or touching jaw 2:\n"
      << Describe(contact_failures);
}

INSTANTIATE_TEST_SUITE_P(JawFriction, PushFunction, ::testing::Values(0.0, 0.3, 0.8),
                         [](const ::testing::TestParamInfo<double>& info) {
                           return "mu" + std::to_string(static_cast<int>(info.param * 10 + 0.5)) +
                                  "tenths";
                         });

// Then jaw 2 closes with frictionless jaws: the part descends the width function along the closing
// axis (psi = −theta) from its orientation after the push to the nearest local minimum.
TEST(SqueezeFunction, FrictionlessEndsAtTheWidthFunctionsLocalMinimum) {
  std::vector<Failure> failures;
  int total = 0, not_held = 0, turned = 0;
  std::string not_held_list;
  for (const auto& [name, vertices] : AllTestPolygons()) {
    const Part part = MakePart(name, vertices);
    const double d = OwnDiameter(vertices);
    const Scene scene(part, LongJawGripper(d, 0.0), TestSimulationOptions());
    Simulator sim(scene);
    const Grasp grasp = CentredGrasp(part, 0, kPushOpening);
    const Polygon& outline = vertices;  // clang 14 cannot capture a structured binding
    const CircleFunction w = [&](double psi) { return OwnWidth(outline, psi); };
    const std::vector<double> maxima = LocalMaxima(w);
    int checked = 0;
    double worst = 0;
    const int n = StartCount(name);
    for (int k = 0; k < n; ++k) {
      const double theta0 = StartTheta(k, n);
      SimulationResult result;
      sim.Run(grasp, PoseError{0, 0, theta0}, &result);
      if (result.outcome != Outcome::kNoForceClosure) {
        ++not_held;
        char buf[96];
        std::snprintf(buf, sizeof buf, "  %s start %.2f°: %s\n", name.c_str(), Deg(theta0),
                      std::string(ToString(result.outcome)).c_str());
        not_held_list += buf;
      }
      if (result.phases.size() < 2) {
        failures.push_back({name, Deg(theta0), 0, 0, std::string(ToString(result.outcome)),
                            "(no close phase recorded)"});
        continue;
      }
      const double start = result.phases[0].part_pose.theta;  // after the push
      if (DistanceToNearest(SqueezePsi(start), maxima) < Rad(kAmbiguous)) continue;
      double min_arm = 0;
      const double expected = TheorySqueezeTheta(vertices, start, &min_arm);
      if (min_arm < kMinArm * d) {
        std::printf("[ squeeze mu=0 ] %s: skipped start %.2f° (contact offset down to %.3f%% of D)\n",
                    name.c_str(), Deg(start), 100 * min_arm / d);
        continue;
      }
      ++checked;
      const double got = result.phases[1].part_pose.theta;
      const double err = Deg(std::abs(AngleDiff(got, expected)));
      worst = std::max(worst, err);
      turned += std::abs(AngleDiff(expected, start)) > Rad(5);
      if (err > kTolerance) {
        char note[96];
        std::snprintf(note, sizeof note, "(push started at %.2f°)", Deg(theta0));
        failures.push_back({name, Deg(std::remainder(start, 2 * kPi)),
                            Deg(std::remainder(expected, 2 * kPi)),
                            Deg(std::remainder(got, 2 * kPi)), std::string(ToString(result.outcome)),
                            note});
      }
    }
    std::printf("[ squeeze mu=0 ] %-15s checked %2d of %2d starts, worst error %.3f°\n",
                name.c_str(), checked, n, worst);
    EXPECT_GE(checked, 10) << name;
    total += checked;
  }
  std::printf("[ squeeze mu=0 ] %d cases checked (%d where theory turns the part by over 5°), %zu "
              "off by more than %.1f°\n", total, turned, failures.size(), kTolerance);
  EXPECT_GE(turned, 30) << "too few squeezes that turn the part: the test would be weak";
  EXPECT_TRUE(failures.empty()) << failures.size() << " of " << total
                                << " frictionless squeezes did not end at the width function's "
                                   "local minimum (start = orientation after the push):\n"
                                << Describe(failures);
  EXPECT_EQ(not_held, 0) << "with frictionless long jaws every part should end held without force "
                            "closure (no_force_closure):\n"
                         << not_held_list;
}

// The theory code itself, on shapes whose extrema are known in closed form.
TEST(PushTheory, RadiusAndWidthExtremaOfTheRectangle) {
  const Polygon p = RectanglePolygon();  // 100 x 40, centroid (50, 20)
  const Vec2 c(50, 20);
  const CircleFunction r = [&](double psi) { return OwnRadius(p, c, psi); };
  // Minima at the four edge normals, maxima at the corner directions.
  const std::vector<double> minima = LocalMinima(r), maxima = LocalMaxima(r);
  ASSERT_EQ(minima.size(), 4u);
  ASSERT_EQ(maxima.size(), 4u);
  for (double e : {0.0, kPi / 2, kPi, 3 * kPi / 2}) EXPECT_LT(DistanceToNearest(e, minima), 1e-3);
  const double corner = std::atan2(20, 50);
  for (double e : {corner, kPi - corner, kPi + corner, -corner})
    EXPECT_LT(DistanceToNearest(e, maxima), 1e-3);
  // Pushing the rectangle at 10° turns it back flush: theta 0. At 80° (past the corner, which is
  // at 68.2° from the short edge's normal): the long edge lands, theta 90°.
  EXPECT_NEAR(AngleDiff(TheoryPushTheta(p, c, Rad(10)), 0), 0, 1e-6);
  EXPECT_NEAR(AngleDiff(TheoryPushTheta(p, c, Rad(-10)), 0), 0, 1e-6);
  // At −30° the corner (0,0) touches jaw 1 8.2° past the centroid's line: the long edge lands.
  EXPECT_NEAR(AngleDiff(TheoryPushTheta(p, c, Rad(-30)), -kPi / 2), 0, 1e-6);
  EXPECT_NEAR(AngleDiff(TheoryPushTheta(p, c, Rad(80)), kPi / 2), 0, 1e-6);
  EXPECT_NEAR(AngleDiff(TheoryPushTheta(p, c, Rad(200)), kPi), 0, 1e-6);
  // Width along the closing axis: minima 40 (theta ±90°) and 100 (theta 0, 180°); squeezing from
  // 30° goes to 0, from 60° to 90°; the maxima are the diagonals at ±21.8°.
  EXPECT_NEAR(AngleDiff(TheorySqueezeTheta(p, Rad(10)), 0), 0, 1e-6);
  EXPECT_NEAR(AngleDiff(TheorySqueezeTheta(p, Rad(30)), kPi / 2), 0, 1e-6);
  EXPECT_NEAR(AngleDiff(TheorySqueezeTheta(p, Rad(-30)), -kPi / 2), 0, 1e-6);
  const std::vector<double> wmax = LocalMaxima([&](double psi) { return OwnWidth(p, psi); });
  EXPECT_EQ(wmax.size(), 4u);
  EXPECT_LT(DistanceToNearest(std::atan2(40, 100), wmax), 1e-3);
}

TEST(PushTheory, TriangleMinimaAreEdgesWithTheCentroidsFootInside) {
  const Polygon p = TrianglePolygon();
  const Vec2 c = OwnCentroid(p);
  const CircleFunction r = [&](double psi) { return OwnRadius(p, c, psi); };
  // Every edge of a triangle is stable for the centroid (its foot lies inside every edge).
  const std::vector<double> minima = LocalMinima(r);
  ASSERT_EQ(minima.size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    const Vec2 e = p[(i + 1) % 3] - p[i];
    const double normal = std::atan2(-e.x(), e.y());  // outward normal of a ccw edge: (e.y, −e.x)
    EXPECT_LT(DistanceToNearest(normal, minima), 1e-3) << "edge " << i;
    // The push that ends on edge i has that normal pointing at jaw 1 (−x): theta = π − normal.
    const double theta_end = ThetaFromPushPsi(normal);
    EXPECT_NEAR(AngleDiff(TheoryPushTheta(p, c, theta_end + Rad(3)), theta_end), 0, 1e-6);
    EXPECT_NEAR(AngleDiff(TheoryPushTheta(p, c, theta_end - Rad(3)), theta_end), 0, 1e-6);
  }
  // The L-shape's reflex side is bridged by the hull: r uses the hull, so its minima are hull edges.
  const Polygon l = LShapePolygon();
  const Vec2 cl = OwnCentroid(l);
  const std::vector<double> lmin = LocalMinima([&](double psi) { return OwnRadius(l, cl, psi); });
  const double bridge = std::atan2(55 - 0, 45);  // normal of the hull edge (80,25)-(25,70): (45,55)
  EXPECT_LT(DistanceToNearest(bridge, lmin), 1e-3);
}

}  // namespace
}  // namespace pushgrasp
