// Graded measures of a successful push-grasp from its final contacts and poses.
#include "pushgrasp/evaluator/grasp_measures.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace pushgrasp {

std::string_view ToString(Measure measure) {
  switch (measure) {
    case Measure::kEpsilon: return "epsilon";
    case Measure::kFrictionMargin: return "friction_margin";
    case Measure::kJaw1Extent: return "jaw1_extent";
    case Measure::kJaw2Extent: return "jaw2_extent";
    case Measure::kComOffset: return "com_offset";
    case Measure::kComOffsetDiameters: return "com_offset_diameters";
    case Measure::kPushStroke: return "push_stroke";
    case Measure::kFinalX: return "final_centroid_x";
    case Measure::kFinalY: return "final_centroid_y";
    case Measure::kFinalThetaDeg: return "final_turn_deg";
    case Measure::kJawSeparation: return "jaw_separation";
  }
  return "?";
}

MeasureValues MeasureGrasp(const Part& part, const Gripper& gripper, const Grasp& grasp,
                           const SimulationResult& result) {
  if (result.outcome != Outcome::kForceClosure || result.phases.empty()) return kNoMeasures;
  const PhaseRecord& last = result.phases.back();
  const Vec2 centroid = Rotate(part.centroid, last.part_pose.theta) + Vec2(last.part_pose.x, last.part_pose.y);

  // Each jaw's contact span across the closing axis (y in the gripper frame).
  double low[2] = {INFINITY, INFINITY}, high[2] = {-INFINITY, -INFINITY};
  for (const Contact& c : result.contacts) {
    const int j = c.jaw == 1 ? 0 : 1;
    low[j] = std::min(low[j], c.point.y());
    high[j] = std::max(high[j], c.point.y());
  }
  if (!(low[0] <= high[0] && low[1] <= high[1])) return kNoMeasures;  // a jaw without contact
  const double line = 0.25 * (low[0] + high[0] + low[1] + high[1]);

  MeasureValues v{};
  const auto set = [&v](Measure m, double value) { v[static_cast<int>(m)] = value; };
  set(Measure::kEpsilon, FerrariCannyEpsilon(result.contacts, gripper.friction, centroid, part.mean_radius));
  set(Measure::kFrictionMargin, 1 - FrictionNeeded(result.contacts) / gripper.friction);
  set(Measure::kJaw1Extent, high[0] - low[0]);
  set(Measure::kJaw2Extent, high[1] - low[1]);
  set(Measure::kComOffset, std::abs(centroid.y() - line));
  set(Measure::kComOffsetDiameters, std::abs(centroid.y() - line) / part.diameter);
  // Jaw 1 starts at −opening/2 (the pre-grasp pose); with jaws started at contact the simulator skips
  // the free travel, which the robot still makes.
  set(Measure::kPushStroke, last.jaw1_x + 0.5 * grasp.opening);
  set(Measure::kFinalX, centroid.x());
  set(Measure::kFinalY, centroid.y());
  const double turn = std::remainder(last.part_pose.theta + grasp.angle, 2 * std::numbers::pi);
  set(Measure::kFinalThetaDeg, turn * 180 / std::numbers::pi);
  set(Measure::kJawSeparation, result.jaw_separation);
  return v;
}

MeasureSummary SummarizeMeasure(std::vector<double> values) {
  std::erase_if(values, [](double x) { return std::isnan(x); });
  MeasureSummary s;
  s.count = static_cast<std::int64_t>(values.size());
  if (values.empty()) return s;
  std::sort(values.begin(), values.end());
  double sum = 0;
  for (double x : values) sum += x;
  s.mean = sum / static_cast<double>(values.size());
  const auto order = [&](double p) {  // the ⌈p·n⌉-th smallest, 1-based
    const auto k = static_cast<std::size_t>(std::ceil(p * static_cast<double>(values.size())));
    return values[std::clamp<std::size_t>(k, 1, values.size()) - 1];
  };
  s.q05 = order(0.05);
  s.median = order(0.5);
  s.q95 = order(0.95);
  return s;
}

}  // namespace pushgrasp
