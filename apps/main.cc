// The `pushgrasp` command line: registers the subcommands, parses, and maps errors to exit codes
// (0 ok, 2 usage or input error, 1 internal failure). Under mpirun every process runs this; an error
// on any one of them ends the whole job with its exit code (docs/cluster.md).
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "cli.h"
#include "exec_beside.h"
#include "output_files.h"
#include "pushgrasp/evaluator/error.h"
#include "pushgrasp/evaluator/processes.h"

namespace {

// "pushgrasp: error: MESSAGE", with " (process 1 of 3)" when there are several so that a failing one
// can be told apart, written at once so that processes sharing the terminal do not interleave it. A
// hidden temporary's path in the message is replaced by the user's path it stands for.
void PrintError(const std::string& message) {
  using namespace pushgrasp;
  std::string line = "pushgrasp: error: " + WithUserPaths(message);
  if (processes::Count() > 1)
    line += " (process " + std::to_string(processes::Index()) + " of " + std::to_string(processes::Count()) + ")";
  std::cerr << line + "\n" << std::flush;
}

// The edit distance of `a` and `b`, a swap of two neighbours counting as one edit (optimal string
// alignment): the usual typos are each one edit.
std::size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
  for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
  for (std::size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i)
    for (std::size_t j = 1; j <= b.size(); ++j) {
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[a.size()][b.size()];
}

// The name in `names` closest to `word`, if near enough to be a typo of it (at most a third of its
// letters wrong); else empty.
std::string Closest(const std::string& word, const std::vector<std::string>& names) {
  std::string best;
  std::size_t best_distance = std::max<std::size_t>(1, word.size() / 3) + 1;
  for (const std::string& name : names)
    if (const std::size_t distance = EditDistance(word, name); distance < best_distance) {
      best = name;
      best_distance = distance;
    }
  return best;
}

// "; --sampels: did you mean --samples?" for each unknown long flag that is close to one of the
// command's own flags (of the program's, before a command).
std::string FlagSuggestions(const CLI::App& app) {
  const CLI::App* command = &app;
  for (const CLI::App* parsed : app.get_subcommands()) command = parsed;
  std::vector<std::string> flags;
  for (const CLI::Option* option : command->get_options())
    for (const std::string& name : option->get_lnames()) flags.push_back("--" + name);
  std::string suggestions;
  for (const std::string& arg : app.remaining(true)) {
    if (arg.rfind("--", 0) != 0) continue;  // one-letter flags are too short to guess from
    const std::string flag = arg.substr(0, arg.find('='));
    if (const std::string closest = Closest(flag, flags); !closest.empty())
      suggestions += "; " + flag + ": did you mean " + closest + "?";
  }
  return suggestions;
}

int RunCommandLine(int argc, char** argv);

// The same for a command line given as words (`replay`'s).
int RunWords(const std::vector<std::string>& words) {
  std::vector<char*> argv;
  for (const std::string& word : words) argv.push_back(const_cast<char*>(word.c_str()));
  argv.push_back(nullptr);
  return RunCommandLine(static_cast<int>(words.size()), argv.data());
}

int RunCommandLine(int argc, char** argv) {
  using namespace pushgrasp;
  if (CurrentRun().replaying == nullptr) CurrentRun().argv.assign(argv, argv + argc);  // for the records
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
  AddReplayCommand(app, &action, RunWords);
  AddServeCommand(app, &action);

  // CLI11 would call an unknown command an unexpected argument: name it, the closest one and the
  // commands there are.
  std::vector<std::string> names;
  bool known = false;
  for (const CLI::App* command : app.get_subcommands([](const CLI::App*) { return true; })) {
    names.push_back(command->get_name());
    known = known || (argc > 1 && command->check_name(argv[1]));
  }
  if (argc > 1 && argv[1][0] != '-' && !known) {
    std::string commands;
    for (const std::string& name : names) commands += (commands.empty() ? "" : ", ") + name;
    const std::string closest = Closest(argv[1], names);
    PrintError("unknown command '" + std::string(argv[1]) + "'" + (closest.empty() ? "" : " (did you mean '" + closest + "'?)") +
               "; the commands are " + commands + " (see pushgrasp --help)");
    return kExitInput;
  }
  try {
    try {
      app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
      if (e.get_exit_code() != 0) {
        PrintError(std::string(e.what()) + FlagSuggestions(app) + " (see pushgrasp --help)");
        return kExitInput;
      }
      if (!processes::IsRoot()) return kExitOk;  // --help, --version: printed once
      const int code = app.exit(e);
      CheckStdout();  // help lost on a full stdout is not a success either
      return code;
    }
    const int code = action ? action() : kExitOk;
    CheckStdout();  // a result lost on the way out is not a success
    return code;
  } catch (const InputError& e) {
    PrintError(e.what());
    return kExitInput;
  } catch (const WriteError& e) {
    PrintError(e.what());
    return kExitInternal;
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
#ifdef PUSHGRASP_MPI_PROGRAM
  // Started by mpirun or srun, the program without MPI (pushgrasp, which so starts without MPI's
  // libraries) runs the one with it, installed beside it.
  if (!processes::WithMpi() && processes::StartedByLauncher()) {
    std::cerr << "pushgrasp: error: " << ExecBeside(PUSHGRASP_MPI_PROGRAM, std::vector<std::string>(argv, argv + argc))
              << "\n";
    return kExitInternal;
  }
#endif
  InstallInterruptHandler();
  const ProcessGroup process_group(&argc, &argv);  // MPI under mpirun or srun; else one process
  const int code = RunCommandLine(argc, argv);
  // The other processes may be waiting for this one in a collective: end them all, never hang.
  if (code != kExitOk && processes::Count() > 1) processes::Abort(code);
  return code;
}
