// The whole search for the best grasp of a part: candidates → bandit ranking → NLopt refinement of
// the recommendation → validation on fresh pose errors.
//
// Honest numbers. The ranking (kEvaluationStream) and the refinement (kRefinementStream) select
// grasps on their own samples, so their estimates of the winner are biased upwards. Every quality the
// plan reports comes from the validation stream (kValidationStream), never used in the search: the
// top candidates of the ranking, the recommendation and the refined grasp are all re-estimated on the
// same `validation_samples` fresh pose errors (common random numbers, so their differences are
// sharp). The refined grasp is returned only if it has strictly more successes there than the
// recommendation; otherwise the recommendation stands. (Picking the better of two on the validation
// samples is a mild selection again; with two grasps and >= 2,000 samples it is small.)
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "pushgrasp/candidates/candidate.h"
#include "pushgrasp/evaluator/quality.h"
#include "pushgrasp/planner/bandit.h"
#include "pushgrasp/planner/refine.h"

namespace pushgrasp {

// Enough fresh samples that the reported interval is honest and narrow (±0.01 at q = 0.95).
inline constexpr std::int64_t kMinValidationSamples = 2000;

struct PlanOptions {
  PlannerOptions rank;        // the bandit ranking (its seed and threads are overridden by these)
  RefineOptions refine;       // its seed and threads too
  bool refine_enabled = true;
  std::int64_t validation_samples = 2000;  // fresh pose errors per validated grasp, >= kMinValidationSamples
  int top = 10;                            // ranked candidates validated and reported, >= 1
  std::uint64_t seed = 1;                  // of every stream and the policy
  int threads = 0;                         // worker threads, >= 0; 0 = all the hardware offers
  // Wall-clock limit of the search [s], >= 0; 0 = none. The ranking gets 60% of it, the refinement the
  // rest of it; the validation is not limited (its cost is fixed: (top + 1) · validation_samples).
  double time_limit = 0;
  // Optional: (stage, done, total) from the calling thread; stage is "rank", "refine" or "validate".
  std::function<void(std::string_view, std::int64_t, std::int64_t)> progress;

  std::string Validate(int candidates = 0) const;  // empty if valid, else "field: ..." with the range
};

struct ValidatedGrasp {
  Candidate candidate;
  QualityResult validation;  // on the validation stream
  ArmSummary rank;           // its ranking statistics (pulls 0 for the refined grasp)
};

struct StageRecord {
  std::string name;  // "rank", "refine", "validate"
  std::int64_t samples = 0;
  double seconds = 0;
};

struct PlanResult {
  RankSummary ranking;
  RefineResult refinement;          // evaluations 0 if refinement was off
  ValidatedGrasp recommended;       // the bandit's recommendation
  ValidatedGrasp refined;           // meaningful if refinement ran
  bool refinement_ran = false;
  bool refined_won = false;         // the refined grasp won on the validation samples
  ValidatedGrasp best;              // refined if it won, else recommended
  std::vector<ValidatedGrasp> top;  // the ranking's first `top` candidates, in ranking order
  std::vector<StageRecord> stages;  // in order
  std::int64_t samples = 0;         // over all stages
  double seconds = 0;
};

// Plans over `candidates` (non-empty). Throws InputError for invalid options or no candidates,
// std::runtime_error if NLopt fails.
PlanResult Plan(const Scene& scene, const Uncertainty& uncertainty, const std::vector<Candidate>& candidates,
                const PlanOptions& options);

}  // namespace pushgrasp
