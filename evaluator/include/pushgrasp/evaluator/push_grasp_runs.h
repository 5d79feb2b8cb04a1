// The push-grasps a picture shows, simulated and handed over as data: `pushgrasp render`, the plan
// report and Python's render take them from here, so that drawing/ only draws.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "pushgrasp/evaluator/scenario.h"
#include "pushgrasp/evaluator/simulator.h"

namespace pushgrasp {

// One push-grasp to show: its pose error and what Simulator::Run reported for it.
struct PushGraspRun {
  std::string label;  // the column's heading, e.g. "sample 3"
  PoseError error;
  SimulationResult result;
};

// Columns a picture of sampled poses can show and still be read.
inline constexpr int kMaxPictureSamples = 64;

// Which push-grasps: samples 0 … K−1 of the seed's evaluation stream (the pose errors `evaluate
// --samples-out` lists for that seed), or one at a given pose error.
struct PushGraspRunsRequest {
  int samples = 0;                     // K, from 0 to kMaxPictureSamples; 0: the one run at `error`
  std::uint64_t seed = 1;              // of the sampled poses
  PoseError error;                     // of the one run (samples 0)
  std::string label = "nominal pose";  // of the one run
  bool record_steps = false;           // the one run records every step (for an animation)

  std::string Validate() const;  // empty if valid, else "field: ..." with the range
};

// Simulates the request's push-grasps of `grasp`, the poses drawn from `uncertainty`: sampled runs
// labelled "sample i", successes first, then failures, each in index order. Deterministic. Throws
// InputError for an invalid request.
std::vector<PushGraspRun> SimulatePushGraspRuns(const Scene& scene, const Grasp& grasp, const Uncertainty& uncertainty,
                                                const PushGraspRunsRequest& request);

}  // namespace pushgrasp
