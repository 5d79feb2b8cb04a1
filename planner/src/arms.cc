// Synthetic Bernoulli arms for tests and experiments.
#include "pushgrasp/planner/arms.h"

#include "pushgrasp/evaluator/sampling.h"

namespace pushgrasp {

bool BernoulliArms::Pull(int arm, std::int64_t pull) const {
  // Stream 0x4241 ("BA"): apart from the pose-error streams and the policies' own.
  return CounterUniform(seed_, 0x4241, static_cast<std::uint64_t>(arm), static_cast<std::uint64_t>(pull)) <
         means_[arm];
}

}  // namespace pushgrasp
