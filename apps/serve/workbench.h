// The workbench behind `pushgrasp serve` (docs/serve.md): sessions, each with its scenario, its
// candidates and at most one long job (rank, live evaluation, plan, sensing study) on a worker
// thread, answered as JSON. It calls the library as the CLI does and answers with the CLI's JSON
// records (pushgrasp/records/results_json.h); the HTTP transport is server.h's.
#pragma once

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "pushgrasp/scenario/config.h"

namespace pushgrasp::serve {

// One answer: an HTTP status and its body (JSON unless content_type says otherwise).
struct Reply {
  int status = 200;
  std::string body;
  std::string content_type = "application/json";
  std::string filename;  // set: a download (Content-Disposition: attachment)
};

// An answer {"error": message, "field": field}: what the page shows next to the field it names.
Reply ErrorReply(int status, const std::string& message, const std::string& field = "");

// The live evaluation's sample counts: a first answer within the benchmark's 150 ms, then ever
// narrower intervals while the user waits. Sample i is the same at every stage (one seed, one stream).
inline constexpr std::int64_t kLiveStages[] = {500, 2000, 8000};

// One setting of the form: its key as the scenario file spells it, its section and its value as the
// scenario gives it ("" for an unset optional); then what its declaration (FieldSpec) says of it.
struct FormField {
  std::string key, section, value;
  std::string kind;   // number, integer, bool, choice or text (any other: a list, a map)
  std::string unit;   // "mm" (the scenario's length unit), "deg", "s", "samples", ... or ""
  std::string range;  // the valid values, e.g. "[0, 1]", ">= 0", "> 0"; "" if any
  double min = NAN, max = NAN;  // the closed, finite ends of the range (HTML min and max); NaN: none
  std::string doc;    // the declaration's one line
  std::vector<std::string> choices;  // kind choice: the allowed names
};
// The settings form, key by key: every key of ScenarioKeys() but the part's outline keys, the grasp's
// and the top-level ones (the part's mass keys are in it), with its value in `scenario` (the structs'
// defaults where the file sets none) and its unit, range and doc from the key's one declaration.
std::vector<FormField> FormFields(const Scenario& scenario);

// The scenario as a self-contained YAML file: its units, its part inline (vertices and holes) and
// every field with a value (grasp.* among them), section by section, so that LoadScenario on it
// gives the same results.
std::string ScenarioYaml(const Scenario& scenario, const std::vector<FormField>& fields);

struct WorkbenchOptions {
  std::string config;                 // the scenario opened first; empty: the bundled default.yaml
  std::filesystem::path folder;       // the sessions' folders go here (created by the caller)
  int threads = 0;                    // of every job (0: every core)
  std::size_t max_sessions = 16;      // beyond: the least recently used idle session is dropped
};

class Workbench {
 public:
  explicit Workbench(WorkbenchOptions options);
  ~Workbench();  // cancels and joins every job, removes the sessions' folders
  Workbench(const Workbench&) = delete;
  Workbench& operator=(const Workbench&) = delete;

  // The API, one call per route (server.cc maps them; docs/serve.md lists them). `session` is the
  // id NewSession returned; `body` the request's body.
  Reply NewSession();
  Reply State(const std::string& session);
  Reply OpenBundled(const std::string& session, const std::string& body);  // {"bundled": "gear.yaml"}
  Reply Upload(const std::string& session, const std::string& name, const std::string& content);
  // {"key": K, "value": V}, or {"edits": [{"key": K, "value": V}, ...]} for keys valid only together.
  Reply Set(const std::string& session, const std::string& body);
  Reply StartRank(const std::string& session, const std::string& body);
  // {"grasp": {...}, "replace": bool}; `replace` cancels a running evaluation or ranking first.
  Reply StartEvaluate(const std::string& session, const std::string& body);
  Reply StartPlan(const std::string& session, const std::string& body);
  // The sensing study (`pushgrasp tradeoff --sensors`): {"sensors": [{"name", "position_std",
  // "orientation_std_deg", "along_axis_std", "sensing_time_s"}, ...], "pick_time_s", "retry_time_s",
  // "budget", "validation_samples"}, checked as the sensors file and the flags are.
  Reply StartTradeoff(const std::string& session, const std::string& body);
  // The push-grasps to show of a grasp, simulated at once (a few runs, no job): {"grasp": {...},
  // "samples": K} gives the outcome strip of samples 0…K−1, {"grasp": {...}, "error": {"dx", "dy",
  // "dtheta_deg"}} one run with every step (`frames`), for the animation.
  Reply Runs(const std::string& session, const std::string& body);
  Reply Job(const std::string& session);
  Reply Cancel(const std::string& session);
  // scenario.yaml, plan.json, report.html (the last plan's), tradeoff.json, tradeoff.html and
  // tradeoff_frontier.svg (the last sensing study's).
  Reply Download(const std::string& session, const std::string& name);

  const std::filesystem::path& folder() const { return options_.folder; }

 private:
  struct Session;
  std::shared_ptr<Session> Find(const std::string& id);

  WorkbenchOptions options_;
  std::mutex mutex_;  // guards sessions_ and next_
  std::map<std::string, std::shared_ptr<Session>> sessions_;
  std::uint64_t next_ = 0;
};

}  // namespace pushgrasp::serve
