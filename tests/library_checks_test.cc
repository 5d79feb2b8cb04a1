// The library refuses, with the field named in InputError::field(), every bad value that the command
// line refuses: a program calling it directly gets the same checks as a scenario file.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <regex>
#include <set>
#include <string>

#include "pushgrasp/candidates/generator.h"
#include "pushgrasp/evaluator/error.h"
#include "pushgrasp/evaluator/part.h"
#include "pushgrasp/evaluator/quality.h"
#include "pushgrasp/evaluator/simulator.h"
#include "pushgrasp/scenario/config.h"
#include "pushgrasp/planner/plan.h"
#include "pushgrasp/planner/simulator_arms.h"
#include "pushgrasp/planner/tradeoff.h"
#include "test_parts.h"

namespace pushgrasp {
namespace {

// The field of the InputError that `call` throws ("" if it throws none or another exception).
std::string FieldOf(const std::function<void()>& call) {
  try {
    call();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(e.field()), std::string::npos) << "the message names the field: " << e.what();
    return e.field();
  }
  return "";
}

const Part kSquare = MakePart("square", testing::SquarePolygon());

std::string SceneField(const Gripper& gripper, const SimulationOptions& options = {}) {
  return FieldOf([&] { const Scene scene(kSquare, gripper, options); });
}

TEST(LibraryChecks, SceneRefusesWhatTheCliRefuses) {
  EXPECT_EQ(SceneField(Gripper{}), "");
  EXPECT_EQ(SceneField({.friction = -0.5}), "gripper.friction");
  EXPECT_EQ(SceneField({.friction = NAN}), "gripper.friction");
  EXPECT_EQ(SceneField({.jaw_length = -60}), "gripper.jaw_length");
  EXPECT_EQ(SceneField({.jaw_thickness = 0}), "gripper.jaw_thickness");
  EXPECT_EQ(SceneField({.max_opening = INFINITY}), "gripper.max_opening");
  EXPECT_EQ(SceneField({.jaw_thickness = 1, .tip_radius = 1}), "gripper.tip_radius");
  EXPECT_EQ(SceneField({.tip_radius = -1}), "gripper.tip_radius");
  // In range for the checks above, beyond what Box2D resolves for a part 70 across.
  EXPECT_EQ(SceneField({.jaw_length = 1e6}), "gripper.jaw_length");
  EXPECT_EQ(SceneField({}, {.step_scale = 0}), "simulation.step_scale");
  EXPECT_EQ(SceneField({}, {.max_steps = 0}), "simulation.max_steps");
  EXPECT_EQ(SceneField({}, {.stall_fraction = 1}), "simulation.stall_fraction");
  EXPECT_EQ(SceneField({}, {.window_scale = -1}), "simulation.window_scale");
}

TEST(LibraryChecks, EvaluateQualityRefusesBadGraspsOptionsAndContext) {
  const Scene scene(kSquare, Gripper{});
  const Grasp good{kSquare.centroid, 0, 80};
  const auto field = [&](Grasp grasp, QualityOptions options, Uncertainty u = {1, 0.05, 1},
                         ExecutionContext context = {.threads = 1}) {
    options.samples = std::min<std::int64_t>(options.samples, 8);
    return FieldOf([&] { EvaluateQuality(scene, grasp, u, options, context); });
  };
  EXPECT_EQ(field(good, {}), "");
  EXPECT_EQ(field({kSquare.centroid, 0, 250}, {}), "grasp.opening");  // above max_opening 200
  EXPECT_EQ(field({kSquare.centroid, 0, 0}, {}), "grasp.opening");
  EXPECT_EQ(field({{NAN, 0}, 0, 80}, {}), "grasp.center");
  EXPECT_EQ(field({kSquare.centroid, INFINITY, 80}, {}), "grasp.angle_deg");
  EXPECT_EQ(field(good, {}, {1, 0.05, 1}, {.threads = -1}), "threads");
}

// The options of the planning calls: each refused at its config key, checked before any simulation.
TEST(LibraryChecks, PlanningCallsNameTheConfigKey) {
  const Scene scene(kSquare, Gripper{});
  const Uncertainty u{1, 0.05, 1};
  CandidateOptions step;
  step.angle_step_deg = 0;
  EXPECT_EQ(FieldOf([&] { GenerateCandidates(kSquare, Gripper{}, step); }), "candidates.angle_step_deg");
  const std::vector<Candidate> candidates = GenerateCandidates(kSquare, Gripper{}, {}).candidates;
  ASSERT_GE(candidates.size(), 2u);
  std::vector<Grasp> grasps;
  for (const Candidate& c : candidates) grasps.push_back(c.ToGrasp());
  const SimulatorArms arms(scene, grasps, u, Sampler::kRandom, 1);
  PlannerOptions rank;
  rank.delta = 1;
  EXPECT_EQ(FieldOf([&] { Rank(arms, rank); }), "planner.delta");
  rank = {};
  rank.policy = Policy::kUcb1;  // one pull per arm at least
  rank.budget = 1;
  EXPECT_EQ(FieldOf([&] { Rank(arms, rank); }), "planner.budget");
  EXPECT_EQ(FieldOf([&] { Rank(arms, {}, {.threads = -1}); }), "threads");

  const auto plan_field = [&](PlanOptions options) {
    return FieldOf([&] { Plan(scene, u, candidates, options, {.threads = 1}); });
  };
  PlanOptions plan;
  plan.top = 0;
  EXPECT_EQ(plan_field(plan), "plan.top");
  plan = {};
  plan.rank.batch = 0;  // nested options keep their own section
  EXPECT_EQ(plan_field(plan), "planner.batch");
  plan = {};
  plan.refine.xtol = 2;
  EXPECT_EQ(plan_field(plan), "refine.xtol");
  plan = {};
  plan.seed = 7;
  plan.rank.seed = 8;
  EXPECT_EQ(plan_field(plan), "planner.seed");

  // The tradeoff's options: the same nested rules, its own field without a section.
  TradeoffOptions tradeoff;
  tradeoff.seed = 7;
  tradeoff.refine.seed = 9;
  EXPECT_EQ(tradeoff.Validate().key(), "refine.seed");
  EXPECT_NE(tradeoff.Validate().problem.find("the tradeoff uses one seed, got 9"), std::string::npos);
  tradeoff = {};
  tradeoff.rank.delta = 1;
  EXPECT_EQ(tradeoff.Validate().key(), "planner.delta");
  tradeoff = {};
  tradeoff.validation_samples = 1;
  EXPECT_EQ(tradeoff.Validate().key(), "validation_samples");
  EXPECT_FALSE(TradeoffOptions{}.Validate());
}

// The typed error: its field apart from its text, and the text the messages print.
TEST(LibraryChecks, FieldErrorKeepsTheFieldApart) {
  EXPECT_FALSE(FieldError{});
  EXPECT_EQ(FieldError{}.message(), "");
  const FieldError e{"budget", "must be >= 1, got 0"};
  EXPECT_TRUE(e);
  EXPECT_EQ(e.message(), "budget must be >= 1, got 0");
  EXPECT_EQ(e.In("planner").key(), "planner.budget");
  EXPECT_EQ(e.In("planner").message(), "planner.budget must be >= 1, got 0");
  EXPECT_EQ(e.In("planner").In("plan").key(), "planner.budget");  // the innermost section stays
  const InputError thrown(e.In("planner"));
  EXPECT_EQ(thrown.field(), "planner.budget");
  EXPECT_STREQ(thrown.what(), "planner.budget must be >= 1, got 0");
}

// The keys configs/README.md documents: the first cell of each row of its generated key reference
// (the only key table), without the keys a record holds for its reader only.
std::set<std::string> DocumentedKeys() {
  std::ifstream in(std::string(PUSHGRASP_SOURCE_DIR) + "/configs/README.md");
  EXPECT_TRUE(in) << "configs/README.md";
  std::set<std::string> keys;
  bool in_reference = false;
  const std::regex row("^\\| `([^`]+)` \\|");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("<!-- key reference:", 0) == 0) in_reference = true;
    if (line.rfind("<!-- end of the key reference", 0) == 0) in_reference = false;
    std::smatch m;
    if (in_reference && std::regex_search(line, m, row) && line.find("(recorded only)") == std::string::npos)
      keys.insert(m[1]);
  }
  return keys;
}

