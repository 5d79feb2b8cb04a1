// The workbench's sessions and jobs (workbench.h). Every long call runs on the session's one worker
// thread with the library's ExecutionContext (threads, progress, cancel); the answers are the CLI's
// JSON records, so the page shows what `--json` prints.
#include "workbench.h"

#include <algorithm>
#include <atomic>
#include <charconv>
#include <chrono>
#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <numbers>
#include <random>
#include <set>
#include <sstream>
#include <system_error>
#include <thread>
#include <type_traits>
#include <utility>

#include "assets.h"
#include "pushgrasp/candidates/generator.h"
#include "pushgrasp/drawing/line_chart.h"
#include "pushgrasp/drawing/tradeoff_report.h"
#include "pushgrasp/evaluator/context.h"
#include "pushgrasp/evaluator/error.h"
#include "pushgrasp/evaluator/push_grasp_runs.h"
#include "pushgrasp/evaluator/quality.h"
#include "pushgrasp/evaluator/simulator.h"
#include "pushgrasp/planner/arms.h"
#include "pushgrasp/planner/bandit.h"
#include "pushgrasp/planner/plan.h"
#include "pushgrasp/planner/simulator_arms.h"
#include "pushgrasp/planner/tradeoff.h"
#include "pushgrasp/records/grid_args.h"
#include "pushgrasp/records/plan_report.h"
#include "pushgrasp/records/results_json.h"
#include "pushgrasp/records/tradeoff_report_input.h"

#ifndef PUSHGRASP_VERSION
#define PUSHGRASP_VERSION "unknown"
#endif

namespace pushgrasp::serve {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

namespace {
// JSON text even of strings that are not UTF-8 (a message quoting a bad upload): those bytes become U+FFFD.
std::string Dump(const Json& json, int indent = -1) {
  return json.dump(indent, ' ', false, Json::error_handler_t::replace);
}
}  // namespace

Reply ErrorReply(int status, const std::string& message, const std::string& field) {
  Json body = {{"error", message}};
  if (!field.empty()) body["field"] = field;
  return {status, Dump(body), "application/json", ""};
}

namespace {

constexpr double kDegree = std::numbers::pi / 180;

Reply JsonReply(const Json& json) { return {200, Dump(json), "application/json", ""}; }

// ---- The settings form ----

// A recorded value as the form shows it and a scenario file takes it: text as is, unset (null) empty.
std::string FormText(const Json& value) {
  if (value.is_null()) return "";
  if (value.is_string()) return value.get<std::string>();
  if (value.is_array()) {
    std::string text = "[";
    for (std::size_t i = 0; i < value.size(); ++i) text += (i ? ", " : "") + FormText(value[i]);
    return text + "]";
  }
  if (value.is_number_float()) return Number(value.get<double>());
  return value.dump();
}

// Every value the scenario's structs hold, by dotted key: its record (EffectiveJson), which the key
// declarations write.
std::map<std::string, std::string> ScenarioValues(const Scenario& s) {
  std::map<std::string, std::string> v;
  const Json effective = EffectiveJson(s);
  for (const std::string& key : ScenarioKeys()) {
    const Json* node = &effective;
    for (std::size_t begin = 0, dot = 0; node != nullptr && begin <= key.size(); begin = dot + 1) {
      dot = std::min(key.find('.', begin), key.size());
      const std::string name = key.substr(begin, dot - begin);
      node = node->is_object() && node->contains(name) ? &(*node)[name] : nullptr;
      if (dot == key.size()) break;
    }
    if (node != nullptr) v[key] = FormText(*node);
  }
  return v;
}

// A setting by its key, section and value alone (the grasp's have no declaration in the form).
FormField Setting(std::string key, std::string section, std::string value) {
  FormField f;
  f.key = std::move(key);
  f.section = std::move(section);
  f.value = std::move(value);
  return f;
}

// The valid values of a declared number: "[0, 1]", ">= 0", "< 90", "" if any.
std::string RangeText(const FieldSpec& spec) {
  const bool low = std::isfinite(spec.min), high = std::isfinite(spec.max);
  if (low && high)
    return std::string(spec.min_open ? "(" : "[") + Number(spec.min) + ", " + Number(spec.max) + (spec.max_open ? ")" : "]");
  if (low) return std::string(spec.min_open ? "> " : ">= ") + Number(spec.min);
  if (high) return std::string(spec.max_open ? "< " : "<= ") + Number(spec.max);
  return "";
}

// Every declared key of the form (the sections' and the part's mass keys), by dotted key.
std::map<std::string, FieldSpec> FormSpecs() {
  std::map<std::string, FieldSpec> specs;
  const Scenario scenario;
  const auto add = [&specs](const std::string& section) {
    return [&specs, section](const FieldSpec& spec, const auto&) { specs[section + "." + std::string(spec.key)] = spec; };
  };
  VisitConfigKeys(scenario.part.mass_properties, add("part"));
  VisitSections(scenario, [&](const char* name, const auto& options) { VisitConfigKeys(options, add(name)); });
  return specs;
}

std::string KindText(FieldKind kind) {
  switch (kind) {
    case FieldKind::kNumber: return "number";
    case FieldKind::kInteger: return "integer";
    case FieldKind::kBool: return "bool";
    case FieldKind::kChoice: return "choice";
    case FieldKind::kText: return "text";
    default: return "list";
  }
}

}  // namespace

std::vector<FormField> FormFields(const Scenario& scenario) {
  static const std::map<std::string, FieldSpec> specs = FormSpecs();
  const std::map<std::string, std::string> values = ScenarioValues(scenario);
  std::vector<FormField> fields;
  for (const std::string& key : ScenarioKeys()) {
    const std::string section = key.substr(0, key.find('.'));
    if (section == key || section == "grasp") continue;  // top-level keys, the grasp (picked on the map)
    const auto spec = specs.find(key);
    if (spec == specs.end()) continue;  // the part's outline keys (the part is opened as a file)
    const FieldSpec& s = spec->second;
    const auto it = values.find(key);
    FormField f = Setting(key, section, it != values.end() ? it->second : "");
    f.kind = KindText(s.kind);
    f.unit = s.unit == "length" ? scenario.units : std::string(s.unit);
    if (s.kind == FieldKind::kNumber || s.kind == FieldKind::kInteger) {
      f.range = RangeText(s);
      if (std::isfinite(s.min) && !s.min_open) f.min = s.min;
      if (std::isfinite(s.max) && !s.max_open) f.max = s.max;
    }
    f.doc = s.doc;
    if (s.choices != nullptr) f.choices = s.choices();
    fields.push_back(f);
  }
  return fields;
}

std::string ScenarioYaml(const Scenario& scenario, const std::vector<FormField>& fields) {
  std::ostringstream out;
  const auto point = [](const Vec2& p) { return "[" + Number(p.x()) + ", " + Number(p.y()) + "]"; };
  const auto polygon = [&](const Polygon& polygon) {
    std::string text = "[";
    for (std::size_t i = 0; i < polygon.size(); ++i) text += (i ? ", " : "") + point(polygon[i]);
    return text + "]";
  };
  out << "# A scenario as edited in `pushgrasp serve`, its part inline (part " << Dump(Json(scenario.part.name)) << ").\n";
  out << "units: " << scenario.units << "\n";
  if (scenario.accept_unusual_sizes) out << "accept_unusual_sizes: true\n";
  out << "part:\n  name: " << Dump(Json(scenario.part.name)) << "\n  vertices: " << polygon(scenario.part.outline) << "\n";
  if (!scenario.part.holes.empty()) {
    out << "  holes:\n";
    for (const Polygon& hole : scenario.part.holes) out << "    - " << polygon(hole) << "\n";
  }
  for (const FormField& f : fields)  // the part's mass keys, in its section
    if (f.section == "part" && !f.value.empty()) out << "  " << f.key.substr(5) << ": " << f.value << "\n";
  std::string section, group;  // the section and the sub-map (uncertainty.friction) written last
  for (const FormField& f : fields) {
    if (f.value.empty() || f.section == "part") continue;
    if (f.section != section) {
      out << f.section << ":\n";
      section = f.section;
      group.clear();
    }
    std::string key = f.key.substr(f.section.size() + 1);
    if (const auto dot = key.find('.'); dot != std::string::npos) {
      if (key.substr(0, dot) != group) out << "  " << key.substr(0, dot) << ":\n";
      group = key.substr(0, dot);
      out << "    " << key.substr(dot + 1) << ": " << f.value << "\n";
    } else {
      group.clear();
      out << "  " << key << ": " << f.value << "\n";
    }
  }
  return out.str();
}

namespace {

// ---- Jobs ----

// The ranking's arms with every pull counted per arm, so that the page can colour the candidates by
// their estimates while Rank runs. Counting changes nothing the ranking sees.
class CountingArms : public Arms {
 public:
  explicit CountingArms(std::unique_ptr<Arms> inner)
      : inner_(std::move(inner)), pulls_(inner_->size()), successes_(inner_->size()) {}
  int size() const override { return inner_->size(); }
  bool Pull(int arm, std::int64_t pull) const override {
    const bool success = inner_->Pull(arm, pull);
    pulls_[arm].fetch_add(1, std::memory_order_relaxed);
    if (success) successes_[arm].fetch_add(1, std::memory_order_relaxed);
    return success;
  }
  std::vector<double> Coordinates(int arm) const override { return inner_->Coordinates(arm); }
  std::vector<double> TwinCoordinates(int arm) const override { return inner_->TwinCoordinates(arm); }
  std::int64_t Fallbacks() const override { return inner_->Fallbacks(); }
  // [[pulls, successes], ...] in candidate order.
  Json Counts() const {
    Json counts = Json::array();
    for (std::size_t k = 0; k < pulls_.size(); ++k)
      counts.push_back({pulls_[k].load(std::memory_order_relaxed), successes_[k].load(std::memory_order_relaxed)});
    return counts;
  }

