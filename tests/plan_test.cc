// The NLopt refinement and the plan pipeline: bounds from the neighbours, a deterministic objective,
// the NLopt wrapper's failures, "never reported worse", known best grasps, and `pushgrasp plan`.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli_runner.h"
#include "pushgrasp/scenario/config.h"
#include "pushgrasp/candidates/generator.h"
#include "pushgrasp/drawing/plan_report.h"
#include "pushgrasp/evaluator/error.h"
#include "pushgrasp/planner/plan.h"
#include "pushgrasp/planner/refine.h"
#include "pushgrasp/planner/tradeoff.h"
#include "planner/src/box_maximizer.h"  // internal: MaximizeInBox
#include "planner/src/ties.h"           // internal: the tie rule

namespace pushgrasp {
namespace {

using testing::Pushgrasp;
using ::testing::HasSubstr;

const std::string kConfigs = std::string(PUSHGRASP_SOURCE_DIR) + "/configs/";

// The 120 x 40 rectangle with enough clearance that the opening never limits it: the best grasp
// closes across the short width (angle 90° or 270°) through the middle.
const std::vector<std::string> kRectangleSets = {"--set", "uncertainty.position_std=20", "--set",
                                                 "candidates.clearance=80"};
// Small but real settings, so that a plan takes a few seconds.
const std::vector<std::string> kQuick = {"--budget", "3000", "--set", "refine.max_evaluations=25",
                                         "--set",    "refine.samples=200", "--set", "plan.top=3"};

std::vector<std::string> Concat(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

struct Fixture {
  Scenario scenario;
  Scene scene;
  std::vector<Candidate> candidates;
  explicit Fixture(const std::vector<std::string>& sets)
      : scenario(LoadScenario(kConfigs + "rectangle.yaml", sets)),
        scene(scenario.part, scenario.gripper, scenario.simulation),
        candidates(GenerateCandidates(scenario.part, scenario.gripper, scenario.candidates).candidates) {}
  const Candidate& At(double angle_deg, double lateral) const {
    for (const Candidate& c : candidates) {
      const GraspPlacement p = PlacementOf(scenario.part, c);
      if (std::abs(p.angle_deg - angle_deg) < 1e-6 && std::abs(p.lateral - lateral) < 1e-6) return c;
    }
    throw std::logic_error("no such candidate");
  }
};

double AngleDistance(double a, double b) {
  const double d = std::abs(std::remainder(a - b, 360.0));
  return d;
}

TEST(PlacementTest, PlaceGraspInvertsPlacementOf) {
  const Fixture f({"candidates.clearance=80"});
  for (const Candidate& c : f.candidates) {
    const Candidate back = PlaceGrasp(f.scenario.part, f.scenario.gripper, PlacementOf(f.scenario.part, c));
    EXPECT_NEAR((back.center - c.center).norm(), 0, 1e-9) << c.id;
    EXPECT_NEAR(back.opening, c.opening, 1e-9) << c.id;
  }
}

TEST(NeighbourBoundsTest, SpanTheNeighbouringCandidates) {
  const Fixture f({"candidates.clearance=80"});  // angles every 15°, 7 offsets over the 120 mm length
  const Candidate& start = f.At(90, 0);
  const PlacementBounds b = NeighbourBounds(f.scenario.part, f.scenario.gripper, start, f.candidates);
  EXPECT_NEAR(b.angle_deg.low, 75, 1e-9);
  EXPECT_NEAR(b.angle_deg.high, 105, 1e-9);
  EXPECT_NEAR(b.lateral.low, -20, 1e-9);  // offsets 20 mm apart
  EXPECT_NEAR(b.lateral.high, 20, 1e-9);
  EXPECT_NEAR(b.clearance.low, 40, 1e-9);                 // half the start's 80
  EXPECT_NEAR(b.clearance.high, 200 - 40, 1e-9);          // all the gripper opens past the width
  // At 0° the lower neighbour is 345°: the bounds reach across 0°.
  const PlacementBounds zero = NeighbourBounds(f.scenario.part, f.scenario.gripper, f.At(0, 0), f.candidates);
  EXPECT_NEAR(zero.angle_deg.low, -15, 1e-9);
  EXPECT_NEAR(zero.angle_deg.high, 15, 1e-9);
}

TEST(RefineObjectiveTest, EpsilonBreaksTiesBelowOneSuccessWorth) {
  const Fixture f({"candidates.clearance=80"});
  RefineOptions with, without;
  with.samples = without.samples = 200;
  without.epsilon_tie_break = false;
  const ExecutionContext two{.threads = 2};
  const RefineObjective tie(f.scene, f.scenario.uncertainty, with, two), plain(f.scene, f.scenario.uncertainty, without, two);
  std::vector<double> values, rates;
  for (double angle : {0.0, 30.0, 60.0, 90.0}) {
    const double rate = plain(f.At(angle, 0)), value = tie(f.At(angle, 0));
    // The success count is unchanged; the ε term lies in [0, 1/samples).
    EXPECT_EQ(std::floor(rate * 200 + 0.5), std::floor(value * 200 + 1e-9)) << angle;
    EXPECT_GE(value, rate) << angle;
    EXPECT_LT(value - rate, 1.0 / 200) << angle;
    if (rate > 0) {
      EXPECT_GT(value, rate) << angle << ": a grasp with successes has ε > 0";
    }
    values.push_back(value);
    rates.push_back(rate);
  }
  // So the order by success count is kept.
  for (std::size_t a = 0; a < values.size(); ++a)
    for (std::size_t b = 0; b < values.size(); ++b) {
      if (rates[a] > rates[b]) {
        EXPECT_GT(values[a], values[b]) << a << " " << b;
      }
    }
}

TEST(RefineObjectiveTest, SeesTheSamePoseErrorsAtEveryEvaluation) {
  const Fixture f({"candidates.clearance=80"});
  std::vector<std::vector<PoseError>> seen(3);
  int evaluation = 0;
  RefineOptions options;
  options.samples = 150;
  options.epsilon_tie_break = false;  // the success rate alone, to compare with EvaluateQuality's
  options.sample_sink = [&](const SampleRecord& r) { seen[evaluation].push_back(r.sample.error); };
  const RefineObjective objective(f.scene, f.scenario.uncertainty, options, {.threads = 2});
  const double first = objective(f.At(90, 0));
  evaluation = 1;
  objective(f.At(60, 0));
  evaluation = 2;
  const double again = objective(f.At(90, 0));
  EXPECT_EQ(first, again);
  for (int e = 1; e < 3; ++e) {
    ASSERT_EQ(seen[e].size(), seen[0].size());
    for (std::size_t i = 0; i < seen[0].size(); ++i) {
      EXPECT_EQ(seen[e][i].dx, seen[0][i].dx);
      EXPECT_EQ(seen[e][i].dy, seen[0][i].dy);
      EXPECT_EQ(seen[e][i].dtheta, seen[0][i].dtheta);
    }
  }
  // Its errors are the refinement stream's, not the ranking's or the validation's.
  QualityOptions q;
  q.samples = 150;
  q.stream = kRefinementStream;
  EXPECT_EQ(first, EvaluateQuality(f.scene, f.At(90, 0).ToGrasp(), f.scenario.uncertainty, q).mean);
}

TEST(MaximizeInBoxTest, EveryAlgorithmFindsTheTopOfASmoothHill) {
  for (const std::string name : {"LN_SBPLX", "LN_NELDERMEAD", "LN_COBYLA", "LN_BOBYQA", "LN_NEWUOA_BOUND",
                                 "LN_PRAXIS", "GN_DIRECT", "GN_DIRECT_L", "GN_CRS2_LM"}) {
    BoxProblem p{{0, 0}, {-1, -1}, {1, 1}, {0.25, 0.25}, {1e-4, 1e-4}, 2000};
    std::vector<double> best;
    double best_value = -1e9;
    MaximizeInBox(name, p, [&](const std::vector<double>& x) {
      const double v = -(x[0] - 0.3) * (x[0] - 0.3) - (x[1] + 0.2) * (x[1] + 0.2);
      if (v > best_value) best_value = v, best = x;
      return v;
    });
    EXPECT_NEAR(best[0], 0.3, 0.01) << name;
    EXPECT_NEAR(best[1], -0.2, 0.01) << name;
  }
}

TEST(MaximizeInBoxTest, FailuresAreClearErrors) {
  // NLopt refuses bounds with low > high: a runtime_error naming NLopt and the algorithm.
  const BoxProblem bad{{0}, {1}, {0}, {0.1}, {1e-3}, 10};
  try {
    MaximizeInBox("LN_SBPLX", bad, [](const std::vector<double>&) { return 0.0; });
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("NLopt LN_SBPLX failed"), std::string::npos) << e.what();
  }
  // What the objective throws comes through as it was, not as an NLopt failure.
  const BoxProblem ok{{0}, {-1}, {1}, {0.1}, {1e-3}, 10};
  EXPECT_THROW(MaximizeInBox("LN_SBPLX", ok, [](const std::vector<double>&) -> double { throw std::out_of_range("x"); }),
               std::out_of_range);
  EXPECT_THROW(MaximizeInBox("LD_LBFGS", ok, [](const std::vector<double>&) { return 0.0; }), InputError);
}

TEST(RefineTest, StaysInItsBoundsAndNeverLosesTheStart) {
  const Fixture f({"uncertainty.position_std=30"});  // opening limits it: refinement has room to win
  const Candidate& start = f.At(90, 0);
  RefineOptions options;
  options.samples = 200;
  options.max_evaluations = 30;
  int progress_calls = 0;
  ExecutionContext context;
  context.progress = [&](std::string_view stage, std::int64_t done, std::int64_t total) {
    ++progress_calls;
    EXPECT_EQ(stage, "refine");
    EXPECT_LE(done, total);
  };
  const RefineResult r = Refine(f.scene, f.scenario.uncertainty, start, f.candidates, options, context);
  EXPECT_GE(r.best_objective, r.start_objective);
  EXPECT_GT(r.best_objective, r.start_objective) << "a clearance of 0.2 d is too small at 10 deg";
  EXPECT_LE(r.evaluations, options.max_evaluations);
  EXPECT_EQ(progress_calls, r.evaluations);
  EXPECT_EQ(r.samples, r.evaluations * options.samples);
  EXPECT_TRUE(r.bounds.angle_deg.Contains(r.best_placement.angle_deg));
  EXPECT_TRUE(r.bounds.lateral.Contains(r.best_placement.lateral));
  EXPECT_TRUE(r.bounds.clearance.Contains(r.best_placement.clearance));
  EXPECT_EQ(r.best.id, start.id + "r");
  // The best objective is what the objective says of the best grasp.
  EXPECT_EQ(r.best_objective, RefineObjective(f.scene, f.scenario.uncertainty, options)(r.best));
}

TEST(RefineTest, RejectsBoundsThatExcludeTheStartAndBadSettings) {
  const Fixture f({});
  const Candidate& start = f.At(90, 0);
  RefineOptions options;
  options.angle_deg_bounds = Range{0, 10};
  try {
    Refine(f.scene, f.scenario.uncertainty, start, f.candidates, options);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("angle_deg_bounds [0, 10] must contain the start's angle_deg 90"),
              std::string::npos)
        << e.what();
  }
  options = {};
  options.max_evaluations = 0;
  EXPECT_THROW(Refine(f.scene, f.scenario.uncertainty, start, f.candidates, options), InputError);
  options = {};
  options.algorithm = "GN_NOPE";
  EXPECT_THROW(Refine(f.scene, f.scenario.uncertainty, start, f.candidates, options), InputError);
}

TEST(PlanTest, TheRefinedGraspIsNeverReportedWorse) {
  for (const char* std : {"uncertainty.position_std=10", "uncertainty.position_std=30"}) {
    const Fixture f({std});
    PlanOptions options;
    options.rank.budget = 2000;
    options.refine.samples = 200;
    options.refine.max_evaluations = 20;
    options.top = 2;
    options.tie_break = TieBreak::kNone;  // a tie-break may choose a third grasp: this is about the refinement
    for (std::uint64_t seed : {1, 2}) {
      options.seed = seed;
      const PlanResult r = Plan(f.scene, f.scenario.uncertainty, f.candidates, options);
      ASSERT_TRUE(r.refinement_ran);
      EXPECT_GE(r.best.validation.successes, r.recommended.validation.successes) << std << " seed " << seed;
      EXPECT_EQ(r.refined_won, r.refined.validation.successes > r.recommended.validation.successes);
      EXPECT_EQ(r.best.candidate, r.refined_won ? r.refined.candidate : r.recommended.candidate);
      EXPECT_EQ(r.best.validation.samples, 2000);
      // The recommendation's validation is the top list's first row (one grasp, one estimate).
      EXPECT_EQ(r.top.front().candidate, r.recommended.candidate);
      EXPECT_EQ(r.top.front().validation.successes, r.recommended.validation.successes);
      EXPECT_EQ(r.samples, r.ranking.samples + r.refinement.samples + r.stages.back().samples);
    }
  }
}

TEST(PlanTest, NoCandidatesAndBadOptionsAreInputErrors) {
  const Fixture f({});
  PlanOptions options;
  EXPECT_THROW(Plan(f.scene, f.scenario.uncertainty, {}, options), InputError);
  options.validation_samples = 500;  // below the honest minimum
  EXPECT_THROW(Plan(f.scene, f.scenario.uncertainty, f.candidates, options), InputError);
}

// ---------------------------------------------------------------------------------------------
// `pushgrasp plan`, end to end.

nlohmann::json PlanJson(const std::vector<std::string>& args) {
  const testing::CliRun run = Pushgrasp(Concat({"plan", "--json"}, args));
  EXPECT_EQ(run.exit_code, 0) << run.err;
  return nlohmann::json::parse(run.out);
}

TEST(PlanCliTest, FindsTheShortWidthOfALongRectangleThroughItsMiddle) {
  const nlohmann::json j = PlanJson(Concat(Concat({kConfigs + "rectangle.yaml"}, kRectangleSets), kQuick));
  const nlohmann::json& grasp = j["best"]["grasp"];
  const double angle = grasp["angle_deg"];
  EXPECT_LE(std::min(AngleDistance(angle, 90), AngleDistance(angle, 270)), 5.0) << j.dump(1);
  EXPECT_NEAR(grasp["center"][0].get<double>(), 60, 12) << "through the middle of the 120 mm length";
  EXPECT_NEAR(grasp["center"][1].get<double>(), 20, 1);
  EXPECT_GT(j["best"]["quality"].get<double>(), 0.97);
}

TEST(PlanCliTest, FindsTheOnePairOfParallelEdgesOfATrapezoid) {
  const nlohmann::json j = PlanJson(Concat({kConfigs + "rectangle.yaml", "--set",
                                            "part.vertices=[[0,0],[100,0],[75,40],[25,40]]", "--set",
                                            "candidates.clearance=60"},
                                           kQuick));
  const double angle = j["best"]["grasp"]["angle_deg"];
  EXPECT_LE(std::min(AngleDistance(angle, 90), AngleDistance(angle, 270)), 8.0) << j.dump(1);
  EXPECT_GT(j["best"]["quality"].get<double>(), 0.97);
}

TEST(PlanCliTest, JsonHasTheIssuesKeysAndPlanJsonMatchesIt) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("pushgrasp_plan_" + std::to_string(getpid()));
  fs::remove_all(dir);
  const nlohmann::json j = PlanJson(Concat({kConfigs + "rectangle.yaml", "--out", (dir / "sub").string()}, kQuick));
  const nlohmann::json& best = j["best"];
  for (const char* key : {"quality", "ci_low", "ci_high", "refined"}) EXPECT_TRUE(best.contains(key)) << key;
  ASSERT_EQ(best["grasp"]["center"].size(), 2u);
  EXPECT_TRUE(best["grasp"].contains("angle_deg"));
  EXPECT_TRUE(best["grasp"].contains("opening"));
  EXPECT_LE(best["ci_low"].get<double>(), best["quality"].get<double>());
  EXPECT_GE(best["ci_high"].get<double>(), best["quality"].get<double>());
  EXPECT_EQ(best["samples"], 2000);
  ASSERT_EQ(j["top"].size(), 3u);  // plan.top=3
  for (const auto& row : j["top"]) EXPECT_EQ(row["samples"], 2000);
  EXPECT_EQ(j["samples"]["rank"], 3000);
  EXPECT_EQ(j["samples"]["total"].get<long long>(),
            j["samples"]["rank"].get<long long>() + j["samples"]["refine"].get<long long>() +
                j["samples"]["validate"].get<long long>());
  for (const char* stage : {"rank", "refine", "validate", "total"}) EXPECT_TRUE(j["seconds"].contains(stage));
  std::ifstream file(dir / "sub" / "plan.json");
  ASSERT_TRUE(file) << "plan.json written";
  nlohmann::json written = nlohmann::json::parse(file);
  nlohmann::json printed = j;
  for (nlohmann::json* k : {&written, &printed}) k->erase("seconds");
  EXPECT_EQ(written, printed);
  fs::remove_all(dir);
}

