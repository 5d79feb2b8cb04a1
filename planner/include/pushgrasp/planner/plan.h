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
//
// Ties (docs/plan.md, "Tie-breaks"). Success probability alone cannot rank grasps that all succeed.
// Among the validated grasps, those whose 95% interval overlaps the best's are tied with it; unless
// tie_break is kNone, a secondary score picks among them. The default, kBreakingScale: the grasp's
// breaking scale (the largest multiple of the uncertainty at which its 95% lower bound on the first
// breaking_samples pose errors of the validation stream, scaled, still reaches `target`; a bisection
// as tradeoff's inverse query makes, LargestPassingScale), then the mean centre-of-mass offset, then
// the 5% quantile of Ferrari–Canny ε. The other rules: the success rate at robustness_factor times the
// uncertainty (on the first robustness_samples pose errors, scaled), ε's quantile and the offset, in
// the order tie_break says.
#pragma once

#include <cmath>
#include <cstdint>
#include <functional>
#include <string>
#include <optional>
#include <string_view>
#include <vector>

#include "pushgrasp/candidates/candidate.h"
#include "pushgrasp/evaluator/quality.h"
#include "pushgrasp/planner/bandit.h"
#include "pushgrasp/planner/refine.h"

namespace pushgrasp {

// Enough fresh samples that the reported interval is honest and narrow (±0.01 at q = 0.95).
inline constexpr std::int64_t kMinValidationSamples = 2000;

// Which secondary score decides first among tied grasps; the others follow in the default order.
enum class TieBreak {
  kBreakingScale,  // breaking_scale, then com_offset, then epsilon (default)
  kRobustness,  // robustness, then epsilon, then com_offset
  kEpsilon,     // epsilon, then robustness, then com_offset
  kComOffset,   // com_offset, then robustness, then epsilon
  kNone,        // no tie-break: the recommendation, or the refined grasp if strictly better
};
std::string_view ToString(TieBreak rule);
std::optional<TieBreak> TieBreakFromString(std::string_view name);

struct PlanOptions {
  PlannerOptions rank;        // the bandit ranking; its seed must be left at 1 or equal `seed`
  RefineOptions refine;       // the refinement; its seed too
  bool refine_enabled = true;
  std::int64_t validation_samples = 2000;  // fresh pose errors per validated grasp, >= kMinValidationSamples
  int top = 10;                            // ranked candidates validated and reported, >= 1
  TieBreak tie_break = TieBreak::kBreakingScale;  // how grasps tied on quality are told apart
  // breaking_scale: the quality a tied grasp's 95% lower bound must still reach at its breaking scale,
  // in (0, 1), and no more than breaking_samples successes out of breaking_samples can show.
  double target = 0.98;
  std::int64_t breaking_samples = 500;  // breaking_scale: pose errors per scale tried, >= 100
  double robustness_factor = 1.5;              // robustness: quality at this multiple of the uncertainty, >= 1
  std::int64_t robustness_samples = 1000;      // of the validation stream, for tied grasps only, >= 100
  std::uint64_t seed = 1;                  // of every stream and the policy
  // Wall-clock limit of the search [s], >= 0; 0 = none. The ranking gets 60% of it, the refinement the
  // rest of it; the validation is not limited (its cost is fixed: (top + 1) · validation_samples).
  double time_limit = 0;

