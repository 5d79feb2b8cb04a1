// pushgrasp-serve's RunServe: the workbench's server. Serves until SIGINT or SIGTERM, then cancels
// the jobs and removes the sessions' temporary folder.
#include <pthread.h>

#include <csignal>
#include <cstdio>
#include <string>
#include <thread>

#include "quality_args.h"
#include "serve_args.h"
#include "server.h"

namespace pushgrasp {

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

}  // namespace pushgrasp
