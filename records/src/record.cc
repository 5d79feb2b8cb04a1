// The `record` of every command's JSON, and reading it back for `pushgrasp replay`.
#include "pushgrasp/records/record.h"

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include "pushgrasp/evaluator/error.h"
#include "pushgrasp/records/results_json.h"

namespace pushgrasp {

namespace {

// The keys of `record`, in the order written.
const std::vector<std::string> kRecordKeys = {"tool",   "version", "command", "argv",     "scenario",
                                              "seed",   "engine",  "inputs",  "effective"};
constexpr const char* kRecordOutputs =
    "a record is the JSON a command writes: evaluate, rank, candidates or simulate --json, sweep.json, plan.json, "
    "tradeoff.json";

std::string KeyList() {
  std::string list;
  for (const std::string& key : kRecordKeys) list += (list.empty() ? "" : ", ") + key;
  return list;
}

}  // namespace

std::string FileDigest(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) return "";
  std::uint64_t hash = 0xcbf29ce484222325ULL;
  char buffer[65536];
  while (file.read(buffer, sizeof buffer) || file.gcount() > 0)
    for (std::streamsize i = 0; i < file.gcount(); ++i)
      hash = (hash ^ static_cast<unsigned char>(buffer[i])) * 0x100000001b3ULL;
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(hash));
  return hex;
}

nlohmann::ordered_json RecordJson(const RunRecord& run, const Scenario& scenario, std::uint64_t seed,
                                  const SimulationOptions& simulation) {
  nlohmann::ordered_json inputs = nlohmann::ordered_json::object();
  for (const auto& [flag, path] : run.inputs)
    if (!path.empty()) inputs[flag] = {{"path", path}, {"fnv1a64", FileDigest(path)}};
  return {{"tool", run.tool},
          {"version", run.version},
          {"command", run.command},
          {"argv", run.argv},
          {"scenario", scenario.path},
          {"seed", seed},
          {"engine", std::string(ToString(EngineInUse(simulation)))},
          {"inputs", inputs},
          {"effective", EffectiveJson(scenario)}};
}

ReadRecord ReadRecordFile(const std::string& path, const std::string& version) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw InputError(path + ": cannot open the record: " + std::strerror(errno));
  std::stringstream text;
  text << file.rdbuf();
  ReadRecord read;
  try {
    read.result = nlohmann::json::parse(text.str());
  } catch (const nlohmann::json::exception&) {
    throw InputError(path + ": not a pushgrasp record: the file is not JSON (" + kRecordOutputs + ")");
  }
  if (!read.result.is_object() || !read.result.contains("record"))
    throw InputError(path + ": not a pushgrasp record: it has no `record` object (" + kRecordOutputs +
                     "; JSON written before records existed has none)");
  const nlohmann::json& record = read.result["record"];
  const std::string where = path + ": record";
  if (!record.is_object()) throw InputError(where + ": must be a map with the keys " + KeyList());
  for (const auto& [key, value] : record.items())
    if (std::find(kRecordKeys.begin(), kRecordKeys.end(), key) == kRecordKeys.end())
      throw InputError("record." + key, where + "." + key + ": not a key of a record of pushgrasp " + version +
                                            " (its keys are " + KeyList() + "); replay it with the version that made it");
  const auto string = [&](const char* key) {
    if (!record.contains(key) || !record[key].is_string())
      throw InputError(std::string("record.") + key, where + "." + key + ": missing or not a string");
    return record[key].get<std::string>();
  };
  RunRecord& run = read.run;
  run.tool = string("tool");
  if (run.tool == kPythonTool)
    throw InputError("record.tool", where + ".tool " + run.tool + ": a result of the Python module, which has no "
                                    "command line to replay; call it again with the same arguments");
  if (run.tool != kCliTool)
    throw InputError("record.tool", where + ".tool " + run.tool + ": not a pushgrasp record (the tool must be " +
                                    kCliTool + ")");
  run.version = string("version");
  if (run.version != version)
    throw InputError("record.version", where + ".version " + run.version + ": made by pushgrasp " + run.version +
                                       ", this is " + version + "; a result is replayed bit for bit only by the version "
                                       "that made it");
  run.command = string("command");
  if (!record.contains("argv") || !record["argv"].is_array() || record["argv"].size() < 2)
    throw InputError("record.argv", where + ".argv: missing or not the list of the command line's words");
  for (const nlohmann::json& word : record["argv"]) {
    if (!word.is_string()) throw InputError("record.argv", where + ".argv: every word must be a string");
    run.argv.push_back(word.get<std::string>());
  }
  if (run.argv[1] != run.command)
    throw InputError("record.argv", where + ".argv: runs " + run.argv[1] + ", not record.command " + run.command);
  if (record.contains("inputs")) {
    if (!record["inputs"].is_object()) throw InputError("record.inputs", where + ".inputs: must be a map");
    for (const auto& [flag, input] : record["inputs"].items()) {
      const std::string at = where + ".inputs." + flag;
      if (!input.is_object() || !input.contains("path") || !input["path"].is_string() || !input.contains("fnv1a64"))
        throw InputError("record.inputs", at + ": must be a map with path and fnv1a64");
      const std::string input_path = input["path"].get<std::string>();
      const std::string digest = FileDigest(input_path);
      if (digest.empty())
        throw InputError("record.inputs", at + ": " + input_path + " cannot be read; replay reads the files the " +
                                          "command's flags named again, so it must still exist");
      if (input["fnv1a64"] != digest)
        throw InputError("record.inputs", at + ": " + input_path + " has changed since the record was made " +
                                          "(its digest is " + digest + ", the record's " + input["fnv1a64"].dump() + ")");
      run.inputs.emplace_back(flag, input_path);
    }
  }
  if (!record.contains("effective") || !record["effective"].is_object())
    throw InputError("record.effective", where + ".effective: missing or not the scenario's map");
  read.scenario = ScenarioFromRecord(record["effective"].dump(), where + ".effective");
  read.scenario.path = string("scenario");
  read.scenario.part_file = path;  // the part was read from the record: an input no output may replace
  return read;
}

}  // namespace pushgrasp
