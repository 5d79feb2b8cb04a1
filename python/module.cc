// The compiled part of the `pushgrasp` Python package (docs/python.md): the scenario's structs and the
// commands' library calls, with the CLI's JSON (pushgrasp/records/results_json.h) as every result. Each long call
// runs on a worker thread with the GIL released while the Python thread waits in short slices,
// checking for Ctrl-C and reporting progress; InputError becomes ValueError.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <type_traits>
#include <vector>

#include <unistd.h>  // sysconf: the machine's memory

#include "pushgrasp/records/grid_args.h"  // the sweep's default grid
#include "pushgrasp/scenario/config.h"
#include "pushgrasp/records/record.h"
#include "pushgrasp/records/results_json.h"
#include "pushgrasp/candidates/candidate_csv.h"
#include "pushgrasp/candidates/generator.h"
#include "pushgrasp/drawing/image_format.h"
#include "pushgrasp/drawing/scene_pictures.h"
#include "pushgrasp/evaluator/context.h"
#include "pushgrasp/evaluator/error.h"
#include "pushgrasp/evaluator/part.h"
#include "pushgrasp/evaluator/push_grasp_runs.h"
#include "pushgrasp/evaluator/quality.h"
#include "pushgrasp/evaluator/sampling.h"
#include "pushgrasp/evaluator/simulation_limits.h"
#include "pushgrasp/evaluator/simulator.h"
#include "pushgrasp/planner/bandit.h"
#include "pushgrasp/planner/plan.h"
#include "pushgrasp/planner/simulator_arms.h"
#include "pushgrasp/planner/tradeoff.h"

#ifndef PUSHGRASP_VERSION
#define PUSHGRASP_VERSION "unknown"
#endif

namespace py = pybind11;

