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

namespace {

// The ⌈p·n⌉-th smallest (1-based) of sorted, non-empty values.
double OrderStatistic(const std::vector<double>& sorted, double p) {
  const auto k = static_cast<std::size_t>(std::ceil(p * static_cast<double>(sorted.size())));
  return sorted[std::clamp<std::size_t>(k, 1, sorted.size()) - 1];
}

void SetQuantiles(const std::vector<double>& sorted, MeasureSummary& s) {
  s.quantiles_from = static_cast<std::int64_t>(sorted.size());
  s.q05 = OrderStatistic(sorted, 0.05);
  s.median = OrderStatistic(sorted, 0.5);
  s.q95 = OrderStatistic(sorted, 0.95);
}

// splitmix64's finaliser: a bijection, so distinct indices never tie.
std::uint64_t Mix(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// Tells the subsample's keys apart from every pose-error draw of the same (seed, stream).
constexpr std::uint64_t kSubsampleTag = 0x4d53'5542'5341'4d50ULL;  // "MSUBSAMP"

}  // namespace

MeasureSummary SummarizeMeasure(std::vector<double> values) {
  std::erase_if(values, [](double x) { return std::isnan(x); });
  MeasureSummary s;
  s.count = static_cast<std::int64_t>(values.size());
  if (values.empty()) return s;
  std::sort(values.begin(), values.end());
  double sum = 0;
  for (double x : values) sum += x;
  s.mean = sum / static_cast<double>(values.size());
  SetQuantiles(values, s);
  return s;
}

MeasureAccumulator::MeasureAccumulator(std::uint64_t seed, std::uint64_t stream, std::int64_t keep)
    : salt_(Mix(Mix(Mix(seed) ^ stream) ^ kSubsampleTag)), keep_(static_cast<std::size_t>(std::max<std::int64_t>(keep, 1))) {}

void MeasureAccumulator::Add(std::uint64_t index, const MeasureValues& values) {
  bool any = false;
  for (int m = 0; m < kMeasureCount; ++m) {
    const double x = values[m];
    if (std::isnan(x)) continue;
    any = true;
    ++counts_[m];
    const double t = sums_[m] + x;  // Neumaier: the low-order bits a plain sum of many values loses
    compensations_[m] += std::abs(sums_[m]) >= std::abs(x) ? (sums_[m] - t) + x : (x - t) + sums_[m];
    sums_[m] = t;
  }
  if (!any) return;
  const auto heap_less = [](const Kept& a, const Kept& b) { return a.key < b.key; };
  const Kept sample{Mix(salt_ ^ index), values};
  if (kept_.size() < keep_) {
    kept_.push_back(sample);
    if (kept_.size() == keep_) std::make_heap(kept_.begin(), kept_.end(), heap_less);
    return;
  }
  dropped_ = true;
  if (sample.key >= kept_.front().key) return;  // not among the smallest keys
  std::pop_heap(kept_.begin(), kept_.end(), heap_less);
  kept_.back() = sample;
  std::push_heap(kept_.begin(), kept_.end(), heap_less);
}

std::array<MeasureSummary, kMeasureCount> MeasureAccumulator::Summarize() const {
  std::array<MeasureSummary, kMeasureCount> summaries;
  for (int m = 0; m < kMeasureCount; ++m) {
    std::vector<double> values;
    values.reserve(kept_.size());
    for (const Kept& k : kept_) values.push_back(k.values[m]);
    if (!dropped_) {  // every value: exactly as summarising them all
      summaries[m] = SummarizeMeasure(std::move(values));
      continue;
    }
    std::erase_if(values, [](double x) { return std::isnan(x); });
    MeasureSummary& s = summaries[m];
    s.count = counts_[m];
    if (s.count > 0) s.mean = (sums_[m] + compensations_[m]) / static_cast<double>(s.count);
    if (values.empty()) continue;
    std::sort(values.begin(), values.end());
    SetQuantiles(values, s);
  }
  return summaries;
}

}  // namespace pushgrasp
