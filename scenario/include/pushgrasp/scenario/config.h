// The YAML scenario file: loading, `--set` overrides and validation. Only this layer knows YAML.
#pragma once

#include <cstdint>
#include <optional>
#include <map>
#include <string>
#include <vector>

#include "pushgrasp/candidates/generator.h"
#include "pushgrasp/evaluator/fields.h"
#include "pushgrasp/evaluator/part.h"
#include "pushgrasp/evaluator/quality.h"
#include "pushgrasp/evaluator/scenario.h"
#include "pushgrasp/evaluator/simulator.h"
#include "pushgrasp/planner/bandit.h"
#include "pushgrasp/planner/plan.h"
#include "pushgrasp/planner/refine.h"

namespace pushgrasp {

struct EvaluationSettings {
  std::int64_t samples = 100;  // Monte Carlo samples per grasp, 1..kMaxSamples
  std::uint64_t seed = 1;  // seed of the pose-error streams
  // What rank, plan and tradeoff maximise: "auto" (lift with mass properties, else force_closure),
  // "force_closure" or "lift". The reader puts it into SimulationOptions::success, where the
  // evaluator reads it.
  std::string success = "auto";
};

// The `evaluation:` section's keys (evaluator/fields.h).
template <typename O, typename Visit>
  requires ConfigOf<O, EvaluationSettings>
void VisitConfigKeys(O& o, Visit&& visit) {
  visit(FieldSpec{.key = "samples", .kind = FieldKind::kInteger, .unit = "samples", .min = 1, .max = 1e12,
                  .doc = "Monte Carlo samples per grasp (per cell of a sweep)"},
        o.samples);
  visit(FieldSpec{.key = "seed", .kind = FieldKind::kInteger, .min = 0, .doc = "seed of every random stream"}, o.seed);
  visit(FieldSpec{.key = "success", .kind = FieldKind::kChoice,
                  .doc = "what rank, plan and tradeoff maximise; auto: lift when the part has mass properties, else force_closure",
                  .choices = [] { return std::vector<std::string>{"auto", "force_closure", "lift"}; }},
        o.success);
}

// Everything a scenario file says, converted to the libraries' plain structs: lengths stay in the
// file's unit, angles become radians.
struct Scenario {
  std::string path;         // the file it came from
  std::string part_file;    // part.file resolved against it; empty for inline vertices
  std::string gripper_file;  // --gripper's file (path is then a part); empty otherwise
  std::string units = "mm";  // "mm" or "m"
  // The part and the gripper go together although their sizes look like a unit mix-up (the part less
  // than 1/100 of gripper.max_opening across, or wider than it in every direction).
  bool accept_unusual_sizes = false;
  Part part;
  Gripper gripper;
  Grasp grasp;
  // Every file the scenario was read from, then `more`: what no output of the run may replace.
  std::vector<std::string> InputFiles(std::vector<std::string> more = {}) const {
    more.insert(more.begin(), {path, part_file, gripper_file});
    return more;
  }
  bool grasp_given = true;  // false: no grasp section (ScenarioRequest::grasp_required), `grasp` is grasp: {}
  Uncertainty uncertainty;
  EvaluationSettings evaluation;
  SimulationOptions simulation;  // optional `simulation:` section
  CandidateOptions candidates;   // optional `candidates:` section (pushgrasp candidates)
  PlannerOptions planner;        // optional `planner:` section (pushgrasp rank, plan)
  RefineOptions refine;          // optional `refine:` section (pushgrasp plan)
  PlanOptions plan;              // optional `plan:` section; its rank and refine fields are unset here
  std::vector<std::string> notes;  // "note: ..." and "warning: ..." lines for stderr (not errors)
  // Where each planner.*, refine.* and plan.* key given came from: "file:line" or "--set KEY=VALUE",
  // for the checks that can only run once the candidates are known (e.g. a budget below their number).
  std::map<std::string, std::string> places;
  // places' entry for `dotted`, else the file's path.
  std::string Where(const std::string& dotted) const {
    const auto it = places.find(dotted);
    return it != places.end() ? it->second : path;
  }
};

// The top level's own keys (the rest are sections, VisitSections).
template <typename O, typename Visit>
  requires ConfigOf<O, Scenario>
void VisitConfigKeys(O& s, Visit&& visit) {
  visit(FieldSpec{.key = "units", .kind = FieldKind::kChoice, .doc = "the unit of every length in the scenario and its results",
                  .choices = [] { return std::vector<std::string>{"mm", "m"}; }},
        s.units);
  visit(FieldSpec{.key = "accept_unusual_sizes", .kind = FieldKind::kBool,
                  .doc = "a part and a gripper whose sizes look like a unit mix-up go together"},
        s.accept_unusual_sizes);
}

// The sections made of one options struct each, in the file's order after `part`: visit(name, struct).
template <typename S, typename Visit>
  requires ConfigOf<S, Scenario>
void VisitSections(S& s, Visit&& visit) {
  visit("gripper", s.gripper);
  visit("grasp", s.grasp);
  visit("uncertainty", s.uncertainty);
  visit("evaluation", s.evaluation);
  visit("simulation", s.simulation);
  visit("candidates", s.candidates);
  visit("planner", s.planner);
  visit("refine", s.refine);
  visit("plan", s.plan);
}

// The `part:` section's keys. The part is read by hand (inline vertices, or a part file, or a DXF or
// SVG drawing with the CAD keys) and recorded as its vertices and holes; the derived keys are
// recorded only, for the reader of a record.
inline const std::vector<FieldSpec>& PartKeys() {
  using enum FieldKind;
  static const std::vector<FieldSpec> keys = {
      {.key = "name", .kind = kText, .doc = "the part's name; default the file's stem, or \"part\""},
      {.key = "vertices", .kind = kPolygon, .unit = "length", .doc = "the outline, a list of [x, y] (either order); or file"},
      {.key = "holes", .kind = kPolygons, .unit = "length", .doc = "with vertices: a list of vertex lists inside the outline"},
      {.key = "file", .kind = kText, .doc = "a part file (YAML) or a DXF or SVG drawing, relative to the scenario",
       .record = FieldRecord::kInputOnly},
      {.key = "layer", .kind = kText, .doc = "DXF/SVG: only this layer's outlines", .record = FieldRecord::kInputOnly},
      {.key = "element_id", .kind = kText, .doc = "DXF/SVG: only this element", .record = FieldRecord::kInputOnly},
      {.key = "chord_tolerance", .unit = "length", .min = 0, .doc = "DXF/SVG: curves flattened within this; 0: the default",
       .record = FieldRecord::kInputOnly},
      {.key = "file_units", .kind = kText, .doc = "DXF/SVG: the drawing's unit when it states none", .record = FieldRecord::kInputOnly},
      {.key = "outline", .kind = kPolygon, .unit = "length", .doc = "the outline as read, counter-clockwise", .record = FieldRecord::kDerived},
      {.key = "centroid", .kind = kPoint, .unit = "length", .doc = "the area centroid", .record = FieldRecord::kDerived},
      {.key = "mean_radius", .unit = "length", .doc = "the mean distance from the centroid", .record = FieldRecord::kDerived},
      {.key = "diameter", .unit = "length", .doc = "the largest vertex-to-vertex distance", .record = FieldRecord::kDerived},
  };
  return keys;
}

// The keys a record holds besides the scenario's, each a copy of another (the plan's seed is
// evaluation.seed, refine.enabled is plan.refine) or derived from them (part.centroid, ...): what
// ScenarioFromRecord ignores.
std::vector<std::string> DerivedRecordKeys();

// What a command needs of its scenario.
struct ScenarioRequest {
  bool grasp_required = true;  // false for the commands that find the grasp (plan, rank, candidates, tradeoff)
  std::string command;         // named in the message of a missing grasp, e.g. "evaluate"
  // The one-step form: `path` is a part (a DXF or SVG drawing, or a part YAML file) and this a YAML map
  // of the gripper's keys and optionally `units`; every other key takes its default.
  std::string gripper_file;
};

// Loads `path`, applies `overrides` ("dotted.key=value", in order, each validated exactly like the
// file), and validates the result. Throws InputError whose message names the file, the line and the
// key, and what would be valid; a file that is not a scenario is said to be what it is (a drawing, a
// part file, not YAML) without quoting it. Omitted keys take the structs' defaults, except that the
// gripper's lengths are the same millimetres in a file in metres, gripper.tip_radius defaults to a
// tenth of gripper.jaw_thickness, grasp.center to the part's centroid and grasp.opening to
// gripper.max_opening; `part` is required, and `grasp` unless `request` says otherwise. A part and a
// gripper whose sizes look like a unit mix-up are refused unless accept_unusual_sizes is true.
// configs/README.md documents every key.
Scenario LoadScenario(const std::string& path, const std::vector<std::string>& overrides = {},
                      const ScenarioRequest& request = {});

// The scenario a record states: `text` is a JSON (or YAML) map of the scenario's keys as
// EffectiveJson (records/results_json.h) writes it, e.g. plan.json's `effective`. The keys it marks
// derived (part.outline, part.centroid, part.mean_radius, part.diameter, refine.enabled, seed) are
// ignored; any other key must be a scenario key, else InputError naming it. `where` names the record
// in messages ("plan.json: effective"). The result equals, field for field, the Scenario the record
// was made from (its path is `where`, and it has no part or gripper file).
Scenario ScenarioFromRecord(const std::string& text, const std::string& where);

// Every key a scenario file may set, dotted ("units", "gripper.friction", "uncertainty.friction.range"),
// section by section: what LoadScenario and --set accept, and what configs/README.md documents.
std::vector<std::string> ScenarioKeys();

// configs/README.md's key reference, generated from the declarations: one markdown table per section
// (key, meaning, unit, default, valid). A test holds the file to it; regenerate with
// `PUSHGRASP_UPDATE_KEY_TABLE=1 build/bin/pushgrasp_tests --gtest_filter=ScenarioRecord.KeyReference*`.
std::string ScenarioKeyTable();

// One named sensing option of a `tradeoff --sensors` file (docs/tradeoff.md).
struct SensorOption {
  std::string name;
  double position_std = 0;                // across the closing axis, in the scenario's unit
  double orientation_std_deg = 0;
  std::optional<double> along_axis_std;   // always given: LoadSensors refuses a sensor without it
  double sensing_time_s = 0;              // time to sense once [s]
};
struct SensorsFile {
  std::vector<SensorOption> sensors;  // at least one, names unique
  double pick_time_s = 0;             // one pick attempt after sensing [s]
  double retry_time_s = 0;            // extra time a failed attempt costs [s]
};
// Loads a sensors file; throws InputError naming the file, the line and the key.
SensorsFile LoadSensors(const std::string& path);

}  // namespace pushgrasp