// A validated grasp with the given quality interval and secondary scores.
ValidatedGrasp Synthetic(const std::string& id, double mean, double low, double high, double robustness = NAN,
                         double epsilon_q05 = NAN, double com_offset = NAN) {
  ValidatedGrasp g;
  g.candidate.id = id;
  g.validation.mean = mean;
  g.validation.ci_low = low;
  g.validation.ci_high = high;
  g.robustness.mean = robustness;
  g.validation.measures[static_cast<int>(Measure::kEpsilon)].q05 = epsilon_q05;
  g.validation.measures[static_cast<int>(Measure::kComOffsetDiameters)].mean = com_offset;
  return g;
}

TEST(TieBreak, OverlappingIntervalsAreTiedWithTheBest) {
  const std::vector<ValidatedGrasp> grasps = {Synthetic("a", 0.990, 0.985, 0.994), Synthetic("b", 0.999, 0.996, 1.0),
                                              Synthetic("c", 0.980, 0.970, 0.9955), Synthetic("d", 0.997, 0.993, 0.999),
                                              Synthetic("e", 0.999, 0.996, 1.0)};
  // b is best (first of the two at 0.999); a ends below b's 0.996, c's 0.9955 too; d and e overlap.
  EXPECT_EQ(TiedWithBest(grasps), (std::vector<int>{1, 3, 4}));
  EXPECT_EQ(TiedWithBest({Synthetic("only", 0.5, 0.4, 0.6)}), (std::vector<int>{0}));
}

