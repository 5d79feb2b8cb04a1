// Tests of the YAML scenario layer: the bundled configs load, every bad input is an InputError naming
// the file, the line and the key, and --set overrides are applied and validated like the file.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "temp_dir_test.h"
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <numbers>
#include <string>
#include <vector>

#include "pushgrasp/scenario/config.h"
#include "pushgrasp/evaluator/error.h"

namespace pushgrasp {
namespace {

namespace fs = std::filesystem;
using ::testing::AnyOf;
using ::testing::HasSubstr;
using ::testing::StartsWith;

constexpr double kDegree = std::numbers::pi / 180;
const fs::path kConfigs = fs::path(PUSHGRASP_SOURCE_DIR) / "configs";

// A fresh directory per test for small YAML files.
class ConfigFiles : public testing::TempDirTest {
 protected:
  // The InputError message of loading `path`; fails the test if it loads.
  static std::string ErrorOf(const std::string& path, const std::vector<std::string>& sets = {}) {
    try {
      LoadScenario(path, sets);
    } catch (const InputError& e) {
      return e.what();
    }
    ADD_FAILURE() << path << " loaded without error";
    return "";
  }
  void ExpectRefusedAtItsLine(const std::string& key, const std::string& good, std::initializer_list<const char*> bad,
                              const std::string& rule);
};

// A valid scenario; the bad-input cases below each change one line of it.
const char* kGood = R"(units: mm
part:
  name: box
  vertices: [[0, 0], [100, 0], [100, 50], [0, 50]]
gripper:
  jaw_length: 60
  jaw_thickness: 10
  max_opening: 200
  friction: 0.5
grasp:
  center: [50, 25]
  angle_deg: 90
  opening: 150
uncertainty:
  position_std: 10
  orientation_std_deg: 10
  along_axis_std: 0
evaluation:
  samples: 100
  seed: 1
)";

// kGood with line `line` (1-based) replaced by `text`.
std::string WithLine(int line, const std::string& text) {
  std::string yaml = kGood;
  std::size_t begin = 0;
  for (int i = 1; i < line; ++i) begin = yaml.find('\n', begin) + 1;
  const std::size_t end = yaml.find('\n', begin);
  return yaml.replace(begin, end - begin, text);
}

TEST(ConfigBundled, EveryScenarioLoads) {
  int scenarios = 0;
  for (const auto& entry : fs::directory_iterator(kConfigs)) {
    if (entry.path().extension() != ".yaml") continue;
    SCOPED_TRACE(entry.path().string());
    const Scenario scenario = LoadScenario(entry.path().string());
    EXPECT_GE(scenario.part.outline.size(), 3u);
    EXPECT_GT(scenario.part.area, 0);
    EXPECT_GT(scenario.grasp.opening, 0);
    EXPECT_LE(scenario.grasp.opening, scenario.gripper.max_opening);
    ++scenarios;
  }
  EXPECT_GE(scenarios, 6);  // default plus one per other part
}

TEST(ConfigBundled, EveryPartFileLoadsAsAPart) {
  int parts = 0;
  for (const auto& entry : fs::directory_iterator(kConfigs / "parts")) {
    SCOPED_TRACE(entry.path().string());
    const Scenario scenario =
        LoadScenario((kConfigs / "default.yaml").string(), {"part.file=parts/" + entry.path().filename().string()});
    EXPECT_EQ(scenario.part.name, entry.path().stem().string());
    EXPECT_GT(scenario.part.area, 0);
    ++parts;
  }
  EXPECT_GE(parts, 6);
}

TEST(ConfigBundled, DefaultIsTheIssueScenario) {
  const Scenario s = LoadScenario((kConfigs / "default.yaml").string());
  EXPECT_EQ(s.units, "mm");
  EXPECT_EQ(s.part.name, "tape_dispenser");
  const Polygon expected = {{0, 0},    {150, 0},  {150, 12}, {135, 15}, {128, 40},
                            {140, 48}, {120, 52}, {95, 35},  {80, 60},  {60, 72},
                            {35, 70},  {15, 58},  {3, 38},   {0, 20}};
  ASSERT_EQ(s.part.outline.size(), expected.size());
  for (const Vec2& v : expected)
    EXPECT_NE(std::find(s.part.outline.begin(), s.part.outline.end(), v), s.part.outline.end()) << v.transpose();
  EXPECT_EQ(s.gripper.jaw_length, 60);
  EXPECT_EQ(s.gripper.jaw_thickness, 10);
  EXPECT_EQ(s.gripper.max_opening, 200);
  EXPECT_EQ(s.gripper.friction, 0.5);
  EXPECT_EQ(s.grasp.center, Vec2(75, 30));
  EXPECT_EQ(s.grasp.angle, 0);
  EXPECT_EQ(s.grasp.opening, 180);
  EXPECT_EQ(s.uncertainty.position_std, 10);
  EXPECT_DOUBLE_EQ(s.uncertainty.orientation_std, 10 * kDegree);
  EXPECT_EQ(s.uncertainty.along_axis_std, 0);
  EXPECT_EQ(s.evaluation.samples, 100);
  EXPECT_EQ(s.evaluation.seed, 1u);
}

TEST_F(ConfigFiles, GoodFileConvertsDegreesAndKeepsLengths) {
  const Scenario s = LoadScenario(Write("good.yaml", kGood));
  EXPECT_DOUBLE_EQ(s.grasp.angle, std::numbers::pi / 2);
  EXPECT_EQ(s.grasp.center, Vec2(50, 25));
  EXPECT_EQ(s.part.name, "box");
  EXPECT_DOUBLE_EQ(s.part.area, 5000);
}

TEST_F(ConfigFiles, OmittedKeysTakeDefaults) {
  const Scenario s = LoadScenario(Write("min.yaml", R"(part:
  vertices: [[0, 0], [100, 0], [100, 50], [0, 50]]
grasp: {}
)"));
  const Gripper g;
  EXPECT_EQ(s.units, "mm");
  EXPECT_EQ(s.gripper.jaw_length, g.jaw_length);
  EXPECT_EQ(s.gripper.friction, g.friction);
  EXPECT_EQ(s.grasp.opening, s.gripper.max_opening);      // opening defaults to fully open
  EXPECT_TRUE(s.grasp.center.isApprox(Vec2(50, 25)));      // center defaults to the centroid
  EXPECT_EQ(s.grasp.angle, 0);
  EXPECT_EQ(s.evaluation.samples, EvaluationSettings{}.samples);
  EXPECT_EQ(s.simulation.max_steps, SimulationOptions{}.max_steps);
}

TEST_F(ConfigFiles, ClockwisePolygonIsAcceptedAndNormalised) {
  const Scenario s = LoadScenario(Write("cw.yaml", WithLine(4, "  vertices: [[0, 0], [0, 50], [100, 50], [100, 0]]")));
  EXPECT_GT(SignedArea(s.part.outline), 0);
  EXPECT_DOUBLE_EQ(s.part.area, 5000);
}

TEST_F(ConfigFiles, PartFileIsRelativeToTheScenario) {
  fs::create_directories(dir_ / "parts");
  Write("parts/tri.yaml", "name: tri\nvertices: [[0, 0], [90, 0], [0, 60]]\n");
  const Scenario s = LoadScenario(Write("s.yaml", "part: {file: parts/tri.yaml}\ngrasp: {angle_deg: 45}\n"));
  EXPECT_EQ(s.part.name, "tri");
  EXPECT_DOUBLE_EQ(s.part.area, 2700);
  EXPECT_DOUBLE_EQ(s.grasp.angle, std::numbers::pi / 4);
}

TEST_F(ConfigFiles, SimulationSection) {
  const Scenario s = LoadScenario(Write("sim.yaml", std::string(kGood) + R"(simulation:
  accuracy: reference
  step_scale: 0.5
  max_steps: 500
  settle_travel: 0.1
  settle_rotation_deg: 0.01
  settle_slide: 0.001
  stall_fraction: 0.02
)"));
  EXPECT_EQ(s.simulation.accuracy, Accuracy::kReference);
  EXPECT_EQ(s.simulation.step_scale, 0.5);
  EXPECT_EQ(s.simulation.max_steps, 500);
  EXPECT_EQ(s.simulation.settle_travel, 0.1);
  EXPECT_EQ(s.simulation.settle_rotation_deg, 0.01);
  EXPECT_EQ(s.simulation.settle_slide, 0.001);
  EXPECT_EQ(s.simulation.stall_fraction, 0.02);
}

// One bad input: kGood with a line replaced, the line and key the message must name, and a phrase.
struct BadCase {
  const char* label;
  int line;
  const char* text;
  const char* key;
  const char* phrase;
};

TEST_F(ConfigFiles, EveryBadInputNamesFileLineAndKey) {
  const std::vector<BadCase> cases = {
      {"self-crossing", 4, "  vertices: [[0, 0], [10, 0], [0, 10], [12, 12]]", "part.vertices",
       "crosses itself: edge 1"},
      {"two vertices", 4, "  vertices: [[0, 0], [10, 0]]", "part.vertices", "at least 3 vertices"},
      {"no vertices", 4, "  vertices: []", "part.vertices", "at least 3 vertices"},
      {"repeated vertex", 4, "  vertices: [[0, 0], [10, 0], [10, 10], [10, 0]]", "part.vertices",
       "same point"},
      {"collinear", 4, "  vertices: [[0, 0], [10, 0], [20, 0], [30, 0]]", "part.vertices", "zero area"},
      {"folded, zero area", 4, "  vertices: [[0, 0], [10, 10], [20, 20], [5, 5]]", "part.vertices",
       "zero area"},
      {"NaN vertex", 4, "  vertices: [[0, 0], [100, .nan], [100, 50], [0, 50]]", "part.vertices[1][1]",
       "must be a finite number, got .nan"},
      {"vertex not a pair", 4, "  vertices: [[0, 0], [100, 0, 3], [100, 50]]", "part.vertices[1]",
       "list [x, y]"},
      {"vertices a scalar", 4, "  vertices: 7", "part.vertices", "list of [x, y] pairs"},
      {"infinite friction", 9, "  friction: .inf", "gripper.friction", "finite number >= 0, got .inf"},
      {"negative friction", 9, "  friction: -1", "gripper.friction", "finite number >= 0, got -1"},
      {"friction a string", 9, "  friction: lots", "gripper.friction", "got lots"},
      {"friction quoted", 9, "  friction: \"0.5\"", "gripper.friction", "the string"},
      {"friction a list", 9, "  friction: [0.5]", "gripper.friction", "got a list"},
      {"negative jaw length", 6, "  jaw_length: -60", "gripper.jaw_length", "finite number > 0"},
      {"zero jaw thickness", 7, "  jaw_thickness: 0", "gripper.jaw_thickness", "finite number > 0"},
      {"zero max opening", 8, "  max_opening: 0", "gripper.max_opening", "finite number > 0"},
      {"opening above max", 13, "  opening: 250", "grasp.opening", "<= gripper.max_opening (200)"},
      {"opening zero", 13, "  opening: 0", "grasp.opening", "> 0"},
      {"opening negative", 13, "  opening: -5", "grasp.opening", "> 0"},
      {"center a scalar", 11, "  center: 50", "grasp.center", "list [x, y] of two finite numbers"},
      {"center NaN", 11, "  center: [.nan, 25]", "grasp.center[0]", "finite"},
      {"angle a string", 12, "  angle_deg: ninety", "grasp.angle_deg", "finite number"},
      {"negative position std", 15, "  position_std: -1", "uncertainty.position_std", ">= 0"},
      {"negative orientation std", 16, "  orientation_std_deg: -2", "uncertainty.orientation_std_deg",
       ">= 0"},
      {"NaN along-axis std", 17, "  along_axis_std: .NaN", "uncertainty.along_axis_std", "finite"},
      {"zero samples", 19, "  samples: 0", "evaluation.samples", "integer from 1 to 1000000000000"},
      {"fractional samples", 19, "  samples: 1.5", "evaluation.samples", "integer from 1 to 1000000000000"},
      {"negative seed", 20, "  seed: -3", "evaluation.seed", "integer from 0 to 18446744073709551615"},
      {"unknown units", 1, "units: cm", "units", "mm or m"},
      {"duplicate key", 9, "  jaw_length: 70", "gripper.jaw_length", "twice"},
  };
  for (const BadCase& c : cases) {
    SCOPED_TRACE(c.label);
    const std::string path = Write("bad.yaml", WithLine(c.line, c.text));
    const std::string message = ErrorOf(path);
    EXPECT_THAT(message, StartsWith(path + ":" + std::to_string(c.line) + ": " + c.key + ": "));
    EXPECT_THAT(message, HasSubstr(c.phrase));
    EXPECT_EQ(message.find('\n'), std::string::npos);
  }
}

TEST_F(ConfigFiles, UnknownKeysSuggestTheNearest) {
  std::string path = Write("a.yaml", WithLine(9, "  frction: 0.5"));
  EXPECT_EQ(ErrorOf(path), path + ":9: unknown key 'gripper.frction'; did you mean 'friction'?");
  path = Write("b.yaml", WithLine(5, "griper:"));
  EXPECT_EQ(ErrorOf(path), path + ":5: unknown key 'griper'; did you mean 'gripper'?");
  path = Write("c.yaml", WithLine(16, "  orientation_std: 10"));
  EXPECT_EQ(ErrorOf(path),
            path + ":16: unknown key 'uncertainty.orientation_std'; did you mean 'orientation_std_deg'?");
  path = Write("d.yaml", std::string(kGood) + "simulation:\n  max_step: 10\n");
  EXPECT_EQ(ErrorOf(path), path + ":22: unknown key 'simulation.max_step'; did you mean 'max_steps'?");
}

TEST_F(ConfigFiles, BadPartFileNamesThatFile) {
  Write("p.yaml", "name: p\nvertices: [[0, 0], [10, 0],\n  [10, 10], [0, 10], [10, 0]]\n");
  const std::string scenario = Write("s.yaml", "part:\n  file: p.yaml\ngrasp: {}\n");
  const std::string part = (dir_ / "p.yaml").string();
  EXPECT_THAT(ErrorOf(scenario), StartsWith(part + ":2: vertices: vertices 1 and 4 are the same point"));

  Write("q.yaml", "name: q\nvertexes: [[0, 0], [10, 0], [0, 10]]\n");
  const std::string q = Write("t.yaml", "part:\n  file: q.yaml\ngrasp: {}\n");
  EXPECT_EQ(ErrorOf(q), (dir_ / "q.yaml").string() + ":2: unknown key 'vertexes'; did you mean 'vertices'?");
}

TEST_F(ConfigFiles, MissingFiles) {
  const std::string missing = (dir_ / "nope.yaml").string();
  EXPECT_EQ(ErrorOf(missing), missing + ": cannot open file");
  const std::string scenario = Write("s.yaml", "part:\n  file: parts/nope.yaml\ngrasp: {}\n");
  EXPECT_EQ(ErrorOf(scenario), scenario + ":2: part.file: cannot open file '" +
                                   (dir_ / "parts/nope.yaml").string() + "'");
}

TEST_F(ConfigFiles, MalformedYamlNamesTheLine) {
  const std::string path = Write("bad.yaml", WithLine(11, "  center: [50, 25"));
  EXPECT_THAT(ErrorOf(path), StartsWith(path + ":12: malformed YAML: "));
  const std::string indent = Write("indent.yaml", WithLine(7, "      jaw_thickness: 10"));
  EXPECT_THAT(ErrorOf(indent), StartsWith(indent + ":7: malformed YAML: "));
}

TEST_F(ConfigFiles, MissingRequiredSections) {
  const std::string no_part = Write("np.yaml", "grasp: {}\n");
  EXPECT_THAT(ErrorOf(no_part), HasSubstr("part: missing"));
  const std::string no_grasp = Write("ng.yaml", "part:\n  vertices: [[0, 0], [1, 0], [0, 1]]\n");
  EXPECT_THAT(ErrorOf(no_grasp), HasSubstr("grasp: missing"));
  const std::string both = Write("both.yaml", "part:\n  file: x.yaml\n  vertices: [[0, 0], [1, 0], [0, 1]]\ngrasp: {}\n");
  EXPECT_THAT(ErrorOf(both), StartsWith(both + ":1: part: give either vertices or file"));
  EXPECT_THAT(ErrorOf(Write("empty.yaml", "")), HasSubstr("part: missing"));
  const std::string scalar = Write("scalar.yaml", "part:\n  vertices: [[0, 0], [1, 0], [0, 1]]\ngrasp: 5\n");
  EXPECT_EQ(ErrorOf(scalar), scalar + ":3: grasp: must be a map of keys, got 5");
  const std::string list = Write("list.yaml", "- 1\n- 2\n");
  EXPECT_THAT(ErrorOf(list), StartsWith(list + ":1: expected a map of keys"));
}

TEST_F(ConfigFiles, SimulationOptionsAreValidated) {
  std::string path = Write("a.yaml", std::string(kGood) + "simulation:\n  accuracy: fast\n");
  EXPECT_EQ(ErrorOf(path), path + ":22: simulation.accuracy: must be default or reference, got fast");
  path = Write("b.yaml", std::string(kGood) + "simulation:\n  accuracy: default\n  stall_fraction: 2\n");
  EXPECT_THAT(ErrorOf(path), StartsWith(path + ":23: simulation.stall_fraction: "));
  path = Write("c.yaml", std::string(kGood) + "simulation:\n  max_steps: 0\n");
  EXPECT_THAT(ErrorOf(path), StartsWith(path + ":22: simulation.max_steps: "));
}

// Each of `bad`, given for simulation.`key` (on line 22) in a file or a --set, is refused at its line
// with the key and `rule` (or that it must be a finite number).
void ConfigFiles::ExpectRefusedAtItsLine(const std::string& key, const std::string& good,
                                         std::initializer_list<const char*> bad, const std::string& rule) {
  for (const char* value : bad) {
    const std::string path = Write("v.yaml", std::string(kGood) + "simulation:\n  " + key + ": " + value + "\n");
    const std::string error = ErrorOf(path);
    EXPECT_THAT(error, StartsWith(path + ":22: simulation." + key + ": ")) << value;
    EXPECT_THAT(error, AnyOf(HasSubstr(rule), HasSubstr("must be a finite number"))) << value;
    const std::string set = "simulation." + key + "=" + value;
    EXPECT_THAT(ErrorOf(good, {set}), StartsWith("--set " + set + ": simulation." + key + ": ")) << value;
  }
}

// simulation.friction_tolerance: read, and refused outside [0, 1) at its line, in a file or a --set.
TEST_F(ConfigFiles, FrictionToleranceIsReadAndBounded) {
  const std::string good = Write("t.yaml", std::string(kGood) + "simulation:\n  friction_tolerance: 0\n");
  EXPECT_EQ(LoadScenario(good).simulation.friction_tolerance, 0);
  EXPECT_EQ(LoadScenario(Write("u.yaml", kGood)).simulation.friction_tolerance, SimulationOptions{}.friction_tolerance);
  ExpectRefusedAtItsLine("friction_tolerance", good, {"-0.01", "1", "1.5", ".nan", ".inf", "lots"}, "must be in [0, 1)");
}

// simulation.collision_tolerance: read, and refused outside [0, 0.01] at its line, in a file or a --set.
TEST_F(ConfigFiles, CollisionToleranceIsReadAndBounded) {
  const std::string good = Write("t.yaml", std::string(kGood) + "simulation:\n  collision_tolerance: 0.0002\n");
  EXPECT_EQ(LoadScenario(good).simulation.collision_tolerance, 0.0002);
  EXPECT_EQ(LoadScenario(Write("u.yaml", kGood)).simulation.collision_tolerance, 0);
  ExpectRefusedAtItsLine("collision_tolerance", good, {"-0.001", "0.02", ".nan", "fine"}, "must be in [0, 0.01]");
  // A tolerance under which the outline would cross itself is refused at its line too: a 600 x 100
  // block whose slot has a wall bulging 4 and a bump 12 that comes 2 short of it.
  const std::string slotted = Write("w.yaml", WithLine(4, "  vertices: [[0, 0], [600, 0], [600, 100], [60, 100], [64, 50], "
                                                          "[60, 5], [50, 5], [50, 45], [62, 50], [50, 55], [50, 100], [0, 100]]") +
                                                 "simulation:\n  collision_tolerance: 0.009\n");
  EXPECT_THAT(ErrorOf(slotted), StartsWith(slotted + ":22: simulation.collision_tolerance: 0.009 diameters"));
  EXPECT_THAT(ErrorOf(slotted), HasSubstr("too coarse for this outline: simplified, it crosses itself"));
  EXPECT_EQ(LoadScenario(slotted, {"simulation.collision_tolerance=0.0001"}).simulation.collision_tolerance, 0.0001);
}

// gripper.tip_radius: read, and rejected where the rounded tip would not fit the jaw.
TEST_F(ConfigFiles, TipRadiusIsReadAndBounded) {
  EXPECT_EQ(LoadScenario(Write("d.yaml", WithLine(9, "  friction: 0.5\n  tip_radius: 2"))).gripper.tip_radius, 2);
  EXPECT_EQ(LoadScenario(Write("e.yaml", kGood)).gripper.tip_radius, Gripper{}.tip_radius);
  const std::string path = Write("f.yaml", WithLine(9, "  friction: 0.5\n  tip_radius: 10"));
  EXPECT_EQ(ErrorOf(path), path + ":10: gripper.tip_radius: must be less than gripper.jaw_thickness and at most "
                                  "half gripper.jaw_length, got 10");
  const std::string negative = Write("g.yaml", WithLine(9, "  friction: 0.5\n  tip_radius: -1"));
  EXPECT_THAT(ErrorOf(negative), StartsWith(negative + ":10: gripper.tip_radius: "));
}

TEST_F(ConfigFiles, OverridesApplyInOrder) {
  const std::string path = Write("good.yaml", kGood);
  const Scenario s = LoadScenario(path, {"gripper.friction=0", "grasp.center=[10,20]", "grasp.angle_deg=30",
                                         "grasp.angle_deg=45", "evaluation.samples=7",
                                         "simulation.max_steps=99", "units=m"});
  EXPECT_EQ(s.gripper.friction, 0);
  EXPECT_EQ(s.grasp.center, Vec2(10, 20));
  EXPECT_DOUBLE_EQ(s.grasp.angle, 45 * kDegree);  // the later --set wins
  EXPECT_EQ(s.evaluation.samples, 7);
  EXPECT_EQ(s.simulation.max_steps, 99);  // a section the file does not have
  EXPECT_EQ(s.units, "m");
  EXPECT_EQ(s.gripper.jaw_length, 60);  // untouched keys keep the file's values
}

TEST_F(ConfigFiles, OverrideOfThePart) {
  const std::string path = (kConfigs / "default.yaml").string();
  const Scenario inline_part = LoadScenario(path, {"part.vertices=[[0,0],[0,10],[10,10],[10,0]]"});
  EXPECT_DOUBLE_EQ(inline_part.part.area, 100);  // replaces part.file; clockwise is fine
  const Scenario other_file = LoadScenario(path, {"part.file=parts/square.yaml"});
  EXPECT_EQ(other_file.part.name, "square");
  const Scenario whole = LoadScenario(path, {"gripper={friction: 0.25}"});
  EXPECT_EQ(whole.gripper.friction, 0.25);
  EXPECT_EQ(whole.gripper.jaw_length, Gripper{}.jaw_length);  // the whole section was replaced
}

TEST_F(ConfigFiles, OverridesAreValidatedLikeTheFile) {
  const std::string path = Write("good.yaml", kGood);
  EXPECT_EQ(ErrorOf(path, {"gripper.friction=-1"}),
            "--set gripper.friction=-1: gripper.friction: must be a finite number >= 0, got -1");
  EXPECT_EQ(ErrorOf(path, {"gripper.frction=0"}),
            "--set gripper.frction=0: unknown key 'gripper.frction'; did you mean 'friction'?");
  EXPECT_EQ(ErrorOf(path, {"gripers.friction=0"}),
            "--set gripers.friction=0: unknown key 'gripers.friction'; did you mean 'gripper'?");
  EXPECT_THAT(ErrorOf(path, {"gripper.friction"}), StartsWith("--set gripper.friction: expected KEY=VALUE"));
  EXPECT_THAT(ErrorOf(path, {"=3"}), StartsWith("--set =3: expected KEY=VALUE"));
  EXPECT_THAT(ErrorOf(path, {"grasp.center=[1,"}), StartsWith("--set grasp.center=[1,: malformed YAML value"));
  EXPECT_THAT(ErrorOf(path, {"grasp.center=5"}), StartsWith("--set grasp.center=5: grasp.center: must be a list"));
  EXPECT_THAT(ErrorOf(path, {"grasp.opening=.nan"}), StartsWith("--set grasp.opening=.nan: grasp.opening: "));
  EXPECT_THAT(ErrorOf(path, {"units.mm=1"}), HasSubstr("'units' has no sub-keys"));
  EXPECT_THAT(ErrorOf(path, {"part.vertices=[[0,0],[10,0],[0,10],[12,12]]"}),
              StartsWith("--set part.vertices=[[0,0],[10,0],[0,10],[12,12]]: part.vertices: the polygon "
                         "crosses itself: edge 1"));
  EXPECT_THAT(ErrorOf(path, {"simulation.step_scale=0"}),
              StartsWith("--set simulation.step_scale=0: simulation.step_scale: "));
  EXPECT_THAT(ErrorOf(path, {"gripper={frction: 1}"}),
              StartsWith("--set gripper={frction: 1}: unknown key 'gripper.frction'"));
  // A later --set repairs an earlier one: only the final tree is validated.
  EXPECT_NO_THROW(LoadScenario(path, {"gripper.friction=-1", "gripper.friction=0.1"}));
  // An error in the file is still reported at its line when a --set touches another key.
  const std::string bad = Write("bad.yaml", WithLine(9, "  friction: -1"));
  EXPECT_THAT(ErrorOf(bad, {"gripper.jaw_length=50"}), StartsWith(bad + ":9: gripper.friction: "));
}

// A sensors file is read by its keys' declarations (SensorsFile, SensorOption): every key, each value
// against its declared range, every missing required key named.
TEST_F(ConfigFiles, SensorsFileIsReadByItsDeclarations) {
  const auto error_of = [](const std::string& path) {
    try {
      LoadSensors(path);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    ADD_FAILURE() << path << " loaded without error";
    return std::string();
  };
  const std::string good = Write("sensors.yaml",
                                 "pick_time_s: 3\nretry_time_s: 2\nsensors:\n  - name: cam\n    position_std: 1.5\n"
                                 "    orientation_std_deg: 2\n    along_axis_std: 1.5\n    sensing_time_s: 0.25\n");
  const SensorsFile file = LoadSensors(good);
  EXPECT_EQ(file.pick_time_s, 3);
  EXPECT_EQ(file.retry_time_s, 2);
  ASSERT_EQ(file.sensors.size(), 1u);
  EXPECT_EQ(file.sensors[0].name, "cam");
  EXPECT_EQ(file.sensors[0].position_std, 1.5);
  EXPECT_EQ(file.sensors[0].orientation_std_deg, 2);
  EXPECT_EQ(file.sensors[0].along_axis_std, 1.5);
  EXPECT_EQ(file.sensors[0].sensing_time_s, 0.25);
  const std::string bad = Write("bad.yaml", "pick_time_s: -1\nsensors: [{name: a, position_std: 1, orientation_std_deg: 1, "
                                            "along_axis_std: 0}]\n");
  EXPECT_EQ(error_of(bad), bad + ":1: pick_time_s: must be a finite number >= 0, got -1");
  const std::string negative = Write("negative.yaml", "sensors:\n  - {name: a, position_std: -2, orientation_std_deg: 1, "
                                                      "along_axis_std: 0}\n");
  EXPECT_EQ(error_of(negative), negative + ":2: sensors[0].position_std: must be a finite number >= 0, got -2");
  const std::string no_name = Write("no_name.yaml", "sensors:\n  - {position_std: 1, orientation_std_deg: 1, along_axis_std: 0}\n");
  EXPECT_EQ(error_of(no_name), no_name + ":2: sensors[0].name: missing");
  const std::string null_along = Write("null.yaml", "sensors:\n  - {name: a, position_std: 1, orientation_std_deg: 1, "
                                                    "along_axis_std: ~}\n");
  EXPECT_THAT(error_of(null_along), HasSubstr("sensors[0].along_axis_std: missing: give the sensor's position std"));
}

// The CAD keys are read by PartFileOptions' declarations, and only with a drawing.
TEST_F(ConfigFiles, CadKeysAreReadByTheirDeclarations) {
  fs::copy_file(fs::path(PUSHGRASP_SOURCE_DIR) / "tests/fixtures/cad/tape_dispenser.dxf", Path("part.dxf"));
  const std::string scenario = "part: {file: part.dxf, layer: outline, chord_tolerance: -1}\n"
                               "gripper: {max_opening: 200}\ngrasp: {opening: 180}\n";
  const std::string path = Write("cad.yaml", scenario);
  EXPECT_EQ(ErrorOf(path), path + ":1: part.chord_tolerance: must be a finite number >= 0, got -1");
  const std::string inline_part = Write("inline.yaml", "part: {vertices: [[0, 0], [10, 0], [0, 10]], layer: outline}\n"
                                                       "grasp: {opening: 30}\n");
  EXPECT_EQ(ErrorOf(inline_part), inline_part + ":1: part.layer: goes with a DXF or SVG part.file only");
  EXPECT_NO_THROW(LoadScenario(Write("ok.yaml", "part: {file: part.dxf, layer: outline, chord_tolerance: 0.1}\n"
                                                "grasp: {opening: 180}\n")));
}

}  // namespace
}  // namespace pushgrasp
