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
  std::int64_t count = 0;
  double mean = std::numeric_limits<double>::quiet_NaN();
  double q05 = std::numeric_limits<double>::quiet_NaN();     // the ⌈0.05·n⌉-th smallest
  double median = std::numeric_limits<double>::quiet_NaN();  // the ⌈0.5·n⌉-th smallest
  double q95 = std::numeric_limits<double>::quiet_NaN();     // the ⌈0.95·n⌉-th smallest
};
// Sorts `values` (NaNs dropped) and sums in sorted order: the result depends on the multiset only,
// never on the order the samples were evaluated in.
MeasureSummary SummarizeMeasure(std::vector<double> values);

}  // namespace pushgrasp