TEST(TieBreak, KeysInOrderEachNarrowingTheField) {
  // Robustness first: c and d hold 0.97 at k× the error; c's ε quantile is higher.
  std::vector<ValidatedGrasp> g = {Synthetic("a", 1, 0.998, 1, 0.95, 0.30, 0.01),
                                   Synthetic("b", 1, 0.998, 1, 0.90, 0.40, 0.00),
                                   Synthetic("c", 1, 0.998, 1, 0.97, 0.25, 0.20),
                                   Synthetic("d", 1, 0.998, 1, 0.97, 0.20, 0.00)};
  const std::vector<int> all = {0, 1, 2, 3};
  TieBreakChoice c = BreakTie(g, all, TieBreak::kRobustness);
  EXPECT_EQ(c.chosen, 2);
  EXPECT_EQ(c.decided_by, "epsilon");
  c = BreakTie(g, all, TieBreak::kEpsilon);
  EXPECT_EQ(c.chosen, 1);
  EXPECT_EQ(c.decided_by, "epsilon");
  c = BreakTie(g, all, TieBreak::kComOffset);  // b and d at offset 0; d holds more at k×
  EXPECT_EQ(c.chosen, 3);
  EXPECT_EQ(c.decided_by, "robustness");
  // A single key that settles it, and a grasp not measured (NaN) counts as worst.
  g[0].robustness.mean = 0.99;
  c = BreakTie(g, all, TieBreak::kRobustness);
  EXPECT_EQ(c.chosen, 0);
  EXPECT_EQ(c.decided_by, "robustness");
  g[0].robustness.mean = NAN;
  EXPECT_EQ(BreakTie(g, {0, 1}, TieBreak::kRobustness).chosen, 1);
  // Equal on every key: the first listed (the highest quality), decided by quality.
  const std::vector<ValidatedGrasp> same = {Synthetic("x", 1, 0.99, 1, 0.9, 0.2, 0.1), Synthetic("y", 1, 0.99, 1, 0.9, 0.2, 0.1)};
  EXPECT_EQ(BreakTie(same, {1, 0}, TieBreak::kRobustness).chosen, 1);
  EXPECT_EQ(BreakTie(same, {1, 0}, TieBreak::kRobustness).decided_by, "quality");
  EXPECT_EQ(TieBreakKeys(TieBreak::kComOffset), (std::vector<std::string_view>{"com_offset", "robustness", "epsilon"}));
  EXPECT_TRUE(TieBreakKeys(TieBreak::kNone).empty());
  EXPECT_EQ(TieBreakFromString("epsilon"), TieBreak::kEpsilon);
  EXPECT_FALSE(TieBreakFromString("luck").has_value());
}

