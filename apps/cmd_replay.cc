// `pushgrasp replay RECORD.json`: runs a result's recorded command again with the recorded scenario
// (its `record.effective`, not the original files), which gives the same result bit for bit
// (docs/records.md). The recorded command line is parsed again as it was, except that its output
// flags are replaced by replay's own.
#include <algorithm>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "cli.h"
#include "pushgrasp/evaluator/error.h"

namespace pushgrasp {
namespace {

// The commands that write a record.
const std::vector<std::string> kRecorded = {"evaluate", "sweep", "rank", "plan", "tradeoff", "candidates", "simulate"};
// The commands' flags that say where output goes (the value ones, then --json): not part of the result.
const std::vector<std::string> kOutputFlags = {"--out", "--samples-out", "--trace", "--picture"};
// Which commands take replay's --out and --json.
const std::vector<std::string> kTakeOut = {"sweep", "plan", "tradeoff", "candidates"};
const std::vector<std::string> kTakeJson = {"evaluate", "sweep", "rank", "plan", "candidates", "simulate"};
const std::vector<std::string> kTakeThreads = {"evaluate", "sweep", "rank", "plan", "tradeoff"};

struct ReplayArgs {
  std::string record, out, threads;
  bool json = false;
  const CLI::App* command = nullptr;
  bool Given(const std::string& flag) const { return command != nullptr && command->count(flag) > 0; }
};

bool Contains(const std::vector<std::string>& list, const std::string& word) {
  return std::find(list.begin(), list.end(), word) != list.end();
}

// `argv` without the words of `flags` (as "--flag VALUE" or "--flag=VALUE") and, if `json`, --json.
std::vector<std::string> Without(const std::vector<std::string>& argv, const std::vector<std::string>& flags, bool json) {
  std::vector<std::string> kept;
  for (std::size_t i = 0; i < argv.size(); ++i) {
    const std::string name = argv[i].substr(0, argv[i].find('='));
    if (json && name == "--json") continue;
    if (!Contains(flags, name)) kept.push_back(argv[i]);
    else if (name == argv[i]) ++i;  // its value is the next word
  }
  return kept;
}

// Where the recorded run stopped on its clock ("ranking.stop_reason time_limit"), empty if nowhere:
// such a result depends on the machine's speed, so a replay need not give it again.
std::string TimeStop(const nlohmann::json& json, const std::string& at = "") {
  if (json.is_object()) {
    for (const auto& [key, value] : json.items()) {
      const std::string dotted = at.empty() ? key : at + "." + key;
      if ((key == "stop_reason" || key == "stop") && value.is_string() &&
          (value == "time_limit" || value == "maxtime_reached"))
        return dotted + " " + value.get<std::string>();
      if (key != "record")
        if (std::string found = TimeStop(value, dotted); !found.empty()) return found;
    }
  } else if (json.is_array()) {
    for (std::size_t i = 0; i < json.size(); ++i)
      if (std::string found = TimeStop(json[i], at + "[" + std::to_string(i) + "]"); !found.empty()) return found;
  }
  return "";
}

int RunReplay(const ReplayArgs& args, const std::function<int(const std::vector<std::string>&)>& run) {
  const ReadRecord record = ReadRecordFile(args.record, PUSHGRASP_VERSION);
  const std::string& command = record.run.command;
  if (!Contains(kRecorded, command))
    throw InputError("record.command", args.record + ": record.command " + command + ": not a command that writes a record");
  if (args.Given("--out") && !Contains(kTakeOut, command))
    throw InputError("--out: " + command + " writes no output directory or file; replay it with --json or without");
  if (args.json && !Contains(kTakeJson, command))
    throw InputError("--json: " + command + " has no --json; replay it with --out DIR");
  if (args.Given("--threads") && !Contains(kTakeThreads, command))
    throw InputError("--threads: " + command + " runs on one thread; replay it without --threads");
  std::vector<std::string> argv = Without(record.run.argv, kOutputFlags, true);
  if (args.Given("--threads")) {
    argv = Without(argv, {"--threads"}, false);
    argv.insert(argv.end(), {"--threads", args.threads});
  }
  if (args.Given("--out")) argv.insert(argv.end(), {"--out", args.out});
  if (args.json) argv.push_back("--json");
  if (processes::IsRoot()) {
    if (const std::string stop = TimeStop(record.result); !stop.empty())
      std::cerr << "pushgrasp: replay: warning: the recorded run stopped on its time limit (" << stop
                << "), so this replay need not give the same result: it stops where its own time runs out\n";
  }
  CurrentRun().argv = record.run.argv;  // the result's record names the command that made it
  CurrentRun().replaying = &record;
  const int code = run(argv);
  CurrentRun().replaying = nullptr;
  return code;
}

}  // namespace

void AddReplayCommand(CLI::App& app, Action* action, std::function<int(const std::vector<std::string>&)> run) {
  auto args = std::make_shared<ReplayArgs>();
  CLI::App* command = app.add_subcommand(
      "replay", "run a result's recorded command again with its recorded scenario: the same result bit for bit");
  args->command = command;
  command->add_option("RECORD", args->record, "a command's JSON output: plan.json, sweep.json, tradeoff.json, or --json's")
      ->required();
  command->add_option("--out", args->out, "the command's --out (plan, sweep, tradeoff, candidates); the record's is not reused")
      ->type_name("PATH");
  command->add_flag("--json", args->json, "the command's --json (evaluate, sweep, rank, plan, candidates, simulate)");
  command->add_option("--threads", args->threads, "worker threads (default: the record's --threads, else every core)")
      ->type_name("T");
  command->callback([args, action, run] { *action = [args, run] { return RunReplay(*args, run); }; });
}

}  // namespace pushgrasp