 private:
  std::unique_ptr<Arms> inner_;
  mutable std::vector<std::atomic<std::int64_t>> pulls_, successes_;
};

struct JobState {
  std::string kind;  // rank, evaluate, plan
  std::atomic<bool> cancel{false};
  std::thread thread;
  std::mutex mutex;  // guards everything below
  std::string state = "running";  // running, done, error, cancelled
  std::string stage, error, field;
  std::int64_t done = 0, total = 0;
  Json partial, result;
  Json extra;  // beside `result` in the status once done (tradeoff: the recommendation)
  std::map<std::string, Reply> downloads;  // the files a finished job offers (plan: report.html)
  std::shared_ptr<const CountingArms> arms;  // rank: the counts while it runs

  bool Running() {
    std::lock_guard lock(mutex);
    return state == "running";
  }
  void Progress(std::string_view s, std::int64_t d, std::int64_t t) {
    std::lock_guard lock(mutex);
    stage = s;
    done = d;
    total = t;
  }
  Json Status() {
    std::shared_ptr<const CountingArms> counting;
    Json status;
    {
      std::lock_guard lock(mutex);
      status = {{"kind", kind}, {"state", state}, {"stage", stage}, {"done", done}, {"total", total}};
      if (!partial.is_null()) status["partial"] = partial;
      if (!result.is_null()) status["result"] = result;
      if (extra.is_object()) status.update(extra);
      if (!error.empty()) status["error"] = error;
      if (!field.empty()) status["field"] = field;
      counting = arms;
    }
    if (counting) status["counts"] = counting->Counts();
    return status;
  }
  void StopAndJoin() {
    cancel = true;
    if (thread.joinable()) thread.join();
  }
  // The job's context: `threads`, its progress and its cancel flag.
  ExecutionContext Context(int threads) {
    return {.threads = threads,
            .progress = [this](std::string_view s, std::int64_t d, std::int64_t t) { Progress(s, d, t); },
            .cancel = &cancel};
  }
  // A download of the finished job, or a 404 naming what to run first.
  Reply Download(const std::string& name, const std::string& run) {
    std::lock_guard lock(mutex);
    const auto it = downloads.find(name);
    if (state != "done" || it == downloads.end())
      return ErrorReply(404, name + ": no finished " + kind + " in this session; " + run, kind);
    return it->second;
  }
};

std::string RandomId() {
  std::random_device device;
  std::ostringstream id;
  for (int i = 0; i < 4; ++i) id << std::hex << device();
  return id.str();
}

// A name an upload may have: a plain file name (no folder, no "..") ending in a part's or a scenario's
// extension. Anything else is refused before a byte is written.
std::string CheckUploadName(const std::string& name) {
  static const std::set<std::string> extensions = {".dxf", ".svg", ".yaml", ".yml"};
  const std::string why = "must be a plain file name (letters, digits, '.', '_', '-'; no folder) ending in .dxf, .svg, .yaml or .yml";
  if (name.empty() || name.size() > 100 || name[0] == '.') return "file name '" + name + "': " + why;
  for (char c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-'))
      return "file name '" + name + "': " + why;
  std::string extension = fs::path(name).extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(), [](unsigned char c) { return std::tolower(c); });
  if (extensions.count(extension) == 0) return "file name '" + name + "': " + why;
  return "";
}

bool IsDrawing(const std::string& name) {
  std::string extension = fs::path(name).extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(), [](unsigned char c) { return std::tolower(c); });
  return extension == ".dxf" || extension == ".svg";
}

bool Inside(const fs::path& folder, const fs::path& path) {
  const fs::path a = fs::weakly_canonical(folder), b = fs::weakly_canonical(path);
  const auto mismatch = std::mismatch(a.begin(), a.end(), b.begin(), b.end());
  return mismatch.first == a.end();
}

// The request's JSON body; an empty body is {}.
Json ParseBody(const std::string& body) {
  if (body.empty()) return Json::object();
  try {
    Json json = Json::parse(body);
    if (!json.is_object()) throw InputError("request body: expected a JSON object, got " + std::string(json.type_name()));
    return json;
  } catch (const Json::parse_error& e) {
    throw InputError(std::string("request body: malformed JSON: ") + e.what());
  }
}

double NumberIn(const std::string& path, const Json& value) {
  if (!value.is_number() || !std::isfinite(value.get<double>()))
    throw InputError(path, path + ": must be a finite number, got " + value.dump());
  return value.get<double>();
}

// The request's grasp {"center": [x, y], "angle_deg": a, "opening": o} as `--set` would give it, so
// that `pushgrasp evaluate` with these sets runs the very same grasp.
std::vector<std::string> GraspSets(const Json& request) {
  if (!request.contains("grasp") || !request["grasp"].is_object())
    throw InputError("grasp", "grasp: give {\"center\": [x, y], \"angle_deg\": a, \"opening\": o}");
  const Json& g = request["grasp"];
  if (!g.contains("center") || !g["center"].is_array() || g["center"].size() != 2)
    throw InputError("grasp.center", "grasp.center: must be [x, y]");
  const double x = NumberIn("grasp.center", g["center"][0]);
  const double y = NumberIn("grasp.center", g["center"][1]);
  const double angle = NumberIn("grasp.angle_deg", g.value("angle_deg", Json()));
  const double opening = NumberIn("grasp.opening", g.value("opening", Json()));
  return {"grasp.center=[" + Number(x) + ", " + Number(y) + "]", "grasp.angle_deg=" + Number(angle),
          "grasp.opening=" + Number(opening)};
}

Json PoseJson(const Pose2& pose) { return {{"x", pose.x}, {"y", pose.y}, {"theta_deg", pose.theta / kDegree}}; }

}  // namespace

