// Sensing accuracy against grasp quality: the best grasp re-planned at every accuracy level, the cost
// of not re-planning (one fixed grasp at every level), the largest uncertainty at which a target
// quality is still reached, and the expected time per successful pick of a sensor (docs/tradeoff.md).
//
// Common random numbers. Every level ranks on (seed, kEvaluationStream) and validates on (seed,
// kValidationStream), so pose error i of a level is that level's stds times the same standard normal
// deviates i (PoseSampler): levels differ by their stds, not by chance, and the inverse query's
// bisection moves along one fixed table of normals.
//
// Honest numbers: the ranking selects on its own samples. The contenders validated at a level are the
// ranking's recommendation, the fixed grasp and the best grasp of the nearest level already solved
// (the warm start); the one with the most successes wins, ties to that order. That is a selection on
// the validation samples, and with common random numbers a grasp handed on by the warm start was
// chosen on nearly the same samples at the levels before (reported on them, claims ran up to 0.05
// high), so the winner is reported on a third stream, kReportStream. The fixed grasp is not chosen at
// the level: when it loses, its validation is its reported quality (docs/tradeoff.md says what that
// conditioning costs). Ranking evidence is not carried between levels:
// a pull's outcome belongs to its level's stds, and pooling them would bias every level towards its
// neighbours.
//
// Consistent by construction: after the levels (and the inverse queries) are solved, every grasp the
// study chose anywhere — each level's winner, the fixed grasp, each inverse query's grasp — is
// validated at every level on the same validation samples (CrossValidate), and each level reports the
// grasp with the most successes there, saying where it was found. A contender stops as soon as its
// failures reach the leader's (it can no longer have more successes) or its Wilson upper bound at z = 4
// falls below the leader's success rate (it almost surely will not), so the choice costs few samples
// where a contender is clearly worse.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "pushgrasp/candidates/candidate.h"
#include "pushgrasp/evaluator/quality.h"
#include "pushgrasp/planner/bandit.h"
#include "pushgrasp/planner/refine.h"

namespace pushgrasp {

// One accuracy to plan for: a cell of a grid or a named sensing option.
struct AccuracyLevel {
  std::string name;          // e.g. "camera_a", or the grid cell's stds
  Uncertainty uncertainty;   // the pose error this sensing leaves
  double sensing_time_s = 0; // time to sense once [s], >= 0 (throughput only)
};

struct TradeoffOptions {
  // The ranking at every level; its seed must be left at 1 or equal `seed`. `tradeoff` ranks until the
  // (epsilon, delta) certificate holds (rank.certify), with rank.budget pulls as the cap.
  PlannerOptions rank;
  RefineOptions refine;           // its seed too
  bool refine_enabled = false;    // run the NLopt stage per level on the recommendation
  std::int64_t validation_samples = 1000;  // fresh pose errors per contender per level, >= 100
  std::uint64_t seed = 1;                  // of every stream and the policy

