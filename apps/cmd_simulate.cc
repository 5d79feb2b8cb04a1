// `pushgrasp simulate`: one push-grasp at the nominal pose plus an optional error, printed as a short
// summary or as one JSON object.
#include <nlohmann/json.hpp>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <numbers>
#include <optional>
#include <string>

#include "cli.h"
#include "pushgrasp/records/results_json.h"
#include "pushgrasp/evaluator/error.h"
#include "pushgrasp/evaluator/sampling.h"
#include "pushgrasp/evaluator/simulator.h"
#include "pushgrasp/evaluator/text.h"
#include "pushgrasp/evaluator/variation.h"

namespace pushgrasp {
namespace {

constexpr double kDegree = std::numbers::pi / 180;

struct SimulateArgs {
  ScenarioArgs scenario;
  std::optional<std::string> pose_error;  // "DX,DY,DTHETA_DEG"; given empty, it is refused
  bool json = false;
  // Beyond the pose, to replay an `evaluate --samples-out` row (docs/uncertainty.md).
  std::optional<double> friction;  // the jaws' μ
  std::string com_offset;          // "X,Y": centre of mass off the area centroid
  std::optional<std::uint64_t> shape_sample;  // redraw this sample's outline from uncertainty.shape_tolerance
  std::optional<std::uint64_t> seed;          // of the shape sample's stream (default: evaluation.seed)
};

// "X,Y", two finite numbers.
Vec2 ParseComOffset(const std::string& text) {
  const std::size_t comma = text.find(',');
  double values[2];
  for (int i = 0; i < 2; ++i) {
    const std::string part = i == 0 ? text.substr(0, comma) : comma == std::string::npos ? "" : text.substr(comma + 1);
    const auto [end, error] = std::from_chars(part.data(), part.data() + part.size(), values[i]);
    if (part.empty() || error != std::errc() || end != part.data() + part.size() || !std::isfinite(values[i]))
      throw InputError("--com-offset " + text + ": expected two finite comma-separated numbers X,Y, e.g. 0.5,-1");
  }
  return {values[0], values[1]};
}

// The run's variation from the flags; nothing if none is given. `part` is the scene's (its pieces
// may be a simplified outline's).
PartVariation VariationFromArgs(const SimulateArgs& args, const Scenario& scenario, const Part& part) {
  PartVariation v;
  if (args.friction) v.friction = *args.friction;
  if (!args.shape_sample && args.com_offset.empty()) return v;
  if (!args.com_offset.empty()) v.com_offset = ParseComOffset(args.com_offset);
  if (args.shape_sample) {
    if (!scenario.uncertainty.VariesShape())
      throw InputError("--shape-sample: " + scenario.path + " sets no uncertainty.shape_tolerance to draw the outline from");
    Uncertainty shape_only;
    shape_only.shape_std = scenario.uncertainty.shape_std;
    shape_only.shape_bound = scenario.uncertainty.shape_bound;
    const VariationSampler sampler(part, scenario.gripper.friction, shape_only,
                                   args.seed.value_or(scenario.evaluation.seed), kEvaluationStream);
    v.outline = sampler.Draw(*args.shape_sample).outline;
  }
  SetBody(part, PartitionIndices(part), &v);
  return v;
}

void PrintSummary(const Scenario& scenario, const PoseError& error, const SimulationResult& result) {
  const char* u = scenario.units.c_str();
  std::printf("scenario  %s (part %s, %zu vertices)\n", scenario.path.c_str(),
              scenario.part.name.c_str(), scenario.part.outline.size());
  std::printf("grasp     center (%g, %g) %s, angle %g deg, opening %g %s\n", scenario.grasp.center.x(),
              scenario.grasp.center.y(), u, scenario.grasp.angle / kDegree, scenario.grasp.opening, u);
  std::printf("error     dx %g %s, dy %g %s, dtheta %g deg\n", error.dx, u, error.dy, u,
              error.dtheta / kDegree);
  std::printf("outcome   %s (%s)\n", std::string(ToString(result.outcome)).c_str(),
              result.outcome == Outcome::kForceClosure ? "success" : "failure");
  std::printf("phase     part x [%s]  part y [%s]  theta [deg]  jaw1 x [%s]  jaw2 x [%s]\n", u, u, u, u);
  for (const PhaseRecord& phase : result.phases)
    std::printf("%-9s %11.4f  %11.4f  %11.4f  %10.4f  %10.4f\n", phase.name.c_str(), phase.part_pose.x,
                phase.part_pose.y, phase.part_pose.theta / kDegree, phase.jaw1_x, phase.jaw2_x);
  std::printf("contacts  %zu\n", result.contacts.size());
  for (const Contact& contact : result.contacts)
    std::printf("  jaw %d at (%.4f, %.4f) normal (%.4f, %.4f) on its %s\n", contact.jaw, contact.point.x(),
                contact.point.y(), contact.normal.x(), contact.normal.y(), contact.tip ? "tip" : "face");
  std::printf("jaw separation %.4f %s\nsteps     %d\n", result.jaw_separation, u, result.steps);
}

int RunSimulate(const SimulateArgs& args) {
  const PoseError error = args.pose_error ? ParsePoseError(*args.pose_error) : PoseError{};
  const Scenario scenario = args.scenario.Load();
  const Scene scene(scenario.part, scenario.gripper, scenario.simulation);
  if (WritesOutput()) std::fputs(CollisionOutlineNote(scene, scenario.units).c_str(), stderr);
  Simulator simulator(scene);
  SimulationResult result;
  const PartVariation variation = VariationFromArgs(args, scenario, scene.part());
  simulator.Run(scenario.grasp, error, &result, &variation);
  if (!WritesOutput()) return kExitOk;  // under mpirun every process ran the same simulation
  if (args.json) {
    nlohmann::ordered_json json = SimulationJson(result);
    AddCollisionOutline(scene, &json);
    // The record's scenario is the one that ran: --seed folded in. --friction, --com-offset and
    // --shape-sample are one run's variation, not scenario keys: argv keeps them.
    Scenario as_run = scenario;
    as_run.evaluation.seed = args.seed.value_or(scenario.evaluation.seed);
    json["record"] = Record(as_run, as_run.evaluation.seed, scenario.simulation);
    std::cout << json.dump() << "\n";
  } else {
    PrintSummary(scenario, error, result);
  }
  return kExitOk;
}

}  // namespace

PoseError ParsePoseError(const std::string& text) {
  double values[3];
  std::size_t begin = 0;
  for (int i = 0; i < 3; ++i) {
    const std::size_t comma = i < 2 ? text.find(',', begin) : text.size();
    const auto fail = [&] {
      throw InputError("--pose-error " + (text.empty() ? std::string("\"\"") : Excerpt(text)) +
                       ": expected three finite comma-separated numbers DX,DY,DTHETA_DEG, e.g. 0,5,-10");
    };
    if (comma == std::string::npos) fail();
    std::string part = text.substr(begin, comma - begin);
    if (!part.empty() && part[0] == '+') part.erase(0, 1);
    const auto [end, error] = std::from_chars(part.data(), part.data() + part.size(), values[i]);
    if (part.empty() || error != std::errc() || end != part.data() + part.size() ||
        !std::isfinite(values[i]))
      fail();
    begin = comma + 1;
  }
  return {values[0], values[1], values[2] * kDegree};
}

void AddSimulateCommand(CLI::App& app, Action* action) {
  auto args = std::make_shared<SimulateArgs>();
  CLI::App* command = app.add_subcommand("simulate", "run one push-grasp and print what happened");
  AddScenarioArgs(command, &args->scenario);
  command->add_option("--pose-error", args->pose_error,
                      "part pose error DX,DY,DTHETA_DEG (gripper frame; lengths in the config's unit)")
      ->type_name("DX,DY,DTHETA_DEG");
  command->add_flag("--json", args->json, "print one JSON object instead of a summary");
  command->add_option("--friction", args->friction, "the jaws' friction for this run (default: gripper.friction)")
      ->check(CLI::NonNegativeNumber)
      ->type_name("MU");
  command->add_option("--com-offset", args->com_offset,
                      "centre of mass this far off the area centroid, part frame (as --samples-out lists it)")
      ->type_name("X,Y");
  command->add_option("--shape-sample", args->shape_sample,
                      "the outline evaluate's sample N drew under uncertainty.shape_tolerance")
      ->type_name("N");
  command->add_option("--seed", args->seed, "seed of --shape-sample's stream (default: evaluation.seed)")->type_name("S");
  command->callback([args, action] { *action = [args] { return RunSimulate(*args); }; });
}

}  // namespace pushgrasp
