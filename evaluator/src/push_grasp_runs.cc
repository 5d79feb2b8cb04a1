// The push-grasps of a picture (push_grasp_runs.h).
#include "pushgrasp/evaluator/push_grasp_runs.h"

#include "pushgrasp/evaluator/error.h"
#include "pushgrasp/evaluator/sampling.h"

namespace pushgrasp {

std::string PushGraspRunsRequest::Validate() const {
  if (samples < 0 || samples > kMaxPictureSamples)
    return "samples " + std::to_string(samples) + ": must be from 0 to " + std::to_string(kMaxPictureSamples) +
           " (0: one push-grasp at the pose error)";
  if (samples > 0 && record_steps) return "record_steps: records one push-grasp; give samples 0";
  return "";
}

std::vector<PushGraspRun> SimulatePushGraspRuns(const Scene& scene, const Grasp& grasp, const Uncertainty& uncertainty,
                                                const PushGraspRunsRequest& request) {
  if (const std::string error = request.Validate(); !error.empty()) throw InputError(error);
  Simulator simulator(scene);
  std::vector<PushGraspRun> runs;
  if (request.samples == 0) {
    PushGraspRun run{request.label, request.error, {}};
    simulator.Run(grasp, run.error, &run.result, nullptr, request.record_steps);
    runs.push_back(std::move(run));
    return runs;
  }
  PoseSampler sampler(uncertainty, Sampler::kRandom, request.seed, kEvaluationStream);
  std::vector<PushGraspRun> failures;
  for (int i = 0; i < request.samples; ++i) {
    PushGraspRun run{"sample " + std::to_string(i), sampler.Draw(static_cast<std::uint64_t>(i)).error, {}};
    simulator.Run(grasp, run.error, &run.result);
    (run.result.outcome == Outcome::kForceClosure ? runs : failures).push_back(std::move(run));
  }
  for (PushGraspRun& run : failures) runs.push_back(std::move(run));
  return runs;
}

}  // namespace pushgrasp