  FieldError Validate(int candidates = 0) const;  // the field (with its section if nested) and the range
};

// A grasp's successes on the first `samples` validation samples of a level (kValidationStream).
struct LevelValidation {
  Candidate grasp;
  std::int64_t successes = 0;
  std::int64_t samples = 0;  // < the validation samples: stopped once it could (almost surely) no longer win
};

// The result at one level.
struct LevelResult {
  AccuracyLevel level;
  Candidate best;            // the best grasp the study knows here (after CrossValidate)
  QualityResult quality;     // its quality on fresh samples (kReportStream) that took no part in choosing it
  QualityResult fixed;       // the fixed grasp: the best's report if it won, else its validation (PlanLevel)
  // "ranking", "refined", "fixed" or "neighbour": which of the level's own contenders won; "study": a
  // grasp found elsewhere (found_at) beat them in CrossValidate.
  std::string chosen_from;
  std::string found_at;      // where `best` was chosen: a level's name, "--grasp" or "target <q>"
  std::vector<LevelValidation> validated;  // every grasp validated here, in the order validated
  std::int64_t ranking_samples = 0;  // of `samples`, the ranking's pulls (its budget follows the certificate)
  bool certified = false;    // the ranking's (epsilon, delta) certificate held when it stopped
  std::int64_t samples = 0;  // simulations at this level (ranking, refinement, validation)
  std::int64_t fallbacks = 0;  // of them, those the event engine handed to Box2D
};

// The inverse query's answer (PlanForTarget, below).
struct ScaleAnswer {
  bool reachable = false;  // passes(s) held at some s searched
  double scale = 0;        // the largest passing scale found (0 if none)
  double failing = 0;      // the failing scale that brackets it (infinity if none failed)
  int evaluations = 0;
};
struct TargetAnswer {
  double target = 0;
  ScaleAnswer answer;
  std::optional<LevelResult> at;  // the plan at answer.scale, if reachable
  std::int64_t fallbacks = 0;     // samples the event engine handed to Box2D, over every plan the query ran
  double seconds = 0;             // wall time of the query
};

// What CrossValidate cost and changed.
struct CrossValidationSummary {
  int grasps = 0;            // distinct grasps the study chose (levels' winners, fixed, targets')
  int replaced = 0;          // levels whose own winner was beaten by a grasp found elsewhere
  std::int64_t samples = 0;  // simulations (validation and the new winners' reports)
  std::int64_t fallbacks = 0;
  double seconds = 0;
};

struct TradeoffResult {
  std::vector<LevelResult> levels;  // in the order given
  Candidate fixed;                  // the grasp evaluated at every level
  std::string fixed_found_at;       // the most accurate level's name, or "--grasp"
  std::vector<TargetAnswer> targets;  // the inverse queries, in the order asked
  CrossValidationSummary cross;
  std::int64_t samples = 0;         // over the levels, the cross-validation included (not the targets)
  std::int64_t fallbacks = 0;       // over the levels, the cross-validation included
  double seconds = 0;               // the levels' plans
};

// Plans at one level: rank `candidates` at level.uncertainty, optionally refine, validate the
// contenders (the recommendation, `fixed` and `incumbent` if given) and keep the best, reported on
// kReportStream. Without `fixed`, or when it wins, LevelResult::fixed is the best's report; when it
// loses, its validation (the samples it lost on, which played no part in making it the fixed grasp),
// unless `fixed_chosen_on_validation` says they did: then its own kReportStream evaluation. Runs on
// context.threads threads, reports no progress, throws Cancelled once context.cancel reads true.
LevelResult PlanLevel(const Scene& scene, const AccuracyLevel& level, const std::vector<Candidate>& candidates,
                      const std::optional<Candidate>& fixed, const std::optional<Candidate>& incumbent,
                      const TradeoffOptions& options, const ExecutionContext& context = {},
                      bool fixed_chosen_on_validation = false);

// The inverse queries of a study: each target's largest scale of `base` along `axis` (PlanForTarget).
enum class ScaleAxis { kRay, kPosition, kOrientation };  // "ray" scales every std together
struct TargetQueries {
  std::vector<double> targets;  // in (0, 1); empty: none
  ScaleAxis axis = ScaleAxis::kRay;
  Uncertainty base;             // the configured uncertainty
};

// Plans at every level in order; each warm-starts from the nearest level already solved (stds
// normalised by their largest value over the levels). `fixed` empty: the best grasp of the most
// accurate level (the smallest sum of normalised stds, planned first). Then answers `queries` and
// cross-validates (CrossValidate). Throws InputError for no levels, no candidates, invalid options or
// an invalid uncertainty, Cancelled once context.cancel reads true. context.progress gets ("tradeoff",
// levels done, levels in all) on the calling thread.
TradeoffResult RunTradeoff(const Scene& scene, const std::vector<AccuracyLevel>& levels,
                           const std::vector<Candidate>& candidates, const std::optional<Candidate>& fixed,
                           const TradeoffOptions& options, const ExecutionContext& context = {},
                           const TargetQueries& queries = {});

// Validates every grasp the study chose (the levels' winners, result->fixed, the targets' grasps) at
// every level on the first validation samples and makes each level's best the one with the most
// successes (ties: the level's own winner, then the study's order: fixed, levels in order, targets).
// A grasp stops at a level once its failures reach the leader's, or its Wilson upper bound at z = 4 is
// below the leader's success rate; a new winner is reported on
// kReportStream, as PlanLevel's are. Deterministic at any thread count (pulls in fixed chunks).
void CrossValidate(const Scene& scene, const TradeoffOptions& options, const ExecutionContext& context,
                   TradeoffResult* result);

// The uncertainty `base` scaled by `scale` along the chosen axes (the others as in `base`).
Uncertainty ScaleUncertainty(const Uncertainty& base, double scale, ScaleAxis axis);

// The inverse query: the largest scale s at which passes(s) holds, for a predicate that holds at
// small scales and fails at large ones (the validated lower bound of the best grasp >= the target).
// From `start`, doubles (or halves) until the answer is bracketed, then bisects geometrically until
// the bracket's ratio is below 1 + relative_tolerance.
struct ScaleQuery {
  double start = 1;                  // > 0
  double smallest = 1.0 / 1024;      // below it: not reachable
  double largest = 1024;             // above it: reached everywhere searched
  double relative_tolerance = 0.02;  // > 0
};
ScaleAnswer LargestPassingScale(const std::function<bool(double)>& passes, const ScaleQuery& query);

// The axis names of `tradeoff --target-axis`: "ray", "position", "orientation".
std::string_view ToString(ScaleAxis axis);
std::optional<ScaleAxis> ScaleAxisFromString(std::string_view name);

// The inverse query for one target, answered by re-planning (PlanLevel, warm-started from the last
// plan) at scaled copies of `base`: passes(s) is "the best grasp's validated lower bound >= target".
// Throws Cancelled once context.cancel reads true; reports no progress.
TargetAnswer PlanForTarget(const Scene& scene, const Uncertainty& base, double target, ScaleAxis axis,
                           const std::vector<Candidate>& candidates, const TradeoffOptions& options,
                           const ExecutionContext& context = {});

// Expected time per successful pick: every attempt senses and picks, a failed one also costs the
// retry; attempts succeed independently with probability `quality`, so 1/quality attempts are
// expected: (sensing + pick)/q + retry·(1 − q)/q. Infinity for q = 0.
double ExpectedTimePerPick(double quality, double sensing_s, double pick_s, double retry_s);

}  // namespace pushgrasp
