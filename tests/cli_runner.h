// Runs the built `pushgrasp` binary (alone or under a launcher) for the end-to-end tests: its stdout,
// stderr and exit code.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace pushgrasp::testing {

struct CliRun {
  int exit_code = -1;
  std::string out, err;
};

// Single-quotes an argument for the shell.
inline std::string Quote(const std::string& arg) {
  std::string quoted = "'";
  for (char c : arg) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

// Runs a shell command line, capturing stdout, stderr and the exit code.
inline CliRun RunCommand(std::string command) {
  namespace fs = std::filesystem;
  static int calls = 0;  // the tests of one process run one after another
  const fs::path err_path = fs::temp_directory_path() /
                            ("pushgrasp_test_" + std::to_string(getpid()) + "_" + std::to_string(++calls) + ".err");
  command.append(" 2>").append(Quote(err_path.string()));
  CliRun run;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return run;
  char buffer[4096];
  for (std::size_t n; (n = fread(buffer, 1, sizeof buffer, pipe)) > 0;) run.out.append(buffer, n);
  const int status = pclose(pipe);
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::stringstream err;
  err << std::ifstream(err_path).rdbuf();
  run.err = err.str();
  fs::remove(err_path);
  return run;
}

// `prefix` (a launcher such as mpirun, or nothing) then the pushgrasp binary with `args`, quoted.
inline std::string PushgraspCommand(const std::vector<std::string>& args, const std::string& prefix = "") {
  std::string command = prefix + Quote(PUSHGRASP_BINARY);
  // Appends, not " " + Quote(...): GCC 12 warns falsely (-Wrestrict) on that operator+.
  for (const std::string& arg : args) command.append(" ").append(Quote(arg));
  return command;
}

// Runs the pushgrasp binary with `args`, capturing stdout, stderr and the exit code.
inline CliRun Pushgrasp(const std::vector<std::string>& args) { return RunCommand(PushgraspCommand(args)); }

}  // namespace pushgrasp::testing
