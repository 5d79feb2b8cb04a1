// The rank and refine options nested in a call that has one seed at the top (Plan, RunTradeoff).
#pragma once

#include <cstdint>
#include <string>

#include "pushgrasp/evaluator/error.h"
#include "pushgrasp/planner/bandit.h"
#include "pushgrasp/planner/refine.h"

namespace pushgrasp {

// Their seeds left at the default or equal to `seed` (never overwritten silently), then their own
// checks; each error named by its section ("planner", "refine"). `what` names the call: "the plan".
inline FieldError ValidateNested(std::uint64_t seed, const PlannerOptions& rank, const RefineOptions& refine,
                                 int candidates, const std::string& what) {
  const auto seed_error = [&](std::uint64_t given, const char* section) {
    return FieldError("seed", "must be left unset or equal seed (" + std::to_string(seed) + "): " + what +
                                  " uses one seed, got " + std::to_string(given), section);
  };
  if (rank.seed != PlannerOptions{}.seed && rank.seed != seed) return seed_error(rank.seed, "planner");
  if (refine.seed != RefineOptions{}.seed && refine.seed != seed) return seed_error(refine.seed, "refine");
  if (FieldError e = rank.Validate(candidates)) return e.In("planner");
  return refine.Validate().In("refine");
}

}  // namespace pushgrasp
