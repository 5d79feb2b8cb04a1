// The one declaration per scenario key (evaluator/fields.h) and what derives from it: the complete
// effective scenario a record holds (EffectiveJson), read back by ScenarioFromRecord to the same
// Scenario bit for bit, and configs/README.md's key reference.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "pushgrasp/evaluator/error.h"
#include "pushgrasp/records/results_json.h"
#include "pushgrasp/scenario/config.h"

namespace pushgrasp {
namespace {

using ::testing::HasSubstr;

const std::string kSource = PUSHGRASP_SOURCE_DIR;
const std::string kDefault = kSource + "/configs/default.yaml";
const std::string kDxf = kSource + "/tests/fixtures/cad/tape_dispenser.dxf";

// A double's exact bits as text, so that equal texts are equal doubles.
std::string Bits(double v) {
  char text[64];
  std::snprintf(text, sizeof text, "%a", v);
  return text;
}

template <typename T>
std::string ValueText(const T& field) {
  if constexpr (kIsAccessor<T>) return ValueText(field.get());
  else if constexpr (std::is_same_v<T, double>) return Bits(field);
  else if constexpr (std::is_enum_v<T>) return std::to_string(static_cast<int>(field));
  else if constexpr (std::is_same_v<T, std::string>) return field;
  else if constexpr (std::is_same_v<T, std::optional<double>>) return field ? Bits(*field) : "unset";
  else if constexpr (std::is_same_v<T, std::optional<Range>>) return field ? Bits(field->low) + "," + Bits(field->high) : "unset";
  else if constexpr (std::is_same_v<T, Vec2>) return Bits(field.x()) + "," + Bits(field.y());
  else return std::to_string(field);
}

// Every struct field a scenario key sets (the radian fields themselves, not only their degrees),
// and the part, by dotted key.
std::map<std::string, std::string> Fields(const Scenario& s) {
  std::map<std::string, std::string> fields;
  const auto add = [&fields](const std::string& section) {
    return [&fields, section](const FieldSpec& spec, const auto& field) {
      fields[(section.empty() ? "" : section + ".") + std::string(spec.key)] = ValueText(field);
    };
  };
  VisitConfigKeys(s, add(""));
  VisitSections(s, [&](const char* name, const auto& options) { VisitConfigKeys(options, add(name)); });
  fields["grasp.angle (rad)"] = Bits(s.grasp.angle);
  fields["uncertainty.orientation_std (rad)"] = Bits(s.uncertainty.orientation_std);
  fields["uncertainty.friction bounds"] = Bits(s.uncertainty.friction_low) + "," + Bits(s.uncertainty.friction_high);
  fields["grasp_given"] = std::to_string(s.grasp_given);
  fields["part.name"] = s.part.name;
  std::string polygons;
  for (const Vec2& v : s.part.outline) polygons += Bits(v.x()) + "," + Bits(v.y()) + ";";
  for (const Polygon& hole : s.part.holes) {
    polygons += "|";
    for (const Vec2& v : hole) polygons += Bits(v.x()) + "," + Bits(v.y()) + ";";
  }
  fields["part.vertices+holes"] = polygons;
  fields["part.centroid"] = Bits(s.part.centroid.x()) + "," + Bits(s.part.centroid.y());
  fields["part.mean_radius"] = Bits(s.part.mean_radius);
  // The record says which engine ran: the reference accuracy's is always Box2D, whatever was asked.
  fields["simulation.engine"] = ToString(EngineInUse(s.simulation));
  return fields;
}

void ExpectRoundTrip(const Scenario& original) {
  const std::string record = EffectiveJson(original).dump(2);
  const Scenario back = ScenarioFromRecord(record, "record.json: effective");
  const auto expected = Fields(original), got = Fields(back);
  for (const auto& [key, value] : expected) EXPECT_EQ(got.at(key), value) << key << " in\n" << record;
  EXPECT_EQ(EffectiveJson(back), EffectiveJson(original));
}

// Non-default values in every section; angles whose degrees do not survive a plain
// radians/degrees round trip (0.1 and 29.7).
const std::vector<std::string> kEverySection = {
    "units=mm",
    "accept_unusual_sizes=true",
    "part.thickness=4.5",
    "part.density=2712.5",
    "gripper.jaw_length=55.5",
    "gripper.jaw_thickness=9.25",
    "gripper.max_opening=190.125",
    "gripper.friction=0.37",
    "gripper.tip_radius=0.7",
    "gripper.grip_force=15.5",
    "grasp.center=[1.5, -2.25]",
    "grasp.angle_deg=29.7",
    "grasp.opening=150.3",
    "uncertainty.position_std=1.1",
    "uncertainty.orientation_std_deg=0.1",
    "uncertainty.along_axis_std=0.3",
    "uncertainty.friction={range: [0.2, 0.6]}",
    "uncertainty.shape_tolerance={bound: 0.05}",
    "uncertainty.com_offset={std: 0.4}",
    "evaluation.samples=123",
    "evaluation.seed=987654321987",
    "evaluation.success=force_closure",
    "simulation.accuracy=default",
    "simulation.engine=box2d",
    "simulation.step_scale=0.75",
    "simulation.max_steps=12345",
    "simulation.settle_travel=0.06",
    "simulation.settle_slide=0.0006",
    "simulation.settle_rotation_deg=0.07",
    "simulation.stall_travel=0.03",
    "simulation.stall_fraction=0.02",
    "simulation.stick_margin=0.002",
    "simulation.window_scale=1.5",
    "simulation.friction_tolerance=0.02",
    "simulation.collision_tolerance=0.0002",
    "candidates.angle_step_deg=7.5",
    "candidates.offsets=5",
    "candidates.clearance=3.3",
    "candidates.lateral_margin=0.9",
    "planner.policy=ucb1",
    "planner.budget=4321",
    "planner.time_limit=12.5",
    "planner.certify=true",
    "planner.epsilon=0.03",
    "planner.delta=0.1",
    "planner.batch=8",
    "planner.prune_interval=500",
    "planner.prune_fraction=0.25",
    "planner.recommend=mean",
    "planner.neighbour_weight=150",
    "planner.twin_weight=0.5",
    "refine.algorithm=LN_SBPLX",
    "refine.max_evaluations=33",
    "refine.samples=444",
    "refine.xtol=0.05",
    "refine.time_limit=3.5",
    "refine.angle=false",
    "refine.lateral=false",
    "refine.clearance=false",
    "refine.angle_deg_bounds=[-10.5, 20]",
    "refine.lateral_bounds=[-3, 4]",
    "refine.clearance_bounds=[1, 9]",
    "plan.refine=false",
    "plan.validation_samples=2500",
    "plan.top=4",
    "plan.time_limit=60",
    "plan.tie_break=epsilon",
    "plan.robustness_factor=2",
    "plan.robustness_samples=300",
    "plan.target=0.95",
    "plan.breaking_samples=600",
};

TEST(ScenarioRecord, ReadsBackTheSameScenarioWithEverySectionChanged) {
  const Scenario original = LoadScenario(kDefault, kEverySection);
  // The overrides took: a default would hide a key that is read but not recorded.
  const Scenario defaults = LoadScenario(kDefault);
  const auto changed = Fields(original), before = Fields(defaults);
  for (const std::string& set : kEverySection) {
    const std::string key = set.substr(0, set.find('='));
    if (key == "units" || key == "simulation.accuracy") continue;  // their defaults, given to be recorded
    if (changed.count(key)) EXPECT_NE(changed.at(key), before.at(key)) << key << " kept its default";
  }
  ExpectRoundTrip(original);
}

TEST(ScenarioRecord, ReadsBackDefaultsAMetreFileAndADrawing) {
  ExpectRoundTrip(LoadScenario(kDefault));
  ExpectRoundTrip(LoadScenario(kDefault, {"uncertainty.friction={std: 0.1}", "uncertainty.shape_tolerance={std: 0.02}",
                                          "uncertainty.isotropic=true", "simulation.accuracy=reference"}));
  ExpectRoundTrip(LoadScenario(kSource + "/configs/l_shape.yaml", {"units=m", "gripper.jaw_length=60",
                                                                   "gripper.jaw_thickness=10", "gripper.max_opening=200",
                                                                   "accept_unusual_sizes=true"}));
  const Scenario dxf = LoadScenario(kDefault, {"part.file=" + kDxf, "grasp={angle_deg: 12.3}"});
  EXPECT_GT(dxf.part.outline.size(), 10u);
  ExpectRoundTrip(dxf);
  Scenario plan_scenario = dxf;  // as plan reads one without a grasp: the grasp's defaults
  plan_scenario.grasp_given = false;
  plan_scenario.grasp = {dxf.part.centroid, 0, dxf.gripper.max_opening};
  ExpectRoundTrip(plan_scenario);
}

// Every key the reader takes is in the record, but for the part's input-only keys (their effect is
// the recorded vertices); the derived keys are there too.
TEST(ScenarioRecord, RecordsEveryDeclaredKey) {
  const nlohmann::ordered_json record = EffectiveJson(LoadScenario(kDefault, kEverySection));
  std::vector<std::string> input_only;
  for (const FieldSpec& spec : PartKeys())
    if (spec.record == FieldRecord::kInputOnly) input_only.push_back("part." + std::string(spec.key));
  const auto find = [&record](const std::string& dotted) {
    const nlohmann::ordered_json* node = &record;
    for (std::size_t start = 0;;) {
      const std::size_t dot = dotted.find('.', start);
      const std::string name = dotted.substr(start, dot - start);
      if (!node->is_object() || !node->contains(name)) return false;
      node = &(*node)[name];
      if (dot == std::string::npos) return true;
      start = dot + 1;
    }
  };
  for (const std::string& key : ScenarioKeys())
    if (std::find(input_only.begin(), input_only.end(), key) == input_only.end())
      EXPECT_TRUE(find(key)) << key << " is read but not recorded";
  for (const std::string& key : DerivedRecordKeys()) EXPECT_TRUE(find(key)) << key;
  // plan.json's `effective` has kept its keys.
  for (const char* key : {"part.outline", "part.centroid", "part.mean_radius", "part.diameter", "refine.enabled", "seed",
                          "simulation.engine", "planner.budget", "plan.tie_break"})
    EXPECT_TRUE(find(key)) << key;
}

TEST(ScenarioRecord, RefusesAnUnknownKeyByName) {
  nlohmann::ordered_json record = EffectiveJson(LoadScenario(kDefault));
  record["simulation"]["warp_factor"] = 9;
  try {
    ScenarioFromRecord(record.dump(), "old.json: effective");
    ADD_FAILURE() << "an unknown key was accepted";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("old.json: effective"));
    EXPECT_THAT(e.what(), HasSubstr("unknown key 'simulation.warp_factor'"));
  }
  nlohmann::ordered_json top = EffectiveJson(LoadScenario(kDefault));
  top["engine_version"] = 2;
  EXPECT_THROW(ScenarioFromRecord(top.dump(), "old.json"), InputError);
}

// The plan's own options (after --budget, --seed) are what plan.json's effective says.
TEST(ScenarioRecord, APlansRecordHoldsItsOwnOptions) {
  const Scenario scenario = LoadScenario(kDefault);
  PlanOptions options = scenario.plan;
  options.rank = scenario.planner;
  options.refine = scenario.refine;
  options.rank.budget = 777;
  options.seed = 42;
  const nlohmann::ordered_json record = EffectiveJson(scenario, options);
  EXPECT_EQ(record["planner"]["budget"], 777);
  EXPECT_EQ(record["seed"], 42u);
  const Scenario back = ScenarioFromRecord(record.dump(), "plan.json: effective");
  EXPECT_EQ(back.planner.budget, 777);
  EXPECT_EQ(back.evaluation.seed, 42u);
}

// configs/README.md's key reference is the generated one (ScenarioKeyTable), between its markers.
// configs/README.md's generated tables, each between its markers, are the declarations' (regenerated
// with PUSHGRASP_UPDATE_KEY_TABLE=1).
void ExpectGeneratedBlock(const std::string& name, const std::string& table) {
  const std::string path = kSource + "/configs/README.md";
  std::ifstream in(path);
  ASSERT_TRUE(in) << path;
  std::stringstream buffer;
  buffer << in.rdbuf();
  std::string text = buffer.str();
  const std::string begin = "<!-- " + name + ": generated from the declarations, do not edit -->\n";
  const std::string end = "<!-- end of the " + name + " -->";
  const std::size_t from = text.find(begin), to = text.find(end);
  ASSERT_NE(from, std::string::npos) << "configs/README.md lacks the marker " << begin;
  ASSERT_NE(to, std::string::npos);
  if (std::getenv("PUSHGRASP_UPDATE_KEY_TABLE") != nullptr) {
    text.replace(from + begin.size(), to - from - begin.size(), table);
    std::ofstream(path) << text;
    return;
  }
  EXPECT_EQ(text.substr(from + begin.size(), to - from - begin.size()), table)
      << "regenerate: PUSHGRASP_UPDATE_KEY_TABLE=1 build/bin/pushgrasp_tests --gtest_filter=ScenarioRecord.KeyReference*";
}

TEST(ScenarioRecord, KeyReferenceInConfigsReadmeIsTheDeclarations) {
  ExpectGeneratedBlock("key reference", ScenarioKeyTable());
}

TEST(ScenarioRecord, KeyReferenceOfTheSensorsFileIsTheDeclarations) {
  ExpectGeneratedBlock("sensors file's keys", SensorsKeyTable());
}

}  // namespace
}  // namespace pushgrasp
