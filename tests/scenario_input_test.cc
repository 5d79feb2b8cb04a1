// Scenario reading at its edges (issue 32, part B): values accepted that should not be, what errors
// quote of a file, defaults that follow the jaws' size, the size plausibility check, and scenarios
// without a grasp or made of a part and a gripper (`--gripper`).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "cli_runner.h"
#include "pushgrasp/evaluator/error.h"
#include "pushgrasp/evaluator/quality.h"
#include "pushgrasp/evaluator/simulator.h"
#include "pushgrasp/evaluator/text.h"
#include "pushgrasp/scenario/config.h"
#include "temp_dir_test.h"

namespace pushgrasp {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::StartsWith;
using testing::CliRun;
using testing::Pushgrasp;

const std::string kSource = PUSHGRASP_SOURCE_DIR;
const std::string kDefault = kSource + "/configs/default.yaml";
const std::string kDxf = kSource + "/tests/fixtures/cad/tape_dispenser.dxf";

std::string ErrorOf(const std::string& path, const std::vector<std::string>& sets = {},
                    const ScenarioRequest& request = {}) {
  try {
    LoadScenario(path, sets, request);
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << path << " loaded without error";
  return "";
}

void ExpectInputError(const CliRun& run, const std::string& what) {
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_THAT(run.err, StartsWith("pushgrasp: error: "));
  EXPECT_THAT(run.err, HasSubstr(what));
  EXPECT_EQ(run.err.find('\n'), run.err.size() - 1) << "one line: " << run.err;
}

class ScenarioInput : public testing::TempDirTest {};

// --- 1. Accepted but should not be -------------------------------------------------------------

TEST_F(ScenarioInput, AnEmptyPoseErrorIsRefused) {
  for (const char* command : {"simulate", "render"}) {
    std::vector<std::string> args = {command, kDefault, "--pose-error", ""};
    if (std::string(command) == "render") args.insert(args.end(), {"--out", Path("r.svg")});
    ExpectInputError(Pushgrasp(args), "--pose-error \"\": expected three finite comma-separated numbers");
  }
}

TEST_F(ScenarioInput, ASecondYamlDocumentIsRefused) {
  EXPECT_THAT(ErrorOf(kDefault, {"gripper.friction=1\n---\n2"}),
              StartsWith("--set gripper.friction=1\\x0a---\\x0a2: more than one YAML document (separated by ---); give one value"));
  const std::string two = Write("two.yaml", "part:\n  vertices: [[0, 0], [50, 0], [0, 40]]\ngrasp: {}\n---\nunits: m\n");
  EXPECT_THAT(ErrorOf(two), StartsWith(two + ":5: more than one YAML document"));  // where the second one starts
  // An empty document after the first is no second one.
  const std::string trailing = Write("trailing.yaml", "part:\n  vertices: [[0, 0], [50, 0], [0, 40]]\ngrasp: {}\n---\n");
  EXPECT_EQ(LoadScenario(trailing).part.outline.size(), 3u);
  // Found by fuzzing: yaml-cpp's LoadAll never returns on ",0p" (an endless run of empty documents).
  EXPECT_THAT(ErrorOf(Write("endless.yaml", ",0p")), HasSubstr("part: missing"));
}

TEST_F(ScenarioInput, ConvergenceQuartilesOutOfOrderAreRefused) {
  const std::string header = "scenario,policy,samples,regret_median,regret_q1,regret_q3\n";
  Write("q.csv", header + "default,uniform,16,0.2,0.3,0.1\n");  // q1 > q3
  ExpectInputError(Pushgrasp({"plot-convergence", Path("q.csv"), "--out", Path("q.svg")}),
                   Path("q.csv") + ":2: regret_q1, regret_median, regret_q3: must be in order (q1 <= median <= q3), "
                                   "got 0.3, 0.2, 0.1");
  Write("m.csv", header + "default,uniform,16,0.5,0.1,0.3\n");  // the median outside its band
  ExpectInputError(Pushgrasp({"plot-convergence", Path("m.csv"), "--out", Path("m.svg")}), ":2: regret_q1");
}

// --- 2. What errors quote ----------------------------------------------------------------------

TEST(Excerpt, IsShortPrintableAndCutBetweenCharacters) {
  EXPECT_EQ(Excerpt("gear"), "gear");
  EXPECT_EQ(Excerpt("gr\xC3\xB6\xC3\x9F" "e"), "gr\xC3\xB6\xC3\x9F" "e");  // größe: UTF-8 is kept
  EXPECT_EQ(Excerpt("a\tb\nc\x7F"), "a\\x09b\\x0ac\\x7f");
  EXPECT_EQ(Excerpt("x\xFFy"), "x\\xffy");                       // not UTF-8
  EXPECT_EQ(Excerpt("\xC2\x85" "a\xE2\x80\xAE" "b"), "\\u0085a\\u202eb");  // C1 NEL, right-to-left override
  const std::string long_text(1000, 'z');
  EXPECT_EQ(Excerpt(long_text), std::string(60, 'z') + "... (1000 bytes)");
  // A character is never split: 30 two-byte characters fill 60 bytes, the 31st is cut whole.
  std::string umlauts;
  for (int i = 0; i < 31; ++i) umlauts += "\xC3\xB6";
  EXPECT_EQ(Excerpt(umlauts), umlauts.substr(0, 60) + "... (62 bytes)");
  EXPECT_EQ(Excerpt(std::string(100, '\n')).substr(0, 60), Excerpt(std::string(15, '\n')));  // escapes count
}

TEST_F(ScenarioInput, AFileThatIsNoScenarioIsNotQuoted) {
  const std::vector<std::pair<std::string, std::string>> files = {
      {"shadow", "root:$y$j9T$SECRETHASH:19700:0:99999:7:::\ndaemon:*:19700:0:99999:7:::\n"},
      {"passwd", "root:x:0:0:SECRETNAME:/root:/bin/bash\n"},
      {"map.yaml", "password: SECRET\nuser: admin\n"},
      {"list.yaml", "- SECRET\n- 2\n"},
      {"binary.yaml", std::string("\x01\0SECRET\x03\n", 10)},
  };
  for (const auto& [name, text] : files) {
    const std::string what = ErrorOf(Write(name, text));
    EXPECT_THAT(what, StartsWith(Path(name)));
    EXPECT_THAT(what, Not(HasSubstr("SECRET"))) << what;
    EXPECT_THAT(what, Not(HasSubstr("\n"))) << what;
  }
  EXPECT_THAT(ErrorOf(Path("passwd")), HasSubstr(":1: expected a map of keys (units, part, gripper, grasp, ..."));
  EXPECT_THAT(ErrorOf(Path("map.yaml")), HasSubstr("a map none of whose keys is a scenario's: not a scenario"));
  EXPECT_EQ(ErrorOf(Path("binary.yaml")), Path("binary.yaml") + ": a binary file, not a scenario (a YAML text file)");
  // A scenario with a misspelt key still gets the suggestion, its key quoted.
  const std::string typo = Write("typo.yaml", "part:\n  vertices: [[0, 0], [50, 0], [0, 40]]\ngrsp: {}\n");
  EXPECT_EQ(ErrorOf(typo), typo + ":3: unknown key 'grsp'; did you mean 'grasp'?");
  // A value inside a scenario is quoted, at most 60 bytes of it, on one line.
  const std::string long_value = Write("long.yaml", "part:\n  vertices: [[0, 0], [50, 0], [0, 40]]\ngrasp:\n  angle_deg: " +
                                                        std::string(500, 'q') + "\n");
  const std::string what = ErrorOf(long_value);
  EXPECT_THAT(what, HasSubstr("grasp.angle_deg: must be a finite number, got " + std::string(60, 'q') + "... (500 bytes)"));
}

// --- 3. Defaults that follow the jaws; scaled scenarios ----------------------------------------

TEST_F(ScenarioInput, TheDefaultTipRadiusFollowsTheJaws) {
  EXPECT_EQ(LoadScenario(kDefault).gripper.tip_radius, 1);  // the bundled value, bit for bit
  EXPECT_EQ(DefaultTipRadius(10), 1);
  EXPECT_EQ(DefaultTipRadius(0.01), 0.001);  // the bundled metre scenarios' (bench/heldout/t_profile_m.yaml)
  const Scenario thin = LoadScenario(kDefault, {"gripper.jaw_thickness=2"});
  EXPECT_EQ(thin.gripper.tip_radius, 0.2);
  // A default that does not fit says that it is the default and how to set it.
  const std::string what = ErrorOf(kDefault, {"gripper.jaw_length=1"});
  EXPECT_THAT(what, StartsWith(kDefault + ":5: gripper.tip_radius: not given, so it is its default, a tenth of "
                                          "gripper.jaw_thickness (1), which is more than half gripper.jaw_length (1)"));
  EXPECT_THAT(what, HasSubstr("--set gripper.tip_radius=VALUE"));
  // The library's own check gives the bounds it holds the radius to.
  Gripper g;
  g.jaw_thickness = 0.01;
  g.jaw_length = 0.06;
  try {
    CheckGripper(g);
    ADD_FAILURE() << "a 1 mm tip on 0.01 mm jaws was accepted";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("less than gripper.jaw_thickness (0.01) and at most half gripper.jaw_length (0.03), got 1"));
  }
}

TEST_F(ScenarioInput, GripperDefaultsAreTheSameMillimetresInAFileInMetres) {
  const std::string path = Write("m.yaml", "units: m\npart:\n  vertices: [[0, 0], [0.1, 0], [0.1, 0.05], [0, 0.05]]\n"
                                           "grasp: {}\n");
  const Scenario s = LoadScenario(path);
  EXPECT_EQ(s.gripper.jaw_length, 0.06);
  EXPECT_EQ(s.gripper.jaw_thickness, 0.01);
  EXPECT_EQ(s.gripper.max_opening, 0.2);
  EXPECT_EQ(s.gripper.tip_radius, 0.001);
  EXPECT_TRUE(s.notes.empty());
}

TEST_F(ScenarioInput, AGripperDefaultRefusedSaysItIsTheDefault) {
  // 10 mm jaws against a 0.04 mm part: thicker than 100 part diameters, and the file never set them.
  const std::string path = Write("thin.yaml", "part:\n  vertices: [[0, 0], [0.04, 0], [0, 0.03]]\n"
                                              "gripper:\n  max_opening: 0.1\n  jaw_length: 0.1\n  tip_radius: 0.01\n"
                                              "grasp: {}\n");
  const std::string what = ErrorOf(path);
  EXPECT_THAT(what, HasSubstr("gripper.jaw_thickness"));
  EXPECT_THAT(what, HasSubstr("(gripper.jaw_thickness is not given: that is its default, 10 mm; set it in the gripper "
                              "section or with --set gripper.jaw_thickness=VALUE)"));
}

// configs/default.yaml with every length times `scale`, in `units`, as one file.
std::string ScaledDefault(double scale, const std::string& units) {
  const Scenario s = LoadScenario(kDefault);
  std::ostringstream yaml;
  yaml.precision(17);
  yaml << "units: " << units << "\npart:\n  name: tape_dispenser\n  vertices: [";
  for (std::size_t i = 0; i < s.part.outline.size(); ++i)
    yaml << (i ? ", " : "") << "[" << s.part.outline[i].x() * scale << ", " << s.part.outline[i].y() * scale << "]";
  yaml << "]\ngripper: {jaw_length: " << 60 * scale << ", jaw_thickness: " << 10 * scale << ", max_opening: " << 200 * scale
       << ", friction: 0.5}\ngrasp: {center: [" << 75 * scale << ", " << 30 * scale << "], angle_deg: 0, opening: "
       << 180 * scale << "}\nuncertainty: {position_std: " << 10 * scale
       << ", orientation_std_deg: 10, along_axis_std: 0}\nevaluation: {samples: 100, seed: 1}\n";
  return yaml.str();
}

std::vector<Outcome> Outcomes(const Scenario& s, int samples) {
  const Scene scene(s.part, s.gripper, s.simulation);
  QualityOptions options;
  options.samples = samples;
  options.seed = s.evaluation.seed;
  std::vector<Outcome> outcomes(samples);
  options.sample_sink = [&](const SampleRecord& r) { outcomes[r.index] = r.outcome; };
  EvaluateQuality(scene, s.grasp, s.uncertainty, options, {.threads = 2});
  return outcomes;
}

TEST_F(ScenarioInput, AScaledScenarioLoadsAndGivesTheSameOutcomes) {
  const Scenario original = LoadScenario(kDefault);
  const std::vector<Outcome> expected = Outcomes(original, 200);
  for (const auto& [scale, units] : {std::pair{1e-3, "m"}, std::pair{1e-6, "m"}, std::pair{1e-3, "mm"}}) {
    SCOPED_TRACE(std::to_string(scale) + " " + units);
    const Scenario scaled = LoadScenario(Write("scaled.yaml", ScaledDefault(scale, units)));
    EXPECT_TRUE(scaled.notes.empty());
    EXPECT_DOUBLE_EQ(scaled.gripper.tip_radius, scale * 1);  // a tenth of the scaled jaw
    EXPECT_NEAR(scaled.part.diameter, original.part.diameter * scale, 1e-12 * original.part.diameter * scale);
    const std::vector<Outcome> outcomes = Outcomes(scaled, 200);
    int differ = 0;
    for (int i = 0; i < 200; ++i) differ += outcomes[i] != expected[i];
    EXPECT_EQ(differ, 0) << "of 200 samples";
  }
}

// --- 4. Sizes that look like a unit mix-up -----------------------------------------------------

TEST_F(ScenarioInput, APartInMetresReadAsMillimetresIsAnErrorBlamingThePart) {
  const std::string what = ErrorOf(kDefault, {"part.vertices=[[0,0],[0.1,0],[0.1,0.05],[0,0.05]]", "grasp={}"});
  EXPECT_THAT(what, StartsWith("--set part.vertices=[[0,0],[0.1,0],[0.1,0.05],[0,0.05]]: part.vertices: the part is "
                               "0.111803 mm across, 1789 times less than gripper.max_opening (200 mm); is the part in "
                               "m read as mm?"));
  EXPECT_THAT(what, HasSubstr("set accept_unusual_sizes: true"));
  // The CLI: exit 2 before any sample.
  ExpectInputError(Pushgrasp({"evaluate", kDefault, "--set", "part.vertices=[[0,0],[0.1,0],[0.1,0.05],[0,0.05]]",
                              "--set", "grasp={}"}),
                   "is the part in m read as mm?");
}

TEST_F(ScenarioInput, AGripperInMillimetresInAMetreScenarioIsBlamedOnTheGripper) {
  const std::string what = ErrorOf(kDefault, {"part.file=" + kDxf, "units=m"});
  EXPECT_THAT(what, StartsWith(kDefault + ":8: gripper.max_opening: the part is 0.151832 m across, 1317 times less than "
                                          "gripper.max_opening (200 m); are the gripper's sizes in mm read as m?"));
}

TEST_F(ScenarioInput, APartSlightlyTooWideGetsItsRatioAndNoUnitHint) {
  const std::string what = ErrorOf(kDefault, {"part.vertices=[[0,0],[228,0],[228,228],[0,228]]", "grasp={}"});
  EXPECT_THAT(what, StartsWith(kDefault + ": the part is wider than gripper.max_opening (200 mm) in every direction: "
                                          "its narrowest width, 228 mm, is 1.14 times the opening, so no grasp can "
                                          "close on it. Check units"));
  EXPECT_THAT(what, Not(HasSubstr("read as")));
}

TEST_F(ScenarioInput, ADrawingInMillimetresReadAsInchesIsNamed) {
  const std::string what = ErrorOf(kDefault, {"part.file=" + kDxf, "part.file_units=in"});
  EXPECT_THAT(what, HasSubstr("part.file: the part is wider than gripper.max_opening (200 mm) in every direction"));
  EXPECT_THAT(what, HasSubstr("is the part in mm read as in?"));
}

TEST_F(ScenarioInput, AcceptUnusualSizesRunsWithANote) {
  const Scenario s = LoadScenario(kDefault, {"part.vertices=[[0,0],[228,0],[228,228],[0,228]]", "grasp={}",
                                             "accept_unusual_sizes=true"});
  EXPECT_TRUE(s.accept_unusual_sizes);
  ASSERT_EQ(s.notes.size(), 1u);
  EXPECT_THAT(s.notes[0], StartsWith("note: accept_unusual_sizes: the part is wider than gripper.max_opening"));
  EXPECT_FALSE(LoadScenario(kDefault).accept_unusual_sizes);
  const std::string file = Write("a.yaml", "accept_unusual_sizes: yes\npart:\n  vertices: [[0, 0], [50, 0], [0, 40]]\ngrasp: {}\n");
  EXPECT_EQ(ErrorOf(file), file + ":1: accept_unusual_sizes: must be true or false, got yes");
  const CliRun run = Pushgrasp({"simulate", kDefault, "--set", "part.vertices=[[0,0],[228,0],[228,228],[0,228]]",
                                "--set", "grasp={}", "--set", "accept_unusual_sizes=true", "--json"});
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.err, HasSubstr("pushgrasp: note: accept_unusual_sizes: "));
}

