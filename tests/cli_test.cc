// End-to-end tests of the `pushgrasp` binary: exit codes, error messages on stderr, and the JSON of
// `pushgrasp simulate`.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cli_runner.h"
#include "temp_dir_test.h"

namespace pushgrasp {
namespace {

namespace fs = std::filesystem;
using pushgrasp::testing::CliRun;
using pushgrasp::testing::Pushgrasp;
using pushgrasp::testing::Quote;
using pushgrasp::testing::RunCommand;
using ::testing::AllOf;
using ::testing::AnyOf;
using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::StartsWith;

const std::string kDefault = std::string(PUSHGRASP_SOURCE_DIR) + "/configs/default.yaml";

// A scenario file with the given part vertices, in a fresh temp dir.
class CliFiles : public testing::TempDirTest {
 protected:
  std::string Scenario(const std::string& vertices) {
    return Write("s.yaml", "units: mm\npart:\n  vertices: " + vertices + "\ngrasp:\n  angle_deg: 0\n");
  }
};

// Exit code 2 and exactly one `pushgrasp: error:` line on stderr, nothing on stdout.
void ExpectInputError(const CliRun& run, const std::string& message_start) {
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_THAT(run.err, StartsWith("pushgrasp: error: " + message_start));
  EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
  EXPECT_EQ(run.out, "");
}

TEST(Cli, VersionAndHelp) {
  const CliRun version = Pushgrasp({"--version"});
  EXPECT_EQ(version.exit_code, 0);
  EXPECT_THAT(version.out, HasSubstr("0."));
  const CliRun help = Pushgrasp({"--help"});
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_THAT(help.out, HasSubstr("simulate"));
  const CliRun sub_help = Pushgrasp({"simulate", "--help"});
  EXPECT_EQ(sub_help.exit_code, 0);
  EXPECT_THAT(sub_help.out, HasSubstr("--pose-error"));
  EXPECT_THAT(sub_help.out, HasSubstr("--set"));
}

// `serve` runs pushgrasp-serve from pushgrasp's own folder, so that only it loads the HTTP server's
// libraries: the same command line, its errors and help; without it, an error that names it.
TEST_F(CliFiles, ServeRunsPushgraspServeTheOnlyProgramWithTheHttpServer) {
  EXPECT_THAT(RunCommand("ldd " + Quote(PUSHGRASP_BINARY)).out, Not(AnyOf(HasSubstr("httplib"), HasSubstr("libssl"))));
  const std::string server = (fs::path(PUSHGRASP_BINARY).parent_path() / "pushgrasp-serve").string();
  EXPECT_THAT(RunCommand("ldd " + Quote(server)).out, HasSubstr("httplib"));

  ExpectInputError(Pushgrasp({"serve", Path("missing.yaml")}), Path("missing.yaml"));
  ExpectInputError(Pushgrasp({"serve", "--port", "70000"}), "--port");
  const CliRun help = Pushgrasp({"serve", "--help"});
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_THAT(help.out, AllOf(HasSubstr("Usage: pushgrasp serve"), HasSubstr("--allow-remote")));

  fs::copy_file(PUSHGRASP_BINARY, Path("pushgrasp"));
  fs::permissions(Path("pushgrasp"), fs::perms::owner_all);
  const CliRun alone = RunCommand(Quote(Path("pushgrasp")) + " serve");
  EXPECT_EQ(alone.exit_code, 1);
  EXPECT_THAT(alone.err, HasSubstr("serve runs " + Path("pushgrasp-serve")));
  EXPECT_EQ(RunCommand(Quote(Path("pushgrasp")) + " --version").exit_code, 0);  // the rest does not need it
}

// libxml2 (and the ICU it brings) is loaded when an SVG part is first read, not at every start; the
// SVG tests (part_file_test.cc, `part` below) read through it.
TEST_F(CliFiles, StartsWithoutLibxml2AndReadsSvgThroughIt) {
  EXPECT_THAT(RunCommand("ldd " + Quote(PUSHGRASP_BINARY)).out, Not(AnyOf(HasSubstr("libxml2"), HasSubstr("libicu"))));
  const std::string svg = Write("p.svg",
                                "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"100mm\" height=\"50mm\" "
                                "viewBox=\"0 0 100 50\"><polygon points=\"0,0 100,0 100,50 0,50\"/></svg>");
  const CliRun run = Pushgrasp({"part", svg});
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("5000 mm²"));
  ExpectInputError(Pushgrasp({"part", Write("bad.svg", "not xml")}), Path("bad.svg") + ":1: malformed XML");
}

TEST(Cli, UsageErrorsExitTwo) {
  EXPECT_EQ(Pushgrasp({}).exit_code, 2);
  EXPECT_EQ(Pushgrasp({"simulate"}).exit_code, 2);
  EXPECT_EQ(Pushgrasp({"simulate", kDefault, "--no-such-flag"}).exit_code, 2);
  const CliRun run = Pushgrasp({"simulate", kDefault, "extra"});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_THAT(run.err, StartsWith("pushgrasp: error: "));
}

TEST_F(CliFiles, SelfCrossingPolygonNamesTheTwoEdges) {
  const std::string path = Scenario("[[0, 0], [10, 0], [0, 10], [12, 12]]");
  const CliRun run = Pushgrasp({"simulate", path});
  ExpectInputError(run, path + ":3: part.vertices: the polygon crosses itself");
  EXPECT_THAT(run.err, HasSubstr("edge 1 (vertex 1 to 2)"));
  EXPECT_THAT(run.err, HasSubstr("edge 3 (vertex 3 to 0)"));
}

TEST_F(CliFiles, TooFewVertices) {
  const std::string path = Scenario("[[0, 0], [10, 0]]");
  ExpectInputError(Pushgrasp({"simulate", path}), path + ":3: part.vertices: a polygon needs at least 3 vertices");
}

TEST_F(CliFiles, MissingFile) {
  const std::string path = (dir_ / "nope.yaml").string();
  ExpectInputError(Pushgrasp({"simulate", path}), path + ": cannot open file");
}

TEST_F(CliFiles, MalformedYaml) {
  const std::string path = Write("bad.yaml", "part:\n  vertices: [[0, 0], [1, 0]\n  name: x\ngrasp: {}\n");
  const CliRun run = Pushgrasp({"simulate", path});
  ExpectInputError(run, path + ":");
  EXPECT_THAT(run.err, HasSubstr("malformed YAML"));
}

TEST_F(CliFiles, UnknownKey) {
  ExpectInputError(Pushgrasp({"simulate", Scenario("[[0, 0], [10, 0], [0, 10]]"), "--set", "grasp.angle=3"}),
                   "--set grasp.angle=3: unknown key 'grasp.angle'; did you mean 'angle_deg'?");
  const std::string path = Write("k.yaml", "part:\n  vertices: [[0, 0], [10, 0], [0, 10]]\n  nmae: x\ngrasp: {}\n");
  ExpectInputError(Pushgrasp({"simulate", path}), path + ":3: unknown key 'part.nmae'; did you mean 'name'?");
}

TEST(Cli, BadSet) {
  ExpectInputError(Pushgrasp({"simulate", kDefault, "--set", "gripper.friction=-1"}),
                   "--set gripper.friction=-1: gripper.friction: must be a finite number >= 0, got -1");
  ExpectInputError(Pushgrasp({"simulate", kDefault, "--set", "gripper.friction"}),
                   "--set gripper.friction: expected KEY=VALUE");
  ExpectInputError(Pushgrasp({"simulate", kDefault, "--set", "grasp.opening=500"}),
                   "--set grasp.opening=500: grasp.opening: must be a finite number > 0 and <= gripper.max_opening");
}

TEST(Cli, BadPoseError) {
  for (const char* bad : {"1,2", "1,2,3,4", "a,0,0", "0,0,.nan", "0,,0", "0,0,inf"}) {
    SCOPED_TRACE(bad);
    ExpectInputError(Pushgrasp({"simulate", kDefault, "--pose-error", bad}), std::string("--pose-error ") + bad);
  }
}

void ExpectSimulateJson(const nlohmann::json& j) {
  for (const char* key : {"outcome", "success", "phases", "contacts", "jaw_separation", "steps"})
    EXPECT_TRUE(j.contains(key)) << key;
  const std::vector<std::string> outcomes = {"force_closure",    "jaw_lands_on_part", "missed",
                                             "pushed_out",       "no_force_closure",  "not_settled"};
  EXPECT_NE(std::find(outcomes.begin(), outcomes.end(), j["outcome"].get<std::string>()), outcomes.end());
  EXPECT_EQ(j["success"].get<bool>(), j["outcome"] == "force_closure");
  ASSERT_TRUE(j["phases"].is_array());
  for (const auto& phase : j["phases"]) {
    EXPECT_TRUE(phase["name"] == "push" || phase["name"] == "close") << phase;
    for (const char* key : {"x", "y", "theta_deg"}) EXPECT_TRUE(phase["part_pose"][key].is_number()) << key;
    EXPECT_TRUE(phase["jaw1_x"].is_number());
    EXPECT_TRUE(phase["jaw2_x"].is_number());
  }
  ASSERT_TRUE(j["contacts"].is_array());
  for (const auto& contact : j["contacts"]) {
    EXPECT_TRUE(contact["jaw"] == 1 || contact["jaw"] == 2) << contact;
    ASSERT_EQ(contact["point"].size(), 2u);
    ASSERT_EQ(contact["normal"].size(), 2u);
    const double nx = contact["normal"][0], ny = contact["normal"][1];
    EXPECT_NEAR(nx * nx + ny * ny, 1.0, 1e-9);
  }
  EXPECT_TRUE(j["jaw_separation"].is_number());
  EXPECT_TRUE(j["steps"].is_number_integer());
}

TEST(Cli, SimulateDefaultJson) {
  const CliRun run = Pushgrasp({"simulate", kDefault, "--json"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(run.err, "");
  const nlohmann::json j = nlohmann::json::parse(run.out);  // exactly one JSON object, nothing else
  ASSERT_TRUE(j.is_object());
  ExpectSimulateJson(j);
  // The nominal default grasp holds the part: both phases ran and both jaws touch it.
  EXPECT_EQ(j["phases"].size(), 2u);
  EXPECT_EQ(j["phases"][0]["name"], "push");
  EXPECT_EQ(j["phases"][1]["name"], "close");
  EXPECT_GT(j["jaw_separation"].get<double>(), 0);
  EXPECT_GT(j["steps"].get<int>(), 0);
}

TEST(Cli, SimulateWithPoseErrorAndSetsJson) {
  // Frictionless jaws can never give force closure, whatever the pose.
  const CliRun run = Pushgrasp({"simulate", kDefault, "--json", "--pose-error", "0,5,-10", "--set",
                             "gripper.friction=0", "--set", "grasp.angle_deg=0"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json j = nlohmann::json::parse(run.out);
  ExpectSimulateJson(j);
  EXPECT_FALSE(j["success"].get<bool>());
  EXPECT_NE(j["outcome"], "force_closure");
}

TEST(Cli, SimulateMissesWhenThePartIsFarOff) {
  // A pose error larger than the part and the jaws puts the part outside the gripper.
  const CliRun run = Pushgrasp({"simulate", kDefault, "--json", "--pose-error=0,500,0"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json j = nlohmann::json::parse(run.out);
  ExpectSimulateJson(j);
  EXPECT_EQ(j["outcome"], "missed");
  EXPECT_FALSE(j["success"].get<bool>());
}

// With simulation.collision_tolerance the JSON says what the jaws touched, and stderr says so once;
// without it neither does.
TEST_F(CliFiles, ASimplifiedCollisionOutlineIsReported) {
  std::string vertices = "[";  // a 64-gon of radius 50: its chords of two edges lie 0.24 inside it
  for (int k = 0; k < 64; ++k) {
    const double a = 2 * 3.14159265358979 * k / 64;
    vertices += (k ? ", [" : "[") + std::to_string(50 * std::cos(a)) + ", " + std::to_string(50 * std::sin(a)) + "]";
  }
  const std::string config = Scenario(vertices + "]");
  const CliRun off = Pushgrasp({"evaluate", config, "--samples", "20", "--json"});
  ASSERT_EQ(off.exit_code, 0) << off.err;
  EXPECT_FALSE(nlohmann::json::parse(off.out).contains("collision_outline"));
  EXPECT_EQ(off.err, "");
  const CliRun on = Pushgrasp({"evaluate", config, "--samples", "20", "--json", "--set", "simulation.collision_tolerance=0.003"});
  ASSERT_EQ(on.exit_code, 0) << on.err;
  const nlohmann::json j = nlohmann::json::parse(on.out);
  ASSERT_TRUE(j.contains("collision_outline")) << on.out;
  const nlohmann::json& c = j["collision_outline"];
  EXPECT_EQ(c["tolerance"], 0.003);
  EXPECT_EQ(c["outline_vertices"], 64);
  EXPECT_EQ(c["vertices"], 32);  // 0.3: every second vertex goes (a chord of four edges lies 0.96 inside)
  EXPECT_GT(c["max_deviation"].get<double>(), 0.2);
  EXPECT_LE(c["max_deviation"].get<double>(), 0.3);
  EXPECT_THAT(on.err, StartsWith("pushgrasp: the jaws touch the outline simplified within 0.003 diameters (0.3 mm): 32 of its 64"));
  EXPECT_EQ(std::count(on.err.begin(), on.err.end(), '\n'), 1) << on.err;
}

TEST(Cli, SetMayComeBeforeConfig) {
  // Each --set takes exactly one value, so CONFIG and later options after it still parse.
  const CliRun run = Pushgrasp({"simulate", "--set", "grasp.opening=170", "--set", "grasp.center=[70,30]",
                                kDefault, "--pose-error", "0,5,-10", "--json"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  ExpectSimulateJson(nlohmann::json::parse(run.out));
  const CliRun summary =
      Pushgrasp({"simulate", "--set", "grasp.opening=170", "--set", "grasp.center=[70,30]", kDefault});
  ASSERT_EQ(summary.exit_code, 0) << summary.err;
  EXPECT_THAT(summary.out, HasSubstr("center (70, 30) mm"));
  EXPECT_THAT(summary.out, HasSubstr("opening 170 mm"));
}

TEST(Cli, PoseErrorAngleIsInDegrees) {
  // The rectangle (120 x 40) is closed across its 40 side with a 100 opening: turned by 90 degrees
  // its 120 side lies along the closing axis and a jaw lands on it; turned by 180 degrees it is the
  // same shape as unturned (180 radians would be neither).
  const std::string rectangle = std::string(PUSHGRASP_SOURCE_DIR) + "/configs/rectangle.yaml";
  const auto outcome = [&](const std::string& error) {
    const CliRun run = Pushgrasp({"simulate", rectangle, "--json", "--pose-error", error});
    EXPECT_EQ(run.exit_code, 0) << run.err;
    return nlohmann::json::parse(run.out)["outcome"].get<std::string>();
  };
  EXPECT_EQ(outcome("0,0,90"), "jaw_lands_on_part");
  EXPECT_EQ(outcome("0,0,180"), outcome("0,0,0"));
  EXPECT_EQ(outcome("0,0,0"), "force_closure");
}

TEST(Cli, SimulateHumanSummary) {
  const CliRun run = Pushgrasp({"simulate", kDefault});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("outcome"));
  EXPECT_THAT(run.out, HasSubstr("tape_dispenser"));
  EXPECT_THAT(run.out, HasSubstr("jaw separation"));
}

TEST(Cli, EveryBundledScenarioSimulates) {
  for (const auto& entry : fs::directory_iterator(fs::path(PUSHGRASP_SOURCE_DIR) / "configs")) {
    if (entry.path().extension() != ".yaml") continue;
    SCOPED_TRACE(entry.path().string());
    const CliRun run = Pushgrasp({"simulate", entry.path().string(), "--json"});
    ASSERT_EQ(run.exit_code, 0) << run.err;
    ExpectSimulateJson(nlohmann::json::parse(run.out));
  }
}

}  // namespace
}  // namespace pushgrasp
