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
  std::string units = "mm";  // "mm" or "m"
  Part part;
  Gripper gripper;
  Grasp grasp;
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

// Loads `path`, applies `overrides` ("dotted.key=value", in order, each validated exactly like the
// file), and validates the result. Throws InputError whose message names the file, the line and the
// key, and what would be valid. Omitted keys take the structs' defaults, except that grasp.center
// defaults to the part's centroid and grasp.opening to gripper.max_opening; `part` and `grasp` are
// required. configs/README.md documents every key.
Scenario LoadScenario(const std::string& path, const std::vector<std::string>& overrides = {});

// Every key a scenario file may set, dotted ("units", "gripper.friction", "uncertainty.friction.range"),
// section by section: what LoadScenario and --set accept, and what configs/README.md documents.
std::vector<std::string> ScenarioKeys();

// One named sensing option of a `tradeoff --sensors` file (docs/tradeoff.md).
struct SensorOption {
  std::string name;
  double position_std = 0;                // across the closing axis, in the scenario's unit
  double orientation_std_deg = 0;
  std::optional<double> along_axis_std;   // absent: as the scenario's uncertainty says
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