// --- 5. No grasp; a part where a scenario belongs; the one-step form ---------------------------

TEST_F(ScenarioInput, AMissingGraspIsFineWhereTheGraspIsFound) {
  const std::string path = Write("nograsp.yaml", "part:\n  vertices: [[0, 0], [60, 0], [60, 40], [0, 40]]\n");
  ScenarioRequest finds;
  finds.grasp_required = false;
  const Scenario s = LoadScenario(path, {}, finds);
  EXPECT_FALSE(s.grasp_given);
  EXPECT_TRUE(s.grasp.center.isApprox(Vec2(30, 20)));
  EXPECT_EQ(s.grasp.opening, s.gripper.max_opening);
  const CliRun candidates = Pushgrasp({"candidates", path, "--json"});
  EXPECT_EQ(candidates.exit_code, 0) << candidates.err;
  // Where the grasp is the input, the message says what to add.
  ScenarioRequest evaluate;
  evaluate.command = "evaluate";
  EXPECT_EQ(ErrorOf(path, {}, evaluate),
            path + ":1: grasp: missing; evaluate needs the grasp: add a grasp section with center: [x, y], angle_deg and "
                   "opening (each may be left out: `grasp: {}` grasps across the centroid at 0 degrees, fully open), "
                   "e.g. --set 'grasp={angle_deg: 0}'; or let `pushgrasp plan` find the best grasp");
  ExpectInputError(Pushgrasp({"evaluate", path}), "grasp: missing; evaluate needs the grasp");
  ExpectInputError(Pushgrasp({"tradeoff", path, "--out", Path("t"), "--grasp", "config"}),
                   "--grasp config: " + path + " has no grasp section");
}

