// Shared pieces of the `pushgrasp` subcommands: how each one registers itself, the arguments every
// one takes, and the exit codes. A new subcommand is a cmd_<name>.cc defining Add<Name>Command, one
// line in main.cc and one in apps/CMakeLists.txt.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <iostream>
#include <string>
#include <vector>

#include "pushgrasp/scenario/config.h"
#include "pushgrasp/evaluator/processes.h"
#include "pushgrasp/records/record.h"

#ifndef PUSHGRASP_VERSION
#define PUSHGRASP_VERSION "unknown"
#endif

namespace pushgrasp {

inline constexpr int kExitOk = 0;
inline constexpr int kExitInternal = 1;  // any exception other than InputError
inline constexpr int kExitInput = 2;     // usage errors and InputError

// What the chosen subcommand does once the whole command line has parsed; returns the exit code.
// main turns exceptions into exit codes and `pushgrasp: error: ...` lines.
using Action = std::function<int()>;

// Under mpirun every process runs the chosen command (docs/cluster.md): each loads the same input and
// makes the same library calls, which split the work and give every process the same result. Only
// the root writes output: a command creates its files and directories only if WritesOutput(), and
// returns kExitOk before printing or writing its results if not.
inline bool WritesOutput() { return processes::IsRoot(); }

// This run's command line (main sets it) and, under `pushgrasp replay`, the record being replayed:
// then every command takes its scenario from the record (ScenarioArgs::Load) and records the
// recorded command line.
struct RunContext {
  std::vector<std::string> argv;
  const ReadRecord* replaying = nullptr;
};
inline RunContext& CurrentRun() {
  static RunContext run;
  return run;
}

// The `record` of a command's JSON (pushgrasp/records/record.h): this run's command line, `seed` and
// the engine in use; `inputs` the files its flags named besides the scenario ({flag, path}).
inline nlohmann::ordered_json Record(const Scenario& scenario, std::uint64_t seed, const SimulationOptions& simulation,
                                     std::vector<std::pair<std::string, std::string>> inputs = {}) {
  const std::vector<std::string>& argv = CurrentRun().argv;
  return RecordJson({kCliTool, PUSHGRASP_VERSION, argv.size() > 1 ? argv[1] : "", argv, std::move(inputs)}, scenario,
                    seed, simulation);
}

// Whether a command needs the scenario's grasp section, or finds the grasp itself.
enum class GraspSection { kRequired, kOptional };

// The arguments every subcommand takes: the scenario file (or a part with --gripper) and its --set
// overrides.
struct ScenarioArgs {
  std::string config;
  std::vector<std::string> sets;
  std::string gripper;  // --gripper FILE: CONFIG is a part, this its gripper (the one-step form)
  ScenarioRequest request;

  // Loads the scenario (replaying: the record's, with the --set overrides already applied) and prints
  // its notes and warnings on stderr (once, from the root process).
  Scenario Load() const {
    ScenarioRequest with_gripper = request;
    with_gripper.gripper_file = gripper;
    const ReadRecord* replaying = CurrentRun().replaying;
    Scenario scenario = replaying != nullptr ? replaying->scenario : LoadScenario(config, sets, with_gripper);
    if (processes::IsRoot())
      for (const std::string& note : scenario.notes) std::cerr << "pushgrasp: " << note << "\n";
    return scenario;
  }
};

inline void AddScenarioArgs(CLI::App* command, ScenarioArgs* args, GraspSection grasp = GraspSection::kRequired) {
  args->request.grasp_required = grasp == GraspSection::kRequired;
  args->request.command = command->get_name();
  command->add_option("CONFIG", args->config, "scenario YAML file (see configs/README.md), or a part with --gripper")
      ->required();
  command
      ->add_option("--set", args->sets,
                   "override a config key, e.g. --set gripper.friction=0 (repeatable, applied in order)")
      ->type_name("KEY=VALUE")
      ->allow_extra_args(false)  // one value per --set, so CONFIG may follow it
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  command
      ->add_option("--gripper", args->gripper,
                   "CONFIG is a part (DXF, SVG or part YAML) and FILE its gripper (jaw_length, jaw_thickness, "
                   "max_opening, friction, units): the scenario with default uncertainty")
      ->type_name("FILE");
}

// "DX,DY,DTHETA_DEG" (the --pose-error of simulate and render) → PoseError, dtheta in radians.
// Throws InputError naming --pose-error.
PoseError ParsePoseError(const std::string& text);

// One registration function per subcommand: adds it to `app`; when it is chosen, stores what it
// does in `*action`.
void AddSimulateCommand(CLI::App& app, Action* action);
void AddEvaluateCommand(CLI::App& app, Action* action);
void AddSweepCommand(CLI::App& app, Action* action);
void AddTradeoffCommand(CLI::App& app, Action* action);
void AddCandidatesCommand(CLI::App& app, Action* action);
void AddRankCommand(CLI::App& app, Action* action);
void AddPlanCommand(CLI::App& app, Action* action);
void AddRenderCommand(CLI::App& app, Action* action);
void AddPlotConvergenceCommand(CLI::App& app, Action* action);
void AddPartCommand(CLI::App& app, Action* action);
// `replay` runs a record's command line again through `run` (main's parse and run).
void AddReplayCommand(CLI::App& app, Action* action, std::function<int(const std::vector<std::string>&)> run);
void AddServeCommand(CLI::App& app, Action* action);

}  // namespace pushgrasp