// ---- Sessions ----

struct Workbench::Session {
  std::string id;
  fs::path dir;
  std::chrono::steady_clock::time_point used = std::chrono::steady_clock::now();  // guarded by the workbench's mutex
  std::mutex mutex;  // guards everything below; never held while waiting for a job
  std::string base;          // the scenario's path (or the part's, with gripper_file)
  std::string opened;        // what the page calls it
  std::string gripper_file;  // the one-step form: base is a part, this its gripper
  std::vector<std::pair<std::string, std::string>> overrides;  // the form's edits, key → value, in order
  Scenario scenario;
  std::vector<Candidate> candidates;
  Json candidates_json;
  std::vector<std::string> grasp_sets;  // the last grasp evaluated, as --set (the download's grasp section)
  std::shared_ptr<JobState> plan;      // the last plan job: its result is plan.json
  std::shared_ptr<JobState> tradeoff;  // the last sensing study: its result is tradeoff.json
  std::shared_ptr<JobState> job;

  // What a job over the candidates (rank, plan, tradeoff) starts from, copied under the mutex: the
  // scenario named as the page knows it (its JSON and report name no temporary folder), its
  // candidates and its scene.
  struct JobInputs {
    Scenario scenario;
    std::vector<Candidate> candidates;
    std::shared_ptr<const Scene> scene;
  };
  JobInputs ForJob(const std::string& what) const {
    if (candidates.empty())
      throw InputError("candidates", "no feasible candidate grasp to " + what + ": every one proposed was filtered (see candidates.*)");
    JobInputs in{scenario, candidates, std::make_shared<const Scene>(scenario.part, scenario.gripper, scenario.simulation)};
    in.scenario.path = opened;
    return in;
  }

  std::vector<std::string> Sets(const std::vector<std::pair<std::string, std::string>>& edits,
                                const std::vector<std::string>& more = {}) const {
    std::vector<std::string> sets;
    for (const auto& [key, value] : edits) sets.push_back(key + "=" + value);
    sets.insert(sets.end(), more.begin(), more.end());
    return sets;
  }
  Scenario Load(const std::vector<std::pair<std::string, std::string>>& edits, const std::vector<std::string>& more = {}) const {
    ScenarioRequest request;
    request.grasp_required = false;
    request.command = "serve";
    request.gripper_file = gripper_file;
    return LoadScenario(base, Sets(edits, more), request);
  }
  // Messages name files as the page knows them, not by the session's folder.
  std::string Tidy(std::string message) const {
    for (const std::string& folder : {(dir / "uploads").string() + "/", (dir / "bundled").string() + "/", dir.string() + "/"})
      for (std::size_t at; (at = message.find(folder)) != std::string::npos;) message.erase(at, folder.size());
    return message;
  }
  bool Busy() const { return job && job->Running(); }

  // Makes `scenario` the session's, with its candidates.
  void Adopt(Scenario loaded) {
    scenario = std::move(loaded);
    const CandidateSet set = GenerateCandidates(scenario.part, scenario.gripper, scenario.candidates);
    candidates = set.candidates;
    candidates_json = CandidatesJson(scenario, scenario.candidates, set);
  }

