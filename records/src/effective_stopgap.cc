// STOPGAP until the "keys" branch lands: EffectiveJson(const Scenario&) and ScenarioFromRecord, which
// that branch defines from the key declarations (records/src/results_json.cc, scenario/src/config.cc).
// Delete this file (and its line in records/CMakeLists.txt) when merging "keys". It writes only keys
// the YAML reader knows, and reads a record back through LoadScenario from a temporary file.
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <optional>
#include <type_traits>

#include "pushgrasp/evaluator/error.h"
#include "pushgrasp/records/results_json.h"

namespace pushgrasp {
namespace {

constexpr double kDegree = std::numbers::pi / 180;

nlohmann::ordered_json Points(const Polygon& polygon) {
  nlohmann::ordered_json points = nlohmann::ordered_json::array();
  for (const Vec2& v : polygon) points.push_back({v.x(), v.y()});
  return points;
}

template <typename T>
nlohmann::ordered_json Value(const T& v) {
  if constexpr (std::is_enum_v<T>) return std::string(ToString(v));
  else if constexpr (std::is_same_v<T, Range>) return {v.low, v.high};
  else return v;
}
template <typename T>
nlohmann::ordered_json Value(const std::optional<T>& v) {
  return v ? Value(*v) : nlohmann::ordered_json();
}

template <typename Options>
nlohmann::ordered_json Section(const Options& o) {
  nlohmann::ordered_json json = nlohmann::ordered_json::object();
  VisitConfigKeys(o, [&json](const char* key, const auto& field) {
    if (const nlohmann::ordered_json value = Value(field); !value.is_null()) json[key] = value;
  });
  return json;
}

}  // namespace

nlohmann::ordered_json EffectiveJson(const Scenario& sc) {
  nlohmann::ordered_json part = {{"name", sc.part.name}, {"vertices", Points(sc.part.outline)}};
  if (!sc.part.holes.empty()) {
    part["holes"] = nlohmann::ordered_json::array();
    for (const Polygon& hole : sc.part.holes) part["holes"].push_back(Points(hole));
  }
  const Gripper& g = sc.gripper;
  const Uncertainty& u = sc.uncertainty;
  nlohmann::ordered_json uncertainty = {{"position_std", u.position_std},
                                        {"orientation_std_deg", u.orientation_std / kDegree},
                                        {"isotropic", u.isotropic}};
  if (!u.isotropic) uncertainty["along_axis_std"] = u.along_axis_std;
  if (u.friction_uniform) uncertainty["friction"] = {{"range", {u.friction_low, u.friction_high}}};
  if (u.friction_std > 0) uncertainty["friction"] = {{"std", u.friction_std}};
  if (u.shape_std > 0) uncertainty["shape_tolerance"] = {{"std", u.shape_std}};
  if (u.shape_bound > 0) uncertainty["shape_tolerance"] = {{"bound", u.shape_bound}};
  if (u.com_offset_std > 0) uncertainty["com_offset"] = {{"std", u.com_offset_std}};
  const SimulationOptions& s = sc.simulation;
  nlohmann::ordered_json json = {
      {"units", sc.units},
      {"accept_unusual_sizes", sc.accept_unusual_sizes},
      {"part", part},
      {"gripper", {{"jaw_length", g.jaw_length}, {"jaw_thickness", g.jaw_thickness}, {"max_opening", g.max_opening},
                   {"friction", g.friction}, {"tip_radius", g.tip_radius}}}};
  if (sc.grasp_given)
    json["grasp"] = {{"center", {sc.grasp.center.x(), sc.grasp.center.y()}}, {"angle_deg", sc.grasp.angle / kDegree},
                     {"opening", sc.grasp.opening}};
  json["uncertainty"] = uncertainty;
  json["evaluation"] = {{"samples", sc.evaluation.samples}, {"seed", sc.evaluation.seed}};
  json["simulation"] = {{"accuracy", std::string(ToString(s.accuracy))}, {"engine", std::string(ToString(s.engine))},
                        {"step_scale", s.step_scale}, {"max_steps", s.max_steps}, {"settle_travel", s.settle_travel},
                        {"settle_slide", s.settle_slide}, {"settle_rotation_deg", s.settle_rotation_deg},
                        {"stall_travel", s.stall_travel}, {"stall_fraction", s.stall_fraction},
                        {"stick_margin", s.stick_margin}, {"window_scale", s.window_scale},
                        {"friction_tolerance", s.friction_tolerance}, {"collision_tolerance", s.collision_tolerance}};
  json["candidates"] = Section(sc.candidates);
  nlohmann::ordered_json planner = Section(sc.planner);
  planner["recommend"] = sc.planner.recommend_lower_bound ? "lower_bound" : "mean";
  json["planner"] = planner;
  json["refine"] = Section(sc.refine);
  json["plan"] = Section(sc.plan);
  return json;
}

Scenario ScenarioFromRecord(const std::string& text, const std::string& where) {
  nlohmann::json json;
  try {
    json = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception&) {
    throw InputError(where + ": not JSON");
  }
  if (!json.is_object()) throw InputError(where + ": expected a map of the scenario's keys");
  json.erase("seed");  // the derived keys EffectiveJson(scenario, plan options) adds
  if (json.contains("part") && json["part"].is_object())
    for (const char* derived : {"outline", "centroid", "mean_radius", "diameter"}) json["part"].erase(derived);
  if (json.contains("refine") && json["refine"].is_object()) json["refine"].erase("enabled");
  char path[] = "/tmp/pushgrasp_record_XXXXXX";
  const int fd = mkstemp(path);
  if (fd < 0) throw InputError(where + ": cannot create a temporary file to read the record");
  close(fd);
  std::ofstream(path) << json.dump();
  Scenario scenario;
  try {
    ScenarioRequest request;
    request.grasp_required = false;
    scenario = LoadScenario(path, {}, request);
  } catch (const InputError& e) {
    std::filesystem::remove(path);
    std::string message = e.what();
    for (std::size_t at; (at = message.find(path)) != std::string::npos;) message.replace(at, std::string(path).size(), where);
    throw InputError(e.field(), message);
  }
  std::filesystem::remove(path);
  scenario.path = where;
  return scenario;
}

}  // namespace pushgrasp
