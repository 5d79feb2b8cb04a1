// `pushgrasp serve`: the local web workbench (docs/serve.md). Serves until SIGINT or SIGTERM, then
// cancels the jobs and removes the sessions' temporary folder.
#include <pthread.h>

#include <csignal>
#include <cstdio>
#include <memory>
#include <string>
#include <thread>

#include "cli.h"
#include "quality_args.h"
#include "server.h"

namespace pushgrasp {
namespace {

struct ServeArgs {
  std::string config;  // empty: the bundled default.yaml
  std::string host = "127.0.0.1";
  std::string port = "8080";
  std::string threads;
  bool allow_remote = false;
  const CLI::App* command = nullptr;
  bool Given(const std::string& flag) const { return command != nullptr && command->count(flag) > 0; }
};

int RunServe(const ServeArgs& args) {
  serve::ServerOptions options;
  options.host = args.host;
  options.port = ParseIntegerFlag<int>("--port", args.port, 0, 65535);
  options.threads = ThreadsFlag(args);
  options.allow_remote = args.allow_remote;
  if (!args.config.empty()) {  // a bad CONFIG is exit 2 now, not an error page later
    ScenarioRequest request;
    request.grasp_required = false;
    request.command = "serve";
    LoadScenario(args.config, {}, request);
    options.config = args.config;
  }
  // SIGINT and SIGTERM end the server through sigwait (not the CLI's handler, which exits at once),
  // so that the jobs are cancelled and the temporary folder removed. Blocked before any thread starts.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGINT);
  sigaddset(&signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  serve::Server server(options);
  std::printf("pushgrasp serve: http://%s:%d/ (a single-user local tool without authentication; Ctrl-C ends it)\n",
              args.host.find(':') != std::string::npos ? ("[" + args.host + "]").c_str() : args.host.c_str(), server.Port());
  std::fflush(stdout);
  int received = 0;
  std::thread waiter([&] {
    sigwait(&signals, &received);
    server.Stop();
  });
  server.Run();
  if (received == 0) pthread_kill(waiter.native_handle(), SIGTERM);  // Run ended on its own: release the waiter
  waiter.join();
  std::fprintf(stderr, "pushgrasp serve: stopped; the sessions' temporary folder is removed\n");
  return kExitOk;
}

}  // namespace

void AddServeCommand(CLI::App& app, Action* action) {
  auto args = std::make_shared<ServeArgs>();
  CLI::App* command = app.add_subcommand(
      "serve", "the local web workbench: open a part, see the candidates, evaluate and plan grasps (docs/serve.md)");
  args->command = command;
  command->add_option("CONFIG", args->config, "scenario a new session opens (default: the bundled configs/default.yaml)");
  command->add_option("--port", args->port, "TCP port, 0 to 65535 (0: any free one, printed; default 8080)")->type_name("P");
  command->add_option("--host", args->host, "address to listen on (default 127.0.0.1; a non-loopback one needs --allow-remote)")
      ->type_name("ADDRESS");
  command->add_flag("--allow-remote", args->allow_remote,
                    "listen on a --host other machines can reach, although the workbench has no authentication");
  command->add_option("--threads", args->threads, "worker threads of every job, >= 1 (default: every core)")->type_name("T");
  command->callback([args, action] { *action = [args] { return RunServe(*args); }; });
}

}  // namespace pushgrasp