  Json State() const {
    const Part& part = scenario.part;
    Json polygon_list = Json::array();
    for (const Polygon& hole : part.holes) {
      Json h = Json::array();
      for (const Vec2& p : hole) h.push_back({p.x(), p.y()});
      polygon_list.push_back(h);
    }
    Json outline = Json::array();
    for (const Vec2& p : part.outline) outline.push_back({p.x(), p.y()});
    Json form = Json::array();
    for (const FormField& f : FormFields(scenario)) {
      const auto edit = std::find_if(overrides.begin(), overrides.end(), [&](const auto& o) { return o.first == f.key; });
      Json field = {{"key", f.key}, {"section", f.section}, {"value", edit != overrides.end() ? edit->second : f.value},
                    {"edited", edit != overrides.end()}, {"kind", f.kind}, {"unit", f.unit}, {"range", f.range},
                    {"doc", f.doc}};
      if (!std::isnan(f.min)) field["min"] = f.min;
      if (!std::isnan(f.max)) field["max"] = f.max;
      if (!f.choices.empty()) field["choices"] = f.choices;
      form.push_back(field);
    }
    Json state = {{"session", id},
                  {"opened", opened},
                  {"units", scenario.units},
                  {"part",
                   {{"name", part.name}, {"outline", outline}, {"holes", polygon_list},
                    {"centroid", {part.centroid.x(), part.centroid.y()}}, {"diameter", part.diameter}}},
                  {"gripper",
                   {{"jaw_length", scenario.gripper.jaw_length}, {"jaw_thickness", scenario.gripper.jaw_thickness},
                    {"max_opening", scenario.gripper.max_opening}, {"tip_radius", scenario.gripper.tip_radius}}},
                  {"form", form},
                  {"candidates", candidates_json},
                  {"notes", scenario.notes}};
    if (scenario.grasp_given)
      state["grasp"] = {{"center", {scenario.grasp.center.x(), scenario.grasp.center.y()}},
                        {"angle_deg", scenario.grasp.angle / kDegree},
                        {"opening", scenario.grasp.opening}};
    Json bundled = Json::array();
    for (const Asset& a : BundledConfigs())
      if (a.name.find('/') == std::string_view::npos) bundled.push_back(a.name);
    state["bundled"] = bundled;
    return state;
  }
};

Workbench::Workbench(WorkbenchOptions options) : options_(std::move(options)) {}

Workbench::~Workbench() {
  for (auto& [id, session] : sessions_) {
    if (session->job) session->job->StopAndJoin();
    std::error_code ignored;
    fs::remove_all(session->dir, ignored);
  }
}

std::shared_ptr<Workbench::Session> Workbench::Find(const std::string& id) {
  std::lock_guard lock(mutex_);
  const auto it = sessions_.find(id);
  if (it == sessions_.end()) return nullptr;
  it->second->used = std::chrono::steady_clock::now();
  return it->second;
}

namespace {

// Runs `work` as the session's job; the caller holds the session's mutex and checked it is idle.
// A job's thread takes no lock but its own JobState's, so the session's mutex may be held while joining it.
void Launch(std::shared_ptr<JobState>& slot, const std::string& kind, std::function<Json(JobState&)> work) {
  if (slot) slot->StopAndJoin();  // finished (or replaced): reap its thread
  auto job = std::make_shared<JobState>();
  job->kind = kind;
  slot = job;
  job->thread = std::thread([job, work = std::move(work)] {
    std::string state = "done", error, field;
    Json result;
    try {
      result = work(*job);
    } catch (const Cancelled&) {
      state = "cancelled";
    } catch (const InputError& e) {
      state = "error";
      error = e.what();
      field = e.field();
    } catch (const std::exception& e) {
      state = "error";
      error = std::string("internal error: ") + e.what();
    }
    std::lock_guard lock(job->mutex);
    job->state = state;
    job->error = error;
    job->field = field;
    if (state == "done") job->result = std::move(result);
  });
}

// The page's sensors list as a sensors file (docs/tradeoff.md), a key per line, so that LoadSensors
// checks it as it checks `tradeoff --sensors FILE` and its message names the line. Numbers are written
// as numbers, anything else as a JSON string (which YAML reads as one), so no value changes the file's
// structure.
std::string SensorsYaml(const Json& request) {
  const auto value = [](const Json& v) { return v.is_number() ? Number(v.get<double>()) : Dump(v.is_string() ? v : Json(v.dump())); };
  std::ostringstream out;
  out << "# the sensing study's sensors, as edited in pushgrasp serve\n";
  for (const char* key : {"pick_time_s", "retry_time_s"})
    if (request.contains(key) && !(request[key].is_string() && request[key].get<std::string>().empty()))
      out << key << ": " << value(request[key]) << "\n";
  if (!request.contains("sensors")) return out.str();
  if (!request["sensors"].is_array()) throw InputError("sensors", "sensors: give a list of {name, position_std, orientation_std_deg, along_axis_std, sensing_time_s}");
  out << "sensors:" << (request["sensors"].empty() ? " []" : "") << "\n";
  for (const Json& sensor : request["sensors"]) {
    if (!sensor.is_object()) throw InputError("sensors", "sensors: each sensor is {name, position_std, ...}");
    const char* dash = "  - ";
    for (const auto& [key, v] : sensor.items()) {
      if (v.is_string() && v.get<std::string>().empty()) continue;  // an empty field: not given
      if (key.empty() || key.find_first_not_of("abcdefghijklmnopqrstuvwxyz_") != std::string::npos)
        throw InputError("sensors", "sensors: '" + key + "' is not a sensor's key");
      out << dash << key << ": " << value(v) << "\n";
      dash = "    ";
    }
    if (std::string(dash) != "    ") out << dash << "{}\n";
  }
  return out.str();
}

// The field a sensors file's message blames ("sensors.yaml:5: sensors[1].position_std: must be ..."):
// the dotted key after the place, or "sensors".
std::string SensorsField(const std::string& message) {
  const std::size_t place = message.find(": ");
  if (place == std::string::npos) return "sensors";
  const std::size_t end = message.find(':', place + 2);
  const std::string key = message.substr(place + 2, end == std::string::npos ? std::string::npos : end - place - 2);
  const bool known = key.rfind("sensors", 0) == 0 || key == "pick_time_s" || key == "retry_time_s";
  return known && key.find(' ') == std::string::npos ? key : "sensors";
}

// An integer the page gives for a flag of the command line (a number or its text; "" or absent:
// `fallback`), checked with the flag's message.
std::int64_t IntegerFlagIn(const Json& request, const std::string& key, const std::string& flag, std::int64_t fallback,
                           std::int64_t min, std::int64_t max) {
  if (!request.contains(key)) return fallback;
  const Json& v = request[key];
  const std::string text = v.is_string() ? v.get<std::string>() : v.dump();
  if (text.empty()) return fallback;
  std::int64_t value = 0;
  const auto [stop, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error != std::errc() || stop != text.data() + text.size() || value < min || value > max)
    throw InputError(key, flag + " " + text + ": must be an integer from " + std::to_string(min) + " to " + std::to_string(max));
  return value;
}

Reply BusyReply(const std::string& kind) {
  return ErrorReply(409, "a " + kind + " job is running in this session; cancel it or wait for it (one job at a time)", "job");
}

}  // namespace

