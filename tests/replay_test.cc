// `pushgrasp replay` end to end: every command's record runs again with the recorded scenario and
// gives the same JSON bit for bit (timing and thread counts aside), also with overrides in every
// section and with the scenario's files gone; records it cannot replay are refused naming the key.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cli_runner.h"
#include "temp_dir_test.h"

namespace pushgrasp {
namespace {

using testing::CliRun;
using testing::Pushgrasp;

const std::string kDefault = std::string(PUSHGRASP_SOURCE_DIR) + "/configs/default.yaml";

// A non-default value in every section of the scenario (the ones evaluate ignores are still recorded
// and read back, which the record's own comparison checks).
const std::vector<std::string> kOverrides = {
    "--set", "gripper.friction=0.45",
    "--set", "gripper.tip_radius=0.8",
    "--set", "uncertainty.along_axis_std=2",
    "--set", "uncertainty.friction={range: [0.4, 0.6]}",
    "--set", "uncertainty.shape_tolerance={std: 0.1}",
    "--set", "uncertainty.com_offset={std: 0.5}",
    "--set", "evaluation.samples=24",
    "--set", "evaluation.seed=7",
    "--set", "simulation.engine=events",
    "--set", "simulation.step_scale=0.9",
    "--set", "simulation.friction_tolerance=0.02",
    "--set", "candidates.angle_step_deg=30",
    "--set", "candidates.offsets=3",
    "--set", "planner.policy=uniform",
    "--set", "planner.batch=8",
    "--set", "refine.max_evaluations=3",
    "--set", "refine.samples=40",
    "--set", "refine.xtol=0.05",
    "--set", "plan.robustness_factor=1.5",
    "--set", "plan.top=2",
    "--set", "plan.tie_break=none",
};

std::vector<std::string> Concat(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

nlohmann::json ReadJson(const std::string& path) {
  std::ifstream file(path);
  std::stringstream text;
  text << file.rdbuf();
  return nlohmann::json::parse(text.str());
}

// The JSON without what differs between identical runs (as scripts/compare-results.sh leaves out).
nlohmann::json WithoutTiming(nlohmann::json json) {
  if (json.is_object()) {
    for (const char* key : {"seconds", "samples_per_second", "threads", "processes"}) json.erase(key);
    for (auto& [key, value] : json.items()) value = WithoutTiming(value);
  } else if (json.is_array()) {
    for (auto& value : json) value = WithoutTiming(value);
  }
  return json;
}

class ReplayCli : public testing::TempDirTest {
 protected:
  // Runs `args` (which print JSON), writes it as a record, replays it with --json and expects the same
  // (the original into `*json` if given).
  void ExpectReplayedJson(const std::vector<std::string>& args, nlohmann::json* json = nullptr) {
    const CliRun original = Pushgrasp(Concat(args, {"--json"}));
    ASSERT_EQ(original.exit_code, 0) << original.err;
    const std::string record = Write("record.json", original.out);
    std::vector<std::string> replay = {"replay", record, "--json"};
    if (args[0] != "candidates" && args[0] != "simulate") replay.insert(replay.end(), {"--threads", "1"});
    const CliRun replayed = Pushgrasp(replay);
    ASSERT_EQ(replayed.exit_code, 0) << replayed.err;
    const nlohmann::json a = nlohmann::json::parse(original.out), b = nlohmann::json::parse(replayed.out);
    ASSERT_TRUE(a.contains("record"));
    EXPECT_EQ(WithoutTiming(a), WithoutTiming(b)) << "original:\n" << original.out << "\nreplayed:\n" << replayed.out;
    if (json != nullptr) *json = a;
  }
  // Runs `args` with --out DIR (which write DIR/`file`), replays the file into another directory and
  // expects the same file (the original into `*json` if given).
  void ExpectReplayedFile(const std::vector<std::string>& args, const std::string& file, nlohmann::json* json = nullptr) {
    const CliRun original = Pushgrasp(Concat(args, {"--out", Path("first")}));
    ASSERT_EQ(original.exit_code, 0) << original.err;
    const CliRun replayed = Pushgrasp({"replay", Path("first/" + file), "--out", Path("again"), "--threads", "1"});
    ASSERT_EQ(replayed.exit_code, 0) << replayed.err;
    const nlohmann::json a = ReadJson(Path("first/" + file)), b = ReadJson(Path("again/" + file));
    ASSERT_TRUE(a.contains("record"));
    EXPECT_EQ(WithoutTiming(a), WithoutTiming(b));
    if (json != nullptr) *json = a;
  }
  // A record of evaluate on the default scenario, as JSON to edit.
  nlohmann::json EvaluateRecord() {
    const CliRun run = Pushgrasp({"evaluate", kDefault, "--samples", "8", "--json"});
    EXPECT_EQ(run.exit_code, 0) << run.err;
    return nlohmann::json::parse(run.out);
  }
  CliRun ReplayEdited(const nlohmann::json& json) { return Pushgrasp({"replay", Write("edited.json", json.dump())}); }
};

TEST_F(ReplayCli, EvaluateWithOverridesInEverySection) {
  ExpectReplayedJson(Concat({"evaluate", kDefault, "--threads", "2"}, kOverrides));
}

TEST_F(ReplayCli, EvaluateRecordsTheCommandLineSeedAndEngine) {
  const CliRun run = Pushgrasp(Concat({"evaluate", kDefault, "--json", "--seed", "11"}, kOverrides));
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json record = nlohmann::json::parse(run.out)["record"];
  EXPECT_EQ(record["tool"], "pushgrasp");
  EXPECT_EQ(record["command"], "evaluate");
  EXPECT_EQ(record["argv"][2], kDefault);
  EXPECT_EQ(record["argv"].size(), 2 + 1 + 3 + kOverrides.size());
  EXPECT_EQ(record["seed"], 11);  // the flag's, over evaluation.seed
  EXPECT_EQ(record["engine"], "events");
  EXPECT_EQ(record["scenario"], kDefault);
  EXPECT_EQ(record["effective"]["gripper"]["friction"], 0.45);
  EXPECT_EQ(record["effective"]["uncertainty"]["com_offset"]["std"], 0.5);
  EXPECT_EQ(record["effective"]["planner"]["policy"], "uniform");
}

TEST_F(ReplayCli, RankWithOverrides) {
  ExpectReplayedJson(Concat({"rank", kDefault, "--budget", "200", "--threads", "2"}, kOverrides));
}

TEST_F(ReplayCli, PlanWithOverrides) {
  ExpectReplayedFile(Concat({"plan", kDefault, "--budget", "200", "--threads", "2"}, kOverrides), "plan.json");
}

TEST_F(ReplayCli, PlanJsonKeepsTheRecordedCommandLine) {
  ExpectReplayedJson(Concat({"plan", kDefault, "--budget", "200", "--seed", "3"}, kOverrides));
}

// report.html's settings come from what ran, not from the scenario file read again (issue 31): a
// replay with the file changed, then with it gone, shows the original's.
TEST_F(ReplayCli, PlanReportSettingsAreTheRecordsNotTheFile) {
  std::filesystem::copy_file(std::string(PUSHGRASP_SOURCE_DIR) + "/configs/parts/tape_dispenser.yaml", Path("part.yaml"));
  const std::string scenario = Write("scenario.yaml",
                                     "part: {file: part.yaml}\n"
                                     "gripper: {jaw_length: 60, jaw_thickness: 10, max_opening: 200, friction: 0.5}\n"
                                     "uncertainty: {position_std: 10, orientation_std_deg: 10}\n");
  const std::vector<std::string> quick = {"--set", "plan.top=1", "--set", "plan.validation_samples=2000",
                                          "--set", "plan.refine=false", "--set", "plan.tie_break=none"};
  const CliRun original = Pushgrasp(Concat({"plan", scenario, "--budget", "200", "--out", Path("first")}, quick));
  ASSERT_EQ(original.exit_code, 0) << original.err;
  const auto settings = [&](const std::string& dir) {
    std::ifstream file(Path(dir + "/report.html"));
    const std::string html((std::istreambuf_iterator<char>(file)), {});
    const std::size_t at = html.find("<h2>Settings</h2>");
    return at == std::string::npos ? std::string("(no settings section)") : html.substr(at);
  };
  const std::string expected = settings("first");
  EXPECT_NE(expected.find("--set plan.top=1"), std::string::npos) << expected;
  EXPECT_NE(expected.find("&quot;friction&quot;: 0.5"), std::string::npos) << expected;
  Write("scenario.yaml", "# changed after the run\npart: {file: part.yaml}\ngripper: {friction: 0.1}\n");
  const CliRun changed = Pushgrasp({"replay", Path("first/plan.json"), "--out", Path("changed"), "--threads", "1"});
  ASSERT_EQ(changed.exit_code, 0) << changed.err;
  EXPECT_EQ(settings("changed"), expected);
  std::filesystem::remove(scenario);
  const CliRun gone = Pushgrasp({"replay", Path("first/plan.json"), "--out", Path("gone"), "--threads", "1"});
  ASSERT_EQ(gone.exit_code, 0) << gone.err;
  EXPECT_EQ(settings("gone"), expected);
}

TEST_F(ReplayCli, SweepWithOverrides) {
  ExpectReplayedFile(Concat({"sweep", kDefault, "--samples", "12", "--positions", "1,5", "--orientations-deg", "5",
                             "--threads", "2"},
                            kOverrides),
                     "sweep.json");
}

TEST_F(ReplayCli, TradeoffWithOverrides) {
  ExpectReplayedFile(Concat({"tradeoff", kDefault, "--positions", "2,8", "--orientations-deg", "5", "--budget", "100",
                             "--validation-samples", "100", "--threads", "2"},
                            kOverrides),
                     "tradeoff.json");
}

TEST_F(ReplayCli, CandidatesAndSimulate) {
  ExpectReplayedJson(Concat({"candidates", kDefault}, kOverrides));
  ExpectReplayedJson(Concat({"simulate", kDefault, "--pose-error", "1,2,3"}, kOverrides));
}

// `effective` is the scenario as it ran: each command's flags are folded in, and replay (which applies
// the recorded flags once more) still gives the same result bit for bit.
TEST_F(ReplayCli, EffectiveHoldsTheEvaluateFlags) {
  nlohmann::json json;
  ExpectReplayedJson({"evaluate", kDefault, "--samples", "40", "--seed", "3", "--threads", "2"}, &json);
  EXPECT_EQ(json["record"]["effective"]["evaluation"]["samples"], 40);  // the file says 100
  EXPECT_EQ(json["record"]["effective"]["evaluation"]["seed"], 3);
}

TEST_F(ReplayCli, EffectiveHoldsTheRankAndPlanBudgets) {
  nlohmann::json json;
  ExpectReplayedJson({"rank", kDefault, "--budget", "150", "--seed", "4", "--set", "plan.tie_break=none", "--threads", "2"},
                     &json);
  EXPECT_EQ(json["record"]["effective"]["planner"]["budget"], 150);
  EXPECT_EQ(json["record"]["effective"]["evaluation"]["seed"], 4);
  ExpectReplayedFile({"plan", kDefault, "--budget", "160", "--time-limit", "1000", "--set", "refine.max_evaluations=2",
                      "--set", "refine.samples=20", "--set", "plan.tie_break=none", "--set", "plan.top=1",
                      "--set", "candidates.offsets=2", "--threads", "2"},
                     "plan.json", &json);
  EXPECT_EQ(json["record"]["effective"]["planner"]["budget"], 160);
  EXPECT_EQ(json["record"]["effective"]["plan"]["time_limit"], 1000);
}

TEST_F(ReplayCli, EffectiveHoldsTheSweepAndTradeoffFlags) {
  nlohmann::json json;
  ExpectReplayedFile({"sweep", kDefault, "--samples", "12", "--seed", "5", "--positions", "1,5", "--orientations-deg", "5",
                      "--threads", "2"},
                     "sweep.json", &json);
  EXPECT_EQ(json["record"]["effective"]["evaluation"]["samples"], 12);
  EXPECT_EQ(json["record"]["effective"]["evaluation"]["seed"], 5);
  ExpectReplayedFile({"tradeoff", kDefault, "--positions", "2,8", "--orientations-deg", "5", "--budget", "100",
                      "--validation-samples", "100", "--set", "candidates.offsets=2", "--threads", "2"},
                     "tradeoff.json", &json);
  EXPECT_EQ(json["record"]["effective"]["planner"]["budget"], 100);
}

TEST_F(ReplayCli, EffectiveHoldsTheCandidatesAndSimulateFlags) {
  nlohmann::json json;
  ExpectReplayedJson({"candidates", kDefault, "--offsets", "2", "--angle-step-deg", "45"}, &json);
  EXPECT_EQ(json["record"]["effective"]["candidates"]["offsets"], 2);
  EXPECT_EQ(json["record"]["effective"]["candidates"]["angle_step_deg"], 45);
  ExpectReplayedJson({"simulate", kDefault, "--pose-error", "1,2,3", "--seed", "9"}, &json);
  EXPECT_EQ(json["record"]["effective"]["evaluation"]["seed"], 9);
}

// The record holds the part's vertices: neither the scenario file nor its drawing is read again.
TEST_F(ReplayCli, DxfPartWithoutTheDrawingOrTheScenario) {
  std::filesystem::copy_file(std::string(PUSHGRASP_SOURCE_DIR) + "/tests/fixtures/cad/tape_dispenser.dxf", Path("part.dxf"));
  const std::string scenario = Write("scenario.yaml",
                                     "part: {file: part.dxf, layer: outline}\n"
                                     "gripper: {jaw_length: 60, jaw_thickness: 10, max_opening: 200, friction: 0.5}\n"
                                     "grasp: {center: [75, 30], angle_deg: 0, opening: 180}\n"
                                     "uncertainty: {position_std: 10, orientation_std_deg: 10}\n");
  const CliRun original = Pushgrasp({"evaluate", scenario, "--samples", "16", "--json"});
  ASSERT_EQ(original.exit_code, 0) << original.err;
  const std::string record = Write("record.json", original.out);
  std::filesystem::remove(Path("part.dxf"));
  std::filesystem::remove(scenario);
  const CliRun replayed = Pushgrasp({"replay", record, "--json"});
  ASSERT_EQ(replayed.exit_code, 0) << replayed.err;
  EXPECT_EQ(WithoutTiming(nlohmann::json::parse(original.out)), WithoutTiming(nlohmann::json::parse(replayed.out)));
}

// The scenario is the record's: an edited record runs as edited, whatever the file says.
TEST_F(ReplayCli, RunsTheRecordedScenarioNotTheFile) {
  nlohmann::json json = EvaluateRecord();
  ASSERT_EQ(json["uncertainty"]["position_std"], 10);
  json["record"]["effective"]["uncertainty"]["position_std"] = 0;
  json["record"]["effective"]["uncertainty"]["orientation_std_deg"] = 0;
  const CliRun run = Pushgrasp({"replay", Write("edited.json", json.dump()), "--json"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json replayed = nlohmann::json::parse(run.out);
  EXPECT_EQ(replayed["uncertainty"]["position_std"], 0);
  EXPECT_EQ(replayed["uncertainty"]["orientation_std_deg"], 0);
  EXPECT_EQ(replayed["record"]["effective"]["uncertainty"]["position_std"], 0);
}

TEST_F(ReplayCli, RefusesAnUnknownKeyNamingIt) {
  nlohmann::json json = EvaluateRecord();
  json["record"]["colour"] = "red";
  CliRun run = ReplayEdited(json);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("record.colour"), std::string::npos) << run.err;

  json = EvaluateRecord();
  json["record"]["effective"]["gripper"]["colour"] = "red";
  run = ReplayEdited(json);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("colour"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("edited.json"), std::string::npos) << run.err;
}

TEST_F(ReplayCli, RefusesAnotherVersionAndWhatIsNotARecord) {
  nlohmann::json json = EvaluateRecord();
  json["record"]["version"] = "0.0.1";
  CliRun run = ReplayEdited(json);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("record.version 0.0.1"), std::string::npos) << run.err;

  json = EvaluateRecord();
  json["record"]["tool"] = "pushgrasp-python";
  run = ReplayEdited(json);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("Python module"), std::string::npos) << run.err;

  json = EvaluateRecord();
  json.erase("record");
  run = ReplayEdited(json);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("not a pushgrasp record"), std::string::npos) << run.err;

