// The record of a result through the library API (pushgrasp/records/record.h): written, read back to
// the same scenario, and refused naming the key when it cannot be replayed.
#include "pushgrasp/records/record.h"

#include <gtest/gtest.h>

#include <fstream>
#include <string>

#include "pushgrasp/evaluator/error.h"
#include "temp_dir_test.h"

namespace pushgrasp {
namespace {

const std::string kDefault = std::string(PUSHGRASP_SOURCE_DIR) + "/configs/default.yaml";

class ReplayRecord : public testing::TempDirTest {
 protected:
  std::string Message(const nlohmann::ordered_json& result) {
    const std::string path = Write("r.json", result.dump());
    try {
      ReadRecordFile(path, "1.2.3");
    } catch (const InputError& e) {
      return e.what();
    }
    return "accepted";
  }
  nlohmann::ordered_json Result(const Scenario& scenario) {
    const RunRecord run{kCliTool, "1.2.3", "evaluate", {"pushgrasp", "evaluate", scenario.path}, {}};
    nlohmann::ordered_json result = {{"quality", 0.5}};
    result["record"] = RecordJson(run, scenario, 9, scenario.simulation);
    return result;
  }
};

TEST_F(ReplayRecord, DigestIsFnv1a) {
  EXPECT_EQ(FileDigest(Write("empty", "")), "cbf29ce484222325");  // FNV-1a's offset basis
  EXPECT_EQ(FileDigest(Write("a", "a")), "af63dc4c8601ec8c");     // the published test vector
  EXPECT_EQ(FileDigest(Path("missing")), "");
}

TEST_F(ReplayRecord, ReadsBackTheScenarioItWasMadeFrom) {
  const Scenario scenario = LoadScenario(kDefault, {"gripper.friction=0.3", "uncertainty.com_offset={std: 0.25}",
                                                    "simulation.engine=events", "planner.batch=4", "refine.xtol=0.1",
                                                    "plan.top=3", "candidates.offsets=5", "evaluation.seed=4"});
  const std::string path = Write("r.json", Result(scenario).dump());
  const ReadRecord read = ReadRecordFile(path, "1.2.3");
  EXPECT_EQ(read.run.command, "evaluate");
  EXPECT_EQ(read.run.argv.size(), 3u);
  EXPECT_EQ(read.result["quality"], 0.5);
  EXPECT_EQ(read.result["record"]["seed"], 9);
  EXPECT_EQ(read.result["record"]["engine"], "events");
  const Scenario& back = read.scenario;
  EXPECT_EQ(back.path, kDefault);
  EXPECT_EQ(back.part_file, path);  // an input no output may replace
  EXPECT_EQ(back.part.outline, scenario.part.outline);
  EXPECT_EQ(back.part.centroid, scenario.part.centroid);
  EXPECT_EQ(back.gripper.friction, 0.3);
  EXPECT_EQ(back.gripper.tip_radius, scenario.gripper.tip_radius);
  EXPECT_EQ(back.grasp.center, scenario.grasp.center);
  EXPECT_EQ(back.grasp.angle, scenario.grasp.angle);
  EXPECT_EQ(back.uncertainty.orientation_std, scenario.uncertainty.orientation_std);
  EXPECT_EQ(back.uncertainty.com_offset_std, 0.25);
  EXPECT_EQ(back.simulation.engine, Engine::kEvents);
  EXPECT_EQ(back.planner.batch, 4);
  EXPECT_EQ(back.refine.xtol, 0.1);
  EXPECT_EQ(back.plan.top, 3);
  EXPECT_EQ(back.candidates.offsets, 5);
  EXPECT_EQ(back.evaluation.seed, 4u);
  // Written again, the same record.
  EXPECT_EQ(RecordJson(read.run, back, 9, back.simulation)["effective"].dump(),
            Result(scenario)["record"]["effective"].dump());
}

TEST_F(ReplayRecord, RefusesWhatCannotBeReplayedNamingTheKey) {
  const Scenario scenario = LoadScenario(kDefault);
  nlohmann::ordered_json result = Result(scenario);
  result["record"]["seeds"] = 1;
  EXPECT_NE(Message(result).find("record.seeds: not a key of a record"), std::string::npos) << Message(result);
  result = Result(scenario);
  result["record"]["version"] = "1.2.4";
  EXPECT_NE(Message(result).find("record.version 1.2.4: made by pushgrasp 1.2.4, this is 1.2.3"), std::string::npos);
  result = Result(scenario);
  result["record"]["effective"]["simulation"]["stepscale"] = 1;
  EXPECT_NE(Message(result).find("stepscale"), std::string::npos) << Message(result);
  result = Result(scenario);
  result["record"]["argv"] = {"pushgrasp", "plan", kDefault};
  EXPECT_NE(Message(result).find("record.argv: runs plan, not record.command evaluate"), std::string::npos);
  EXPECT_NE(Message(nlohmann::ordered_json::array()).find("not a pushgrasp record"), std::string::npos);
}

}  // namespace
}  // namespace pushgrasp
