// The NLopt wrapper Refine uses, apart from the public API (refine.h) so that the tests can drive it
// on functions of their own.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace pushgrasp {

// One NLopt maximisation over a box (the wrapper Refine uses): starts at `start`, steps first by
// `initial_step`, stops at `xtol` (absolute, per coordinate), `max_evaluations` or `time_limit` [s].
struct BoxProblem {
  std::vector<double> start, low, high, initial_step, xtol;
  int max_evaluations = 100;
  double time_limit = 0;  // 0: none
  std::uint64_t seed = 1;  // NLopt's own random numbers (CRS2, PRAXIS)
};
// Maximises `f` with `algorithm` (one of RefineAlgorithmNames()); returns NLopt's stop reason
// ("xtol_reached", "maxeval_reached", ...). Rethrows whatever `f` throws; throws std::runtime_error
// naming the algorithm and NLopt's message if NLopt fails (e.g. invalid bounds).
std::string MaximizeInBox(const std::string& algorithm, const BoxProblem& problem,
                          const std::function<double(const std::vector<double>&)>& f);

}  // namespace pushgrasp
