// Local refinement of one grasp with NLopt: the continuous parameters of a candidate (closing-axis
// angle, lateral offset, clearance of the opening) are moved within bounds set by the neighbouring
// candidates to maximise the quality on one fixed set of pose errors.
//
// The objective. Sample i of every evaluation uses pose error i of (seed, kRefinementStream), so the
// objective is a deterministic function of the parameters and differences between two grasps are
// not blurred by sampling noise (common random numbers). It is the success rate on those `samples`
// errors: a step function with steps of 1/samples. It is not smoothed further, by choice: the success
// probability under the Gaussian pose uncertainty is already the pose-error density convolved with
// the success region, so with a few hundred errors the staircase follows a smooth hill closely, and
// its steps only show at parameter scales far below the bounds. What the optimizer must not do is
// chase those steps, so the search starts with steps of a quarter of each bound's width and stops at
// `xtol` of it (no ftol: on a plateau ftol would stop at once). Surrogates such as a graded outcome
// or the force-closure margin were considered and rejected as the objective: they reward something
// else than the success probability, and a grasp that wins on them can lose on it. They serve only
// to break ties (plan.h, "Ties"): with `epsilon_tie_break`, the objective adds ε̄/(1 + ε̄)/samples,
// ε̄ the mean Ferrari–Canny ε over the successful samples. That term is below one success's worth, so
// it never reorders grasps with different success counts, and it gives the flat top of the staircase
// (every sample a success) a smooth slope towards the better-held grasp.
//
// The objective's optimum is biased upwards (the best of many evaluations on one error set), so the
// caller re-estimates it on fresh errors (plan.h).
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "pushgrasp/candidates/candidate.h"
#include "pushgrasp/candidates/generator.h"
#include "pushgrasp/evaluator/error.h"
#include "pushgrasp/evaluator/fields.h"
#include "pushgrasp/evaluator/quality.h"
#include "pushgrasp/evaluator/sampling.h"
#include "pushgrasp/evaluator/scenario.h"
#include "pushgrasp/evaluator/simulator.h"

namespace pushgrasp {

// NLopt's derivative-free algorithms pushgrasp accepts, by NLopt's own names.
std::string RefineAlgorithmNames();  // "LN_SBPLX, LN_NELDERMEAD, ..."
std::vector<std::string> RefineAlgorithms();  // the same as a list
bool IsRefineAlgorithm(const std::string& name);

struct RefineOptions {
  std::string algorithm = "LN_BOBYQA";  // one of RefineAlgorithmNames(); docs/plan.md compares them
  int max_evaluations = 60;            // objective evaluations, >= 1 (the start counts as one)
  std::int64_t samples = 1000;         // pose errors per evaluation, >= 1
  double xtol = 0.02;                  // stop when a step moves every parameter by less than this
                                       // fraction of its bound's width, in (0, 1)
  double time_limit = 0;               // [s], >= 0; 0 = none
  // Which parameters move; a fixed one keeps the start's value.
  bool angle = true, lateral = true, clearance = true;
  // Absolute bounds [deg, length, length]; unset: from the neighbouring candidates (NeighbourBounds).
  std::optional<Range> angle_deg_bounds, lateral_bounds, clearance_bounds;
  std::uint64_t seed = 1;  // of the objective's pose errors (stream kRefinementStream)
  bool epsilon_tie_break = true;  // equal success counts: the higher mean ε wins (above)
  // Optional: every sample of every evaluation (QualityOptions::sample_sink).
  std::function<void(const SampleRecord&)> sample_sink;