// A tied grasp with a breaking scale (and the other secondary scores as Synthetic takes them).
ValidatedGrasp Breaking(const std::string& id, double scale, double com_offset, double epsilon_q05) {
  ValidatedGrasp g = Synthetic(id, 1, 0.998, 1, NAN, epsilon_q05, com_offset);
  g.breaking.scale = scale;
  g.breaking.failing = scale * 1.04;
  g.breaking.evaluations = 6;
  return g;
}

TEST(TieBreak, BreakingScaleFirstThenComOffsetThenEpsilon) {
  EXPECT_EQ(PlanOptions{}.tie_break, TieBreak::kBreakingScale);  // the default
  EXPECT_EQ(TieBreakFromString("breaking_scale"), TieBreak::kBreakingScale);
  EXPECT_EQ(TieBreakKeys(TieBreak::kBreakingScale),
            (std::vector<std::string_view>{"breaking_scale", "com_offset", "epsilon"}));
  // a breaks least far out; b, c and d share the largest scale; c and d the smallest offset; d the higher ε.
  std::vector<ValidatedGrasp> g = {Breaking("a", 2.0, 0.00, 0.50), Breaking("b", 2.5, 0.20, 0.40),
                                   Breaking("c", 2.5, 0.05, 0.10), Breaking("d", 2.5, 0.05, 0.20)};
  TieBreakChoice c = BreakTie(g, {0, 1, 2, 3}, TieBreak::kBreakingScale);
  EXPECT_EQ(c.chosen, 3);
  EXPECT_EQ(c.decided_by, "epsilon");
  c = BreakTie(g, {0, 1, 2}, TieBreak::kBreakingScale);
  EXPECT_EQ(c.chosen, 2);
  EXPECT_EQ(c.decided_by, "com_offset");
  g[0].breaking.scale = 2.6;  // now a breaks furthest out, whatever its other scores
  c = BreakTie(g, {0, 1, 2, 3}, TieBreak::kBreakingScale);
  EXPECT_EQ(c.chosen, 0);
  EXPECT_EQ(c.decided_by, "breaking_scale");
  g[0].breaking = {};  // not measured: worst
  EXPECT_EQ(BreakTie(g, {0, 1}, TieBreak::kBreakingScale).chosen, 1);
  // The ranking's choice keeps the robustness rule (its tie step costs about what the ranking did).
  EXPECT_EQ(RankingTieBreak(TieBreak::kBreakingScale), TieBreak::kRobustness);
  EXPECT_EQ(RankingTieBreak(TieBreak::kEpsilon), TieBreak::kEpsilon);
}