#define PUSHGRASP_SESSION(name)                                                   \
  const std::shared_ptr<Session> name = Find(session_id);                         \
  if (!name) return ErrorReply(404, "unknown session '" + session_id + "'; reload the page", "session")

Reply Workbench::NewSession() {
  std::shared_ptr<Session> session = std::make_shared<Session>();
  {
    std::lock_guard lock(mutex_);
    if (sessions_.size() >= options_.max_sessions) {  // drop the least recently used idle one
      auto oldest = sessions_.end();
      for (auto it = sessions_.begin(); it != sessions_.end(); ++it) {
        std::lock_guard session_lock(it->second->mutex);  // lock order: mutex_, then a session's
        if (!it->second->Busy() && (oldest == sessions_.end() || it->second->used < oldest->second->used)) oldest = it;
      }
      if (oldest == sessions_.end())
        return ErrorReply(503, "every one of the " + std::to_string(options_.max_sessions) + " sessions is running a job; try again later");
      {
        std::lock_guard session_lock(oldest->second->mutex);
        if (oldest->second->job) oldest->second->job->StopAndJoin();
      }
      std::error_code ignored;
      fs::remove_all(oldest->second->dir, ignored);
      sessions_.erase(oldest);
    }
    session->id = RandomId();
    session->dir = options_.folder / ("session" + std::to_string(++next_));
    fs::create_directories(session->dir / "uploads");
    sessions_[session->id] = session;
  }
  std::lock_guard lock(session->mutex);
  try {
    if (!options_.config.empty()) {
      session->base = options_.config;
      session->opened = options_.config;
      session->Adopt(session->Load({}));
    } else {
      // The bundled default, written into the session's folder with the part file it names.
      for (const Asset& a : BundledConfigs()) {
        const fs::path path = session->dir / "bundled" / std::string(a.name);
        fs::create_directories(path.parent_path());
        std::ofstream(path, std::ios::binary) << a.content;
      }
      session->base = (session->dir / "bundled" / "default.yaml").string();
      session->opened = "default.yaml";
      session->Adopt(session->Load({}));
    }
  } catch (const InputError& e) {
    return ErrorReply(400, session->Tidy(e.what()), e.field());
  }
  return JsonReply(session->State());
}

Reply Workbench::State(const std::string& session_id) {
  PUSHGRASP_SESSION(session);
  std::lock_guard lock(session->mutex);
  Json state = session->State();
  if (session->job) state["job"] = session->job->Status();
  return JsonReply(state);
}

Reply Workbench::OpenBundled(const std::string& session_id, const std::string& body) {
  PUSHGRASP_SESSION(session);
  std::lock_guard lock(session->mutex);
  try {
    const Json request = ParseBody(body);
    if (!request.contains("bundled") || !request["bundled"].is_string())
      throw InputError("bundled", "bundled: give the name of a bundled scenario, e.g. {\"bundled\": \"default.yaml\"}");
    const std::string name = request["bundled"];
    std::string names;
    bool known = false;
    for (const Asset& a : BundledConfigs())
      if (a.name.find('/') == std::string_view::npos) {
        names += (names.empty() ? "" : ", ") + std::string(a.name);
        known = known || a.name == name;
      }
    if (!known) throw InputError("bundled", "bundled '" + name + "': not a bundled scenario; the bundled ones are " + names);
    for (const Asset& a : BundledConfigs()) {
      const fs::path path = session->dir / "bundled" / std::string(a.name);
      fs::create_directories(path.parent_path());
      std::ofstream(path, std::ios::binary) << a.content;
    }
    Session trial;
    trial.dir = session->dir;
    trial.base = (session->dir / "bundled" / name).string();
    const Scenario loaded = trial.Load({});
    if (session->job) session->job->StopAndJoin();  // of the scenario before
    session->base = trial.base;
    session->opened = name;
    session->gripper_file.clear();
    session->overrides.clear();
    session->grasp_sets.clear();
    session->plan.reset();
    session->tradeoff.reset();
    session->job.reset();
    session->Adopt(loaded);
  } catch (const InputError& e) {
    return ErrorReply(400, session->Tidy(e.what()), e.field().empty() ? "file" : e.field());
  }
  return JsonReply(session->State());
}

Reply Workbench::Upload(const std::string& session_id, const std::string& name, const std::string& content) {
  PUSHGRASP_SESSION(session);
  std::lock_guard lock(session->mutex);
  if (const std::string problem = CheckUploadName(name); !problem.empty()) return ErrorReply(400, problem, "file");
  const fs::path path = session->dir / "uploads" / name;
  {
    std::ofstream file(path, std::ios::binary | std::ios::trunc);
    file << content;
    if (!file) return ErrorReply(500, name + ": cannot store the upload in the session's folder", "file");
  }
  Session trial;  // the new scenario, tried before it replaces the session's
  trial.dir = session->dir;
  trial.base = path.string();
  const auto as_part = [&] {
    // The gripper of the scenario before, and its pose uncertainty, go with the part.
    const Gripper& g = session->scenario.gripper;
    trial.gripper_file = (session->dir / "gripper.yaml").string();
    std::ofstream(trial.gripper_file) << "units: " << session->scenario.units << "\njaw_length: " << Number(g.jaw_length)
                                      << "\njaw_thickness: " << Number(g.jaw_thickness) << "\nmax_opening: "
                                      << Number(g.max_opening) << "\nfriction: " << Number(g.friction)
                                      << "\ntip_radius: " << Number(g.tip_radius) << "\n";
    const Uncertainty& u = session->scenario.uncertainty;
    trial.overrides = {{"uncertainty.position_std", Number(u.position_std)},
                       {"uncertainty.orientation_std_deg", Number(u.orientation_std / kDegree)},
                       {"uncertainty.along_axis_std", Number(u.along_axis_std)}};
    for (const auto& edit : session->overrides)  // and the form's other edits
      if (std::none_of(trial.overrides.begin(), trial.overrides.end(), [&](const auto& o) { return o.first == edit.first; }))
        trial.overrides.push_back(edit);
    return trial.Load(trial.overrides);
  };
  try {
    Scenario loaded;
    if (IsDrawing(name)) {
      loaded = as_part();
    } else {
      try {
        loaded = trial.Load({});
      } catch (const InputError& e) {
        if (std::string(e.what()).find("a part file (name, vertices, holes)") == std::string::npos) throw;
        loaded = as_part();
      }
      // A scenario from the page may only name files uploaded beside it.
      if (!loaded.part_file.empty() && !Inside(session->dir / "uploads", loaded.part_file))
        throw InputError("part.file", name + ": part.file " + loaded.part_file +
                                          ": an uploaded scenario may only name a part uploaded to this session (upload it first)");
    }
    if (session->job) session->job->StopAndJoin();  // of the scenario before
    session->base = trial.base;
    session->opened = name;
    session->gripper_file = trial.gripper_file;
    session->overrides = trial.overrides;
    session->grasp_sets.clear();
    session->plan.reset();
    session->tradeoff.reset();
    session->job.reset();
    session->Adopt(loaded);
  } catch (const InputError& e) {
    return ErrorReply(400, session->Tidy(e.what()), "file");
  }
  return JsonReply(session->State());
}

