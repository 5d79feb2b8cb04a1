// The sensing-accuracy trade-off (planner/tradeoff.h, `pushgrasp tradeoff`): the shared table of
// normals behind every level, the inverse query on synthetic monotone curves, the throughput
// arithmetic, the isotropic position error, the per-level validation and its winner, and exit code 2
// for bad inputs.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <sstream>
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
#include "pushgrasp/drawing/tradeoff_report.h"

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
    // Level 0 chose the fixed grasp and reported it on the report stream; a grasp found elsewhere may
    // have beaten it there since (CrossValidate), which leaves that report.
    const QualityResult& fixed_expected =
        l.best == one.fixed || k == 0 ? EvaluateQuality(scene, one.fixed.ToGrasp(), u, report) : fixed_validation;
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
  // The fixed grasp is the most accurate level's own winner (level 0: 5 mm, 5°), unless a grasp found
  // elsewhere beat it there.
  EXPECT_TRUE(one.fixed == one.levels[0].best || one.levels[0].chosen_from == "study");
  EXPECT_EQ(one.fixed_found_at, "l");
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
            "fixed_quality,fixed_ci_low,fixed_ci_high,sensing_time_s,time_per_pick_s,fixed_time_per_pick_s,"
            "found_at,ranking_samples,certified");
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
                                         "  - {name: sharp, position_std: 2, orientation_std_deg: 2, along_axis_std: 2, sensing_time_s: 4}\n"
                                         "  - {name: blurry, position_std: 60, orientation_std_deg: 40, along_axis_std: 60, "
                                         "sensing_time_s: 0.1}\n";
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

