// `pushgrasp serve`: the local web workbench (docs/serve.md). Its arguments; what runs is RunServe.
#include <memory>

#include "cli.h"
#include "serve_args.h"

namespace pushgrasp {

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