Reply Workbench::Set(const std::string& session_id, const std::string& body) {
  PUSHGRASP_SESSION(session);
  std::lock_guard lock(session->mutex);
  std::string key;
  try {
    const Json request = ParseBody(body);
    // One setting, or several that are only valid together ({"edits": [...]}: part.thickness and part.mass).
    const Json asked = request.contains("edits") ? request["edits"] : Json::array({request});
    const auto usage = [] {
      return InputError("request body: expected {\"key\": \"gripper.friction\", \"value\": \"0.3\"} (both strings), or "
                        "{\"edits\": [such pairs]}");
    };
    if (!asked.is_array() || asked.empty()) throw usage();
    const std::vector<FormField> fields = FormFields(session->scenario);
    auto edits = session->overrides;
    for (const Json& edit : asked) {
      if (!edit.is_object() || !edit.contains("key") || !edit["key"].is_string() || !edit.contains("value") || !edit["value"].is_string())
        throw usage();
      const std::string value = edit["value"];
      if (key.empty()) key = edit["key"];
      const std::string named = edit["key"];
      if (std::none_of(fields.begin(), fields.end(), [&](const FormField& f) { return f.key == named; }))
        throw InputError(named, named + ": not a setting of the form (the part is opened as a file, the grasp picked on the map)");
      if (value.find('\n') != std::string::npos) throw InputError(named, named + ": a value is one line");
      std::erase_if(edits, [&](const auto& e) { return e.first == named; });
      if (!value.empty()) edits.emplace_back(named, value);  // empty: back to the file's value
    }
    Scenario loaded = session->Load(edits);
    if (session->job) session->job->StopAndJoin();  // its results would be of the settings before
    session->overrides = std::move(edits);
    session->Adopt(std::move(loaded));
  } catch (const InputError& e) {
    return ErrorReply(400, session->Tidy(e.what()), e.field().empty() ? key : e.field());
  }
  return JsonReply(session->State());
}

Reply Workbench::StartRank(const std::string& session_id, const std::string& body) {
  PUSHGRASP_SESSION(session);
  std::lock_guard lock(session->mutex);
  try {
    ParseBody(body);
    if (session->Busy()) return BusyReply(session->job->kind);
    // Named copies, not a structured binding: clang 14 cannot capture those in the job's lambda.
    const auto inputs = session->ForJob("rank");
    const Scenario& scenario = inputs.scenario;
    const std::vector<Candidate>& candidates = inputs.candidates;
    const std::shared_ptr<const Scene>& scene = inputs.scene;
    PlannerOptions options = scenario.planner;
    options.seed = scenario.evaluation.seed;
    if (const FieldError error = options.Validate(static_cast<int>(candidates.size())).In("planner"))
      throw InputError(error.key(), scenario.Where(error.key()) + ": " + error.message());
    std::vector<Grasp> grasps;
    for (const Candidate& c : candidates) grasps.push_back(c.ToGrasp());
    auto arms = std::make_shared<const CountingArms>(
        std::make_unique<SimulatorArms>(*scene, grasps, scenario.uncertainty, Sampler::kRandom, options.seed));
    const int threads = options_.threads;
    Launch(session->job, "rank", [=](JobState& job) {
      {
        std::lock_guard job_lock(job.mutex);
        job.arms = arms;
      }
      const ExecutionContext context = job.Context(threads);
      const RankSummary summary = Rank(*arms, options, context);
      job.Progress("choice", 0, 1);
      PlanOptions tie = scenario.plan;
      tie.seed = options.seed;
      const RankChoice choice = ChooseFromRanking(*scene, scenario.uncertainty, candidates, summary, tie, context);
      Json json = RankJson(summary, options, candidates, choice, tie, scenario.simulation);
      AddCollisionOutline(*scene, &json);
      return json;
    });
  } catch (const InputError& e) {
    return ErrorReply(400, session->Tidy(e.what()), e.field());
  }
  return JsonReply(session->job->Status());
}

Reply Workbench::StartEvaluate(const std::string& session_id, const std::string& body) {
  PUSHGRASP_SESSION(session);
  std::unique_lock lock(session->mutex);
  try {
    const Json request = ParseBody(body);
    const std::vector<std::string> grasp_sets = GraspSets(request);
    const bool replace = request.value("replace", false);
    // A grasp to evaluate replaces a running evaluation or ranking (asked for with `replace`), never a
    // plan or a sensing study: those take long and are started on purpose.
    if (session->Busy()) {
      if (!replace || (session->job->kind != "evaluate" && session->job->kind != "rank")) return BusyReply(session->job->kind);
      session->job->cancel = true;
    }
    const Scenario scenario = session->Load(session->overrides, grasp_sets);
    auto scene = std::make_shared<const Scene>(scenario.part, scenario.gripper, scenario.simulation);
    CheckGrasp(scenario.grasp, scenario.gripper);
    session->grasp_sets = grasp_sets;
    const int threads = options_.threads;
    const Json grasp = request["grasp"];
    Launch(session->job, "evaluate", [=](JobState& job) {
      Json last;
      for (std::size_t stage = 0; stage < std::size(kLiveStages); ++stage) {
        QualityOptions options;
        options.samples = kLiveStages[stage];
        options.seed = scenario.evaluation.seed;
        options.measures = true;
        const std::string name = "evaluate " + std::to_string(stage + 1) + "/" + std::to_string(std::size(kLiveStages));
        ExecutionContext context = job.Context(threads);
        context.progress = [&job, &name](std::string_view, std::int64_t d, std::int64_t t) { job.Progress(name, d, t); };
        const QualityResult result = EvaluateQuality(*scene, scenario.grasp, scenario.uncertainty, options, context);
        last = EvaluationJson(result, options, scenario.simulation, scenario.uncertainty);
        AddCollisionOutline(*scene, &last);
        last["grasp"] = grasp;
        std::lock_guard job_lock(job.mutex);
        job.partial = last;
      }
      return last;
    });
  } catch (const InputError& e) {
    return ErrorReply(400, session->Tidy(e.what()), e.field().empty() ? "grasp" : e.field());
  }
  return JsonReply(session->job->Status());
}

