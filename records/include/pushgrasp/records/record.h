// A result's `record` (docs/records.md): what made it — the tool, its version, the command line, the
// seed, the engine and the complete effective scenario — written into every command's JSON and read
// back by `pushgrasp replay`, which runs it again.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "pushgrasp/evaluator/simulator.h"
#include "pushgrasp/scenario/config.h"

namespace pushgrasp {

inline constexpr const char* kCliTool = "pushgrasp";            // records `replay` runs again
inline constexpr const char* kPythonTool = "pushgrasp-python";  // the Python module's results

struct RunRecord {
  std::string tool = kCliTool;
  std::string version;
  std::string command;             // "plan", "evaluate", ...; the Python function's name
  std::vector<std::string> argv;   // the whole command line, the program first; empty from Python
  // The files the command's flags named besides the scenario (flag, path; empty paths are left out),
  // e.g. --candidates FILE: replay reads them again, so the record holds a digest of each.
  std::vector<std::pair<std::string, std::string>> inputs;
};

// The `record` object: tool, version, command, argv, scenario (its path), seed, engine (the one in
// use), inputs ({flag: {path, fnv1a64}}), effective (EffectiveJson(scenario), read back by replay).
nlohmann::ordered_json RecordJson(const RunRecord& run, const Scenario& scenario, std::uint64_t seed,
                                  const SimulationOptions& simulation);

// A record read back for replay: what made it, its scenario, and the whole result it is part of.
struct ReadRecord {
  RunRecord run;
  Scenario scenario;     // from `effective`, with the recorded path; its part_file is the record's path
  nlohmann::json result;  // the JSON the record came in
};
// Reads `path` (a command's JSON output). Throws InputError naming the file and the key if it is not
// JSON or has no `record` (said to be not a record), comes from another tool or version than
// `version`, has a key this version does not know (in `record` or its `effective` scenario), or names
// an input file that is missing or has changed since.
ReadRecord ReadRecordFile(const std::string& path, const std::string& version);

// FNV-1a (64 bit) of a file's bytes, as 16 hex digits: the record's digest of an input file; empty
// if it cannot be read.
std::string FileDigest(const std::string& path);

}  // namespace pushgrasp
