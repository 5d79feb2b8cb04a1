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
#include "pushgrasp/io/part_file.h"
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
                  .doc = "Monte Carlo samples per grasp (per cell of a sweep); --samples overrides it"},
        o.samples);
  visit(FieldSpec{.key = "seed", .kind = FieldKind::kInteger, .min = 0, .doc = "seed of every random stream; --seed overrides it"}, o.seed);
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
                  .doc = "a part and a gripper whose sizes look like a unit mix-up go together: run anyway, with a note"},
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

// A part file's keys (part YAML), which a scenario's `part:` section also takes inline. The part is
// read by hand (ReadPart: the outline and holes are validated together) and recorded as its
// vertices and holes.
inline const std::vector<FieldSpec>& PartFileKeys() {
  using enum FieldKind;
  static const std::vector<FieldSpec> keys = {
      {.key = "name", .kind = kText, .doc = "the name used in reports; default the part file's name, else its stem, else \"part\""},
      {.key = "vertices", .kind = kPolygon, .unit = "length", .doc = "the outline in the part frame, a simple polygon, either orientation, first vertex not repeated; or file"},
      {.key = "holes", .kind = kPolygons, .unit = "length", .doc = "with vertices: holes inside the outline; they change the mass properties, not what the jaws touch"},
  };
  return keys;
}

// The CAD keys of `part:`, only with a DXF or SVG part.file (io/part_file.h): read into
// PartFileOptions, whose Validate() has the rules; their effect is recorded by part.vertices.
template <typename O, typename Visit>
  requires ConfigOf<O, PartFileOptions>
void VisitConfigKeys(O& o, Visit&& visit) {
  using enum FieldKind;
  visit(FieldSpec{.key = "layer", .kind = kText, .doc = "DXF only: read only this layer; default every layer", .record = FieldRecord::kInputOnly},
        o.layer);
  visit(FieldSpec{.key = "element_id", .kind = kText, .doc = "SVG only: read only the element with this id and what it contains", .record = FieldRecord::kInputOnly},
        o.element_id);
  visit(FieldSpec{.key = "chord_tolerance", .unit = "length", .min = 0, .doc = "DXF/SVG only: largest distance of a flattened curve from the true one; 0: 0.001 x the drawing's size",
                  .record = FieldRecord::kInputOnly},
        o.chord_tolerance);
  visit(FieldSpec{.key = "file_units", .kind = kText, .doc = "DXF/SVG only: the unit of the file's coordinates (mm, cm, dm, m, in, ft, px, pt); default the file's own",
                  .record = FieldRecord::kInputOnly},
        o.file_units);
}

// The `part:` section's keys besides the mass properties: a part file's, `file`, the CAD keys, then
// the derived keys a record holds for its reader (recorded only).
inline const std::vector<FieldSpec>& PartKeys() {
  using enum FieldKind;
  static const std::vector<FieldSpec> keys = [] {
    std::vector<FieldSpec> list = PartFileKeys();
    list.push_back({.key = "file", .kind = kText, .doc = "a part file relative to the scenario: YAML (name, vertices, holes) or a DXF or SVG drawing (docs/cad.md)",
                    .record = FieldRecord::kInputOnly});
    const PartFileOptions cad;
    VisitConfigKeys(cad, [&list](const FieldSpec& spec, const auto&) { list.push_back(spec); });
    list.insert(list.end(), {
        {.key = "outline", .kind = kPolygon, .unit = "length", .doc = "the outline as read, counter-clockwise", .record = FieldRecord::kDerived},
        {.key = "centroid", .kind = kPoint, .unit = "length", .doc = "the area centroid", .record = FieldRecord::kDerived},
        {.key = "mean_radius", .unit = "length", .doc = "the mean distance from the centroid", .record = FieldRecord::kDerived},
        {.key = "diameter", .unit = "length", .doc = "the largest vertex-to-vertex distance", .record = FieldRecord::kDerived},
    });
    return list;
  }();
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

// The keys of one entry of a sensors file's `sensors` list. Every one is required but
// sensing_time_s; the names are unique (LoadSensors).
template <typename O, typename Visit>
  requires ConfigOf<O, SensorOption>
void VisitConfigKeys(O& o, Visit&& visit) {
  visit(FieldSpec{.key = "name", .kind = FieldKind::kText, .doc = "required: the sensor's name in the results, unique, no commas or quotes"}, o.name);
  visit(FieldSpec{.key = "position_std", .unit = "length", .min = 0, .doc = "required: std of its position error across the closing axis"},
        o.position_std);
  visit(FieldSpec{.key = "orientation_std_deg", .unit = "deg", .min = 0, .doc = "required: std of its orientation error"},
        o.orientation_std_deg);
  visit(FieldSpec{.key = "along_axis_std", .unit = "length", .min = 0,
                  .doc = "required: std of its position error along the closing axis (a camera's: its position_std; 0: none)"},
        o.along_axis_std);
  visit(FieldSpec{.key = "sensing_time_s", .unit = "s", .min = 0, .doc = "time to sense once"}, o.sensing_time_s);
}

// A sensors file's own keys besides `sensors` (the list of SensorOption entries).
template <typename O, typename Visit>
  requires ConfigOf<O, SensorsFile>
void VisitConfigKeys(O& o, Visit&& visit) {
  visit(FieldSpec{.key = "pick_time_s", .unit = "s", .min = 0, .doc = "one pick attempt after sensing"}, o.pick_time_s);
  visit(FieldSpec{.key = "retry_time_s", .unit = "s", .min = 0, .doc = "extra time a failed attempt costs"}, o.retry_time_s);
}

// configs/README.md's table of a sensors file's keys, generated from the declarations above (the
// same test and regeneration as ScenarioKeyTable).
std::string SensorsKeyTable();

// Loads a sensors file; throws InputError naming the file, the line and the key.
SensorsFile LoadSensors(const std::string& path);

}  // namespace pushgrasp
