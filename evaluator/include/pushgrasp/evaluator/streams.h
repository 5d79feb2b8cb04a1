// Random-stream ids: the purpose of a sample set, the `stream` of CounterUniform(seed, stream, index,
// dimension). The same (seed, stream) gives every grasp the same pose error at sample i (common random
// numbers); another stream gives a fresh, independent set. Every stream id of the project is listed
// here, so that no two purposes share one by accident.
#pragma once

#include <cstdint>

namespace pushgrasp {

inline constexpr std::uint64_t kEvaluationStream = 0;  // evaluate, rank, sweep: shared by every grasp compared
inline constexpr std::uint64_t kValidationStream = 1;  // the plan's fresh samples; tradeoff's choice among contenders
inline constexpr std::uint64_t kRefinementStream = 2;  // the refiner's fixed set of pose errors
// The quality `tradeoff` reports for a level's winner: the validation stream chose the winner, and
// through the shared normals it also informed the neighbouring levels' choices.
inline constexpr std::uint64_t kReportStream = 3;

// The bandit's own keyed draws (planner/src/policies.cc), far from the pose-error streams and from
// each other. Redraw r of a Thompson pick uses kThompsonStream + r·2^16 (0 <= r <= 64).
inline constexpr std::uint64_t kThompsonStream = 0x5453;      // "TS": the Beta draws of a pick
inline constexpr std::uint64_t kThompsonCoinStream = 0x5443;  // "TC": top_two's coin, leader or challenger
inline constexpr std::uint64_t kThompsonOwnStream = 0x544f;   // "TO": which draws of neighbour_thompson use the arm's own posterior
// BernoulliArms' pulls (planner/src/arms.cc, the tests' and benchmarks' stand-in for simulated arms).
inline constexpr std::uint64_t kBernoulliArmsStream = 0x4241;  // "BA"

}  // namespace pushgrasp
