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
#include "pushgrasp/records/results_json.h"  // CollisionOutlineNote
#include "pushgrasp/evaluator/error.h"
#include "pushgrasp/evaluator/push_grasp_runs.h"
#include "quality_args.h"

namespace pushgrasp {
namespace {

constexpr double kDegree = std::numbers::pi / 180;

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
  if (samples > kMaxPictureSamples)
    throw InputError("--samples " + args.samples + ": must be an integer from 1 to " + std::to_string(kMaxPictureSamples));
  const PoseError error = args.Given("--pose-error") ? ParsePoseError(args.pose_error) : PoseError{};
  const Scenario scenario = args.scenario.Load();
  if (!WritesOutput()) return kExitOk;  // under mpirun one picture, by the root
  OutputSet outputs(scenario.InputFiles());  // every frame replaced together
  const std::string picture_file = args.animate ? "" : outputs.Add("--out", args.out);  // checked before the work

  // The evaluation stream of the config's seed: `evaluate --samples-out` lists the same pose errors.
  const PushGraspRunsRequest request{samples, scenario.evaluation.seed, error,
                                     args.Given("--pose-error") ? "pose error" : "nominal pose", args.animate};
  const Scene scene(scenario.part, scenario.gripper, scenario.simulation);
  std::fputs(CollisionOutlineNote(scene, scenario.units).c_str(), stderr);
  const PushGraspPicture picture =
      RenderPicture(scenario.units, scenario.part, scenario.gripper, scenario.grasp, scenario.uncertainty, request,
                    SimulatePushGraspRuns(scene, scenario.grasp, scenario.uncertainty, request));
  const char* u = scenario.units.c_str();

  // Drawn first, so that nothing is printed when the file cannot be written.
  std::vector<std::string> files = {args.out};
  if (args.animate)
    files = WritePushGraspAnimation(picture, args.out, 60, [&](const std::string& name) { return outputs.Add("--out", name); });
  else
    WritePushGraspPicture(picture, picture_file);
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