  run = Pushgrasp({"replay", kDefault});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("not a pushgrasp record: the file is not JSON"), std::string::npos) << run.err;
}

// A file a flag named is read again: it must be there, unchanged.
TEST_F(ReplayCli, CandidatesFileMustBeThereUnchanged) {
  ASSERT_EQ(Pushgrasp({"candidates", kDefault, "--set", "candidates.offsets=2", "--out", Path("c.csv")}).exit_code, 0);
  const CliRun original = Pushgrasp(
      {"rank", kDefault, "--candidates", Path("c.csv"), "--budget", "100", "--set", "plan.tie_break=none", "--json"});
  ASSERT_EQ(original.exit_code, 0) << original.err;
  const std::string record = Write("record.json", original.out);
  CliRun run = Pushgrasp({"replay", record, "--json"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(WithoutTiming(nlohmann::json::parse(original.out)), WithoutTiming(nlohmann::json::parse(run.out)));

  std::ofstream(Path("c.csv"), std::ios::app) << "\n";
  run = Pushgrasp({"replay", record, "--json"});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("record.inputs.--candidates: " + Path("c.csv") + " has changed"), std::string::npos) << run.err;
  std::filesystem::remove(Path("c.csv"));
  run = Pushgrasp({"replay", record, "--json"});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("must still exist"), std::string::npos) << run.err;
}

