// The YAML scenario file: loading, `--set` overrides and validation. Only this layer knows YAML.
#pragma once

#include <cstdint>
#include <optional>
#include <map>
#include <string>
#include <vector>

#include "pushgrasp/candidates/generator.h"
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
};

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

// Every key a scenario file may set, dotted ("units", "gripper.friction", "uncertainty.friction.range"),
// section by section: what LoadScenario and --set accept, and what configs/README.md documents.
std::vector<std::string> ScenarioKeys();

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