Reply Workbench::StartPlan(const std::string& session_id, const std::string& body) {
  PUSHGRASP_SESSION(session);
  std::lock_guard lock(session->mutex);
  try {
    ParseBody(body);
    if (session->Busy()) return BusyReply(session->job->kind);
    // Named copies, not a structured binding: clang 14 cannot capture those in the job's lambda.
    const auto inputs = session->ForJob("plan over");
    const Scenario& scenario = inputs.scenario;
    const std::vector<Candidate>& candidates = inputs.candidates;
    const std::shared_ptr<const Scene>& scene = inputs.scene;
    PlanOptions options = scenario.plan;  // as `pushgrasp plan` makes them
    options.rank = scenario.planner;
    options.refine = scenario.refine;
    options.seed = scenario.evaluation.seed;
    if (const FieldError error = options.Validate(static_cast<int>(candidates.size())).In("plan"))
      throw InputError(error.key(), scenario.Where(error.key()) + ": " + error.message());
    std::string command_line = "pushgrasp plan " + session->opened;
    if (!session->gripper_file.empty()) command_line += " --gripper gripper.yaml";
    for (const std::string& set : session->Sets(session->overrides)) command_line += " --set " + set;
    const int threads = options_.threads;
    Launch(
        session->job, "plan",
        [=](JobState& job) {
          PlanResult result;
          try {
            result = Plan(*scene, scenario.uncertainty, candidates, options, job.Context(threads));
          } catch (const InputError& e) {
            throw InputError(e.field(), scenario.Where(e.field()) + ": " + e.what());
          }
          Json json = PlanJson(scenario, options, result, static_cast<int>(candidates.size()),
                               "the config's candidates settings", command_line, PUSHGRASP_VERSION);
          AddCollisionOutline(*scene, &json);
          job.Progress("report", 0, 1);
          Reply report{200, PlanReport(scenario, options, result, candidates, command_line), "text/html; charset=utf-8",
                       "report.html"};
          std::lock_guard job_lock(job.mutex);
          job.downloads["report.html"] = std::move(report);
          return json;
        });
    session->plan = session->job;
  } catch (const InputError& e) {
    return ErrorReply(400, session->Tidy(e.what()), e.field());
  }
  return JsonReply(session->job->Status());
}

Reply Workbench::StartTradeoff(const std::string& session_id, const std::string& body) {
  PUSHGRASP_SESSION(session);
  std::lock_guard lock(session->mutex);
  try {
    const Json request = ParseBody(body);
    if (session->Busy()) return BusyReply(session->job->kind);
    // Named copies, not a structured binding: clang 14 cannot capture those in the job's lambda.
    const auto inputs = session->ForJob("study");
    const Scenario& scenario = inputs.scenario;
    const std::vector<Candidate>& candidates = inputs.candidates;
    const std::shared_ptr<const Scene>& scene = inputs.scene;
    const fs::path sensors_file = session->dir / "sensors.yaml";
    std::ofstream(sensors_file) << SensorsYaml(request);
    SensorsFile sensors;
    try {
      sensors = LoadSensors(sensors_file.string());
    } catch (const InputError& e) {
      throw InputError(SensorsField(session->Tidy(e.what())), e.what());
    }
    TradeoffOptions options;  // as `pushgrasp tradeoff --sensors` makes them
    options.rank = scenario.planner;
    options.rank.budget = IntegerFlagIn(request, "budget", "--budget", kTradeoffBudget, 1, std::numeric_limits<std::int64_t>::max());
    options.validation_samples = IntegerFlagIn(request, "validation_samples", "--validation-samples", options.validation_samples,
                                               100, std::numeric_limits<std::int64_t>::max());
    options.refine = scenario.refine;
    options.seed = scenario.evaluation.seed;
    if (const FieldError error = options.Validate(static_cast<int>(candidates.size())).In("plan")) {
      if (error.key() == "planner.budget") throw InputError("budget", "--budget " + std::to_string(options.rank.budget) + ": " + error.message());
      throw InputError(error.key(), scenario.Where(error.key()) + ": " + error.message());
    }
    const std::vector<AccuracyLevel> levels = SensorLevels(scenario.uncertainty, sensors);
    const TradeoffSetup setup{static_cast<int>(candidates.size()), "the config's candidates settings", "sensors.yaml", {}, {},
                              sensors.pick_time_s, sensors.retry_time_s, false, ScaleAxis::kRay, options.rank.epsilon,
                              options.rank.delta, options.rank.budget};
    const int threads = options_.threads;
    const fs::path folder = session->dir / "tradeoff";
    Launch(session->job, "tradeoff", [=](JobState& job) {
      const TradeoffResult result = RunTradeoff(*scene, levels, candidates, std::nullopt, options, job.Context(threads),
                                                TargetQueries{{}, ScaleAxis::kRay, scenario.uncertainty});
      Json json = TradeoffJson(scenario, options, setup, result);
      AddCollisionOutline(*scene, &json);
      // The frontier and the report as `tradeoff --out` draws them, through files in the session's folder.
      const TradeoffReportInput report = TradeoffReportOf(scenario, options, setup, result, {});
      fs::create_directories(folder);
      const fs::path svg = folder / "tradeoff_frontier.svg", png = folder / "tradeoff_frontier.png";
      WriteLineChart(TradeoffFrontier(report), svg.string());
      WriteLineChart(TradeoffFrontier(report), png.string());
      std::ostringstream html;
      WriteTradeoffReport(html, report, {{"frontier", png.string()}});
      std::ifstream svg_file(svg);
      const std::string svg_text((std::istreambuf_iterator<char>(svg_file)), {});
      std::lock_guard job_lock(job.mutex);
      job.extra = {{"recommendation", TradeoffRecommendation(report)}};
      job.downloads["tradeoff.json"] = {200, Dump(json, 2) + "\n", "application/json", "tradeoff.json"};
      job.downloads["tradeoff.html"] = {200, html.str(), "text/html; charset=utf-8", "tradeoff.html"};
      job.downloads["tradeoff_frontier.svg"] = {200, svg_text, "image/svg+xml", ""};
      return json;
    });
    session->tradeoff = session->job;
  } catch (const InputError& e) {
    return ErrorReply(400, session->Tidy(e.what()), e.field().empty() ? "sensors" : e.field());
  }
  return JsonReply(session->job->Status());
}