// A run stopped by its clock depends on the machine's speed: replay says it need not give the same.
TEST_F(ReplayCli, WarnsOfARecordedTimeLimitStop) {
  nlohmann::json json = nlohmann::json::parse(
      Pushgrasp({"rank", kDefault, "--budget", "100", "--set", "plan.tie_break=none", "--json"}).out);
  json["stop_reason"] = "time_limit";  // as a run that ran out of time says
  const CliRun run = Pushgrasp({"replay", Write("record.json", json.dump()), "--json"});
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.err.find("stopped on its time limit (stop_reason time_limit)"), std::string::npos) << run.err;
}

// Outputs follow every command's rules: the record is an input, never replaced.
TEST_F(ReplayCli, NeverReplacesTheRecord) {
  const std::vector<std::string> plan = {"plan", kDefault, "--budget", "100", "--set", "refine.max_evaluations=2",
                                         "--set", "refine.samples=20", "--set", "plan.tie_break=none",
                                         "--set", "plan.top=1", "--set", "candidates.angle_step_deg=45",
                                         "--set", "candidates.offsets=2", "--out", Path("d")};
  ASSERT_EQ(Pushgrasp(plan).exit_code, 0);
  const std::string before = [&] {
    std::stringstream text;
    text << std::ifstream(Path("d/plan.json")).rdbuf();
    return text.str();
  }();
  const CliRun run = Pushgrasp({"replay", Path("d/plan.json"), "--out", Path("d")});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find(Path("d/plan.json")), std::string::npos) << run.err;
  std::stringstream after;
  after << std::ifstream(Path("d/plan.json")).rdbuf();
  EXPECT_EQ(after.str(), before);
}

TEST_F(ReplayCli, ReplayFlagsTheCommandDoesNotTakeAreRefused) {
  const std::string record = Write("record.json", EvaluateRecord().dump());
  CliRun run = Pushgrasp({"replay", record, "--out", Path("x")});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("--out: evaluate writes no output"), std::string::npos) << run.err;
  const CliRun candidates = Pushgrasp({"candidates", kDefault, "--json"});
  ASSERT_EQ(candidates.exit_code, 0) << candidates.err;
  run = Pushgrasp({"replay", Write("candidates.json", candidates.out), "--threads", "2"});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("--threads: candidates runs on one thread"), std::string::npos) << run.err;
}

}  // namespace
}  // namespace pushgrasp