// With mass properties the study maximises the lift: the report quotes the lift's quality, the one
// its time per pick counts, not the force-closure rate beside it.
TEST(TradeoffCli, WithALiftTheReportQuotesTheLiftsQuality) {
  const fs::path dir = TempDir("sensors_lift");
  std::ofstream(dir / "sensors.yaml") << "pick_time_s: 3\nretry_time_s: 2\nsensors:\n"
                                         "  - {name: sharp, position_std: 2, orientation_std_deg: 2, along_axis_std: 2, sensing_time_s: 4}\n";
  const auto run = Pushgrasp({"tradeoff", kConfigs + "default.yaml", "--out", (dir / "out").string(), "--sensors",
                              (dir / "sensors.yaml").string(), "--budget", "200", "--validation-samples", "300",
                              "--set", "candidates.angle_step_deg=45", "--set", "part.thickness=5", "--set",
                              "part.density=2700", "--set", "gripper.grip_force=5"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  std::ifstream file(dir / "out" / "tradeoff.json");
  const nlohmann::json level = nlohmann::json::parse(file)["levels"][0];
  ASSERT_TRUE(level.contains("lift_quality"));
  ASSERT_NE(level["lift_quality"], level["quality"]) << "a grip force this low must drop some grasps";
  std::ifstream html_file(dir / "out" / "tradeoff.html");
  const std::string html((std::istreambuf_iterator<char>(html_file)), std::istreambuf_iterator<char>());
  char lift[64];
  std::snprintf(lift, sizeof lift, "at quality %.4f", level["lift_quality"].get<double>());
  EXPECT_THAT(html, HasSubstr(lift));
  EXPECT_THAT(html, HasSubstr("every quality is the lift's"));
}

// A study where nothing ever succeeds recommends no sensor (its times per pick are all infinite).
TEST(TradeoffReport, NoSensorIsRecommendedWhenNoneGivesASuccessfulPick) {
  TradeoffReportInput in;
  const double never = std::numeric_limits<double>::infinity();
  in.levels = {{"camera_a", 5, 4, 5, "c206", "camera_a", 0, 0, 0.01, 0, 0, 0.01, never},
               {"camera_b", 10, 8, 10, "c043", "camera_b", 0, 0, 0.01, 0, 0, 0.01, never}};
  in.table_order = {0, 1};
  const std::string sentence = TradeoffRecommendation(in);
  EXPECT_THAT(sentence, HasSubstr("No sensor gives a successful pick"));
  EXPECT_THAT(sentence, ::testing::Not(HasSubstr("Choose")));
}

TEST(TradeoffCli, BadInputsExit2NamingTheFlagOrTheFileLineKey) {
  const fs::path dir = TempDir("bad");
  std::ofstream(dir / "typo.yaml") << "pick_time_s: 3\nsensors:\n  - name: a\n    position_std: 2\n"
                                      "    orientation_std_deg: 2\n    sensing_tme_s: 1\n";
  std::ofstream(dir / "no_along.yaml") << "pick_time_s: 3\nsensors:\n  - name: a\n    position_std: 2\n"
                                          "    orientation_std_deg: 2\n";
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
      {{"--sensors", (dir / "no_along.yaml").string()}, "no_along.yaml:3: sensors[0].along_axis_std: missing"},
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

// A part invented for these tests (no bundled scenario has it): a stepped plate, 60 × 35 mm with a
// 20 × 15 mm step cut from one corner.
std::string SteppedPlateScenario(const fs::path& dir) {
  const fs::path path = dir / "stepped_plate.yaml";
  std::ofstream(path) << "units: mm\npart:\n  name: stepped_plate\n"
                         "  vertices: [[0, 0], [60, 0], [60, 20], [40, 20], [40, 35], [0, 35]]\n"
                         "gripper: {jaw_length: 60, jaw_thickness: 10, max_opening: 150, friction: 0.5}\n"
                         "grasp: {angle_deg: 0}\n"
                         "uncertainty: {position_std: 4, orientation_std_deg: 5, along_axis_std: 0}\n"
                         "candidates: {angle_step_deg: 45}\n"
                         "evaluation: {samples: 100, seed: 1}\n";
  return path.string();
}

struct Study {
  std::string name;
  Scenario scenario;
  std::vector<AccuracyLevel> levels;
};

// A grid and a sensors study on a bundled part and on the invented one.
std::vector<Study> Studies(const fs::path& dir) {
  std::vector<Study> studies;
  for (const std::string& config : {kConfigs + "rectangle.yaml", SteppedPlateScenario(dir)}) {
    const Scenario scenario = LoadScenario(config, {"candidates.angle_step_deg=45"});
    Study grid{config + " grid", scenario, {}};
    for (double p : {3.0, 12.0, 30.0})
      for (double o : {5.0, 15.0})
        grid.levels.push_back({"p" + std::to_string(p) + "_o" + std::to_string(o), Uncertainty{p, o * kDegree, 0}, 0});
    Study sensors{config + " sensors", scenario, {}};
    sensors.levels = {{"sharp", Uncertainty{2, 2 * kDegree, 2}, 1.5}, {"mid", Uncertainty{8, 6 * kDegree, 8}, 0.8},
                      {"blurry", Uncertainty{25, 20 * kDegree, 25}, 0.2}};
    studies.push_back(grid);
    studies.push_back(sensors);
  }
  return studies;
}

TradeoffOptions SmallStudyOptions() {
  TradeoffOptions options;
  options.rank.budget = 300;
  options.validation_samples = 300;
  options.seed = 3;
  return options;
}

struct SolvedStudy {
  Study study;
  std::vector<Candidate> candidates;
  TradeoffResult result;
};

// The studies solved once (with an inverse query, so that its grasp joins the cross-validation) and
// shared by the tests below.
const std::vector<SolvedStudy>& SolvedStudies() {
  static const std::vector<SolvedStudy> solved = [] {
    std::vector<SolvedStudy> all;
    for (const Study& study : Studies(TempDir("studies"))) {
      const Scene scene(study.scenario.part, study.scenario.gripper, study.scenario.simulation);
      std::vector<Candidate> candidates =
          GenerateCandidates(study.scenario.part, study.scenario.gripper, study.scenario.candidates).candidates;
      const TargetQueries queries{{0.9}, ScaleAxis::kRay, Uncertainty{4, 4 * kDegree, 0}};
      TradeoffResult result =
          RunTradeoff(scene, study.levels, candidates, std::nullopt, SmallStudyOptions(), {.threads = 2}, queries);
      all.push_back({study, std::move(candidates), std::move(result)});
    }
    return all;
  }();
  return solved;
}

// The study's choice at every level is exact on the validation samples: every grasp the study chose
// anywhere (levels' winners, the fixed grasp, the inverse query's grasp) was validated there, none has
// more successes than the reported best, a grasp stopped early had already failed as often as the
// best (it could not have won) or its z = 4 upper bound lay below the best's rate, every count is EvaluateQuality's on the same samples, and no validated
// grasp's interval lies above the reported best's (reported on fresh samples).
TEST(TradeoffCrossValidation, NoLevelsBestIsBeatenByAGraspTheStudyValidated) {
  const TradeoffOptions options = SmallStudyOptions();
  QualityOptions validation;
  validation.seed = options.seed;
  validation.stream = kValidationStream;
  int replaced = 0, stopped = 0;
  for (const auto& [study, candidates, result] : SolvedStudies()) {
    const Scene scene(study.scenario.part, study.scenario.gripper, study.scenario.simulation);
    ASSERT_EQ(result.targets.size(), 1u);
    std::vector<Candidate> chosen = {result.fixed};
    for (const LevelResult& l : result.levels) chosen.push_back(l.best);
    for (const TargetAnswer& t : result.targets)
      if (t.at) chosen.push_back(t.at->best);
    replaced += result.cross.replaced;
    for (const LevelResult& l : result.levels) {
      const auto best = std::find_if(l.validated.begin(), l.validated.end(), [&](const LevelValidation& v) {
        return v.grasp == l.best && v.samples == options.validation_samples;
      });
      ASSERT_NE(best, l.validated.end()) << study.name << " " << l.level.name;
      for (const Candidate& c : chosen)
        EXPECT_TRUE(std::any_of(l.validated.begin(), l.validated.end(), [&](const LevelValidation& v) { return v.grasp == c; }))
            << study.name << " " << l.level.name << ": " << c.id << " not validated";
      for (const LevelValidation& v : l.validated) {
        EXPECT_LE(v.successes, best->successes) << study.name << " " << l.level.name << ": " << v.grasp.id;
        if (v.samples < options.validation_samples) {
          ++stopped;
          const bool cannot_win = v.samples - v.successes >= options.validation_samples - best->successes;
          const bool bound_below =
              v.samples > 0 && WilsonInterval(static_cast<double>(v.successes), static_cast<double>(v.samples), 4).high <
                                   static_cast<double>(best->successes) / static_cast<double>(options.validation_samples);
          EXPECT_TRUE(cannot_win || bound_below) << v.grasp.id;
        }
        if (v.samples > 0) {
          validation.samples = v.samples;  // the first v.samples of the stream
          EXPECT_EQ(EvaluateQuality(scene, v.grasp.ToGrasp(), l.level.uncertainty, validation).successes, v.successes)
              << study.name << " " << l.level.name << ": " << v.grasp.id;
        }
        // Nor beyond the intervals on fresh samples: its interval reaches the reported best's.
        if (v.samples == options.validation_samples) {
          EXPECT_LE(WilsonInterval(static_cast<double>(v.successes), static_cast<double>(v.samples)).low,
                    l.quality.ci_high)
              << study.name << " " << l.level.name << ": " << v.grasp.id << " above the reported best " << l.best.id;
        }
      }
      if (l.chosen_from == "study") {
        EXPECT_NE(l.found_at, l.level.name);
      }
    }
  }
  EXPECT_GT(stopped, 0);  // the early stop was exercised
  std::printf("levels whose own winner a grasp found elsewhere beat: %d\n", replaced);
}

// More accurate sensing (every std at most the other level's) never reports a lower best beyond the
// two intervals, and the less accurate level's winner was validated at the more accurate level.
TEST(TradeoffCrossValidation, MoreAccurateSensingNeverReportsALowerBest) {
  int pairs = 0;
  for (const auto& [study, candidates, result] : SolvedStudies()) {
    for (const LevelResult& a : result.levels)
      for (const LevelResult& b : result.levels) {
        const Uncertainty &ua = a.level.uncertainty, &ub = b.level.uncertainty;
        if (&a == &b || ua.position_std > ub.position_std || ua.orientation_std > ub.orientation_std ||
            ua.AlongAxisStd() > ub.AlongAxisStd())
          continue;  // a is not more accurate than b
        ++pairs;
        EXPECT_TRUE(std::any_of(a.validated.begin(), a.validated.end(),
                                [&](const LevelValidation& v) { return v.grasp == b.best; }))
            << study.name << ": " << b.best.id << " of " << b.level.name << " not validated at " << a.level.name;
        EXPECT_GE(a.quality.ci_high, b.quality.ci_low)
            << study.name << ": " << a.level.name << " reports " << a.quality.mean << ", less accurate "
            << b.level.name << " " << b.quality.mean;
      }
  }
  EXPECT_GE(pairs, 20);
}

// The same seed gives the same study at 1 and 2 threads, the cross-validation's early stops included.
TEST(TradeoffCrossValidation, IdenticalAtAnyThreadCount) {
  const auto& [study, candidates, two] = SolvedStudies()[2];  // the invented part's grid, at 2 threads
  const Scene scene(study.scenario.part, study.scenario.gripper, study.scenario.simulation);
  const TargetQueries queries{{0.9}, ScaleAxis::kRay, Uncertainty{4, 4 * kDegree, 0}};
  const TradeoffResult one =
      RunTradeoff(scene, study.levels, candidates, std::nullopt, SmallStudyOptions(), {.threads = 1}, queries);
  ASSERT_EQ(one.levels.size(), two.levels.size());
  EXPECT_EQ(one.samples, two.samples);
  for (std::size_t k = 0; k < one.levels.size(); ++k) {
    EXPECT_EQ(one.levels[k].best, two.levels[k].best);
    EXPECT_EQ(one.levels[k].found_at, two.levels[k].found_at);
    EXPECT_EQ(one.levels[k].quality.successes, two.levels[k].quality.successes);
    ASSERT_EQ(one.levels[k].validated.size(), two.levels[k].validated.size());
    for (std::size_t i = 0; i < one.levels[k].validated.size(); ++i) {
      EXPECT_EQ(one.levels[k].validated[i].successes, two.levels[k].validated[i].successes);
      EXPECT_EQ(one.levels[k].validated[i].samples, two.levels[k].validated[i].samples);
    }
  }
}

// The ranking's budget follows the certificate: at a level where a few candidates are far ahead it
// stops certified well before the cap; with a cap of its pulls it stops there, uncertified.
TEST(TradeoffRankingBudget, StopsWhenCertifiedWithACap) {
  const Scenario scenario = LoadScenario(kConfigs + "rectangle.yaml", {"candidates.angle_step_deg=45"});
  const Scene scene(scenario.part, scenario.gripper, scenario.simulation);
  const std::vector<Candidate> candidates =
      GenerateCandidates(scenario.part, scenario.gripper, scenario.candidates).candidates;
  TradeoffOptions options;
  options.rank.budget = 20000;
  options.rank.epsilon = 0.05;
  options.validation_samples = 100;
  const AccuracyLevel level{"sharp", Uncertainty{1, 1 * kDegree, 0}, 0};
  const LevelResult certified = PlanLevel(scene, level, candidates, std::nullopt, std::nullopt, options, {.threads = 2});
  EXPECT_TRUE(certified.certified);
  EXPECT_LT(certified.ranking_samples, options.rank.budget);
  options.rank.budget = certified.ranking_samples / 2;
  const LevelResult capped = PlanLevel(scene, level, candidates, std::nullopt, std::nullopt, options, {.threads = 2});
  EXPECT_FALSE(capped.certified);
  EXPECT_EQ(capped.ranking_samples, options.rank.budget);
}

// The report of a sensors study: the recommendation names the sensor with the shortest time per pick,
// its time and quality; the frontier names every sensor with its along-axis std beside a zoom on
// qualities above 0.95; the page holds the sentence and the along-axis column.
TEST(TradeoffReport, RecommendsTheSensorWithTheShortestTimePerPick) {
  TradeoffReportInput in;
  in.title = "cameras.yaml";
  in.part_name = "part";
  in.fixed_id = "c206";
  in.levels = {{"camera_a", 5, 4, 5, "c206", "camera_a", 0.998, 0.993, 0.999, 0.998, 0.993, 0.999, 5.52},
               {"camera_b", 10, 8, 10, "c043", "camera_b", 0.918, 0.899, 0.933, 0.854, 0.83, 0.87, 5.17}};
  in.table_order = {1, 0};
  const std::string sentence = TradeoffRecommendation(in);
  EXPECT_THAT(sentence, HasSubstr("Choose camera_b"));
  EXPECT_THAT(sentence, HasSubstr("5.17 s"));
  EXPECT_THAT(sentence, HasSubstr("0.9180"));
  EXPECT_THAT(sentence, HasSubstr("next: camera_a, 5.52 s"));
  const LineChart frontier = TradeoffFrontier(in);
  ASSERT_EQ(frontier.panels.size(), 2u);
  EXPECT_EQ(frontier.panels[1].y_min, 0.95);
  EXPECT_THAT(frontier.panels[0].series[0].labels, ::testing::ElementsAre("camera_a (along 5)", "camera_b (along 10)"));
  const fs::path dir = TempDir("report");
  const std::string png = (dir / "frontier.png").string();
  WriteLineChart(frontier, png);
  std::ostringstream html;
  WriteTradeoffReport(html, in, {{"frontier", png}});
  EXPECT_THAT(html.str(), HasSubstr(sentence));
  EXPECT_THAT(html.str(), HasSubstr("<th>along-axis std</th>"));
  EXPECT_THAT(html.str(), HasSubstr("data:image/png;base64,"));
  LineChart bad = frontier;
  bad.panels[1].y_max = 0.9;  // below y_min
  EXPECT_THROW(WriteLineChart(bad, png), InputError);
  bad = frontier;
  bad.panels[0].series[0].labels.pop_back();
  EXPECT_THROW(WriteLineChart(bad, png), InputError);
}

}  // namespace
}  // namespace pushgrasp