namespace pushgrasp {
namespace {

constexpr double kDegree = std::numbers::pi / 180;

// nlohmann JSON → Python objects (dict keeps the JSON's key order).
py::object ToPython(const nlohmann::ordered_json& json) {
  switch (json.type()) {
    case nlohmann::ordered_json::value_t::null: return py::none();
    case nlohmann::ordered_json::value_t::boolean: return py::bool_(json.get<bool>());
    case nlohmann::ordered_json::value_t::number_integer: return py::int_(json.get<std::int64_t>());
    case nlohmann::ordered_json::value_t::number_unsigned: return py::int_(json.get<std::uint64_t>());
    case nlohmann::ordered_json::value_t::number_float: return py::float_(json.get<double>());
    case nlohmann::ordered_json::value_t::string: return py::str(json.get<std::string>());
    case nlohmann::ordered_json::value_t::array: {
      py::list list;
      for (const auto& item : json) list.append(ToPython(item));
      return list;
    }
    case nlohmann::ordered_json::value_t::object: {
      py::dict dict;
      for (const auto& [key, value] : json.items()) dict[py::str(key)] = ToPython(value);
      return dict;
    }
    default: return py::none();
  }
}

// ---- Running a long call: worker thread, Ctrl-C, progress ----

// The latest progress report, handed from the worker to the waiting Python thread.
struct ProgressBox {
  std::mutex mutex;
  std::string stage;
  std::int64_t done = 0, total = 0;
  bool fresh = false;
};

// Runs work(context) on a worker thread. The calling (Python) thread waits in 50 ms slices without
// the GIL; between them it calls the progress callback with the latest report and checks for signals:
// on KeyboardInterrupt (or an exception in the callback) it sets the cancel flag, joins the worker and
// raises. The worker's exceptions are raised here, InputError as ValueError.
template <typename Work>
auto RunCancellable(const py::object& progress, int threads, Work work) -> decltype(work(std::declval<const ExecutionContext&>())) {
  using Result = decltype(work(std::declval<const ExecutionContext&>()));
  std::atomic<bool> cancel{false};
  ProgressBox box;
  ExecutionContext context;
  context.threads = threads;
  if (const std::string e = context.Validate(); !e.empty()) throw InputError(e);
  context.cancel = &cancel;
  if (!progress.is_none())  // no reports to take when nobody reads them
    context.progress = [&box](std::string_view stage, std::int64_t done, std::int64_t total) {
      std::lock_guard<std::mutex> lock(box.mutex);
      box.stage = stage;
      box.done = done;
      box.total = total;
      box.fresh = true;
    };
  std::optional<Result> result;
  std::exception_ptr error;
  std::mutex finished_mutex;
  std::condition_variable finished_signal;
  bool finished = false;
  std::thread worker([&] {
    try {
      result.emplace(work(context));
    } catch (...) {
      error = std::current_exception();
    }
    std::lock_guard<std::mutex> lock(finished_mutex);
    finished = true;
    finished_signal.notify_all();
  });
  const auto stop = [&] {  // with the GIL held
    cancel = true;
    py::gil_scoped_release release;
    worker.join();
  };
  for (;;) {
    bool done;
    {
      py::gil_scoped_release release;
      std::unique_lock<std::mutex> lock(finished_mutex);
      done = finished_signal.wait_for(lock, std::chrono::milliseconds(50), [&] { return finished; });
    }
    if (PyErr_CheckSignals() != 0) {
      stop();
      throw py::error_already_set();
    }
    if (!progress.is_none()) {
      std::string stage;
      std::int64_t now = 0, total = 0;
      bool fresh;
      {
        std::lock_guard<std::mutex> lock(box.mutex);
        fresh = box.fresh;
        box.fresh = false;
        stage = box.stage, now = box.done, total = box.total;
      }
      if (fresh) {
        try {
          progress(stage, now, total);
        } catch (...) {
          stop();
          throw;
        }
      }
    }
    if (done) break;
  }
  worker.join();
  if (error) std::rethrow_exception(error);
  return std::move(*result);
}

// ---- Scenarios built in Python ----

// What the YAML reader checks of a file's values, for a scenario put together in Python: the same
// library checks (each key's declared range and the rules between keys), in the reader's words; and
// the part's mass properties in the scenario's unit, as the reader gives them.
void CheckScenario(Scenario& s) {
  const auto check = [](const FieldError& error) {
    if (error) throw InputError(error.key(), error.key() + ": " + error.problem);
  };
  if (s.units != "mm" && s.units != "m") throw InputError("units: must be mm or m, got '" + s.units + "'");
  if (s.part.outline.size() < 3) throw InputError("part: missing; give part=pushgrasp.Part(vertices)");
  s.part.mass_properties.metres_per_unit = s.units == "m" ? 1 : 0.001;
  check(GripperError(s.gripper));
  ValidateForSimulation(s.part, s.gripper);
  check(GraspError(s.grasp, s.gripper));
  check(UncertaintyError(s.uncertainty));
  check(s.simulation.Validate().In("simulation"));
}

Polygon ToPolygon(const py::handle& vertices, const std::string& field) {
  py::array_t<double> array;
  try {
    array = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(vertices);
  } catch (const py::error_already_set&) {
  }
  if (!array || array.ndim() != 2 || array.shape(1) != 2)
    throw InputError(field + ": must be an (n, 2) array or a list of [x, y] pairs" +
                     (array ? ", got an array of shape " + py::str(array.attr("shape")).cast<std::string>() : ""));
  Polygon polygon;
  const auto view = array.unchecked<2>();
  for (py::ssize_t i = 0; i < view.shape(0); ++i) polygon.emplace_back(view(i, 0), view(i, 1));
  return polygon;
}

Part MakePythonPart(const py::object& vertices, const std::string& name, const py::object& holes) {
  Polygon outline = ToPolygon(vertices, "part.vertices");
  std::vector<Polygon> hole_polygons;
  if (!holes.is_none())
    for (const py::handle& hole : holes)
      hole_polygons.push_back(ToPolygon(hole, "part.holes[" + std::to_string(hole_polygons.size()) + "]"));
  try {
    return MakePart(name, std::move(outline), std::move(hole_polygons));
  } catch (const InputError& e) {
    throw InputError(std::string("part.vertices: ") + e.what());
  }
}

// "key=value" for the YAML reader: a Python value as YAML text (JSON is YAML).
std::string OverrideText(const std::string& key, const py::handle& value) {
  if (py::isinstance<py::str>(value)) return key + "=" + value.cast<std::string>();
  const py::object json = py::module_::import("json");
  return key + "=" + json.attr("dumps")(value).cast<std::string>();
}

Scenario LoadScenarioPy(const std::string& path, const py::object& overrides) {
  std::vector<std::string> sets;
  if (!overrides.is_none()) {
    if (!py::isinstance<py::dict>(overrides))
      throw InputError("overrides: must be a dict of dotted keys to values, e.g. {\"gripper.friction\": 0.3}");
    for (const auto& [key, value] : overrides.cast<py::dict>()) {
      if (!py::isinstance<py::str>(key)) throw InputError("overrides: every key must be a dotted key string");
      sets.push_back(OverrideText(key.cast<std::string>(), value));
    }
  }
  try {
    return LoadScenario(path, sets);
  } catch (const InputError& e) {  // the reader names an override by its flag; here it is a dict entry
    const std::string what = e.what();
    if (what.rfind("--set ", 0) == 0) throw InputError("overrides: " + what.substr(6));
    throw;
  }
}

// ---- Arguments the library cannot check: memory and output paths ----

// What keep_samples holds per sample: the C++ rows (pose error, weight, outcome name, measures) and
// the NumPy arrays made from them.
constexpr std::int64_t kKeptSampleBytes = 3 * 8 + 8 + 32 + kMeasureCount * 8 + 3 * 8 + 8 + 64 + kMeasureCount * 8;

// keep_samples' arrays must fit in this machine's memory, else a bare MemoryError (or the system's
// out-of-memory killer) is all the caller would see.
void CheckKeptSamples(std::int64_t samples) {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  if (pages <= 0 || page <= 0) return;
  const std::int64_t memory = static_cast<std::int64_t>(pages) * page, most = memory / kKeptSampleBytes;
  if (samples > most)
    throw InputError("samples " + std::to_string(samples) + ": with keep_samples=True at most " + std::to_string(most) +
                     ", whose per-sample arrays (" + std::to_string(kKeptSampleBytes) + " bytes a sample) fill this machine's " +
                     std::to_string(memory >> 20) + " MiB of memory; pass keep_samples=False (the summary's memory does "
                     "not grow with the samples) or fewer samples");
}

// An output that is one of the scenario's files (through a symlink or another name too) is refused,
// as the CLI refuses it: writing it would destroy the input.
void RefuseInputAsOutput(const std::string& field, const std::string& path, const Scenario& scenario) {
  namespace fs = std::filesystem;
  for (const std::string& input : scenario.InputFiles()) {
    std::error_code error;
    if (input.empty() || !fs::exists(input, error)) continue;
    if (fs::equivalent(path, input, error))  // follows symlinks; false if `path` does not exist
      throw InputError(field + " " + path + ": is an input of this scenario (" + input + "); choose another output path");
  }
}

// ---- The classes' fields and constructor arguments, checked by name ----

// pybind11's own error for a value of the wrong type lists the overloads and names no field.
template <typename T>
std::string Expected() {
  if constexpr (std::is_same_v<T, bool>) return "a bool";
  else if constexpr (std::is_same_v<T, double>) return "a number";
  else if constexpr (std::is_same_v<T, std::int64_t>) return "an int";
  else if constexpr (std::is_same_v<T, std::uint64_t>) return "an int from 0 to 18446744073709551615";
  else if constexpr (std::is_same_v<T, std::string>) return "a str";
  else if constexpr (std::is_same_v<T, std::pair<double, double>>) return "a pair of numbers (x, y)";
  else return "a pushgrasp." + py::str(py::type::of<T>().attr("__name__")).cast<std::string>();  // a class of the module
}

// `value` as a T, or pushgrasp.ArgumentTypeError naming `name` ("Gripper.friction: expected a number,
// got str"), as the package's calls name their arguments.
template <typename T>
T Argument(const py::handle& value, const std::string& name) {
  try {
    return value.cast<T>();
  } catch (const py::cast_error&) {
    const std::string got = py::str(py::type::handle_of(value).attr("__name__")).cast<std::string>();
    const py::object error_type = py::module_::import("pushgrasp").attr("ArgumentTypeError");
    PyErr_SetString(error_type.ptr(), (name + ": expected " + Expected<T>() + ", got " + got).c_str());
    throw py::error_already_set();
  }
}

// A read-write attribute whose setter names the field when given the wrong type.
template <typename C, typename T>
void Field(py::class_<C>& cls, const char* name, T C::*member) {
  const std::string qualified = cls.attr("__name__").template cast<std::string>() + "." + name;
  // As def_readwrite: the getter gives the member itself, so `scenario.gripper.friction = 0.3` changes
  // the scenario.
  cls.def_property(
      name, [member](const C& o) -> const T& { return o.*member; },
      [member, qualified](C& o, const py::object& value) { o.*member = Argument<T>(value, qualified); },
      py::return_value_policy::reference_internal);
}

// A declared key's Python name, as a keyword and an attribute: "friction.range" is friction_range.
std::string PythonName(std::string_view key) {
  std::string name(key);
  std::replace(name.begin(), name.end(), '.', '_');
  return name;
}

// The value types a declared key has, as Python gives and takes them: a number, a bool, a pair
// (x, y), a pair (low, high) or None.
template <typename V>
inline constexpr bool kPythonValue = std::is_same_v<V, double> || std::is_same_v<V, bool> || std::is_same_v<V, Vec2> ||
                                     std::is_same_v<V, std::optional<Range>>;

template <typename V>
V FromPython(const py::handle& value, const std::string& qualified) {
  if constexpr (std::is_same_v<V, Vec2>) {
    const auto c = Argument<std::pair<double, double>>(value, qualified);
    return Vec2(c.first, c.second);
  } else if constexpr (std::is_same_v<V, std::optional<Range>>) {
    if (value.is_none()) return std::nullopt;
    const auto r = Argument<std::pair<double, double>>(value, qualified);
    return Range{r.first, r.second};
  } else {
    return Argument<V>(value, qualified);
  }
}

template <typename V>
py::object ToPythonValue(const V& v) {
  if constexpr (std::is_same_v<V, Vec2>) return py::make_tuple(v.x(), v.y());
  else if constexpr (std::is_same_v<V, std::optional<Range>>) return v ? py::object(py::make_tuple(v->low, v->high)) : py::object(py::none());
  else return py::cast(v);
}

template <typename F>
auto ValueOf(const F& field) {
  if constexpr (kIsAccessor<F>) return field.get();
  else return field;
}

// Calls f(spec, value type tag, field) for every declared key of `s`; a key of a type Python has no
// form for does not compile (a new kind of key needs one here).
template <typename S, typename F>
void VisitPythonKeys(S& s, F&& f) {
  VisitConfigKeys(s, [&f](const FieldSpec& spec, auto&& field) {
    using V = typename FieldValue<std::remove_cvref_t<decltype(field)>>::type;
    static_assert(kPythonValue<V>, "a declared key with no Python form: add it to FromPython / ToPythonValue");
    f(spec, V{}, field);
  });
}

template <typename S>
py::object GetDeclared(const S& s, std::string_view key) {
  py::object value;
  VisitPythonKeys(s, [&](const FieldSpec& spec, auto, const auto& field) {
    if (spec.key == key) value = ToPythonValue(ValueOf(field));
  });
  return value;
}

template <typename S>
void SetDeclared(S& s, std::string_view key, const py::handle& given, const std::string& qualified) {
  VisitPythonKeys(s, [&](const FieldSpec& spec, auto tag, auto&& field) {
    using V = decltype(tag);
    if (spec.key != key) return;
    const V value = FromPython<V>(given, qualified);
    if constexpr (kIsAccessor<std::remove_cvref_t<decltype(field)>>) field.set(value);
    else field = value;
  });
}

// `kwargs` set on `s` by its declared keys' Python names. A keyword that is none of them (nor one of
// `also`, the constructor's own) is a TypeError naming it, the nearest name and every valid one; a
// value of the wrong type an ArgumentTypeError ("Gripper.friction: expected a number, got str"); a
// value outside its declared range a ValueError in the YAML reader's words ("gripper.friction: must
// be a finite number >= 0, got -1"). Keys not given keep the struct's defaults.
template <typename S>
void SetKeywords(S* s, const py::dict& kwargs, const std::string& cls, const std::string& section,
                 const std::vector<std::string>& also = {}) {
  std::vector<std::string> names = also;
  VisitPythonKeys(*s, [&names](const FieldSpec& spec, auto, const auto&) { names.push_back(PythonName(spec.key)); });
  for (const auto& item : kwargs) {  // not a structured binding: clang 14 cannot capture one below
    const py::handle value = item.second;
    const std::string name = py::str(item.first).cast<std::string>();
    bool known = false;
    VisitPythonKeys(*s, [&](const FieldSpec& spec, auto, const auto&) {
      if (PythonName(spec.key) != name || known) return;
      known = true;
      SetDeclared(*s, spec.key, value, cls + "." + name);
    });
    if (known || std::find(also.begin(), also.end(), name) != also.end()) continue;
    const py::list nearest = py::module_::import("difflib").attr("get_close_matches")(name, names, 1, 0.0);
    std::string valid;
    for (const std::string& n : names) valid += (valid.empty() ? "" : ", ") + n;
    PyErr_SetString(PyExc_TypeError, (cls + "(): unknown keyword '" + name + "'; did you mean '" +
                                      nearest[0].cast<std::string>() + "'? The keywords are " + valid)
                                         .c_str());
    throw py::error_already_set();
  }
  if (const FieldError error = CheckDeclaredRanges(*s))
    throw InputError(section + "." + error.field, section + "." + error.field + ": " + error.problem);
}

// help(pushgrasp.Gripper): `summary`, then every declared key as a keyword with its unit, doc,
// default and valid values, from the declarations.
template <typename S>
std::string KeywordHelp(const std::string& summary, const std::string& notes = "") {
  std::string text = summary + "\n\nKeyword arguments, each also an attribute (the scenario file's keys, "
                               "configs/README.md):\n";
  const S defaults{};
  VisitPythonKeys(defaults, [&text](const FieldSpec& spec, auto tag, const auto& field) {
    using V = decltype(tag);
    text += "  " + PythonName(spec.key) + (spec.unit.empty() ? "" : " [" + std::string(spec.unit) + "]") + ": " +
            std::string(spec.doc) + "; default " + py::repr(ToPythonValue(ValueOf(field))).template cast<std::string>();
    if constexpr (std::is_same_v<V, double>)
      if (std::isfinite(spec.min) || std::isfinite(spec.max)) text += "; " + AllowedText<double>(spec);
    if constexpr (std::is_same_v<V, std::optional<Range>>) text += "; (low, high) " + RangeRuleText(spec).substr(8);
    text += "\n";
  });
  return text + notes;
}

// A read-write attribute for every declared key of the struct `project` gives of a C (the class's
// own struct, or Part's mass properties), named by PythonName; set without range checks, as every
// call checks the scenario again.
template <typename C, typename Project>
void DeclaredFields(py::class_<C>& cls, Project project) {
  using S = std::remove_cvref_t<decltype(project(std::declval<C&>()))>;
  const S probe{};
  VisitPythonKeys(probe, [&](const FieldSpec& spec, auto, const auto&) {
    const std::string key(spec.key), name = PythonName(key),
        qualified = cls.attr("__name__").template cast<std::string>() + "." + name;
    cls.def_property(
        name.c_str(), [key, project](C& o) { return GetDeclared(project(o), key); },
        [key, qualified, project](C& o, const py::object& given) { SetDeclared(project(o), key, given, qualified); });
  });
}
template <typename C>
void DeclaredFields(py::class_<C>& cls) {
  DeclaredFields(cls, [](C& o) -> C& { return o; });
}

// "Gripper(jaw_length=60.0, ...)": every declared key with its value, as a constructor call.
template <typename S>
std::string Repr(const S& s) {
  std::string text;
  VisitPythonKeys(s, [&text](const FieldSpec& spec, auto, const auto& field) {
    text += (text.empty() ? "" : ", ") + PythonName(spec.key) + "=" + py::repr(ToPythonValue(ValueOf(field))).template cast<std::string>();
  });
  return py::type::of<S>().attr("__name__").template cast<std::string>() + "(" + text + ")";
}

// ---- The commands ----
// Each takes its scenario by value: the worker reads a copy that no Python thread can change meanwhile.

PoseError ToPoseError(const std::vector<double>& e) {
  if (e.size() != 3 || !std::isfinite(e[0]) || !std::isfinite(e[1]) || !std::isfinite(e[2]))
    throw InputError("pose_error: expected three finite numbers (dx, dy, dtheta_deg), e.g. (0, 5, -10)");
  return {e[0], e[1], e[2] * kDegree};
}

// With simulation.collision_tolerance the result says what the jaws touched, as the CLI's JSON does.
nlohmann::ordered_json WithCollisionOutline(nlohmann::ordered_json json, const Scenario& scenario,
                                            const SimulationOptions& simulation) {
  if (simulation.collision_tolerance > 0) AddCollisionOutline(Scene(scenario.part, scenario.gripper, simulation), &json);
  return json;
}

// Every result carries its record (pushgrasp/records/record.h) as the CLI's JSON does; a call has no
// command line (argv is empty), `command` names the function.
nlohmann::ordered_json WithRecord(nlohmann::ordered_json json, const char* command, const Scenario& scenario,
                                  std::uint64_t seed, const SimulationOptions& simulation,
                                  std::vector<std::pair<std::string, std::string>> inputs = {}) {
  json["record"] = RecordJson({kPythonTool, PUSHGRASP_VERSION, command, {}, std::move(inputs)}, scenario, seed, simulation);
  return json;
}

py::dict Simulate(Scenario scenario, const std::vector<double>& pose_error) {
  CheckScenario(scenario);
  const PoseError error = ToPoseError(pose_error);
  SimulationResult result;
  {
    py::gil_scoped_release release;  // one push-grasp: milliseconds, no cancelling needed
    const Scene scene(scenario.part, scenario.gripper, scenario.simulation);
    Simulator simulator(scene);
    simulator.Run(scenario.grasp, error, &result);
  }
  return ToPython(WithRecord(WithCollisionOutline(SimulationJson(result), scenario, scenario.simulation), "simulate",
                             scenario, scenario.evaluation.seed, scenario.simulation));
}

std::int64_t SamplesOr(const std::optional<std::int64_t>& samples, std::int64_t fallback, const char* field) {
  const std::int64_t n = samples.value_or(fallback);
  if (n < 1 || n > kMaxSamples)
    throw InputError(std::string(field) + " " + std::to_string(n) + ": must be an integer from 1 to " +
                     std::to_string(kMaxSamples));
  return n;
}

QualityOptions MakeQualityOptions(const Scenario& scenario, const std::optional<std::int64_t>& samples,
                                  const std::optional<std::uint64_t>& seed, const std::string& estimator,
                                  const std::string& sampler) {
  QualityOptions options;
  options.samples = SamplesOr(samples, scenario.evaluation.samples, "samples");
  options.seed = seed.value_or(scenario.evaluation.seed);
  const auto e = EstimatorFromString(estimator);
  if (!e) throw InputError("estimator " + estimator + ": must be mean or pdf_weighted");
  options.estimator = *e;
  const auto s = SamplerFromString(sampler);
  if (!s) throw InputError("sampler " + sampler + ": must be random or sobol");
  options.sampler = *s;
  return options;
}

SimulationOptions WithAccuracy(const Scenario& scenario, const std::optional<std::string>& accuracy,
                               const std::optional<std::string>& engine) {
  SimulationOptions options = scenario.simulation;
  if (engine) {
    const std::optional<Engine> e = EngineFromString(*engine);
    if (!e) throw InputError("engine " + *engine + ": must be box2d or events");
    options.engine = *e;
  }
  if (!accuracy) return options;
  for (Accuracy a : {Accuracy::kDefault, Accuracy::kReference})
    if (ToString(a) == *accuracy) {
      options.accuracy = a;
      return options;
    }
  throw InputError("accuracy " + *accuracy + ": must be default or reference");
}

// `evaluate`: the JSON, plus every sample as arrays when `keep_samples`.
py::dict Evaluate(Scenario scenario, std::optional<std::int64_t> samples, std::optional<std::uint64_t> seed,
                  int threads, const std::string& estimator, const std::string& sampler,
                  std::optional<std::string> accuracy, std::optional<std::string> engine,
                  std::optional<double> robustness_factor, bool keep_samples,
                  const py::object& progress) {
  CheckScenario(scenario);
  QualityOptions options = MakeQualityOptions(scenario, samples, seed, estimator, sampler);
  options.measures = true;
  const SimulationOptions simulation = WithAccuracy(scenario, accuracy, engine);
  if (robustness_factor && !(*robustness_factor >= 1 && *robustness_factor <= 100))
    throw InputError("robustness_factor: must be from 1 to 100, got " + std::to_string(*robustness_factor));
  // Per sample, filled by the sink (one thread at a time, in index order).
  std::vector<double> errors, weights;
  std::vector<std::string> outcomes;
  std::vector<MeasureValues> measures;
  if (keep_samples) {
    CheckKeptSamples(options.samples);
    const auto n = static_cast<std::size_t>(options.samples);
    errors.reserve(3 * n), weights.reserve(n), outcomes.reserve(n), measures.reserve(n);
    options.sample_sink = [&](const SampleRecord& r) {
      errors.insert(errors.end(), {r.sample.error.dx, r.sample.error.dy, r.sample.dtheta_deg});
      weights.push_back(r.sample.weight);
      outcomes.emplace_back(ToString(r.outcome));
      measures.push_back(r.measures);
    };
  }
  const auto [result, robust] = RunCancellable(progress, threads, [&](const ExecutionContext& context) {
    const Scene scene(scenario.part, scenario.gripper, simulation);
    const QualityResult main = EvaluateQuality(scene, scenario.grasp, scenario.uncertainty, options, context);
    QualityResult wider;
    if (robustness_factor) {  // the same pose errors scaled, as `evaluate --robustness-factor`
      QualityOptions o = options;
      o.sample_sink = nullptr;
      o.measures = false;
      wider = EvaluateQuality(scene, scenario.grasp, ScaledUncertainty(scenario.uncertainty, *robustness_factor), o,
                              context);
    }
    return std::pair{main, wider};
  });
  nlohmann::ordered_json json = EvaluationJson(result, options, simulation, scenario.uncertainty);
  if (robustness_factor) json["robustness"] = RobustnessJson(*robustness_factor, robust);
  Scenario as_run = scenario;  // the record's scenario is the one that ran, as the CLI's
  as_run.evaluation.samples = options.samples;
  as_run.evaluation.seed = options.seed;
  as_run.simulation = simulation;
  json = WithRecord(WithCollisionOutline(std::move(json), scenario, simulation), "evaluate", as_run, options.seed,
                    simulation);
  py::dict out;
  out["json"] = ToPython(json);
  if (keep_samples) {
    const auto n = static_cast<py::ssize_t>(weights.size());
    py::array_t<double> pose({n, py::ssize_t{3}});
    std::copy(errors.begin(), errors.end(), pose.mutable_data());
    out["pose_errors"] = pose;
    out["weights"] = py::array_t<double>(n, weights.data());
    out["sample_outcomes"] = py::module_::import("numpy").attr("array")(py::cast(outcomes));
    py::dict per_measure;
    for (Measure m : kAllMeasures) {
      py::array_t<double> values(n);
      double* data = values.mutable_data();
      for (py::ssize_t i = 0; i < n; ++i) data[i] = measures[i][static_cast<int>(m)];
      per_measure[py::str(std::string(ToString(m)))] = values;
    }
    out["sample_measures"] = per_measure;
  }
  return out;
}

CandidateOptions MakeCandidateOptions(const Scenario& scenario, std::optional<double> angle_step_deg,
                                      std::optional<int> offsets, std::optional<double> clearance) {
  CandidateOptions options = scenario.candidates;
  if (angle_step_deg) options.angle_step_deg = *angle_step_deg;
  if (offsets) options.offsets = *offsets;
  if (clearance) options.clearance = *clearance;
  if (const FieldError e = options.Validate().In("candidates")) throw InputError(e);
  return options;
}

py::dict Candidates(Scenario scenario, std::optional<double> angle_step_deg, std::optional<int> offsets,
                    std::optional<double> clearance) {
  CheckScenario(scenario);
  const CandidateOptions options = MakeCandidateOptions(scenario, angle_step_deg, offsets, clearance);
  CandidateSet set;
  {
    py::gil_scoped_release release;
    set = GenerateCandidates(scenario.part, scenario.gripper, options);
  }
  Scenario as_run = scenario;  // the record's scenario is the one that ran, as the CLI's
  as_run.candidates = options;
  return ToPython(WithRecord(CandidatesJson(scenario, options, set), "candidates", as_run, scenario.evaluation.seed,
                             scenario.simulation));
}

// The candidates of a call: None generates them from the scenario, a str is a CSV file, else a list of
// dicts with id, center, angle_deg, opening (as `candidates()["candidates"]` gives them).
std::pair<std::vector<Candidate>, std::string> ChooseCandidates(const Scenario& scenario, const py::object& given) {
  std::vector<Candidate> candidates;
  std::string source;
  if (given.is_none()) {
    candidates = GenerateCandidates(scenario.part, scenario.gripper, scenario.candidates).candidates;
    source = "the config's candidates settings";
  } else if (py::isinstance<py::str>(given)) {
    source = given.cast<std::string>();
    candidates = ReadCandidatesCsv(source, scenario.gripper.max_opening);
  } else {
    source = "a list";
    for (const py::handle& item : given) {
      const std::string field = "candidates[" + std::to_string(candidates.size()) + "]";
      Candidate c;
      try {
        const py::dict d = item.cast<py::dict>();
        c.id = d["id"].cast<std::string>();
        const auto center = d["center"].cast<std::vector<double>>();
        if (center.size() != 2) throw InputError(field + ".center: must be [x, y]");
        c.center = Vec2(center[0], center[1]);
        c.angle_deg = d["angle_deg"].cast<double>();
        c.opening = d["opening"].cast<double>();
      } catch (const py::error_already_set&) {
        throw InputError(field + ": must be a dict with id, center [x, y], angle_deg, opening");
      } catch (const py::cast_error&) {
        throw InputError(field + ": must be a dict with id, center [x, y], angle_deg, opening");
      }
      if (!std::isfinite(c.center.x()) || !std::isfinite(c.center.y()) || !std::isfinite(c.angle_deg) ||
          !(c.opening > 0 && c.opening <= scenario.gripper.max_opening))
        throw InputError(field + ": center and angle_deg must be finite and opening in (0, gripper.max_opening]");
      candidates.push_back(c);
    }
  }
  if (candidates.empty()) throw InputError("candidates: none to rank (" + source + ")");
  return {candidates, source};
}

py::dict RankPy(Scenario scenario, const py::object& given, std::optional<std::string> policy,
                std::optional<std::int64_t> budget, std::optional<std::uint64_t> seed, int threads,
                const py::object& progress) {
  CheckScenario(scenario);
  const auto found = ChooseCandidates(scenario, given);  // named, not bound: lambdas below capture them
  const std::vector<Candidate>& candidates = found.first;
  PlannerOptions options = scenario.planner;
  options.seed = seed.value_or(scenario.evaluation.seed);
  if (policy) {
    const auto p = PolicyFromString(*policy);
    if (!p) throw InputError("policy " + *policy + ": must be one of " + PolicyNames());
    options.policy = *p;
  }
  if (budget) options.budget = *budget;
  if (const FieldError e = options.Validate(static_cast<int>(candidates.size())).In("planner")) throw InputError(e);
  // The tie rule of plan, as `rank` applies it (docs/rank.md).
  PlanOptions tie = scenario.plan;
  tie.seed = options.seed;
  const auto [summary, choice] = RunCancellable(progress, threads, [&](const ExecutionContext& context) {
    std::vector<Grasp> grasps;
    for (const Candidate& c : candidates) grasps.push_back(c.ToGrasp());
    const Scene scene(scenario.part, scenario.gripper, scenario.simulation);
    const SimulatorArms arms(scene, grasps, scenario.uncertainty, Sampler::kRandom, options.seed);
    RankSummary ranked = Rank(arms, options, context);
    RankChoice chosen = ChooseFromRanking(scene, scenario.uncertainty, candidates, ranked, tie, context);
    return std::pair{std::move(ranked), std::move(chosen)};
  });
  Scenario as_run = scenario;  // the record's scenario is the one that ran, as the CLI's
  as_run.planner = options;
  as_run.evaluation.seed = options.seed;
  return ToPython(WithRecord(
      WithCollisionOutline(RankJson(summary, options, candidates, choice, tie, scenario.simulation), scenario, scenario.simulation),
      "rank", as_run, options.seed, scenario.simulation));
}

py::dict PlanPy(Scenario scenario, const py::object& given, std::optional<std::int64_t> budget,
                std::optional<double> time_limit, std::optional<std::uint64_t> seed, int threads,
                const py::object& progress) {
  CheckScenario(scenario);
  const auto found = ChooseCandidates(scenario, given);  // named, not bound: lambdas below capture them
  const std::vector<Candidate>& candidates = found.first;
  const std::string& source = found.second;
  PlanOptions options = scenario.plan;
  options.rank = scenario.planner;
  options.refine = scenario.refine;
  options.seed = seed.value_or(scenario.evaluation.seed);
  if (budget) options.rank.budget = *budget;
  if (time_limit) options.time_limit = *time_limit;
  if (const FieldError e = options.Validate(static_cast<int>(candidates.size())).In("plan")) throw InputError(e);
  const PlanResult result = RunCancellable(progress, threads, [&](const ExecutionContext& context) {
    const Scene scene(scenario.part, scenario.gripper, scenario.simulation);
    return Plan(scene, scenario.uncertainty, candidates, options, context);
  });
  Scenario as_run = scenario;  // the record's scenario is the one that ran, as the CLI's
  as_run.planner.budget = options.rank.budget;
  as_run.plan.time_limit = options.time_limit;
  as_run.evaluation.seed = options.seed;
  return ToPython(WithRecord(WithCollisionOutline(PlanJson(scenario, options, result, static_cast<int>(candidates.size()),
                                                           source, "python: pushgrasp.plan", PUSHGRASP_VERSION),
                                                  scenario, scenario.simulation),
                             "plan", as_run, options.seed, scenario.simulation));
}

// A sweep axis: None (the default), a list of numbers, or "a:b:n" as the CLI's flag takes it.
std::vector<double> GridAxis(const py::object& given, const std::string& field, std::vector<double> fallback) {
  if (given.is_none()) return fallback;
  if (py::isinstance<py::str>(given)) return ParseGrid(field, given.cast<std::string>());
  std::vector<double> values;
  try {
    values = given.cast<std::vector<double>>();
  } catch (const py::cast_error&) {
    throw InputError(field + ": must be a list of numbers or \"a:b:n\"");
  }
  if (values.empty() || values.size() > static_cast<std::size_t>(kMaxGridValues))
    throw InputError(field + ": must have 1 to " + std::to_string(kMaxGridValues) + " values");
  for (double v : values)
    if (!std::isfinite(v) || v < 0) throw InputError(field + ": every value must be a finite number >= 0");
  return values;
}

py::dict SweepPy(Scenario scenario, const py::object& positions_given, const py::object& orientations_given,
                 const py::object& along_given, const std::vector<double>& targets, std::optional<std::int64_t> samples,
                 std::optional<std::uint64_t> seed, int threads, const std::string& estimator, const std::string& sampler,
                 std::optional<std::string> accuracy, std::optional<std::string> engine, const py::object& progress) {
  CheckScenario(scenario);
  const double d = scenario.part.diameter;
  const std::vector<double> positions =
      GridAxis(positions_given, "positions", Linspace(kPaperPositionLow * d, kPaperPositionHigh * d, kPaperSteps));
  const std::vector<double> orientations =
      GridAxis(orientations_given, "orientations_deg", Linspace(kPaperOrientationLow, kPaperOrientationHigh, kPaperSteps));
  if (!along_given.is_none() && scenario.uncertainty.isotropic)
    throw InputError("along_axis: the scenario's uncertainty is isotropic (the along-axis std is the position std)");
  const std::vector<double> along = GridAxis(along_given, "along_axis", {scenario.uncertainty.along_axis_std});
  for (double t : targets)
    if (!(t > 0 && t < 1)) throw InputError("targets: every target must be in (0, 1), got " + std::to_string(t));
  QualityOptions options = MakeQualityOptions(scenario, samples.value_or(100), seed, estimator, sampler);
  const SimulationOptions simulation = WithAccuracy(scenario, accuracy, engine);
  // Position-major, along-axis fastest, as sweep.csv.
  std::vector<Uncertainty> uncertainties;
  for (double p : positions)
    for (double o : orientations)
      for (double x : along) uncertainties.push_back({p, o * kDegree, x, scenario.uncertainty.isotropic});
  const QualityGridResult grid = RunCancellable(progress, threads, [&](const ExecutionContext& context) {
    const Scene scene(scenario.part, scenario.gripper, simulation);
    return EvaluateQualityGrid(scene, scenario.grasp, uncertainties, options, context);
  });
  std::vector<SweepCell> cells;
  const std::size_t m = orientations.size(), a = along.size();
  for (std::size_t k = 0; k < grid.cells.size(); ++k)
    cells.push_back({positions[k / (m * a)], orientations[(k / a) % m], uncertainties[k].AlongAxisStd(), grid.cells[k],
                     uncertainties[k]});
  Scenario as_run = scenario;  // the record's scenario is the one that ran, as the CLI's
  if (samples) as_run.evaluation.samples = options.samples;
  as_run.evaluation.seed = options.seed;
  as_run.simulation = simulation;
  return ToPython(WithRecord(
      WithCollisionOutline(SweepJson(scenario, options, simulation, positions, orientations, along, targets, cells, grid),
                           scenario, simulation),
      "sweep", as_run, options.seed, simulation));
}

// `tradeoff`: the best grasp re-planned per accuracy level (a grid, or the named sensors of a file),
// the fixed grasp beside it and the inverse queries: tradeoff.json.
py::dict TradeoffPy(Scenario scenario, const py::object& positions_given, const py::object& orientations_given,
                    const std::optional<std::string>& sensors_file, const std::vector<double>& targets,
                    const std::string& target_axis, const std::optional<std::string>& grasp, const py::object& given,
                    bool refine, std::optional<std::int64_t> budget, std::optional<std::int64_t> validation_samples,
                    std::optional<std::uint64_t> seed, int threads, const py::object& progress) {
  CheckScenario(scenario);
  if (sensors_file && !(positions_given.is_none() && orientations_given.is_none()))
    throw InputError("sensors: give either a sensors file or a grid (positions, orientations_deg), not both");
  const auto axis = ScaleAxisFromString(target_axis);
  if (!axis) throw InputError("target_axis " + target_axis + ": must be ray, position or orientation");
  for (double t : targets)
    if (!(t > 0 && t < 1)) throw InputError("targets: every target must be in (0, 1), got " + std::to_string(t));
  const double d = scenario.part.diameter;
  const std::vector<double> positions =
      GridAxis(positions_given, "positions", Linspace(kPaperPositionLow * d, kPaperPositionHigh * d, kPaperSteps));
  const std::vector<double> orientations =
      GridAxis(orientations_given, "orientations_deg", Linspace(kPaperOrientationLow, kPaperOrientationHigh, kPaperSteps));
  const SensorsFile sensors = sensors_file ? LoadSensors(*sensors_file) : SensorsFile{};
  const auto found = ChooseCandidates(scenario, given);  // named, not bound: lambdas below capture them
  const std::vector<Candidate>& candidates = found.first;
  const std::string& source = found.second;
  TradeoffOptions options;
  options.rank = scenario.planner;
  options.rank.budget = budget.value_or(kTradeoffBudget);
  options.refine = scenario.refine;
  options.refine_enabled = refine;
  if (validation_samples) options.validation_samples = *validation_samples;
  options.seed = seed.value_or(scenario.evaluation.seed);
  // Its messages name the argument (validation_samples) or the scenario's key (planner.*, refine.*).
  if (const FieldError e = options.Validate(static_cast<int>(candidates.size()))) {
    if (e.key() == "planner.budget") throw InputError("budget " + std::to_string(options.rank.budget) + ": " + e.message());
    throw InputError(e);
  }
  const std::optional<Candidate> fixed =
      grasp ? std::optional(FixedGrasp("grasp", *grasp, scenario, candidates)) : std::nullopt;
  if (!targets.empty()) RequireScalable("target_axis", scenario, *axis);
  TradeoffSetup setup{static_cast<int>(candidates.size()), source, sensors_file.value_or(""), {}, {},
                      sensors.pick_time_s, sensors.retry_time_s, fixed.has_value(), *axis,
                      options.rank.epsilon, options.rank.delta, options.rank.budget};
  if (setup.Grid()) setup.positions = positions, setup.orientations_deg = orientations;
  const std::vector<AccuracyLevel> levels = setup.Grid() ? GridLevels(scenario.uncertainty, positions, orientations)
                                                         : SensorLevels(scenario.uncertainty, sensors);
  const TradeoffResult result = RunCancellable(progress, threads, [&](const ExecutionContext& context) {
    const Scene scene(scenario.part, scenario.gripper, scenario.simulation);
    return RunTradeoff(scene, levels, candidates, fixed, options, context,
                       TargetQueries{targets, *axis, scenario.uncertainty});
  });
  Scenario as_run = scenario;  // the record's scenario is the one that ran, as the CLI's
  if (budget) as_run.planner.budget = *budget;
  as_run.evaluation.seed = options.seed;
  return ToPython(WithRecord(
      WithCollisionOutline(TradeoffJson(scenario, options, setup, result), scenario, scenario.simulation),
      "tradeoff", as_run, options.seed, scenario.simulation, {{"sensors", setup.sensors}}));
}

// `render`: the push-grasp picture (as `pushgrasp render` draws it) to `path`; the files written.
// `samples` > 0 draws samples 0..K-1 of the scenario's seed (successes first), else one push-grasp at
// `pose_error`; `animate` draws that one frame by frame.
std::vector<std::string> RenderPy(Scenario scenario, const std::string& path,
                                  const std::optional<std::vector<double>>& pose_error, int samples, bool animate) {
  CheckScenario(scenario);
  RequireImageFormat("path", path);
  RefuseInputAsOutput("path", path, scenario);
  if (samples > 0 && (pose_error || animate))
    throw InputError("samples: give samples or pose_error/animate, not both (samples draws the pose errors)");
  const PushGraspRunsRequest request{samples, scenario.evaluation.seed,
                                     pose_error ? ToPoseError(*pose_error) : PoseError{},
                                     pose_error ? "pose error" : "nominal pose", animate};
  if (const std::string e = request.Validate(); !e.empty()) throw InputError(e);
  py::gil_scoped_release release;  // at most kMaxPictureSamples push-grasps
  const Scene scene(scenario.part, scenario.gripper, scenario.simulation);
  const PushGraspPicture picture =
      RenderPicture(scenario.units, scenario.part, scenario.gripper, scenario.grasp, scenario.uncertainty, request,
                    SimulatePushGraspRuns(scene, scenario.grasp, scenario.uncertainty, request));
  if (animate) return WritePushGraspAnimation(picture, path);
  WritePushGraspPicture(picture, path);
  return {path};
}

}  // namespace
}  // namespace pushgrasp

