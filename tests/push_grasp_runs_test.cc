// SimulatePushGraspRuns, the push-grasps a picture shows: sample i is the pose error and the outcome
// that EvaluateQuality gives sample i of the same seed, successes first; one run at a given error is
// Simulator::Run's; bad requests are rejected with the field.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "pushgrasp/evaluator/error.h"
#include "pushgrasp/evaluator/part.h"
#include "pushgrasp/evaluator/push_grasp_runs.h"
#include "pushgrasp/evaluator/quality.h"
#include "test_parts.h"

namespace pushgrasp {
namespace {

using namespace pushgrasp::testing;

// The rectangle grasped across its long side, with errors large enough that some samples fail.
struct Strip : ::testing::Test {
  const Scene scene{MakePart("rectangle", RectanglePolygon()), Gripper{}};
  const Grasp grasp{Vec2(50, 20), Rad(90), 90};
  const Uncertainty uncertainty{25, Rad(40), 10};
};

TEST_F(Strip, SampleIIsEvaluatesSampleISuccessesFirst) {
  constexpr int kSamples = 12;
  std::vector<SampleRecord> records(kSamples);
  QualityOptions options;
  options.samples = kSamples;
  options.seed = 5;
  options.sample_sink = [&](const SampleRecord& r) { records[r.index] = r; };
  EvaluateQuality(scene, grasp, uncertainty, options, {.threads = 1});

  PushGraspRunsRequest request;
  request.samples = kSamples;
  request.seed = 5;
  const std::vector<PushGraspRun> runs = SimulatePushGraspRuns(scene, grasp, uncertainty, request);
  ASSERT_EQ(runs.size(), static_cast<std::size_t>(kSamples));
  std::vector<int> successes, failures;
  for (int i = 0; i < kSamples; ++i)
    (records[i].outcome == Outcome::kForceClosure ? successes : failures).push_back(i);
  ASSERT_FALSE(successes.empty());
  ASSERT_FALSE(failures.empty()) << "the test needs both outcomes to check the order";
  std::vector<int> order = successes;
  order.insert(order.end(), failures.begin(), failures.end());
  for (int k = 0; k < kSamples; ++k) {
    const int i = order[k];
    const PushGraspRun& run = runs[k];
    EXPECT_EQ(run.label, "sample " + std::to_string(i));
    EXPECT_EQ(run.error.dx, records[i].sample.error.dx);  // bit for bit: the same stream
    EXPECT_EQ(run.error.dy, records[i].sample.error.dy);
    EXPECT_EQ(run.error.dtheta, records[i].sample.error.dtheta);
    EXPECT_EQ(run.result.outcome, records[i].outcome) << run.label;
  }
}

TEST_F(Strip, OneRunAtTheGivenErrorWithItsSteps) {
  PushGraspRunsRequest request;
  request.error = {0, 5, Rad(10)};
  request.label = "pose error";
  request.record_steps = true;
  const std::vector<PushGraspRun> runs = SimulatePushGraspRuns(scene, grasp, uncertainty, request);
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0].label, "pose error");
  SimulationResult direct;
  Simulator(scene).Run(grasp, request.error, &direct);
  EXPECT_EQ(runs[0].result.outcome, direct.outcome);
  EXPECT_EQ(runs[0].result.steps, direct.steps);
  EXPECT_EQ(runs[0].result.jaw_separation, direct.jaw_separation);
  EXPECT_EQ(runs[0].result.step_records.size(), static_cast<std::size_t>(direct.steps));
}

TEST_F(Strip, BadRequestsNameTheField) {
  for (int samples : {-1, kMaxPictureSamples + 1}) {
    PushGraspRunsRequest request;
    request.samples = samples;
    EXPECT_EQ(request.Validate().rfind("samples " + std::to_string(samples) + ": must be from 0 to 64", 0), 0u)
        << request.Validate();
    EXPECT_THROW(SimulatePushGraspRuns(scene, grasp, uncertainty, request), InputError);
  }
  PushGraspRunsRequest animated;
  animated.samples = 3;
  animated.record_steps = true;
  EXPECT_EQ(animated.Validate().rfind("record_steps", 0), 0u);
}

}  // namespace
}  // namespace pushgrasp