Reply Workbench::Runs(const std::string& session_id, const std::string& body) {
  PUSHGRASP_SESSION(session);
  std::lock_guard lock(session->mutex);
  try {
    const Json request = ParseBody(body);
    const Scenario scenario = session->Load(session->overrides, GraspSets(request));
    const Scene scene(scenario.part, scenario.gripper, scenario.simulation);
    CheckGrasp(scenario.grasp, scenario.gripper);
    PushGraspRunsRequest runs;
    runs.seed = scenario.evaluation.seed;
    if (request.contains("error")) {
      const Json& e = request["error"];
      if (!e.is_object()) throw InputError("error", "error: give {\"dx\": .., \"dy\": .., \"dtheta_deg\": ..}");
      runs.error = {NumberIn("error.dx", e.value("dx", Json())), NumberIn("error.dy", e.value("dy", Json())),
                    NumberIn("error.dtheta_deg", e.value("dtheta_deg", Json())) * kDegree};
      runs.label = request.value("label", "nominal pose");
      runs.record_steps = true;
    } else {
      const Json samples = request.value("samples", Json(16));
      if (!samples.is_number_integer() || samples.get<int>() < 1 || samples.get<int>() > kMaxPictureSamples)
        throw InputError("samples", "samples: must be an integer from 1 to " + std::to_string(kMaxPictureSamples));
      runs.samples = samples.get<int>();
    }
    Json answer = Json::array();
    for (const PushGraspRun& run : SimulatePushGraspRuns(scene, scenario.grasp, scenario.uncertainty, runs)) {
      Json json = SimulationJson(run.result);  // as `simulate --json`
      json["label"] = run.label;
      json["error"] = {{"dx", run.error.dx}, {"dy", run.error.dy}, {"dtheta_deg", run.error.dtheta / kDegree}};
      if (runs.record_steps) {
        json["start"] = PoseJson(PartPose(scenario.part.centroid, scenario.grasp, run.error));
        Json steps = Json::array();
        for (const PhaseRecord& step : run.result.step_records)
          steps.push_back({{"phase", step.name}, {"part_pose", PoseJson(step.part_pose)}, {"jaw1_x", step.jaw1_x}, {"jaw2_x", step.jaw2_x}});
        json["frames"] = steps;  // beside `steps`, the count simulate --json gives
      }
      answer.push_back(json);
    }
    return JsonReply({{"runs", answer}, {"friction", scenario.gripper.friction}});
  } catch (const InputError& e) {
    return ErrorReply(400, session->Tidy(e.what()), e.field().empty() ? "grasp" : e.field());
  }
}

Reply Workbench::Job(const std::string& session_id) {
  PUSHGRASP_SESSION(session);
  std::shared_ptr<JobState> job;
  {
    std::lock_guard lock(session->mutex);
    job = session->job;
  }
  if (!job) return JsonReply({{"state", "none"}});
  Json status = job->Status();
  if (status.contains("error")) status["error"] = session->Tidy(status["error"]);
  return JsonReply(status);
}

Reply Workbench::Cancel(const std::string& session_id) {
  PUSHGRASP_SESSION(session);
  std::shared_ptr<JobState> job;
  {
    std::lock_guard lock(session->mutex);
    job = session->job;
  }
  if (!job) return JsonReply({{"state", "none"}});
  job->cancel = true;  // the library stops within ~0.1 s of work (a batch, a sample)
  {
    std::lock_guard lock(session->mutex);  // a job's thread is joined under its session's mutex only
    if (session->job == job) job->StopAndJoin();
  }
  return JsonReply(job->Status());
}

Reply Workbench::Download(const std::string& session_id, const std::string& name) {
  PUSHGRASP_SESSION(session);
  std::lock_guard lock(session->mutex);
  if (name == "scenario.yaml") {
    // The grasp as last evaluated (else the file's), then the form with the edits as typed.
    std::vector<FormField> fields;
    if (!session->grasp_sets.empty()) {
      for (const std::string& set : session->grasp_sets)
        fields.push_back(Setting(set.substr(0, set.find('=')), "grasp", set.substr(set.find('=') + 1)));
    } else if (session->scenario.grasp_given) {
      const Grasp& g = session->scenario.grasp;
      fields = {Setting("grasp.center", "grasp", "[" + Number(g.center.x()) + ", " + Number(g.center.y()) + "]"),
                Setting("grasp.angle_deg", "grasp", Number(g.angle / kDegree)),
                Setting("grasp.opening", "grasp", Number(g.opening))};
    }
    for (FormField f : FormFields(session->scenario)) {
      for (const auto& [key, value] : session->overrides)
        if (key == f.key) f.value = value;
      fields.push_back(f);
    }
    return {200, ScenarioYaml(session->scenario, fields), "application/yaml", "scenario.yaml"};
  }
  if (name == "plan.json") {
    const Json result = session->plan ? session->plan->Status().value("result", Json()) : Json();
    if (result.is_null()) return ErrorReply(404, "plan.json: no finished plan in this session; run plan first", "plan");
    return {200, Dump(result, 2) + "\n", "application/json", "plan.json"};
  }
  if (name == "report.html") {
    if (!session->plan) return ErrorReply(404, "report.html: no finished plan in this session; run plan first", "plan");
    return session->plan->Download(name, "run plan first");
  }
  if (name == "tradeoff.json" || name == "tradeoff.html" || name == "tradeoff_frontier.svg") {
    if (!session->tradeoff)
      return ErrorReply(404, name + ": no finished sensing study in this session; run it first", "tradeoff");
    return session->tradeoff->Download(name, "run the sensing study first");
  }
  return ErrorReply(404, "download '" + name + "': there are scenario.yaml, plan.json, report.html, tradeoff.json, "
                     "tradeoff.html and tradeoff_frontier.svg", "download");
}

}  // namespace pushgrasp::serve
