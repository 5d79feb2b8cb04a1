// Plans the best push-grasp for a part given as a vertex list (an L-shaped bracket, in mm): candidate
// generation, the bandit ranking, NLopt refinement and validation on fresh samples, with progress on
// stderr.
#include <cstdio>
#include <numbers>
#include <string_view>

#include "pushgrasp/candidates/generator.h"
#include "pushgrasp/planner/plan.h"

int main() {
  using namespace pushgrasp;
  const Part part = MakePart("l_bracket", {{0, 0}, {60, 0}, {60, 15}, {15, 15}, {15, 45}, {0, 45}});
  const Gripper gripper{.jaw_length = 50, .max_opening = 120, .friction = 0.4};
  const CandidateSet candidates = GenerateCandidates(part, gripper);
  const Uncertainty uncertainty{3, 10 * std::numbers::pi / 180, 3};

  PlanOptions options;
  options.rank.budget = 3000;
  options.refine.max_evaluations = 10;
  options.refine.samples = 200;
  ExecutionContext context;
  context.progress = [](std::string_view stage, std::int64_t done, std::int64_t total) {
    std::fprintf(stderr, "\r%.*s %lld/%lld   ", static_cast<int>(stage.size()), stage.data(),
                 static_cast<long long>(done), static_cast<long long>(total));
  };
  const PlanResult plan = Plan(Scene(part, gripper), uncertainty, candidates.candidates, options, context);
  const Candidate& best = plan.best.candidate;
  std::fprintf(stderr, "\n");
  std::printf("best of %d candidates: %s at %.1f deg, centre (%.2f, %.2f), opening %.1f; quality %.3f [%.3f, %.3f]\n",
              candidates.kept(), best.id.c_str(), best.angle_deg, best.center.x(), best.center.y(), best.opening,
              plan.best.validation.quality, plan.best.validation.ci_low, plan.best.validation.ci_high);
  return 0;
}