  // The first invalid field and its valid range; empty if valid.
  FieldError Validate() const;
};

// The `refine:` section's keys (fields.h).
template <typename O, typename Visit>
  requires ConfigOf<O, RefineOptions>
void VisitConfigKeys(O& o, Visit&& visit) {
  visit(FieldSpec{.key = "algorithm", .kind = FieldKind::kChoice, .doc = "NLopt's derivative-free algorithm (docs/plan.md compares them)",
                  .choices = RefineAlgorithms},
        o.algorithm);
  visit(FieldSpec{.key = "max_evaluations", .kind = FieldKind::kInteger, .min = 1,
                  .doc = "objective evaluations, the start counting as one"},
        o.max_evaluations);
  visit(FieldSpec{.key = "samples", .kind = FieldKind::kInteger, .unit = "samples", .min = 1, .max = 1e12,
                  .doc = "pose errors per evaluation"},
        o.samples);
  visit(FieldSpec{.key = "xtol", .min = 0, .max = 1, .min_open = true, .max_open = true,
                  .doc = "stop when a step moves every parameter by less than this fraction of its bound's width"},
        o.xtol);
  visit(FieldSpec{.key = "time_limit", .unit = "s", .min = 0, .doc = "wall-clock limit; 0: none"}, o.time_limit);
  visit(FieldSpec{.key = "angle", .kind = FieldKind::kBool, .doc = "the closing-axis angle moves"}, o.angle);
  visit(FieldSpec{.key = "lateral", .kind = FieldKind::kBool, .doc = "the lateral offset moves"}, o.lateral);
  visit(FieldSpec{.key = "clearance", .kind = FieldKind::kBool, .doc = "the opening's clearance moves"}, o.clearance);
  visit(FieldSpec{.key = "angle_deg_bounds", .kind = FieldKind::kRange, .unit = "deg",
                  .doc = "absolute bounds of the angle, containing the start's; unset (null): from the neighbouring candidates"},
        o.angle_deg_bounds);
  visit(FieldSpec{.key = "lateral_bounds", .kind = FieldKind::kRange, .unit = "length",
                  .doc = "absolute bounds of the lateral offset, containing the start's; unset: from the neighbours"},
        o.lateral_bounds);
  visit(FieldSpec{.key = "clearance_bounds", .kind = FieldKind::kRange, .unit = "length",
                  .doc = "absolute bounds of the clearance, containing the start's; unset: from the neighbours"},
        o.clearance_bounds);
}

// The bounds of the start's placement that the neighbouring candidates set: the angle between the
// nearest other candidate angles below and above (on the circle), the lateral offset between the
// nearest offsets of candidates at the start's angle, the clearance from half the start's to the most
// the gripper opens. A side with no neighbour mirrors the other side; with none at all the angle gets
// ±15° and the offset ±1/4 of the part's diameter.
struct PlacementBounds {
  Range angle_deg, lateral, clearance;
};
PlacementBounds NeighbourBounds(const Part& part, const Gripper& gripper, const Candidate& start,
                                const std::vector<Candidate>& candidates);

struct RefineResult {
  Candidate start;                   // as given
  Candidate best;                    // the best grasp evaluated (the start if nothing beat it); id
                                     // start.id + "r", source kUser
  GraspPlacement start_placement, best_placement;
  PlacementBounds bounds;            // the bounds used
  double start_objective = 0;        // success rate on the objective's errors (+ the ε term, above)
  double best_objective = 0;
  int evaluations = 0;
  std::string stop;                  // NLopt's reason, e.g. "xtol_reached", "maxeval_reached"
  std::int64_t samples = 0;          // simulations run
  std::int64_t fallbacks = 0;        // of them, those the event engine handed to Box2D
  double seconds = 0;
};

// The success rate of grasps on the fixed pose errors of (seed, kRefinementStream), plus the ε term
// if epsilon_tie_break: the objective.
class RefineObjective {
 public:
  // Evaluates on context.threads threads; throws Cancelled as EvaluateQuality does (no progress).
  RefineObjective(const Scene& scene, const Uncertainty& uncertainty, const RefineOptions& options,
                  const ExecutionContext& context = {});
  double operator()(const Candidate& grasp) const;
  std::int64_t fallbacks() const { return fallbacks_; }  // over every evaluation so far

 private:
  const Scene& scene_;
  Uncertainty uncertainty_;
  QualityOptions quality_;
  bool epsilon_tie_break_;
  ExecutionContext context_;
  mutable std::int64_t fallbacks_ = 0;  // a tally, not state: the value stays a function of the grasp
};

// Refines `start` (one of `candidates` or not; they only set the bounds). Throws InputError for
// invalid options or bounds that exclude the start, std::runtime_error if NLopt fails, Cancelled once
// context.cancel reads true. context.progress gets ("refine", evaluations so far, max_evaluations)
// after every evaluation, on the calling thread.
RefineResult Refine(const Scene& scene, const Uncertainty& uncertainty, const Candidate& start,
                    const std::vector<Candidate>& candidates, const RefineOptions& options,
                    const ExecutionContext& context = {});

}  // namespace pushgrasp