  // The first invalid field and its valid range, empty if valid; a field of `rank` or `refine` has
  // the section "planner" or "refine".
  FieldError Validate(int candidates = 0) const;
};

// The `plan:` section's keys (fields.h); `rank` and `refine` come from their own sections.
template <typename O, typename Visit>
  requires ConfigOf<O, PlanOptions>
void VisitConfigKeys(O& o, Visit&& visit) {
  visit(FieldSpec{.key = "refine", .kind = FieldKind::kBool, .doc = "run the NLopt refinement of the recommendation"}, o.refine_enabled);
  visit(FieldSpec{.key = "validation_samples", .kind = FieldKind::kInteger, .unit = "samples", .min = 2000, .max = 1e12,
                  .doc = "fresh pose errors per validated grasp"},
        o.validation_samples);
  visit(FieldSpec{.key = "top", .kind = FieldKind::kInteger, .min = 1, .doc = "ranked candidates validated and reported"}, o.top);
  visit(FieldSpec{.key = "time_limit", .unit = "s", .min = 0,
                  .doc = "wall-clock limit of the search (60% ranking, the rest refinement; validation after it); 0: none"},
        o.time_limit);
  visit(FieldSpec{.key = "tie_break", .kind = FieldKind::kChoice, .doc = "which secondary score decides first among tied grasps (docs/plan.md, Tie-breaks); none: no tie-break",
                  .choices = EnumNames<TieBreak, 5>},
        o.tie_break);
  visit(FieldSpec{.key = "robustness_factor", .min = 1, .max = 100, .doc = "robustness: the success rate at this multiple of the uncertainty"},
        o.robustness_factor);
  visit(FieldSpec{.key = "robustness_samples", .kind = FieldKind::kInteger, .unit = "samples", .min = 100,
                  .doc = "robustness: samples of the validation stream, for tied grasps only"},
        o.robustness_samples);
  visit(FieldSpec{.key = "target", .min = 0, .max = 1, .min_open = true,
                  .doc = "breaking_scale: the quality a tied grasp's 95% lower bound must still reach at its breaking scale"},
        o.target);
  visit(FieldSpec{.key = "breaking_samples", .kind = FieldKind::kInteger, .unit = "samples", .min = 100, .max = 1e12,
                  .doc = "breaking_scale: pose errors of the validation stream per scale tried"},
        o.breaking_samples);
}

// What bounds a tied grasp's breaking scale (tie_break kBreakingScale): its lower bound reaches the
// target at `scale` and not at `failing` (the uncertainty times each). A grasp that can no longer
// win is not resolved further, so its bracket may be wider than the tolerance.
struct BreakingScale {
  double scale = NAN;    // the largest passing scale found; 0 if none down to 1/1024
  double failing = NAN;  // the smallest failing scale found; infinity if none up to 1024
  int evaluations = 0;   // scales evaluated (each on breaking_samples pose errors)
  std::int64_t samples = 0;
  std::int64_t fallbacks = 0;  // of the samples, those the event engine handed to Box2D
  bool measured() const { return evaluations > 0; }
};

struct ValidatedGrasp {
  Candidate candidate;
  QualityResult validation;  // on the validation stream
  ArmSummary rank;           // its ranking statistics (pulls 0 for the refined grasp)
  // At robustness_factor × the uncertainty; samples 0 unless it was tied and a tie-break ran.
  QualityResult robustness;
  BreakingScale breaking;  // not measured unless it was tied and the rule is kBreakingScale
};

struct RankChoice {
  // The recommended arm first, then the arms tied with it. Their `validation` is on the first
  // `samples` pose errors of the ranking's own stream (kEvaluationStream), measures on.
  std::vector<ValidatedGrasp> grasps;
  int chosen = 0;          // index into grasps
  std::string decided_by;  // empty unless a tie-break ran (more than one grasp, tie_break not kNone)
  std::int64_t samples = 0;  // per grasp and measure
};
// The rule ChooseFromRanking applies for `rule`: kBreakingScale acts as kRobustness, the others as given.
TieBreak RankingTieBreak(TieBreak rule);
// Measures the recommended arm and, unless tie_break is kNone, the arms tied with it (TiedArms with
// most = options.top), with robustness for the tied; BreakTie picks among them. kBreakingScale acts as
// kRobustness here: a bisection per tied arm would cost more than the ranking. The samples per grasp
// and measure, ranking.samples / (1 + 2·tied) within [100, robustness_samples], keep the cost about
// that of the ranking. A collective under MPI, like EvaluateQuality.
RankChoice ChooseFromRanking(const Scene& scene, const Uncertainty& uncertainty,
                             const std::vector<Candidate>& candidates, const RankSummary& ranking,
                             const PlanOptions& options, const ExecutionContext& context = {});

struct StageRecord {
  std::string name;  // "rank", "refine", "validate"
  std::int64_t samples = 0;
  std::int64_t fallbacks = 0;  // of the samples, those the event engine handed to Box2D
  double seconds = 0;
};

struct PlanResult {
  RankSummary ranking;
  RefineResult refinement;          // evaluations 0 if refinement was off
  ValidatedGrasp recommended;       // the bandit's recommendation
  ValidatedGrasp refined;           // meaningful if refinement ran
  bool refinement_ran = false;
  bool refined_won = false;         // the refined grasp won on the validation samples
  ValidatedGrasp best;              // the choice (see "Ties" above)
  bool best_is_refined = false;     // the choice is the refined grasp
  std::vector<std::string> tied;    // ids of the grasps tied with the highest validated quality, it first
  std::string decided_by;           // empty if no tie-break ran, else TieBreakChoice::decided_by
  std::vector<ValidatedGrasp> top;  // the ranking's first `top` candidates, in ranking order
  std::vector<StageRecord> stages;  // in order
  std::int64_t samples = 0;         // over all stages
  std::int64_t fallbacks = 0;       // over all stages
  double seconds = 0;
};

// Plans over `candidates` (non-empty). Throws InputError for invalid options or no candidates,
// std::runtime_error if NLopt fails, Cancelled once context.cancel reads true. Every stage runs on
// context.threads threads; context.progress gets (stage, done, total) on the calling thread, stage
// "rank", "refine" or "validate".
PlanResult Plan(const Scene& scene, const Uncertainty& uncertainty, const std::vector<Candidate>& candidates,
                const PlanOptions& options, const ExecutionContext& context = {});

}  // namespace pushgrasp
