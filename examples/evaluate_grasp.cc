// Evaluates one push-grasp of a 40 × 20 rectangle under pose uncertainty with the pushgrasp library:
// the probability that the gripper ends in a force-closure grasp, with its 95% interval.
#include <cstdio>
#include <numbers>

#include "pushgrasp/evaluator/part.h"
#include "pushgrasp/evaluator/quality.h"

int main() {
  using namespace pushgrasp;
  const Part part = MakePart("rectangle", {{0, 0}, {40, 0}, {40, 20}, {0, 20}});
  const Scene scene(part, Gripper{});  // default jaws: 60 long, μ = 0.5, opening up to 200
  // Jaws closing along y over the short side, 30 apart, centred on the part.
  const Grasp grasp{part.centroid, std::numbers::pi / 2, 30};
  const Uncertainty uncertainty{2, 5 * std::numbers::pi / 180, 2};  // 2 mm and 5° standard deviations
  QualityOptions options;
  options.samples = 500;
  const QualityResult q = EvaluateQuality(scene, grasp, uncertainty, options, {.threads = 2});
  std::printf("quality %.3f [%.3f, %.3f] from %lld samples\n", q.quality, q.ci_low, q.ci_high,
              static_cast<long long>(q.samples));
  return q.samples == options.samples ? 0 : 1;
}
