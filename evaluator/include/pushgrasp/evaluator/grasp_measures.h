// Graded measures of one successful push-grasp, from the simulation's final state: how well it holds
// (Ferrari–Canny ε, friction margin), how much of the part it holds (contact extent), how far the
// part's weight hangs off the grasp line (centre-of-mass offset) and how far jaw 1 pushed. Success
// probability alone cannot rank grasps that all succeed; these can (docs/plan.md, "Tie-breaks").
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <string_view>
#include <vector>

#include "pushgrasp/evaluator/part.h"
#include "pushgrasp/evaluator/scenario.h"
#include "pushgrasp/evaluator/simulator.h"

namespace pushgrasp {

enum class Measure {
  kEpsilon,          // Ferrari–Canny ε (L1, unit normal force per cone edge, torque / mean radius)
  kFrictionMargin,   // 1 − (friction needed / gripper.friction)
  kJaw1Extent,       // length along jaw 1's face between its outermost contacts [unit]
  kJaw2Extent,       // the same on jaw 2 [unit]
  kComOffset,        // centroid's distance from the grasp line [unit]
  kComOffsetDiameters,  // the same in part diameters d
  kPushStroke,       // jaw 1's travel from the pre-grasp opening to its final place [unit]
  kFinalX,           // the part's final pose in the gripper frame: its centroid's x [unit] ...
  kFinalY,           // ... y [unit] ...
  kFinalThetaDeg,    // ... and its turn from the nominal pose [deg], in (−180, 180]: θ = −angle + turn
  kJawSeparation,    // distance between the jaw faces at the end [unit]
};
inline constexpr std::array kAllMeasures = {Measure::kEpsilon,    Measure::kFrictionMargin,
                                            Measure::kJaw1Extent, Measure::kJaw2Extent,
                                            Measure::kComOffset,  Measure::kComOffsetDiameters,
                                            Measure::kPushStroke, Measure::kFinalX,
                                            Measure::kFinalY,     Measure::kFinalThetaDeg,
                                            Measure::kJawSeparation};
inline constexpr int kMeasureCount = static_cast<int>(kAllMeasures.size());
std::string_view ToString(Measure measure);  // "epsilon", "friction_margin", ... (JSON keys, CSV columns)

// One value per measure, indexed by Measure; NaN for a sample that did not succeed.
using MeasureValues = std::array<double, kMeasureCount>;
inline constexpr MeasureValues kNoMeasures = [] {
  MeasureValues v{};
  v.fill(std::numeric_limits<double>::quiet_NaN());
  return v;
}();
inline double Get(const MeasureValues& values, Measure m) { return values[static_cast<int>(m)]; }

// The measures of a run that ended in force closure (kNoMeasures otherwise). The grasp line runs
// along the closing axis midway between the middles of the two jaws' contact spans; ε's reference is
// the part's centroid at its final pose and its torque length the part's mean radius, so ε is
// unitless and the same in mm and m. Lifting moments are not simulated: the centre-of-mass offset is
// their proxy (the moment a lift puts on the grasp is the part's weight times this offset).
MeasureValues MeasureGrasp(const Part& part, const Gripper& gripper, const Grasp& grasp,
                           const SimulationResult& result);

// Mean and order statistics of one measure over the successful samples of a grasp; NaN if none.
struct MeasureSummary {
  std::int64_t count = 0;  // the values (successful samples with this measure); the mean is over all
  double mean = std::numeric_limits<double>::quiet_NaN();
  // The quantiles are order statistics of `quantiles_from` values: all `count` of them, or beyond
  // kExactMeasureSamples a uniform subsample of that many (MeasureAccumulator).
  std::int64_t quantiles_from = 0;
  double q05 = std::numeric_limits<double>::quiet_NaN();     // the ⌈0.05·n⌉-th smallest
  double median = std::numeric_limits<double>::quiet_NaN();  // the ⌈0.5·n⌉-th smallest
  double q95 = std::numeric_limits<double>::quiet_NaN();     // the ⌈0.95·n⌉-th smallest
  bool Subsampled() const { return quantiles_from < count; }
};
// Sorts `values` (NaNs dropped) and sums in sorted order: the result depends on the multiset only,
// never on the order the samples were evaluated in.
MeasureSummary SummarizeMeasure(std::vector<double> values);

// Up to this many successful samples the summaries are exact (SummarizeMeasure of every value).
inline constexpr std::int64_t kExactMeasureSamples = std::int64_t{1} << 16;

// The successful samples' measures of one grasp, kept for their summaries in bounded memory: every
// sample up to `keep` (kExactMeasureSamples) of them, so that the summaries are exact; beyond that
// the `keep` samples whose index hashes smallest under (seed, stream), a bottom-k sketch. The hash
// does not depend on the outcome, so they are a uniform subsample of the successes, and the same
// set whatever order the samples arrive in and however threads and processes split them. The
// quantiles' rank error is then about ±1.96·√(p(1−p)/keep) at 95% (docs/plan.md, "Graded measures");
// the mean stays over every value. Memory: keep × 96 bytes at most (6.3 MB).
class MeasureAccumulator {
 public:
  MeasureAccumulator(std::uint64_t seed, std::uint64_t stream, std::int64_t keep = kExactMeasureSamples);
  // Sample `index`'s values (NaN: no value). In index order: beyond `keep` the means are sums in it.
  void Add(std::uint64_t index, const MeasureValues& values);
  std::array<MeasureSummary, kMeasureCount> Summarize() const;

 private:
  struct Kept {
    std::uint64_t key;  // the index's hash: distinct for distinct indices
    MeasureValues values;
  };
  std::uint64_t salt_;
  std::size_t keep_;
  std::vector<Kept> kept_;  // a max-heap by key once `keep_` are held
  bool dropped_ = false;    // a sample was left out: the quantiles come from a subsample
  // Every value's count and compensated (Neumaier) sum, for the means beyond `keep_`.
  std::array<std::int64_t, kMeasureCount> counts_{};
  std::array<double, kMeasureCount> sums_{}, compensations_{};
};

}  // namespace pushgrasp