TEST_F(ScenarioInput, APartOrADrawingWhereAScenarioBelongsSaysWhatToDo) {
  const std::string part = kSource + "/configs/parts/square.yaml";
  EXPECT_EQ(ErrorOf(part), part + ": a part file (name, vertices, holes), not a scenario; plan it with `pushgrasp plan " +
                               part + " --gripper GRIPPER.yaml` (GRIPPER.yaml: jaw_length, jaw_thickness, max_opening, "
                                      "friction and optionally units; default uncertainty), or name it as part.file in "
                                      "a scenario (configs/README.md)");
  EXPECT_THAT(ErrorOf(kDxf), StartsWith(kDxf + ": a DXF or SVG drawing, not a scenario (a YAML file); plan it with "
                                               "`pushgrasp plan " + kDxf + " --gripper GRIPPER.yaml`"));
  // A drawing by its content, whatever its name.
  const std::string dxf = Write("drawing.yaml", "  0\nSECTION\n  2\nENTITIES\n  0\nENDSEC\n  0\nEOF\n");
  EXPECT_THAT(ErrorOf(dxf), StartsWith(dxf + ": a DXF drawing, not a scenario (a YAML file); a drawing's name must "
                                             "end in .dxf or .svg"));
  const std::string svg = Write("drawing.txt", "<?xml version=\"1.0\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\"/>\n");
  EXPECT_THAT(ErrorOf(svg), StartsWith(svg + ": an SVG or other XML file, not a scenario"));
  ExpectInputError(Pushgrasp({"plan", kDxf}), "--gripper GRIPPER.yaml");
}