// The hand-written sections ("## Keys" up to the key reference) explain in prose; a table of keys
// there would be a second list to drift from the declarations.
std::vector<std::string> HandTableRows() {
  std::ifstream in(std::string(PUSHGRASP_SOURCE_DIR) + "/configs/README.md");
  std::vector<std::string> rows;
  bool in_keys = false;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("## ", 0) == 0) in_keys = line == "## Keys";
    if (in_keys && line.rfind("| `", 0) == 0) rows.push_back(line);
  }
  return rows;
}

TEST(LibraryChecks, EveryKeyTheReaderKnowsIsDocumentedAndNoOther) {
  const std::vector<std::string> known = ScenarioKeys();
  const std::set<std::string> reader(known.begin(), known.end()), documented = DocumentedKeys();
  EXPECT_EQ(reader.size(), known.size()) << "a key listed twice";
  EXPECT_GT(documented.size(), 60u);
  for (const std::string& key : reader) EXPECT_TRUE(documented.count(key)) << key << " is not in configs/README.md";
  for (const std::string& key : documented) EXPECT_TRUE(reader.count(key)) << key << " is documented but not read";
  EXPECT_EQ(HandTableRows(), std::vector<std::string>{}) << "a key table outside the generated key reference";
}

// Every listed key is read: a value no key takes (a map) given to it is refused, at that key.
TEST(LibraryChecks, TheReaderReadsEveryKeyItLists) {
  const std::string scenario = std::string(PUSHGRASP_SOURCE_DIR) + "/configs/default.yaml";
  for (const std::string& key : ScenarioKeys()) {
    // --set takes section.field; a key one level deeper goes in as a map.
    const std::size_t second_dot = key.find('.', key.find('.') + 1);
    const std::string set = second_dot == std::string::npos
                                ? key + "={bad: 1}"
                                : key.substr(0, second_dot) + "={" + key.substr(second_dot + 1) + ": {bad: 1}}";
    try {
      LoadScenario(scenario, {set});
      ADD_FAILURE() << "--set " << set << " was accepted";
    } catch (const InputError& e) {
      // After "--set KEY=VALUE: ", which names the key anyway.
      const std::string what = e.what();
      EXPECT_NE(what.find(": " + key + ": ", set.size()), std::string::npos) << what;
    }
  }
}

}  // namespace
}  // namespace pushgrasp