// A quality that is `high` below `edge` × the uncertainty and `low` beyond: the lower bound passes
// the target exactly below the edge.
QualityResult Step(double scale, double edge) {
  QualityResult q;
  q.samples = 500;
  q.ci_low = scale < edge ? 0.99 : 0.90;
  return q;
}

TEST(TieBreak, BreakingScalesBisectToTheEdgeAndStopGraspsThatCannotWin) {
  const std::vector<double> edges = {2.6, 1.7, 3.1, 3.1, 40.0};
  std::vector<std::pair<int, double>> asked;
  const std::vector<BreakingScale> b = BreakingScales(
      5, [&](int k, double s) { return asked.emplace_back(k, s), Step(s, edges[k]); }, 0.98);
  ASSERT_EQ(b.size(), 5u);
  // Grasp 0 is searched in full: its bracket holds its edge within 5%, as LargestPassingScale finds it.
  const ScaleAnswer alone = LargestPassingScale([](double s) { return s < 2.6; }, ScaleQuery{2, 1.0 / 1024, 1024, 0.05});
  EXPECT_EQ(b[0].scale, alone.scale);
  EXPECT_EQ(b[0].failing, alone.failing);
  EXPECT_LT(b[0].scale, 2.6);
  EXPECT_GE(b[0].failing, 2.6);
  EXPECT_LE(b[0].failing / b[0].scale, 1.05);
  EXPECT_EQ(b[0].samples, 500 * b[0].evaluations);
  // Grasp 1 fails at 2, already below grasp 0's 2.6: one evaluation, then no more.
  EXPECT_EQ(b[1].evaluations, 1);
  EXPECT_EQ(b[1].scale, 0);
  EXPECT_EQ(b[1].failing, 2);
  // Grasps 2 and 3 share their edge: the same search, the same scale, a tie the next keys decide.
  EXPECT_LT(b[2].scale, 3.1);
  EXPECT_GE(b[2].failing, 3.1);
  EXPECT_EQ(b[2].scale, b[3].scale);
  EXPECT_EQ(b[2].evaluations, b[3].evaluations);
  // Grasp 4 breaks far out, found by doubling, then bisected.
  EXPECT_LT(b[4].scale, 40);
  EXPECT_GE(b[4].failing, 40);
  EXPECT_LE(b[4].failing / b[4].scale, 1.05);
  int evaluations = 0;
  for (const BreakingScale& x : b) evaluations += x.evaluations;
  EXPECT_EQ(evaluations, static_cast<int>(asked.size()));
  // The largest breaking scale does not depend on the order the grasps are searched in; the losers'
  // brackets do (searched after grasp 4, grasp 3 stops once it fails at 4).
  const std::vector<BreakingScale> reversed = BreakingScales(
      5, [&](int k, double s) { return Step(s, edges[4 - k]); }, 0.98);
  EXPECT_EQ(reversed[0].scale, b[4].scale);
  EXPECT_EQ(reversed[0].failing, b[4].failing);
  EXPECT_EQ(reversed[1].scale, 2);
  EXPECT_EQ(reversed[1].failing, 4);
  // Never failing up to 1024: the failing scale stays infinite.
  const std::vector<BreakingScale> always = BreakingScales(1, [](int, double s) { return Step(s, 1e9); }, 0.98);
  EXPECT_EQ(always[0].scale, 1024);
  EXPECT_TRUE(std::isinf(always[0].failing));
}

