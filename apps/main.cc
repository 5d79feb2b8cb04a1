// The `pushgrasp` command line: registers the subcommands, parses, and maps errors to exit codes
// (0 ok, 2 usage or input error, 1 internal failure). Under mpirun every process runs this; an error
// on any one of them ends the whole job with its exit code (docs/cluster.md).
#include <fcntl.h>
#include <unistd.h>

#include <csignal>
#include <exception>
#include <iostream>
#include <string>

#include "cli.h"
#include "output_files.h"
#include "pushgrasp/evaluator/error.h"
#include "pushgrasp/evaluator/processes.h"

namespace {

// "pushgrasp: error: MESSAGE", with " (process 1 of 3)" when there are several so that a failing one
// can be told apart, written at once so that processes sharing the terminal do not interleave it.
void PrintError(const std::string& message) {
  using namespace pushgrasp;
  std::string line = "pushgrasp: error: " + message;
  if (processes::Count() > 1)
    line += " (process " + std::to_string(processes::Index()) + " of " + std::to_string(processes::Count()) + ")";
  std::cerr << line + "\n" << std::flush;
}

int RunCommandLine(int argc, char** argv) {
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
  AddTradeoffCommand(app, &action);
  AddCandidatesCommand(app, &action);
  AddRankCommand(app, &action);
  AddPlanCommand(app, &action);
  AddRenderCommand(app, &action);
  AddPlotConvergenceCommand(app, &action);
  AddPartCommand(app, &action);

  // CLI11 would call an unknown command an unexpected argument: name it, and the commands there are.
  std::string commands;
  bool known = false;
  for (const CLI::App* command : app.get_subcommands([](const CLI::App*) { return true; })) {
    commands += (commands.empty() ? "" : ", ") + command->get_name();
    known = known || (argc > 1 && command->check_name(argv[1]));
  }
  if (argc > 1 && argv[1][0] != '-' && !known) {
    PrintError("unknown command '" + std::string(argv[1]) + "'; the commands are " + commands + " (see pushgrasp --help)");
    return kExitInput;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return processes::IsRoot() ? app.exit(e) : kExitOk;  // --help, --version
    PrintError(std::string(e.what()) + " (see pushgrasp --help)");
    return kExitInput;
  }
  try {
    const int code = action ? action() : kExitOk;
    CheckStdout();  // a result lost on the way out is not a success
    return code;
  } catch (const InputError& e) {
    PrintError(e.what());
    return kExitInput;
  } catch (const std::exception& e) {
    PrintError(std::string("internal error: ") + e.what());
    return kExitInternal;
  }
}

// A closed stdout (>&-) would let the next file opened take descriptor 1 and receive the JSON: give
// it a pipe with no reader instead, so writes fail (EPIPE, SIGPIPE ignored) and CheckStdout says so.
void GuardStandardStreams() {
  std::signal(SIGPIPE, SIG_IGN);
  if (fcntl(STDOUT_FILENO, F_GETFD) == -1) {
    int ends[2];
    if (pipe(ends) == 0) {
      close(ends[0]);
      if (ends[1] != STDOUT_FILENO) {
        dup2(ends[1], STDOUT_FILENO);
        close(ends[1]);
      }
    }
  }
  if (fcntl(STDERR_FILENO, F_GETFD) == -1) open("/dev/null", O_WRONLY);  // takes descriptor 2
}

}  // namespace

int main(int argc, char** argv) {
  using namespace pushgrasp;
  GuardStandardStreams();
  InstallInterruptHandler();
  const ProcessGroup process_group(&argc, &argv);  // MPI under mpirun or srun; else one process
  const int code = RunCommandLine(argc, argv);
  // The other processes may be waiting for this one in a collective: end them all, never hang.
  if (code != kExitOk && processes::Count() > 1) processes::Abort(code);
  return code;
}
