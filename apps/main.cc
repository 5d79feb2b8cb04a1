// The `pushgrasp` command line: registers the subcommands, parses, and maps errors to exit codes
// (0 ok, 2 usage or input error, 1 internal failure).
#include <exception>
#include <iostream>

#include "cli.h"
#include "pushgrasp/evaluator/error.h"

int main(int argc, char** argv) {
  using namespace pushgrasp;
  CLI::App app{"pushgrasp: the best push-grasp of a flat part for a parallel-jaw gripper under pose "
               "uncertainty"};
  app.name("pushgrasp");
  app.set_version_flag("--version", PUSHGRASP_VERSION);
  app.require_subcommand(1);

  Action action;
  AddSimulateCommand(app, &action);
  AddEvaluateCommand(app, &action);
  AddSweepCommand(app, &action);
  AddCandidatesCommand(app, &action);
  AddRankCommand(app, &action);
  AddPlanCommand(app, &action);
  AddRenderCommand(app, &action);
  AddPlotConvergenceCommand(app, &action);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    std::cerr << "pushgrasp: error: " << e.what() << " (see pushgrasp --help)\n";
    return kExitInput;
  }
  try {
    return action ? action() : kExitOk;
  } catch (const InputError& e) {
    std::cerr << "pushgrasp: error: " << e.what() << "\n";
    return kExitInput;
  } catch (const std::exception& e) {
    std::cerr << "pushgrasp: error: internal error: " << e.what() << "\n";
    return kExitInternal;
  }
}
