// `engine` and `fallbacks` in the JSON of rank, plan and tradeoff (issue 29): the event engine's
// samples handed to Box2D, counted over every sample the command simulated, the same at any thread
// count, and equal to what `evaluate` counts on the same samples.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>
#include <string>
#include <vector>

#include "pushgrasp/scenario/config.h"

#include "cli_runner.h"
#include "temp_dir_test.h"

namespace pushgrasp {
namespace {

using testing::CliRun;
using testing::Pushgrasp;

// A C-shaped part with a step budget shorter than most of its pushes: the event engine falls back on
// about two thirds of the samples at its own grasp (tests/fixtures/fallbacks/c_part.yaml).
const std::string kFixtures = std::string(PUSHGRASP_SOURCE_DIR) + "/tests/fixtures/fallbacks/";
const std::vector<std::string> kEvents = {"--set", "simulation.engine=events"};
const std::vector<std::string> kBox2d = {"--set", "simulation.engine=box2d"};

std::vector<std::string> Concat(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

nlohmann::json RunJson(const std::vector<std::string>& args) {
  const CliRun run = Pushgrasp(args);
  EXPECT_EQ(run.exit_code, 0) << run.err;
  return run.exit_code == 0 ? nlohmann::json::parse(run.out) : nlohmann::json::object();
}

// What may differ between runs at different thread counts: the timing and the command line (also the
// record's argv).
nlohmann::json WithoutTiming(nlohmann::json j) {
  for (const char* key : {"threads", "seconds", "command_line", "record"}) j.erase(key);
  if (j.contains("targets"))
    for (nlohmann::json& t : j["targets"]) t.erase("seconds");
  return j;
}

class FallbacksCli : public testing::TempDirTest {
 protected:
  // The scenario's own grasp (at 90°) as the only candidate: its samples fall back (pushes longer
  // than the budget), so every stage counts some.
  static std::string OwnGraspCandidate() { return kFixtures + "own_grasp.csv"; }
  const std::string scenario_ = kFixtures + "c_part.yaml";
};

// One arm, the scenario's own grasp: pull j is evaluate's sample j, and the tie rule's measurement of
// the one arm is evaluate's first choice.samples samples.
TEST_F(FallbacksCli, RankCountsTheRankingsAndTheChoicesSamplesAsEvaluateDoes) {
  ASSERT_DOUBLE_EQ(LoadScenario(scenario_).grasp.angle, 90 * 3.14159265358979323846 / 180)
      << "the candidate file assumes the scenario's 90° grasp";
  const std::string csv = OwnGraspCandidate();
  const std::vector<std::string> rank = {"rank", scenario_, "--candidates", csv, "--budget", "300", "--json"};

  const nlohmann::json one = RunJson(Concat(Concat(rank, kEvents), {"--threads", "1"}));
  const nlohmann::json two = RunJson(Concat(Concat(rank, kEvents), {"--threads", "2"}));
  EXPECT_TRUE(WithoutTiming(one) == WithoutTiming(two)) << one["fallbacks"] << " vs " << two["fallbacks"];
  EXPECT_EQ(one["engine"], "events");
  ASSERT_EQ(one["samples"], 300);
  ASSERT_EQ(one["choice"]["samples"], 300);  // the ranking's pulls, clamped to [100, robustness_samples]
  const nlohmann::json evaluated =
      RunJson(Concat({"evaluate", scenario_, "--samples", "300", "--json"}, kEvents));
  const long long per_300 = evaluated["fallbacks"];
  EXPECT_GT(per_300, 150) << "the part falls back on most samples (the budget)";
  EXPECT_EQ(one["ranking"][0]["successes"], evaluated["successes"]) << "the same samples";
  EXPECT_EQ(one["choice"]["fallbacks"], per_300);
  EXPECT_EQ(one["fallbacks"], 2 * per_300) << "the ranking's 300 pulls and the choice's 300 samples";

  const nlohmann::json box2d = RunJson(Concat(rank, kBox2d));
  EXPECT_EQ(box2d["engine"], "box2d");
  EXPECT_EQ(box2d["fallbacks"], 0);
  EXPECT_EQ(box2d["choice"]["fallbacks"], 0);
  // The reference accuracy runs Box2D whatever the engine.
  const nlohmann::json reference = RunJson({"rank", scenario_, "--candidates", csv, "--budget", "100", "--json", "--set",
                                            "simulation.engine=events", "--set", "simulation.accuracy=reference"});
  EXPECT_EQ(reference["engine"], "box2d");
  EXPECT_EQ(reference["fallbacks"], 0);
}

TEST_F(FallbacksCli, PlanCountsEveryStage) {
  const std::vector<std::string> plan = {"plan", scenario_, "--candidates", OwnGraspCandidate(), "--json",
                                         "--budget", "1000", "--set", "refine.max_evaluations=10", "--set",
                                         "refine.samples=200", "--set", "plan.top=2"};
  const nlohmann::json one = RunJson(Concat(Concat(plan, kEvents), {"--threads", "1"}));
  const nlohmann::json two = RunJson(Concat(Concat(plan, kEvents), {"--threads", "2"}));
  EXPECT_TRUE(WithoutTiming(one) == WithoutTiming(two)) << one["fallbacks"] << " vs " << two["fallbacks"];
  EXPECT_EQ(one["engine"], "events");
  EXPECT_EQ(one["effective"]["simulation"]["engine"], "events");
  const nlohmann::json& f = one["fallbacks"];
  long long sum = 0;
  for (const char* stage : {"rank", "refine", "validate"}) {
    ASSERT_TRUE(f.contains(stage)) << stage;
    EXPECT_GT(f[stage].get<long long>(), 0) << stage;
    EXPECT_LE(f[stage].get<long long>(), one["samples"][stage].get<long long>()) << stage;
    sum += f[stage].get<long long>();
  }
  EXPECT_EQ(f["total"], sum);

  const nlohmann::json box2d = RunJson(Concat(plan, kBox2d));
  EXPECT_EQ(box2d["engine"], "box2d");
  for (const char* stage : {"rank", "refine", "validate", "total"}) EXPECT_EQ(box2d["fallbacks"][stage], 0) << stage;
}

TEST_F(FallbacksCli, TradeoffCountsEveryLevelAndTarget) {
  const auto tradeoff = [&](const std::string& out, const std::vector<std::string>& more) {
    const std::vector<std::string> args = {"tradeoff", scenario_, "--out", Path(out), "--positions", "5,30",
                                           "--orientations-deg", "5", "--candidates", OwnGraspCandidate(),
                                           "--budget", "150", "--validation-samples", "100", "--target", "0.9",
                                           "--set", "plan.refine=false"};
    const CliRun run = Pushgrasp(Concat(args, more));
    EXPECT_EQ(run.exit_code, 0) << run.err;
    std::ifstream file(Path(out) + "/tradeoff.json");
    return nlohmann::json::parse(file);
  };
  const nlohmann::json one = tradeoff("one", Concat(kEvents, {"--threads", "1"}));
  const nlohmann::json two = tradeoff("two", Concat(kEvents, {"--threads", "2"}));
  EXPECT_TRUE(WithoutTiming(one) == WithoutTiming(two)) << one["fallbacks"] << " vs " << two["fallbacks"];
  EXPECT_EQ(one["engine"], "events");
  long long sum = 0;
  ASSERT_EQ(one["levels"].size(), 2u);
  for (const nlohmann::json& level : one["levels"]) {
    EXPECT_GT(level["fallbacks"].get<long long>(), 0) << level["name"];
    EXPECT_LE(level["fallbacks"].get<long long>(), level["samples_simulated"].get<long long>());
    sum += level["fallbacks"].get<long long>();
  }
  ASSERT_EQ(one["targets"].size(), 1u);
  EXPECT_GT(one["targets"][0]["fallbacks"].get<long long>(), 0);
  sum += one["targets"][0]["fallbacks"].get<long long>();
  EXPECT_EQ(one["fallbacks"], sum);

  const nlohmann::json box2d = tradeoff("box2d", kBox2d);
  EXPECT_EQ(box2d["engine"], "box2d");
  EXPECT_EQ(box2d["fallbacks"], 0);
  for (const nlohmann::json& level : box2d["levels"]) EXPECT_EQ(level["fallbacks"], 0);
  EXPECT_EQ(box2d["targets"][0]["fallbacks"], 0);
}

}  // namespace
}  // namespace pushgrasp
