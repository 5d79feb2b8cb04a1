// Loads a scenario file (pushgrasp::io) and evaluates its grasp (pushgrasp::evaluator); exit 0 if
// the quality is a probability from the samples asked for.
#include <cstdio>

#include "pushgrasp/evaluator/quality.h"
#include "pushgrasp/scenario/config.h"

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  const pushgrasp::Scenario s = pushgrasp::LoadScenario(argv[1]);
  pushgrasp::QualityOptions options;
  options.samples = 64;
  const pushgrasp::QualityResult q = pushgrasp::EvaluateQuality(
      pushgrasp::Scene(s.part, s.gripper, s.simulation), s.grasp, s.uncertainty, options, {.threads = 1});
  std::printf("quality %.3f of %lld samples\n", q.quality, static_cast<long long>(q.samples));
  return q.samples == 64 && q.quality >= 0 && q.quality <= 1 ? 0 : 1;
}