// Where the lift decides success, a scale passes on the lift's lower bound, not force closure's.
TEST(TieBreak, BreakingScalesCountTheSuccessThePlanCounts) {
  const auto lifted = [](int, double s) {
    QualityResult q = Step(s, 1e9);  // force closure passes everywhere
    q.success = Success::kLift;
    q.lift_ci_low = s < 3 ? 0.99 : 0.5;  // the lift breaks at 3
    return q;
  };
  const std::vector<BreakingScale> b = BreakingScales(1, lifted, 0.98);
  EXPECT_LT(b[0].scale, 3);
  EXPECT_GE(b[0].failing, 3);
}

// The failure limit of a breaking-scale evaluation: one failure more and the lower bound misses the
// target, and so it does for an evaluation stopped there, at any count of samples up to the full one.
TEST(TieBreak, BreakingEvaluationsStopOnceTheirFailuresRuleOutTheTarget) {
  for (const std::int64_t n : {500, 2000})
    for (const double target : {0.5, 0.9, 0.98}) {
      const std::int64_t f = MostFailuresPassing(n, target);
      ASSERT_GE(f, 0);
      EXPECT_GE(WilsonInterval(static_cast<double>(n - f), static_cast<double>(n)).low, target);
      EXPECT_LT(WilsonInterval(static_cast<double>(n - f - 1), static_cast<double>(n)).low, target);
      for (std::int64_t stopped = f + 1; stopped <= n; ++stopped)
        ASSERT_LT(WilsonInterval(static_cast<double>(stopped - f - 1), static_cast<double>(stopped)).low, target)
            << n << " " << target << " " << stopped;
    }
  EXPECT_EQ(MostFailuresPassing(500, WilsonInterval(500, 500).low), 0);
  EXPECT_EQ(MostFailuresPassing(500, 0.995), -1);  // unreachable: every evaluation fails

  // On real evaluations: every scale passes or fails as without the limit, on fewer samples.
  const Scenario sc = LoadScenario(kConfigs + "default.yaml");
  const Scene scene(sc.part, sc.gripper, sc.simulation);
  QualityOptions full;
  full.samples = 500;
  full.stream = kValidationStream;
  QualityOptions limited = full;
  limited.failure_limit = MostFailuresPassing(500, 0.98);
  int stopped = 0;
  for (const double s : {1.0, 2.0, 4.0, 8.0}) {
    const QualityResult a = EvaluateQuality(scene, sc.grasp, ScaledUncertainty(sc.uncertainty, s), full);
    const QualityResult b = EvaluateQuality(scene, sc.grasp, ScaledUncertainty(sc.uncertainty, s), limited);
    EXPECT_EQ(a.ci_low >= 0.98, b.ci_low >= 0.98) << s;
    EXPECT_LE(b.samples, a.samples);
    stopped += b.samples < a.samples;
  }
  EXPECT_GE(stopped, 2);  // the test stops evaluations
}

