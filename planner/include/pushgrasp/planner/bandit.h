// Ranking candidates as a multi-armed bandit: the policies that choose which arm gets the next pulls,
// the stopping rules (budget, wall clock, (ε, δ) certificate), and the summary of a run.
//
// A run proceeds in batches of `batch` pulls. The policy picks a whole batch from the statistics at
// its start (pending pulls count as taken, so a batch spreads over the contenders); the pulls run in
// parallel and their rewards are applied in batch order. Neither the batch nor the order depends on
// the thread count, so a seed gives identical results for any `threads` (and any number of MPI
// processes: the pulls of a batch are split among them and the rewards shared).
//
// Recommendation: the arm with the highest 2.5% quantile of its posterior (or the highest posterior
// mean if !recommend_lower_bound); ties go to the arm with more pulls, then to the lower index. The
// posterior is Beta(1 + s, 1 + f) (so the quantile is the arm's ci_low), except under
// neighbour_thompson: there arm k also borrows its neighbours' evidence, the counts of each arm j at
// distance d (Arms::Coordinates) weighted by exp(−d²/2) — or, if larger, by twin_weight·exp(−d_t²/2)
// with d_t the distance to j's twin (Arms::TwinCoordinates) — and scaled down to at most neighbour_weight
// pulls in all. A quality is a success rate averaged over the pose error, so it changes little within
// one std of it, and the own counts outweigh the borrowed ones once the arm has many pulls. An arm never
// pulled is not recommended once any arm has been. Under pruning only surviving arms are recommended.
// When the certificate ends a run, the recommended arm is the certified one.
//
// Certificate: with β(n) = log(K·π²·n²/(3δ)) and KL bounds L_k, U_k at level β(n_k) (posterior.h),
// every bound holds for every arm at every pull count with probability >= 1 − δ (a union bound over
// arms and counts). The run is certified when L_h > U_l − ε for the recommended arm h and the other
// arm l with the highest U: then μ_h >= μ_k − ε for all k with probability >= 1 − δ, whatever the
// policy that chose the pulls.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "pushgrasp/evaluator/context.h"
#include "pushgrasp/evaluator/error.h"
#include "pushgrasp/evaluator/fields.h"
#include "pushgrasp/planner/arms.h"
#include "pushgrasp/planner/stop_condition.h"  // StopReason

namespace pushgrasp {

enum class Policy {
  kUniform,   // "uniform": round robin over all arms
  kPruning,   // "pruning": round robin over the survivors; every prune_interval pulls drop the worst
              // prune_fraction of them (iterative pruning)
  kUcb1,      // "ucb1": empirical mean + sqrt(2 ln t / n)
  kBayesUcb,  // "bayes_ucb": the 1 − 1/t quantile of the Beta posterior
  kThompson,  // "thompson": each pull goes to the argmax of one posterior draw per arm
  kLucb,      // "lucb": KL-LUCB best-arm identification; pulls the leader and its strongest rival,
              // stops when certified
  kTopTwo,    // "top_two": top-two Thompson sampling (Russo 2016): each pull goes with probability 1/2
              // to the argmax of a posterior draw, else to the argmax of fresh draws that differs from
              // it; stops when certified. Needs no pull per arm
  kNeighbourThompson,  // "neighbour_thompson": Thompson sampling on posteriors that borrow the evidence
                       // of neighbouring arms and twins (above), except that a fifth of the draws use the
                       // arms' own posteriors; arms without coordinates: plain thompson
};
std::string_view ToString(Policy policy);
std::optional<Policy> PolicyFromString(std::string_view name);
std::string PolicyNames();  // "uniform, pruning, ucb1, bayes_ucb, thompson, lucb, top_two, neighbour_thompson"
// Whether the policy needs every arm pulled once (so a budget below the number of arms is an error).
bool NeedsPullPerArm(Policy policy);

// One line of the trace: the state after a batch.
struct BatchRecord {
  std::int64_t batch = 0;    // 1-based
  std::int64_t samples = 0;  // pulls so far
  int recommended = 0;       // arm index
  double recommended_mean = 0;  // its posterior mean
};

struct PlannerOptions {
  Policy policy = Policy::kThompson;
  std::int64_t budget = 20000;  // most pulls in all, >= 1 (>= the number of arms if NeedsPullPerArm)
  double time_limit = 0;        // wall-clock limit [s], >= 0; 0 = none. Checked between batches
  bool certify = false;         // also stop on the (ε, δ) certificate (always on for lucb and top_two)
  double epsilon = 0.02;        // certificate: within this of the best, >= 0
  double delta = 0.05;          // certificate: wrong with probability at most this, in (0, 1)
  int batch = 16;               // pulls per batch, >= 1; fixes the results (never derived from threads)
  std::int64_t prune_interval = 1000;  // pruning: drop arms every this many pulls, >= 1
  double prune_fraction = 0.3;  // pruning: the fraction of survivors dropped, in (0, 1); at least one
  // neighbour_thompson: the most pulls' worth of evidence an arm borrows from its neighbours, finite,
  // >= 0 (0: none, plain thompson). Benchmarked on the wide bench scenario (40 seeds, before the own
  // draws): median samples needed 504 at 200, 1280 at 100, 1632 at 50.
  double neighbour_weight = 200;
  // neighbour_thompson: how much an arm near another's twin (the jaws swapped) counts as its neighbour,
  // in [0, 1] (0: twins are not neighbours; 1: as much as an arm at the twin's place).
  double twin_weight = 1;
  // Recommend by the posterior's 2.5% quantile (ci_low) rather than its mean: an arm with few lucky
  // pulls does not displace a well-sampled one (benchmarked: fewer samples to a stable answer).
  bool recommend_lower_bound = true;
  std::uint64_t seed = 1;       // seed of the policy's own randomness (thompson)
  // Optional: called after every batch, from the calling thread, on the root process only.
  std::function<void(const BatchRecord&)> trace;

