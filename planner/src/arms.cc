// Synthetic Bernoulli arms for tests and experiments.
#include "pushgrasp/planner/arms.h"

#include "pushgrasp/evaluator/sampling.h"
#include "pushgrasp/evaluator/streams.h"

namespace pushgrasp {

bool BernoulliArms::Pull(int arm, std::int64_t pull) const {
  return CounterUniform(seed_, kBernoulliArmsStream, static_cast<std::uint64_t>(arm), static_cast<std::uint64_t>(pull)) <
         means_[arm];
}

}  // namespace pushgrasp
