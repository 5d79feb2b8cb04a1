// Uncertainty beyond the pose (issue 21): friction, shape tolerance and centre of mass. Held to
// theory (the push function about the shifted centre of mass, friction's monotone effect), to
// geometry (toleranced outlines stay simple, the reused partition tiles them) and to exact replay.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cli_runner.h"
#include "pushgrasp/scenario/config.h"
#include "pushgrasp/evaluator/error.h"
#include "pushgrasp/evaluator/quality.h"
#include "pushgrasp/evaluator/variation.h"
#include "temp_dir_test.h"
#include "test_parts.h"

namespace pushgrasp {
namespace {

using namespace pushgrasp::testing;
using ::testing::HasSubstr;
using ::testing::StartsWith;

// The bundled default scenario's part, gripper, grasp and pose uncertainty.
struct DefaultScenario {
  Part part = MakePart("tape_dispenser", TapeDispenserPolygon());
  Gripper gripper;
  Grasp grasp{{75, 30}, 0, 180};
  Uncertainty pose{10, Rad(10), 0};
};

QualityOptions Options(std::int64_t samples) {
  QualityOptions o;
  o.samples = samples;
  o.seed = 7;
  return o;
}

bool SameDetail(const SimulationResult& a, const SimulationResult& b) {
  if (a.outcome != b.outcome || a.steps != b.steps || a.phases.size() != b.phases.size() ||
      a.contacts.size() != b.contacts.size() || a.jaw_separation != b.jaw_separation)
    return false;
  for (std::size_t i = 0; i < a.phases.size(); ++i) {
    const PhaseRecord &p = a.phases[i], &q = b.phases[i];
    if (p.part_pose.x != q.part_pose.x || p.part_pose.y != q.part_pose.y || p.part_pose.theta != q.part_pose.theta ||
        p.jaw1_x != q.jaw1_x || p.jaw2_x != q.jaw2_x)
      return false;
  }
  for (std::size_t i = 0; i < a.contacts.size(); ++i)
    if (a.contacts[i].point != b.contacts[i].point || a.contacts[i].normal != b.contacts[i].normal) return false;
  return true;
}

// With nothing drawn beyond the pose, a run with a variation is the nominal run bit for bit, and a
// variation that restates the nominal body (centre of mass offset 0) is too: the per-sample body is
// built exactly as the scene's, and the nominal one is restored after it.
TEST(Variation, NominalBodyAndZeroStdsAreBitIdentical) {
  const DefaultScenario d;
  const Scene scene(d.part, d.gripper);
  Simulator plain(scene), varied(scene);
  PoseSampler sampler(d.pose, Sampler::kRandom, 7);
  const VariationSampler nothing(d.part, d.gripper.friction, d.pose, 7, kEvaluationStream);
  PartVariation nominal_body;
  SetBody(d.part, PartitionIndices(d.part), &nominal_body);
  ASSERT_TRUE(nominal_body.VariesBody());
  for (std::uint64_t i = 0; i < 12; ++i) {
    const PoseError error = sampler.Draw(i).error;
    const PartVariation none = nothing.Draw(i);
    EXPECT_FALSE(none.VariesBody() || none.VariesFriction());
    SimulationResult a, b, c, e;
    plain.Run(d.grasp, error, &a);
    varied.Run(d.grasp, error, &b, &none);
    varied.Run(d.grasp, error, &c, &nominal_body);
    varied.Run(d.grasp, error, &e);  // the nominal body back after a varied run
    EXPECT_TRUE(SameDetail(a, b)) << "sample " << i;
    EXPECT_TRUE(SameDetail(a, c)) << "sample " << i;
    EXPECT_TRUE(SameDetail(a, e)) << "sample " << i;
  }
}

// With μ drawn from [0.1, 0.3] on shared pose samples the quality lies strictly between the qualities
// at fixed 0.1 and 0.3. The bundled triangle grasped at 15°, where friction matters: with less of it
// the push slides the part out past a tip more often. (Between 0.3 and 0.6 it does not: the part slides
// into a limiting equilibrium that either μ holds.)
TEST(Variation, FrictionRangeLiesBetweenItsEnds) {
  Scenario sc = LoadScenario(PUSHGRASP_SOURCE_DIR "/configs/triangle.yaml", {"grasp.angle_deg=15"});
  Gripper low = sc.gripper, high = sc.gripper;
  low.friction = 0.1;
  high.friction = 0.3;
  Uncertainty range = sc.uncertainty;
  range.friction_uniform = true;
  range.friction_low = 0.1;
  range.friction_high = 0.3;
  QualityOptions o = Options(128);
  o.seed = sc.evaluation.seed;
  const double q_low = EvaluateQuality(Scene(sc.part, low), sc.grasp, sc.uncertainty, o, {.threads = 2}).mean;
  const double q_high = EvaluateQuality(Scene(sc.part, high), sc.grasp, sc.uncertainty, o, {.threads = 2}).mean;
  const double q_range = EvaluateQuality(Scene(sc.part, low), sc.grasp, range, o, {.threads = 2}).mean;
  std::printf("[ friction ] quality at 0.1 %.4f, U[0.1, 0.3] %.4f, at 0.3 %.4f\n", q_low, q_range, q_high);
  ASSERT_LT(q_low + 0.02, q_high) << "the grasp must depend on friction for the test to say anything";
  EXPECT_LT(q_low, q_range);
  EXPECT_LT(q_range, q_high);
}

// Every toleranced outline is simple and counter-clockwise (MakePart accepts it), every vertex moved
// within the bound, and its pieces are convex and tile it.
TEST(Variation, ToleranceSamplesStaySimpleAndTiled) {
  for (const Polygon& vertices : {GearPolygon(), LShapePolygon(), TapeDispenserPolygon()}) {
    const Part part = MakePart("p", vertices);
    const double bound = 0.5 * ThinnestFeature(part.outline);
    for (const bool gaussian : {false, true}) {
      Uncertainty u;
      (gaussian ? u.shape_std : u.shape_bound) = bound;
      const VariationSampler sampler(part, 0.5, u, 3, kEvaluationStream);
      int reused = 0, redrawn = 0;
      for (std::uint64_t i = 0; i < 100; ++i) {
        const PartVariation v = sampler.Draw(i);
        ASSERT_FALSE(v.shape_rejected);
        ASSERT_EQ(v.outline.size(), part.outline.size());
        EXPECT_NO_THROW(MakePart("sample", v.outline));
        EXPECT_GT(SignedArea(v.outline), 0);
        if (!gaussian) {
          for (std::size_t k = 0; k < v.outline.size(); ++k) EXPECT_LE((v.outline[k] - part.outline[k]).norm(), bound);
        }
        double area = 0;
        for (const Polygon& piece : v.pieces) {
          EXPECT_TRUE(IsConvex(piece));
          EXPECT_LE(piece.size(), 8u);
          area += SignedArea(piece);
        }
        EXPECT_NEAR(area, SignedArea(v.outline), 1e-9 * part.area);
        EXPECT_NEAR(v.center_of_mass.x(), OwnCentroid(v.outline).x(), 1e-9 * part.diameter);
        EXPECT_NEAR(v.center_of_mass.y(), OwnCentroid(v.outline).y(), 1e-9 * part.diameter);
        reused += !v.repartitioned;
        redrawn += v.shape_draws > 1;
      }
      std::printf("[ shape ] %zu vertices, %s %.3g: %d of 100 kept the nominal partition, %d redrawn\n",
                  part.outline.size(), gaussian ? "std" : "bound", bound, reused, redrawn);
    }
  }
}

// Jaw 1 pushing a part whose centre of mass is off its area centroid ends at the local minimum of
// the radius function about the centre of mass (Goldberg 1993 with the shifted centre), not about
// the centroid: compared on starts where the two theories disagree.
TEST(Variation, ComOffsetMovesThePushFunction) {
  struct Case {
    const char* name;
    Polygon vertices;
    Vec2 offset;  // of the centre of mass from the area centroid
  };
  // Invented parts (not the bundled ones): a long bar weighted at one end, and an irregular pentagon.
  const std::vector<Case> cases = {{"bar", {{0, 0}, {100, 0}, {100, 30}, {0, 30}}, {30, 6}},
                                   {"pentagon", {{0, 0}, {70, -8}, {90, 35}, {40, 60}, {-5, 40}}, {-12, 8}}};
  int disagreeing = 0;
  for (const Case& c : cases) {
    const Part part = MakePart(c.name, c.vertices);
    const double d = part.diameter;
    const Scene scene(part, LongJawGripper(d, 0.3));
    Simulator sim(scene);
    PartVariation v;
    v.com_offset = c.offset;
    SetBody(part, PartitionIndices(part), &v);
    const Vec2 com = OwnCentroid(c.vertices) + c.offset;
    const CircleFunction r = [&](double psi) { return OwnRadius(c.vertices, com, psi); };
    const std::vector<double> maxima = LocalMaxima(r);
    const Grasp grasp = CentredGrasp(part, 0, 20);
    for (int k = 0; k < 36; ++k) {
      const double theta0 = Rad(10.0 * k + 3.7);
      if (DistanceToNearest(PushPsi(theta0), maxima) < Rad(5)) continue;
      double arm = 0;
      const double shifted = TheoryPushTheta(c.vertices, com, theta0, &arm);
      const double plain = TheoryPushTheta(c.vertices, OwnCentroid(c.vertices), theta0);
      if (arm < 0.0025 * d || std::abs(AngleDiff(shifted, plain)) < Rad(5)) continue;
      ++disagreeing;
      SimulationResult result;
      sim.Run(grasp, PoseError{0, 0, theta0}, &result, &v);
      ASSERT_FALSE(result.phases.empty());
      const double got = result.phases[0].part_pose.theta;
      EXPECT_LT(Deg(std::abs(AngleDiff(got, shifted))), 1.0)
          << c.name << " start " << Deg(theta0) << "°: expected " << Deg(std::remainder(shifted, 2 * kPi))
          << "° (about the centre of mass), got " << Deg(std::remainder(got, 2 * kPi)) << "°, centroid theory "
          << Deg(std::remainder(plain, 2 * kPi)) << "°";
    }
  }
  std::printf("[ com ] %d starts where the shifted centre changes the push function\n", disagreeing);
  EXPECT_GE(disagreeing, 6);
}

class VariationConfig : public TempDirTest {};

const char* kScenario = R"(units: mm
part:
  vertices: [[0, 0], [100, 0], [100, 50], [0, 50]]
grasp:
  center: [50, 25]
  opening: 150
uncertainty:
  position_std: 5
)";

TEST_F(VariationConfig, KeysAreRead) {
  const Scenario s = LoadScenario(Write("s.yaml", std::string(kScenario) +
                                                      "  friction: {range: [0.3, 0.6]}\n"
                                                      "  shape_tolerance: {bound: 0.5}\n"
                                                      "  com_offset: {std: 2}\n"));
  EXPECT_TRUE(s.uncertainty.friction_uniform);
  EXPECT_EQ(s.uncertainty.friction_low, 0.3);
  EXPECT_EQ(s.uncertainty.friction_high, 0.6);
  EXPECT_EQ(s.uncertainty.shape_bound, 0.5);
  EXPECT_EQ(s.uncertainty.com_offset_std, 2);
  const Scenario n = LoadScenario(Write("n.yaml", std::string(kScenario) + "  friction: {std: 0.1}\n"),
                                  {"uncertainty.shape_tolerance={std: 0.2}"});
  EXPECT_EQ(n.uncertainty.friction_std, 0.1);
  EXPECT_FALSE(n.uncertainty.friction_uniform);
  EXPECT_EQ(n.uncertainty.shape_std, 0.2);
}

TEST_F(VariationConfig, BadValuesNameFileLineAndKey) {
  struct Bad {
    std::string text, key, phrase;
  };
  const std::vector<Bad> cases = {
      {"  friction: {std: -0.1}", "uncertainty.friction.std", ">= 0"},
      {"  friction: {range: [0.6, 0.3]}", "uncertainty.friction.range", "low <= high"},
      {"  friction: {range: [-0.1, 0.3]}", "uncertainty.friction.range", "0 <= low"},
      {"  friction: {range: [0.1, 0.3], std: 0.1}", "uncertainty.friction.std", "not both"},
      {"  friction: {mean: 0.3}", "uncertainty.friction.mean", "unknown key"},
      {"  shape_tolerance: {std: -1}", "uncertainty.shape_tolerance.std", ">= 0"},
      {"  shape_tolerance: {bound: 26}", "uncertainty.shape_tolerance.bound", "half the part's thinnest feature (50"},
      {"  shape_tolerance: {std: 1, bound: 1}", "uncertainty.shape_tolerance.bound", "not both"},
      {"  com_offset: {std: .nan}", "uncertainty.com_offset.std", "finite"},
      {"  com_offset: 3", "uncertainty.com_offset", "map"},
  };
  for (const Bad& c : cases) {
    SCOPED_TRACE(c.text);
    const std::string path = Write("bad.yaml", std::string(kScenario) + c.text + "\n");
    std::string message;
    try {
      LoadScenario(path);
      ADD_FAILURE() << "loaded";
    } catch (const InputError& e) {
      message = e.what();
    }
    EXPECT_THAT(message, StartsWith(path + ":9: "));
    EXPECT_THAT(message, HasSubstr(c.key));
    EXPECT_THAT(message, HasSubstr(c.phrase));
  }
  const CliRun run = Pushgrasp({"evaluate", Write("cli.yaml", std::string(kScenario) + "  friction: {std: -1}\n")});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_THAT(run.err, HasSubstr("cli.yaml:9: uncertainty.friction.std"));
}

// A row of `evaluate --samples-out` under friction, shape and centre-of-mass uncertainty, replayed
// through `simulate --pose-error --friction --com-offset --shape-sample`, has the same outcome.
TEST_F(VariationConfig, SamplesOutRowsReplayThroughSimulate) {
  const std::string config = Write("s.yaml", std::string(R"(units: mm
part:
  vertices: [[0, 0], [80, 0], [80, 25], [25, 25], [25, 70], [0, 70]]
grasp:
  center: [40, 12]
  angle_deg: 90
  opening: 120
uncertainty:
  position_std: 8
  orientation_std_deg: 10
  friction: {range: [0.2, 0.8]}
  shape_tolerance: {std: 1.5}
  com_offset: {std: 4}
evaluation:
  seed: 5
)"));
  const std::string csv = Path("samples.csv");
  const CliRun eval = Pushgrasp({"evaluate", config, "--samples", "12", "--threads", "2", "--samples-out", csv});
  ASSERT_EQ(eval.exit_code, 0) << eval.err;
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  for (std::stringstream ss(line); std::getline(ss, line, ',');) header.push_back(line);
  const auto column = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  ASSERT_LT(column("shape_draws"), header.size());
  int rows = 0;
  std::vector<std::string> outcomes;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(cell);
    cells.resize(header.size());
    const CliRun sim = Pushgrasp({"simulate", config, "--json", "--pose-error",
                                  cells[column("dx")] + "," + cells[column("dy")] + "," + cells[column("dtheta_deg")],
                                  "--friction", cells[column("friction")], "--com-offset",
                                  cells[column("com_offset_x")] + "," + cells[column("com_offset_y")],
                                  "--shape-sample", cells[column("index")]});
    ASSERT_EQ(sim.exit_code, 0) << sim.err;
    EXPECT_EQ(nlohmann::json::parse(sim.out)["outcome"], cells[column("outcome")]) << "row " << cells[0];
    outcomes.push_back(cells[column("outcome")]);
    ++rows;
  }
  EXPECT_EQ(rows, 12);
  // Not all one outcome, or the replay would say little.
  EXPECT_NE(std::count(outcomes.begin(), outcomes.end(), "force_closure"), rows);
}

// sweep's axes beyond the pose: one row per (tolerance, friction range), the extra columns at the end,
// the pose-only cell bit-identical to `evaluate` on the same samples; a tolerance past half the thinnest
// feature is refused naming the flag.
TEST_F(VariationConfig, SweepTakesToleranceAndFrictionAxes) {
  const std::string config = Write("s.yaml", std::string(kScenario) + "  orientation_std_deg: 10\nevaluation: {seed: 3}\n");
  const std::string out = Path("sweep");
  const CliRun sweep = Pushgrasp({"sweep", config, "--out", out, "--positions", "5", "--orientations-deg", "10",
                                  "--shape-tolerance", "0,2", "--friction-range", "0.5:0.5,0.1:0.9", "--samples",
                                  "16", "--threads", "2", "--json"});
  ASSERT_EQ(sweep.exit_code, 0) << sweep.err;
  std::ifstream csv(out + "/sweep.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header,
            "position_std,orientation_std_deg,quality,ci_low,ci_high,mean,pdf_weighted,samples,along_axis_std,"
            "shape_tolerance,friction_low,friction_high");
  std::vector<std::string> rows;
  for (std::string row; std::getline(csv, row);) rows.push_back(row);
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_THAT(rows[0], ::testing::EndsWith(",0,0,0.5,0.5"));
  EXPECT_THAT(rows[3], ::testing::EndsWith(",0,2,0.1,0.9"));
  // μ uniform in [0.5, 0.5] is μ = 0.5 (the gripper's default): the cell equals plain evaluate.
  const CliRun eval = Pushgrasp({"evaluate", config, "--samples", "16", "--json"});
  ASSERT_EQ(eval.exit_code, 0) << eval.err;
  const nlohmann::json cell = nlohmann::json::parse(sweep.out)["cells"][0];
  EXPECT_EQ(cell["quality"], nlohmann::json::parse(eval.out)["quality"]);
  const CliRun bad = Pushgrasp({"sweep", config, "--out", out, "--shape-tolerance", "30"});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.err, HasSubstr("--shape-tolerance: 30 is more than half the part's thinnest feature (50)"));
}

}  // namespace
}  // namespace pushgrasp