  // The first invalid field and its valid range; empty if valid. `arms` > 0 also checks the budget
  // against the number of arms.
  FieldError Validate(int arms = 0) const;
};

// The `planner:` section's keys, in one fixed order (fields.h): the YAML reader, the records and the
// job fingerprint come from this list.
template <typename O, typename Visit>
  requires ConfigOf<O, PlannerOptions>
void VisitConfigKeys(O& o, Visit&& visit) {
  visit(FieldSpec{.key = "policy", .kind = FieldKind::kChoice, .doc = "which candidate gets the next samples (docs/rank.md); --policy overrides it",
                  .choices = EnumNames<Policy, 8>},
        o.policy);
  visit(FieldSpec{.key = "budget", .kind = FieldKind::kInteger, .unit = "samples", .min = 1, .max = 1e12,
                  .doc = "most samples in all (>= the candidates for policies that pull every arm); --budget overrides it"},
        o.budget);
  visit(FieldSpec{.key = "time_limit", .unit = "s", .min = 0, .doc = "wall-clock limit, checked between batches; 0: none"}, o.time_limit);
  visit(FieldSpec{.key = "certify", .kind = FieldKind::kBool, .doc = "also stop on the (epsilon, delta) certificate; always on for lucb and top_two"}, o.certify);
  visit(FieldSpec{.key = "epsilon", .min = 0, .doc = "certificate: within this of the best"}, o.epsilon);
  visit(FieldSpec{.key = "delta", .min = 0, .max = 1, .min_open = true, .max_open = true,
                  .doc = "certificate: wrong with probability at most this"},
        o.delta);
  visit(FieldSpec{.key = "batch", .kind = FieldKind::kInteger, .unit = "samples", .min = 1, .doc = "samples per parallel batch; fixes the results, whatever the thread count"},
        o.batch);
  visit(FieldSpec{.key = "prune_interval", .kind = FieldKind::kInteger, .unit = "samples", .min = 1,
                  .doc = "pruning: drop candidates every this many samples"},
        o.prune_interval);
  visit(FieldSpec{.key = "prune_fraction", .min = 0, .max = 1, .min_open = true, .max_open = true,
                  .doc = "pruning: the fraction of survivors dropped (at least one)"},
        o.prune_fraction);
  visit(FieldSpec{.key = "recommend", .kind = FieldKind::kChoice,
                  .doc = "recommend by the posterior's 2.5% quantile (lower_bound) or its mean",
                  .choices = [] { return std::vector<std::string>{"lower_bound", "mean"}; }},
        o.recommend_lower_bound);  // a bool choice: true is the first name
  visit(FieldSpec{.key = "neighbour_weight", .unit = "samples", .min = 0,
                  .doc = "neighbour_thompson: most evidence borrowed from neighbours"},
        o.neighbour_weight);
  visit(FieldSpec{.key = "twin_weight", .min = 0, .max = 1, .doc = "neighbour_thompson: how much a twin counts as a neighbour"},
        o.twin_weight);
}

// Whether the (ε, δ) certificate is a stopping rule: `certify`, or a policy that always stops on it.
bool StopsOnCertificate(const PlannerOptions& options);

struct ArmSummary {
  int arm = 0;                // index into the arms
  std::int64_t pulls = 0;
  std::int64_t successes = 0;
  double mean = 0;            // posterior mean (1 + s) / (2 + n)
  double ci_low = 0, ci_high = 1;  // equal-tailed 95% interval of the Beta posterior
  std::int64_t pruned_at = -1;     // pulls in all when pruning dropped it; -1 while it survives
};

// Starts "not run": StopReason::kNotRun and no arms.
struct RankSummary {
  Policy policy = Policy::kThompson;
  StopReason stop_reason = StopReason::kNotRun;
  std::vector<ArmSummary> ranking;  // best first: survivors, then by the recommendation's order
  int recommended = -1;             // arm index, ranking[0].arm
  bool certified = false;           // the certificate held at the end (checked even if not a stop rule)
  std::int64_t samples = 0;         // pulls in all
  std::int64_t fallbacks = 0;       // of them, those the event engine handed to Box2D (Arms::Fallbacks)
  std::int64_t batches = 0;
  int threads = 0;                  // per process
  int processes = 1;                // that shared each batch's pulls (processes.h)
  double seconds = 0;               // wall time

  std::string BriefReport() const;  // one line
};

// Ranks `arms`. Throws InputError if the options are invalid for them. Under MPI a collective: every
// process calls it with the same arms and options, each batch's pulls are split among them, and every
// process gets the same summary (timing aside), that of one process. A time_limit is judged by the
// root's clock. Pulls run on context.threads threads; context.progress gets ("rank", pulls so far,
// budget) after every batch on the root; Cancelled is thrown after the batch in which context.cancel
// read true on any process.
RankSummary Rank(const Arms& arms, const PlannerOptions& options, const ExecutionContext& context = {});

}  // namespace pushgrasp
