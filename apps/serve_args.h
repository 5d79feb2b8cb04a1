// The arguments of `pushgrasp serve`, declared once (cmd_serve.cc) for both programs: `pushgrasp`,
// whose RunServe runs pushgrasp-serve (serve_exec.cc), and pushgrasp-serve, whose RunServe is the
// workbench's server (serve_run.cc).
#pragma once

#include <string>

#include "cli.h"

namespace pushgrasp {

struct ServeArgs {
  std::string config;  // empty: the bundled default.yaml
  std::string host = "127.0.0.1";
  std::string port = "8080";
  std::string threads;
  bool allow_remote = false;
  const CLI::App* command = nullptr;
  bool Given(const std::string& flag) const { return command != nullptr && command->count(flag) > 0; }
};

int RunServe(const ServeArgs& args);

}  // namespace pushgrasp
