// The sensing-accuracy trade-off (planner/tradeoff.h, `pushgrasp tradeoff`): the shared table of
// normals behind every level, the inverse query on synthetic monotone curves, the throughput
// arithmetic, the isotropic position error, the per-level validation and its winner, and exit code 2
// for bad inputs.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "cli_runner.h"
#include "pushgrasp/scenario/config.h"
#include "pushgrasp/candidates/generator.h"
#include "pushgrasp/evaluator/error.h"
#include "pushgrasp/evaluator/sampling.h"
#include "pushgrasp/planner/bandit.h"
#include "pushgrasp/planner/simulator_arms.h"
#include "pushgrasp/planner/tradeoff.h"

namespace pushgrasp {
namespace {

namespace fs = std::filesystem;
using testing::Pushgrasp;
using ::testing::HasSubstr;

constexpr double kDegree = std::numbers::pi / 180;
const std::string kConfigs = std::string(PUSHGRASP_SOURCE_DIR) + "/configs/";

fs::path TempDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("pushgrasp_tradeoff_test_" + std::to_string(getpid()) + "_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// Pose error i of a level is the level's stds times standard normal i of one shared table: the table
// is the draw at unit stds (1 length, 1 degree, 1 length).
TEST(TradeoffSharedNormals, ALevelsErrorsAreExactlyTheScaledTable) {
  const Uncertainty unit{1, kDegree, 1};
  PoseSampler table(unit, Sampler::kRandom, 7, kValidationStream);
  for (const Uncertainty& level : {Uncertainty{8.35, 5 * kDegree, 0}, Uncertainty{40, 60 * kDegree, 3},
                                  Uncertainty{2.5, 0, 2.5, true}}) {
    PoseSampler sampler(level, Sampler::kRandom, 7, kValidationStream);
    for (std::uint64_t i = 0; i < 200; ++i) {
      const PoseSample z = table.Draw(i), e = sampler.Draw(i);
      EXPECT_EQ(e.error.dy, z.error.dy * level.position_std);
      EXPECT_EQ(e.dtheta_deg, z.dtheta_deg * (level.orientation_std / kDegree));
      EXPECT_EQ(e.error.dx, z.error.dx * level.AlongAxisStd());
    }
  }
}

TEST(TradeoffIsotropic, AlongAxisStdIsThePositionStd) {
  const Uncertainty iso{12, 10 * kDegree, 0, true};
  const Uncertainty explicit_along{12, 10 * kDegree, 12, false};
  EXPECT_EQ(iso.AlongAxisStd(), 12);
  PoseSampler a(iso, Sampler::kRandom, 3), b(explicit_along, Sampler::kRandom, 3);
  PoseSampler sobol_a(iso, Sampler::kSobol, 3), sobol_b(explicit_along, Sampler::kSobol, 3);
  int moved = 0;
  for (std::uint64_t i = 0; i < 100; ++i) {
    const PoseSample x = a.Draw(i), y = b.Draw(i);
    EXPECT_EQ(x.error.dx, y.error.dx);
    EXPECT_EQ(x.error.dy, y.error.dy);
    EXPECT_EQ(x.weight, y.weight);
    EXPECT_EQ(sobol_a.Draw(i).error.dx, sobol_b.Draw(i).error.dx);
    moved += x.error.dx != 0;
  }
  EXPECT_EQ(moved, 100);  // δx is really drawn
}

TEST(TradeoffIsotropic, ConfigKeyAndTheConflictWithAlongAxisStd) {
  const Scenario s = LoadScenario(kConfigs + "default.yaml", {"uncertainty.isotropic=true"});
  EXPECT_TRUE(s.uncertainty.isotropic);
  EXPECT_EQ(s.uncertainty.AlongAxisStd(), s.uncertainty.position_std);
  try {
    LoadScenario(kConfigs + "default.yaml", {"uncertainty.isotropic=true", "uncertainty.along_axis_std=5"});
    FAIL() << "accepted isotropic with along_axis_std 5";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("uncertainty.along_axis_std"));
    EXPECT_THAT(e.what(), HasSubstr("isotropic"));
  }
}

// evaluate honours it: isotropic gives exactly the quality of along_axis_std = position_std.
TEST(TradeoffIsotropic, EvaluateHonoursIt) {
  const auto quality = [](const std::vector<std::string>& sets) {
    std::vector<std::string> args = {"evaluate", kConfigs + "default.yaml", "--samples", "150", "--json",
                                     "--set", "uncertainty.position_std=20"};
    for (const std::string& s : sets) args.insert(args.end(), {"--set", s});
    const auto run = Pushgrasp(args);
    EXPECT_EQ(run.exit_code, 0) << run.err;
    return nlohmann::json::parse(run.out);
  };
  const nlohmann::json iso = quality({"uncertainty.isotropic=true"});
  const nlohmann::json along = quality({"uncertainty.along_axis_std=20"});
  const nlohmann::json none = quality({});
  EXPECT_EQ(iso["successes"], along["successes"]);
  EXPECT_EQ(iso["outcomes"], along["outcomes"]);
  EXPECT_NE(iso["outcomes"], none["outcomes"]);  // δx changes what happens
}

// A synthetic monotone lower bound with a known crossing: the answer brackets it within the tolerance.
TEST(TradeoffInverseQuery, BisectionFindsTheCrossingOfMonotoneCurves) {
  for (const double crossing : {0.013, 0.37, 1.0, 2.9, 300.0}) {
    for (const double steepness : {0.5, 4.0}) {
      const auto lower_bound = [&](double s) { return 1 / (1 + std::pow(s / crossing, steepness) * (1 / 0.99 - 1)); };
      const ScaleQuery query;
      int calls = 0;
      const ScaleAnswer a = LargestPassingScale(
          [&](double s) {
            ++calls;
            return lower_bound(s) >= 0.99;
          },
          query);
      ASSERT_TRUE(a.reachable) << crossing;
      EXPECT_LE(a.scale, crossing * (1 + 1e-12));
      EXPECT_GT(a.failing, crossing * (1 - 1e-12));
      EXPECT_LE(a.failing / a.scale, 1 + query.relative_tolerance);
      EXPECT_EQ(a.evaluations, calls);
      EXPECT_LT(calls, 25);  // bracketing by doubling is logarithmic, bisection too
    }
  }
}

TEST(TradeoffInverseQuery, UnreachableAndEverywhere) {
  const ScaleAnswer never = LargestPassingScale([](double) { return false; }, ScaleQuery{});
  EXPECT_FALSE(never.reachable);
  EXPECT_EQ(never.scale, 0);
  EXPECT_LE(never.failing, ScaleQuery{}.smallest * 2);
  const ScaleAnswer always = LargestPassingScale([](double) { return true; }, ScaleQuery{});
  EXPECT_TRUE(always.reachable);
  EXPECT_EQ(always.scale, ScaleQuery{}.largest);
  EXPECT_TRUE(std::isinf(always.failing));
}

TEST(TradeoffThroughput, ExpectedTimePerPick) {
  EXPECT_DOUBLE_EQ(ExpectedTimePerPick(1, 0.5, 3, 10), 3.5);              // never retries
  EXPECT_DOUBLE_EQ(ExpectedTimePerPick(0.5, 1, 2, 3), 3 / 0.5 + 3 * 0.5 / 0.5);  // 9 s
  EXPECT_TRUE(std::isinf(ExpectedTimePerPick(0, 1, 2, 3)));
  // Against the process it models: attempts until the first success, each failure adding the retry.
  const double q = 0.7, sensing = 0.4, pick = 2, retry = 1.5;
  double total = 0;
  const int picks = 200000;
  std::uint64_t draw = 0;
  for (int p = 0; p < picks; ++p) {
    for (;;) {
      total += sensing + pick;
      if (CounterUniform(11, 0, draw++, 0) < q) break;
      total += retry;
    }
  }
  EXPECT_NEAR(total / picks, ExpectedTimePerPick(q, sensing, pick, retry), 0.01);
}

// Per level: the best's reported quality is a fresh evaluation of the printed grasp on the report
// stream, bit for bit; the fixed grasp's is the same when it is the best, else exactly the evaluation
// it lost with on the validation stream (reused, not re-simulated); the best is at least the fixed on
// the validation samples; the same for 1 and 2 threads.
TEST(TradeoffLevels, QualitiesAreValidationsOfThePrintedGrasps) {
  const Scenario scenario = LoadScenario(kConfigs + "rectangle.yaml", {"candidates.angle_step_deg=45"});
  const Scene scene(scenario.part, scenario.gripper, scenario.simulation);
  const std::vector<Candidate> candidates =
      GenerateCandidates(scenario.part, scenario.gripper, scenario.candidates).candidates;
  ASSERT_GT(candidates.size(), 3u);
  std::vector<AccuracyLevel> levels;
  for (double p : {5.0, 30.0})
    for (double o : {5.0, 40.0}) levels.push_back({"l", Uncertainty{p, o * kDegree, 0, true}, 0});
  TradeoffOptions options;
  options.rank.budget = 300;
  options.validation_samples = 200;
  options.seed = 5;
  const TradeoffResult one = RunTradeoff(scene, levels, candidates, std::nullopt, options, {.threads = 1});
  const TradeoffResult two = RunTradeoff(scene, levels, candidates, std::nullopt, options, {.threads = 2});
  QualityOptions validation, report;
  validation.samples = report.samples = 200;
  validation.seed = report.seed = 5;
  validation.stream = kValidationStream;
  report.stream = kReportStream;  // the reported qualities come from samples that chose nothing
  ASSERT_EQ(one.levels.size(), 4u);
  int fixed_lost = 0;
  for (std::size_t k = 0; k < 4; ++k) {
    const LevelResult& l = one.levels[k];
    const Uncertainty& u = levels[k].uncertainty;
    const QualityResult best_report = EvaluateQuality(scene, l.best.ToGrasp(), u, report);
    EXPECT_EQ(l.quality.successes, best_report.successes) << k;
    EXPECT_EQ(l.quality.outcome_counts, best_report.outcome_counts) << k;
    const QualityResult fixed_validation = EvaluateQuality(scene, one.fixed.ToGrasp(), u, validation);
    const QualityResult& fixed_expected = l.best == one.fixed ? best_report : fixed_validation;
    fixed_lost += !(l.best == one.fixed);
    EXPECT_EQ(l.fixed.samples, fixed_expected.samples) << k;
    EXPECT_EQ(l.fixed.outcome_counts, fixed_expected.outcome_counts) << k;
    EXPECT_EQ(l.fixed.ci_low, fixed_expected.ci_low) << k;
    // The winner was chosen on the validation samples: there it has at least the fixed grasp's successes.
    EXPECT_GE(EvaluateQuality(scene, l.best.ToGrasp(), u, validation).successes, fixed_validation.successes) << k;
    EXPECT_EQ(l.best, two.levels[k].best);
    EXPECT_EQ(l.quality.successes, two.levels[k].quality.successes);
    EXPECT_EQ(l.fixed.successes, two.levels[k].fixed.successes);
  }
  EXPECT_GT(fixed_lost, 0);  // the reuse was exercised
  // The fixed grasp is the most accurate level's best (level 0: 5 mm, 5°).
  EXPECT_EQ(one.fixed, one.levels[0].best);
  EXPECT_THROW(RunTradeoff(scene, {}, candidates, std::nullopt, options), InputError);
}

// The winner is the contender with the most successes on the validation samples, the earliest of
// ranking, fixed, neighbour on a tie; the fixed grasp is reported as PlanLevel says.
TEST(TradeoffLevels, TheWinnerIsTheFullValidationsChoice) {
  const Scenario scenario = LoadScenario(kConfigs + "rectangle.yaml", {"candidates.angle_step_deg=45"});
  const Scene scene(scenario.part, scenario.gripper, scenario.simulation);
  const std::vector<Candidate> candidates =
      GenerateCandidates(scenario.part, scenario.gripper, scenario.candidates).candidates;
  ASSERT_GT(candidates.size(), 3u);
  std::vector<Grasp> grasps;
  for (const Candidate& c : candidates) grasps.push_back(c.ToGrasp());
  TradeoffOptions options;
  options.rank.budget = 300;
  options.validation_samples = 250;
  options.seed = 7;
  QualityOptions validation;
  validation.samples = options.validation_samples;
  validation.seed = options.seed;
  validation.stream = kValidationStream;
  int checked = 0;
  for (const double p : {5.0, 40.0}) {
    const AccuracyLevel level{"l", Uncertainty{p, 20 * kDegree, 0, true}, 0};
    PlannerOptions rank = options.rank;
    rank.seed = options.seed;
    const SimulatorArms arms(scene, grasps, level.uncertainty, Sampler::kRandom, options.seed, kEvaluationStream);
    const Candidate& ranked = candidates[static_cast<std::size_t>(Rank(arms, rank, {.threads = 1}).recommended)];
    for (const std::size_t f : {std::size_t{0}, candidates.size() - 1}) {
      const Candidate& fixed = candidates[f];
      const Candidate& neighbour = candidates[1];
      const bool fixed_chosen_on_validation = f > 0;  // both ways of reporting a fixed grasp that loses
      const LevelResult r =
          PlanLevel(scene, level, candidates, fixed, neighbour, options, {.threads = 2}, fixed_chosen_on_validation);
      const std::vector<const Candidate*> order = {&ranked, &fixed, &neighbour};
      std::size_t expected = 0;
      std::int64_t most = -1;
      for (std::size_t i = 0; i < order.size(); ++i) {
        const std::int64_t s = EvaluateQuality(scene, order[i]->ToGrasp(), level.uncertainty, validation).successes;
        if (s > most) most = s, expected = i;
      }
      EXPECT_EQ(r.best, *order[expected]) << "std " << p << " fixed " << fixed.id << ": chosen from " << r.chosen_from;
      // The fixed grasp's report: the best's if it won; if it lost, the validation it lost with, or a
      // fresh report-stream evaluation when its validation samples had chosen it.
      QualityOptions report = validation;
      report.stream = kReportStream;
      const QualityOptions& fixed_stream = r.best == fixed || fixed_chosen_on_validation ? report : validation;
      EXPECT_EQ(r.fixed.outcome_counts, EvaluateQuality(scene, fixed.ToGrasp(), level.uncertainty, fixed_stream).outcome_counts)
          << "std " << p << " fixed " << fixed.id;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 4);
}

// `pushgrasp tradeoff` end to end on a 2 x 2 grid with the inverse query: the files, the CSV columns,
// the JSON keys, and a target answer whose interval reaches the target.
TEST(TradeoffCli, SmallGridWithTarget) {
  const fs::path dir = TempDir("grid");
  const auto run = Pushgrasp({"tradeoff", kConfigs + "rectangle.yaml", "--out", dir.string(), "--positions", "5,30",
                              "--orientations-deg", "5,40", "--budget", "200", "--validation-samples", "300",
                              "--target", "0.95", "--set", "candidates.angle_step_deg=45"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  for (const char* file : {"tradeoff.csv", "tradeoff.json", "tradeoff.html", "tradeoff_frontier.png",
                           "tradeoff_frontier.svg", "tradeoff_heatmap.png", "tradeoff_winners.png"})
    EXPECT_TRUE(fs::exists(dir / file)) << file;
  std::ifstream csv(dir / "tradeoff.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header,
            "level,name,position_std,orientation_std_deg,along_axis_std,best_id,best_center_x,best_center_y,"
            "best_angle_deg,best_opening,quality,ci_low,ci_high,successes,samples,chosen_from,fixed_id,"
            "fixed_quality,fixed_ci_low,fixed_ci_high,sensing_time_s,time_per_pick_s,fixed_time_per_pick_s");
  int rows = 0;
  for (std::string line; std::getline(csv, line);) ++rows;
  EXPECT_EQ(rows, 4);
  std::ifstream file(dir / "tradeoff.json");
  const nlohmann::json json = nlohmann::json::parse(file);
  ASSERT_EQ(json["levels"].size(), 4u);
  ASSERT_EQ(json["targets"].size(), 1u);
  const nlohmann::json& t = json["targets"][0];
  if (t["reachable"]) {
    EXPECT_GE(t["ci_low"].get<double>(), 0.95);
    EXPECT_GT(t["scale"].get<double>(), 0);
  }
  EXPECT_THAT(run.out, HasSubstr("target 0.95"));
}

TEST(TradeoffCli, SensorsRankedByTimePerPick) {
  const fs::path dir = TempDir("sensors");
  std::ofstream(dir / "sensors.yaml") << "pick_time_s: 3\nretry_time_s: 2\nsensors:\n"
                                         "  - {name: sharp, position_std: 2, orientation_std_deg: 2, sensing_time_s: 4}\n"
                                         "  - {name: blurry, position_std: 60, orientation_std_deg: 40, sensing_time_s: 0.1}\n";
  const auto run = Pushgrasp({"tradeoff", kConfigs + "rectangle.yaml", "--out", (dir / "out").string(), "--sensors",
                              (dir / "sensors.yaml").string(), "--budget", "200", "--validation-samples", "300",
                              "--set", "candidates.angle_step_deg=45"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  std::ifstream file(dir / "out" / "tradeoff.json");
  const nlohmann::json json = nlohmann::json::parse(file);
  ASSERT_EQ(json["levels"].size(), 2u);
  for (const nlohmann::json& l : json["levels"])
    EXPECT_DOUBLE_EQ(l["time_per_pick_s"].get<double>(),
                     ExpectedTimePerPick(l["quality"], l["sensing_time_s"], 3, 2));
  const double a = json["levels"][0]["time_per_pick_s"], b = json["levels"][1]["time_per_pick_s"];
  EXPECT_EQ(json["sensors_by_time_per_pick"][0], a <= b ? "sharp" : "blurry");
}

TEST(TradeoffCli, BadInputsExit2NamingTheFlagOrTheFileLineKey) {
  const fs::path dir = TempDir("bad");
  std::ofstream(dir / "typo.yaml") << "pick_time_s: 3\nsensors:\n  - name: a\n    position_std: 2\n"
                                      "    orientation_std_deg: 2\n    sensing_tme_s: 1\n";
  std::ofstream(dir / "empty.yaml") << "sensors: []\n";
  std::ofstream(dir / "wide.csv") << "id,center_x,center_y,angle_deg,opening,source\nc001,50,20,90,250,grid\n";
  const std::string config = kConfigs + "rectangle.yaml", out = (dir / "out").string();
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"--positions", ""}, "--positions"},
      {{"--orientations-deg", "5:60:0"}, "--orientations-deg"},
      {{"--target", "1.5"}, "--target"},
      {{"--target", "0"}, "--target"},
      {{"--target", "0.9,x"}, "--target"},
      {{"--target-axis", "diagonal"}, "--target-axis"},
      {{"--sensors", (dir / "typo.yaml").string()}, "typo.yaml:6: unknown key 'sensors[0].sensing_tme_s'"},
      {{"--sensors", (dir / "empty.yaml").string()}, "empty.yaml:1: sensors: must be a non-empty list"},
      {{"--sensors", (dir / "missing.yaml").string()}, "--sensors"},
      {{"--grasp", "nosuch"}, "--grasp nosuch"},
      {{"--candidates", (dir / "wide.csv").string()}, "column 'opening': must be <= gripper.max_opening (200)"},
      {{"--budget", "0"}, "--budget"},
      {{"--validation-samples", "10"}, "--validation-samples"},
  };
  for (const auto& [flags, message] : cases) {
    std::vector<std::string> args = {"tradeoff", config, "--out", out};
    args.insert(args.end(), flags.begin(), flags.end());
    const auto run = Pushgrasp(args);
    EXPECT_EQ(run.exit_code, 2) << flags[0] << ": " << run.err;
    EXPECT_THAT(run.err, HasSubstr(message)) << flags[0];
  }
}

}  // namespace
}  // namespace pushgrasp