TEST(TieBreak, TheTargetMustBeReachableByTheSamplesPerScale) {
  PlanOptions o;
  EXPECT_FALSE(o.Validate());
  o.target = 0.995;  // 500/500 successes show at most 0.9924
  FieldError e = o.Validate();
  EXPECT_EQ(e.field, "target");
  EXPECT_THAT(e.problem, HasSubstr("plan.breaking_samples = 500"));
  o.breaking_samples = 2000;  // 2000/2000: 0.9981
  EXPECT_FALSE(o.Validate());
  o.target = 0;
  EXPECT_EQ(o.Validate().field, "target");
  o.target = 0.98;
  o.breaking_samples = 99;
  EXPECT_EQ(o.Validate().field, "breaking_samples");
}

TEST(PlanReport, QualitiesWithTheDigitsTheirSamplesSupportNeverRoundedToOne) {
  EXPECT_EQ(QualityText(1999.0 / 2000, 2000), "0.9995");
  EXPECT_EQ(QualityText(1.0, 2000), "1.0000");
  EXPECT_EQ(QualityText(0.93, 400), "0.930");
  EXPECT_EQ(QualityText(0.97, 100), "0.97");
  EXPECT_EQ(QualityText(999.0 / 1000, 1000), "0.999");
  EXPECT_EQ(QualityText(99999.0 / 100000, 100000), "0.99999");
  EXPECT_EQ(QualityText(0.99997, 1000), "0.99997");  // an interval's bound: not 1.000
  EXPECT_EQ(QualityText(0.0003, 1000), "0.0003");     // nor 0.000
  EXPECT_EQ(QualityText(0.0, 1000), "0.000");
  EXPECT_EQ(ZeroIfNegligible(-2.816e-15, 150), 0.0);
  EXPECT_EQ(ZeroIfNegligible(0.01, 150), 0.01);
}

TEST(PlanCliTest, SelfDescribingPlanWithTheChoiceAndTheGraspInRobotTerms) {
  const nlohmann::json j =
      PlanJson(Concat({kConfigs + "rectangle.yaml", "--set", "gripper.friction=0.6"}, kQuick));
  EXPECT_EQ(j["effective"]["gripper"]["friction"], 0.6);  // after --set, not the file's
  EXPECT_EQ(j["effective"]["plan"]["tie_break"], "breaking_scale");
  EXPECT_EQ(j["effective"]["planner"]["budget"], 3000);
  EXPECT_EQ(j["effective"]["part"]["outline"].size(), 4u);
  EXPECT_TRUE(j.contains("version"));
  EXPECT_THAT(j["command_line"].get<std::string>(), HasSubstr("--set gripper.friction=0.6"));
  const nlohmann::json& tied = j["choice"]["tied"];
  ASSERT_GE(tied.size(), 1u);
  if (tied.size() > 1) {
    EXPECT_TRUE(j["choice"]["decided_by"].is_string());
    EXPECT_TRUE(j["best"].contains("breaking_scale"));
    // Every tied grasp's breaking scale, in the order of `tied`, bracketed; none above the pick's.
    const nlohmann::json& scales = j["choice"]["breaking_scales"];
    ASSERT_EQ(scales.size(), tied.size());
    for (std::size_t k = 0; k < tied.size(); ++k) {
      EXPECT_EQ(scales[k]["id"], tied[k]);
      if (scales[k]["failing_scale"].is_number()) {
        EXPECT_LT(scales[k]["scale"].get<double>(), scales[k]["failing_scale"].get<double>());
      }
      EXPECT_LE(scales[k]["scale"].get<double>(), j["best"]["breaking_scale"]["scale"].get<double>());
      // Each evaluation at least a block of 64; a failing one may stop before its 500.
      EXPECT_LE(scales[k]["samples"].get<long long>(), scales[k]["evaluations"].get<long long>() * 500);
      EXPECT_GE(scales[k]["samples"].get<long long>(), scales[k]["evaluations"].get<long long>() * 64);
    }
  }
  const nlohmann::json& robot = j["best"]["robot"];
  EXPECT_NEAR(robot["com_offset_from_grip_line"]["mean"].get<double>(),
              j["best"]["measures"]["com_offset"]["mean"].get<double>(), 1e-12);
  const double opening = j["best"]["grasp"]["opening"];
  const double a = j["best"]["grasp"]["angle_deg"].get<double>() * std::acos(-1.0) / 180;
  EXPECT_NEAR(robot["jaw2_face_start"][0].get<double>() - robot["jaw1_face_start"][0].get<double>(),
              opening * std::cos(a), 1e-9);
  EXPECT_NEAR(robot["push_direction"][1].get<double>(), std::sin(a), 1e-12);
  // The jaws end the part's width apart (40 or 120 for the rectangle, more on a slant), and jaw 1
  // travels no further than the opening less that width: per sample stroke + separation = opening −
  // jaw 2's travel, so the means obey it too.
  const double separation = robot["final_jaw_separation"]["q05"];
  EXPECT_GE(separation, 40 - 1.0);
  EXPECT_LE(robot["final_jaw_separation"]["q95"].get<double>(), opening);
  EXPECT_GT(robot["push_stroke"]["median"].get<double>(), 0);
  EXPECT_LE(robot["push_stroke"]["mean"].get<double>() + robot["final_jaw_separation"]["mean"].get<double>(),
            opening + 1e-9);
  EXPECT_GT(j["best"]["measures"]["epsilon"]["q05"].get<double>(), 0);
}

