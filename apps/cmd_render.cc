// `pushgrasp render`: pictures of the push-grasp (drawing/scene_pictures.h) — the pre-grasp pose,
// after the push and after the close, at the nominal pose plus an error or on K sampled poses, or an
// animation of one push-grasp frame by frame.
#include <cstdio>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "cli.h"
#include "output_files.h"
#include "pushgrasp/drawing/image_format.h"
#include "pushgrasp/drawing/scene_pictures.h"
#include "pushgrasp/evaluator/error.h"
#include "pushgrasp/evaluator/sampling.h"
#include "quality_args.h"

namespace pushgrasp {
namespace {

constexpr double kDegree = std::numbers::pi / 180;
constexpr int kMostSamples = 64;  // columns: more would not be readable

struct RenderArgs {
  ScenarioArgs scenario;
  std::string out, pose_error, samples;
  bool animate = false;
  const CLI::App* command = nullptr;
  bool Given(const std::string& flag) const { return command != nullptr && command->count(flag) > 0; }
};

int RunRender(const RenderArgs& args) {
  RequireImageFormat("--out", args.out);
  const bool sampled = args.Given("--samples");
  if (sampled && args.Given("--pose-error"))
    throw InputError("--samples and --pose-error: give one (--samples draws the pose errors from the config's uncertainty)");
  if (sampled && args.animate) throw InputError("--animate draws one push-grasp: give --pose-error, not --samples");
  const int samples = sampled ? ParseIntegerFlag<int>("--samples", args.samples, 1) : 0;
  if (samples > kMostSamples)
    throw InputError("--samples " + args.samples + ": must be an integer from 1 to " + std::to_string(kMostSamples));
  const PoseError error = args.Given("--pose-error") ? ParsePoseError(args.pose_error) : PoseError{};
  const Scenario scenario = args.scenario.Load();
  if (!WritesOutput()) return kExitOk;  // under mpirun one picture, by the root

  PushGraspPicture picture;
  picture.units = scenario.units;
  picture.part = scenario.part;
  picture.gripper = scenario.gripper;
  picture.grasp = scenario.grasp;
  const Grasp& g = scenario.grasp;
  const char* u = scenario.units.c_str();
  picture.title = scenario.part.name + ": push-grasp";
  char grasp_text[256];
  std::snprintf(grasp_text, sizeof grasp_text, "grasp center (%g, %g) %s, angle %g°, opening %g %s", g.center.x(),
                g.center.y(), u, g.angle / kDegree, g.opening, u);
  picture.subtitle = grasp_text;

  const Scene scene(scenario.part, scenario.gripper, scenario.simulation);
  Simulator simulator(scene);
  if (sampled) {
    char text[256];
    std::snprintf(text, sizeof text, "  ·  samples 0–%d of seed %llu: position std %g %s, orientation std %g°",
                  samples - 1, static_cast<unsigned long long>(scenario.evaluation.seed),
                  scenario.uncertainty.position_std, u, scenario.uncertainty.orientation_std / kDegree);
    picture.subtitle += text;
    // The evaluation stream of the config's seed: `evaluate --samples-out` lists the same pose errors.
    PoseSampler sampler(scenario.uncertainty, Sampler::kRandom, scenario.evaluation.seed, kEvaluationStream);
    std::vector<PushGraspRun> failures;
    for (int i = 0; i < samples; ++i) {
      PushGraspRun run;
      run.label = "sample " + std::to_string(i);
      run.error = sampler.Draw(static_cast<std::uint64_t>(i)).error;
      simulator.Run(scenario.grasp, run.error, &run.result);
      (run.result.outcome == Outcome::kForceClosure ? picture.runs : failures).push_back(std::move(run));
    }
    for (PushGraspRun& run : failures) picture.runs.push_back(std::move(run));  // successes, then failures
  } else {
    PushGraspRun run;
    run.label = args.Given("--pose-error") ? "pose error" : "nominal pose";
    run.error = error;
    simulator.Run(scenario.grasp, run.error, &run.result, nullptr, /*record_steps=*/args.animate);
    picture.runs.push_back(std::move(run));
  }

  // Drawn first, so that nothing is printed when the file cannot be written.
  std::vector<std::string> files = {args.out};
  OutputSet outputs({scenario.path, scenario.part_file});  // every frame replaced together
  if (args.animate)
    files = WritePushGraspAnimation(picture, args.out, 60, [&](const std::string& name) { return outputs.Add("--out", name); });
  else
    WritePushGraspPicture(picture, outputs.Add("--out", args.out));
  outputs.Commit();
  for (const PushGraspRun& run : picture.runs)
    std::printf("%-12s dx %.6g, dy %.6g %s, dtheta %.6g deg: %s\n", run.label.c_str(), run.error.dx, run.error.dy, u,
                run.error.dtheta / kDegree, std::string(ToString(run.result.outcome)).c_str());
  if (files.size() > 1)
    std::printf("wrote %zu frames %s … %s\n", files.size(), files.front().c_str(), files.back().c_str());
  else
    std::printf("wrote %s\n", args.out.c_str());
  return kExitOk;
}

}  // namespace

void AddRenderCommand(CLI::App& app, Action* action) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* command = app.add_subcommand(
      "render", "draw the push-grasp: pre-grasp, after the push, after the close (PNG, SVG or PDF)");
  args->command = command;
  AddScenarioArgs(command, &args->scenario);
  command->add_option("--out", args->out, "the picture; .png, .svg or .pdf")->type_name("FILE")->required();
  command->add_option("--pose-error", args->pose_error,
                      "part pose error DX,DY,DTHETA_DEG (gripper frame; lengths in the config's unit)")
      ->type_name("DX,DY,DTHETA_DEG");
  command
      ->add_option("--samples", args->samples,
                   "draw K sampled poses side by side (successes first), samples 0…K-1 of the config's "
                   "uncertainty and seed, 1 <= K <= 64")
      ->type_name("K");
  command->add_flag("--animate", args->animate,
                    "draw one push-grasp frame by frame: an animated .svg, numbered FILE_000.png … frames, or "
                    "a .pdf with a page per frame");
  command->callback([args, action] { *action = [args] { return RunRender(*args); }; });
}

}  // namespace pushgrasp