TEST_F(ScenarioInput, APartAndAGripperMakeTheScenario) {
  const std::string gripper = Write("gripper.yaml", "units: mm\njaw_length: 50\njaw_thickness: 8\nmax_opening: 190\nfriction: 0.4\n");
  ScenarioRequest request;
  request.gripper_file = gripper;
  request.grasp_required = false;
  const Scenario dxf = LoadScenario(kDxf, {}, request);
  const Scenario reference = LoadScenario(kDefault, {"part.file=" + kDxf});
  EXPECT_EQ(dxf.part.outline, reference.part.outline);  // read as part.file reads it
  EXPECT_EQ(dxf.part.name, "tape_dispenser");
  EXPECT_EQ(dxf.gripper.jaw_length, 50);
  EXPECT_EQ(dxf.gripper.max_opening, 190);
  EXPECT_EQ(dxf.gripper.friction, 0.4);
  EXPECT_EQ(dxf.gripper.tip_radius, 0.8);
  EXPECT_EQ(dxf.uncertainty.position_std, 0);  // the defaults
  EXPECT_FALSE(dxf.grasp_given);
  EXPECT_THAT(dxf.notes, ::testing::Contains(HasSubstr("note: no pose uncertainty")));
  // A part YAML file too, and --set works as on a scenario.
  const Scenario yaml = LoadScenario(kSource + "/configs/parts/square.yaml", {"uncertainty.position_std=3"}, request);
  EXPECT_EQ(yaml.part.name, "square");
  EXPECT_EQ(yaml.uncertainty.position_std, 3);
  // Errors name the gripper file and its line, or the drawing.
  const std::string bad = Write("bad.yaml", "units: mm\nfriction: -1\n");
  request.gripper_file = bad;
  EXPECT_EQ(ErrorOf(kDxf, {}, request), bad + ":2: gripper.friction: must be a finite number >= 0, got -1");
  const std::string typo = Write("typo.yaml", "jaw_lenght: 3\n");
  request.gripper_file = typo;
  EXPECT_EQ(ErrorOf(kDxf, {}, request), typo + ":1: unknown key 'jaw_lenght'; did you mean 'jaw_length'?");
  request.gripper_file = gripper;
  const std::string open = kSource + "/tests/fixtures/cad/open_outline.dxf";
  EXPECT_THAT(ErrorOf(open, {}, request), StartsWith(open + ": "));
  EXPECT_THAT(ErrorOf(open, {}, request), Not(HasSubstr("part.file")));
  EXPECT_THAT(ErrorOf(kDefault, {}, request), StartsWith("--gripper " + gripper + ": goes with a part as CONFIG"));
  // The command line: the one-step form runs.
  const CliRun run = Pushgrasp({"candidates", kDxf, "--gripper", gripper, "--json"});
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("\"candidates\""));
}

}  // namespace
}  // namespace pushgrasp