TEST(PlanCliTest, ASeedGivesTheSamePlanAtOneAndTwoThreads) {
  const std::vector<std::string> args = Concat({kConfigs + "rectangle.yaml", "--seed", "7"}, kQuick);
  nlohmann::json one = PlanJson(Concat(args, {"--threads", "1"}));
  nlohmann::json two = PlanJson(Concat(args, {"--threads", "2"}));
  for (nlohmann::json* j : {&one, &two}) {
    j->erase("seconds");
    j->erase("threads");
    j->erase("command_line");
    j->erase("record");  // its argv names the thread count
  }
  EXPECT_EQ(one, two);
}

TEST(PlanCliTest, TheTimeLimitStopsTheRanking) {
  const nlohmann::json j = PlanJson({kConfigs + "rectangle.yaml", "--budget", "100000000", "--time-limit", "1",
                                     "--set", "refine.samples=100", "--set", "plan.top=1"});
  EXPECT_EQ(j["ranking"]["stop_reason"], "time_limit");
  EXPECT_LT(j["samples"]["rank"].get<long long>(), 100000000);
}

TEST(PlanCliTest, ProgressOnlyWhenStderrIsATerminal) {
  const std::vector<std::string> args = Concat({"plan", kConfigs + "rectangle.yaml"}, kQuick);
  const testing::CliRun piped = Pushgrasp(args);
  ASSERT_EQ(piped.exit_code, 0) << piped.err;
  EXPECT_EQ(piped.err, "");
  // script(1) gives the command a pseudo-terminal; its output is the terminal's.
  const testing::CliRun tty =
      testing::RunCommand("script -qec " + testing::Quote(testing::PushgraspCommand(args)) + " /dev/null");
  ASSERT_EQ(tty.exit_code, 0) << tty.err;
  for (const char* stage : {"plan: rank: ", "plan: refine: ", "plan: validate: "})
    EXPECT_NE(tty.out.find(stage), std::string::npos) << stage << " in\n" << tty.out;
  EXPECT_NE(tty.out.find("evaluations"), std::string::npos);
  EXPECT_NE(tty.out.find("best grasp"), std::string::npos);
}

TEST(PlanCliTest, BadSettingsAreUsageErrors) {
  const std::string config = kConfigs + "rectangle.yaml";
  const struct {
    std::vector<std::string> args;
    std::string message;
  } cases[] = {
      {{"--set", "refine.algorithm=LN_FOO"}, "refine.algorithm: must be one of LN_SBPLX"},
      {{"--set", "refine.max_evaluations=0"}, "refine.max_evaluations: must be an integer from 1 to 2147483647"},
      {{"--set", "refine.angle_deg_bounds=[1, 2]", "--budget", "300", "--set", "plan.top=1"},
       "refine.angle_deg_bounds [1, 2] must contain the start's angle_deg"},
      {{"--set", "refine.lateral_bounds=[5, 1]"}, "refine.lateral_bounds: must be [low, high] with low <= high"},
      {{"--set", "plan.validation_samples=100"}, "plan.validation_samples: must be an integer from 2000 to 1000000000000"},
      {{"--budget", "0"}, "--budget 0: must be an integer from 1 to 1000000000000"},
      {{"--time-limit", "-1"}, "--time-limit -1: must be a number of seconds >= 0"},
      {{"--set", "planner.policy=uniform", "--budget", "10"}, "--budget 10: must be"},
      {{"--set", "gripper.max_opening=30", "--set", "grasp.opening=20", "--set", "accept_unusual_sizes=true"},
       "no feasible candidate grasp"},
      {{"--set", "gripper.max_opening=30", "--set", "grasp.opening=20"}, "accept_unusual_sizes: true"},
  };
  for (const auto& c : cases) {
    const testing::CliRun run = Pushgrasp(Concat({"plan", config}, c.args));
    EXPECT_EQ(run.exit_code, 2) << c.message << "\n" << run.err;
    EXPECT_NE(run.err.find(c.message), std::string::npos) << run.err;
    EXPECT_TRUE(run.out.empty()) << run.out;
  }
}

}  // namespace
}  // namespace pushgrasp
