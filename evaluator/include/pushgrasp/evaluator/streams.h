// Random-stream ids: the purpose of a sample set, the `stream` of CounterUniform(seed, stream, index,
// dimension). The same (seed, stream) gives every grasp the same pose error at sample i (common random
// numbers); another stream gives a fresh, independent set. Every pose-error stream is listed here.
#pragma once

#include <cstdint>

namespace pushgrasp {

inline constexpr std::uint64_t kEvaluationStream = 0;  // evaluate, rank, sweep: shared by every grasp compared
inline constexpr std::uint64_t kValidationStream = 1;  // the plan's fresh samples; tradeoff's choice among contenders
inline constexpr std::uint64_t kRefinementStream = 2;  // the refiner's fixed set of pose errors
// The quality `tradeoff` reports for a level's winner and the fixed grasp: the validation stream chose
// the winner, and through the shared normals it also informed the neighbouring levels' choices.
inline constexpr std::uint64_t kReportStream = 3;
// The bandit's own keyed draws (Thompson draws, coins) use ids far from these: 0x5453, 0x5443 and
// 0x544f (planner/src/policies.cc).

}  // namespace pushgrasp