PYBIND11_MODULE(_pushgrasp, m) {
  using namespace pushgrasp;
  m.doc() = "pushgrasp's compiled core; use the `pushgrasp` package (docs/python.md).";
  m.attr("__version__") = PUSHGRASP_VERSION;
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const Cancelled& e) {
      PyErr_SetString(PyExc_KeyboardInterrupt, e.what());
    }
  });

  // Each class's keywords, attributes, help and repr come from its struct's key declarations
  // (VisitConfigKeys): a key declared there is a keyword here by itself.
  py::class_<Gripper> gripper(
      m, "Gripper",
      KeywordHelp<Gripper>("A parallel-jaw gripper; lengths in the scenario's unit. Gripper(**keywords), keywords only.",
                           "tip_radius=None or not given: a tenth of jaw_thickness, as a scenario file's default.\n")
          .c_str());
  gripper.def(py::init([](const py::kwargs& kwargs) {
    py::dict given(kwargs);
    if (given.contains("tip_radius") && given["tip_radius"].is_none()) PyDict_DelItemString(given.ptr(), "tip_radius");
    Gripper g;
    g.tip_radius = DefaultTipRadius(kwargs.contains("jaw_thickness") ? Argument<double>(kwargs["jaw_thickness"], "Gripper.jaw_thickness")
                                                                     : g.jaw_thickness);
    SetKeywords(&g, given, "Gripper", "gripper");
    return g;
  }));
  DeclaredFields(gripper);
  gripper.def("__repr__", &Repr<Gripper>);

  py::class_<Grasp> grasp(
      m, "Grasp",
      KeywordHelp<Grasp>("A pre-grasp pose in the part frame. Grasp(center=(x, y), opening=..., angle_deg=0), keywords only.")
          .c_str());
  grasp.def(py::init([](const py::kwargs& kwargs) {
    for (const char* required : {"center", "opening"})
      if (!kwargs.contains(required)) {
        PyErr_SetString(PyExc_TypeError, (std::string("Grasp(): missing keyword '") + required + "'").c_str());
        throw py::error_already_set();
      }
    Grasp g;
    SetKeywords(&g, kwargs, "Grasp", "grasp");
    return g;
  }));
  DeclaredFields(grasp);
  grasp.def("__repr__", &Repr<Grasp>);

  py::class_<Uncertainty> uncertainty(
      m, "Uncertainty",
      KeywordHelp<Uncertainty>("The pose uncertainty and what else varies per sample (docs/uncertainty.md). "
                               "Uncertainty(**keywords), keywords only.")
          .c_str());
  uncertainty.def(py::init([](const py::kwargs& kwargs) {
    Uncertainty u;
    SetKeywords(&u, kwargs, "Uncertainty", "uncertainty");
    return u;
  }));
  DeclaredFields(uncertainty);
  uncertainty.def("__repr__", &Repr<Uncertainty>);

  py::class_<Part> part(
      m, "Part",
      KeywordHelp<MassProperties>("A flat polygonal part, validated (simple, non-zero area); vertices in the scenario's unit. "
                                  "Part(vertices, name='part', holes=None, **mass keywords): vertices an (n, 2) array or a "
                                  "list of [x, y]; holes a list of such polygons inside it.")
          .c_str());
  part.def(py::init([](const py::object& vertices, const std::string& name, const py::object& holes, const py::kwargs& kwargs) {
             Part p = MakePythonPart(vertices, name, holes);
             SetKeywords(&p.mass_properties, kwargs, "Part", "part", {"name", "holes"});
             return p;
           }),
           py::arg("vertices"), py::kw_only(), py::arg("name") = "part", py::arg("holes") = py::none())
      .def_readonly("name", &Part::name)
      .def_property_readonly("vertices",
                             [](const Part& p) {
                               py::array_t<double> a({static_cast<py::ssize_t>(p.outline.size()), py::ssize_t{2}});
                               auto v = a.mutable_unchecked<2>();
                               for (std::size_t i = 0; i < p.outline.size(); ++i) v(i, 0) = p.outline[i].x(), v(i, 1) = p.outline[i].y();
                               return a;
                             })
      .def_property_readonly("centroid", [](const Part& p) { return std::pair{p.centroid.x(), p.centroid.y()}; })
      .def_readonly("area", &Part::area)
      .def_readonly("mean_radius", &Part::mean_radius)
      .def_readonly("diameter", &Part::diameter);
  DeclaredFields(part, [](Part& p) -> MassProperties& { return p.mass_properties; });  // thickness, density, mass

  py::class_<Scenario> scenario(m, "Scenario", "A part, a gripper, a grasp and the pose uncertainty (a scenario file's content).");
  scenario
      .def(py::init([](const py::object& part, const py::object& grasp, const py::object& gripper, const py::object& uncertainty,
                       const py::object& units, const py::object& samples, const py::object& seed) {
             Scenario s;
             s.path = "(python)";
             s.part = Argument<Part>(part, "Scenario.part"), s.grasp = Argument<Grasp>(grasp, "Scenario.grasp");
             s.gripper = Argument<Gripper>(gripper, "Scenario.gripper");
             s.uncertainty = Argument<Uncertainty>(uncertainty, "Scenario.uncertainty");
             s.units = Argument<std::string>(units, "Scenario.units");
             s.evaluation.samples = Argument<std::int64_t>(samples, "Scenario.samples");
             s.evaluation.seed = Argument<std::uint64_t>(seed, "Scenario.seed");
             CheckScenario(s);
             return s;
           }),
           py::kw_only(), py::arg("part"), py::arg("grasp"), py::arg("gripper") = Gripper{},
           py::arg("uncertainty") = Uncertainty{}, py::arg("units") = "mm", py::arg("samples") = 100,
           py::arg("seed") = 1)
      .def_readonly("path", &Scenario::path)
      .def_property(
          "samples", [](const Scenario& s) { return s.evaluation.samples; },
          [](Scenario& s, const py::object& n) { s.evaluation.samples = Argument<std::int64_t>(n, "Scenario.samples"); })
      .def_property(
          "seed", [](const Scenario& s) { return s.evaluation.seed; },
          [](Scenario& s, const py::object& n) { s.evaluation.seed = Argument<std::uint64_t>(n, "Scenario.seed"); })
      .def_readonly("notes", &Scenario::notes);
  Field(scenario, "units", &Scenario::units);
  Field(scenario, "part", &Scenario::part);
  Field(scenario, "gripper", &Scenario::gripper);
  Field(scenario, "grasp", &Scenario::grasp);
  Field(scenario, "uncertainty", &Scenario::uncertainty);

  m.def("load_scenario", &LoadScenarioPy, py::arg("path"), py::arg("overrides") = py::none());
  m.def("check_scenario", &CheckScenario, py::arg("scenario"));
  m.def("simulate", &Simulate, py::arg("scenario"), py::arg("pose_error"));
  m.def("evaluate", &Evaluate, py::arg("scenario"), py::arg("samples"), py::arg("seed"), py::arg("threads"),
        py::arg("estimator"), py::arg("sampler"), py::arg("accuracy"), py::arg("engine"), py::arg("robustness_factor"),
        py::arg("keep_samples"), py::arg("progress"));
  m.def("candidates", &Candidates, py::arg("scenario"), py::arg("angle_step_deg"), py::arg("offsets"),
        py::arg("clearance"));
  m.def("rank", &RankPy, py::arg("scenario"), py::arg("candidates"), py::arg("policy"), py::arg("budget"),
        py::arg("seed"), py::arg("threads"), py::arg("progress"));
  m.def("sweep", &SweepPy, py::arg("scenario"), py::arg("positions"), py::arg("orientations_deg"),
        py::arg("along_axis"), py::arg("targets"), py::arg("samples"), py::arg("seed"), py::arg("threads"),
        py::arg("estimator"), py::arg("sampler"), py::arg("accuracy"), py::arg("engine"), py::arg("progress"));
  m.def("render", &RenderPy, py::arg("scenario"), py::arg("path"), py::arg("pose_error"), py::arg("samples"),
        py::arg("animate"));
  m.def("tradeoff", &TradeoffPy, py::arg("scenario"), py::arg("positions"), py::arg("orientations_deg"),
        py::arg("sensors"), py::arg("targets"), py::arg("target_axis"), py::arg("grasp"), py::arg("candidates"),
        py::arg("refine"), py::arg("budget"), py::arg("validation_samples"), py::arg("seed"), py::arg("threads"),
        py::arg("progress"));
  m.def("plan", &PlanPy, py::arg("scenario"), py::arg("candidates"), py::arg("budget"), py::arg("time_limit"),
        py::arg("seed"), py::arg("threads"), py::arg("progress"));
}
