// Monte Carlo grasp quality under pose uncertainty: the success probability of a push-grasp, estimated
// in parallel over counter-based pose-error samples, bit-identical for any thread count.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "pushgrasp/evaluator/context.h"
#include "pushgrasp/evaluator/error.h"
#include "pushgrasp/evaluator/grasp_measures.h"
#include "pushgrasp/evaluator/outcome.h"
#include "pushgrasp/evaluator/sampling.h"
#include "pushgrasp/evaluator/scenario.h"
#include "pushgrasp/evaluator/simulator.h"
#include "pushgrasp/evaluator/variation.h"

namespace pushgrasp {

enum class Estimator {
  kMean,         // fraction of successes, with a Wilson 95% interval
  kPdfWeighted,  // the paper's Σ p(δi)·s_i / Σ p(δi); see QualityResult::pdf_weighted
};
std::string_view ToString(Estimator estimator);
std::optional<Estimator> EstimatorFromString(std::string_view name);

inline constexpr double kNotEvaluated = std::numeric_limits<double>::quiet_NaN();
inline constexpr double kZ95 = 1.959963984540054;  // two-sided 95% standard normal quantile

struct Interval {
  double low = 0, high = 1;
};
// Wilson score interval for `successes` of `trials` (real, so that an effective sample size can be
// given); [0, 1] for no trials.
Interval WilsonInterval(double successes, double trials, double z = kZ95);

// One evaluated sample, for --samples-out.
struct SampleRecord {
  int cell = 0;             // index into the grid's uncertainties (0 for EvaluateQuality)
  std::uint64_t index = 0;  // sample index in the stream
  PoseSample sample;
  // Drawn beyond the pose (variation.h): μ (NaN: the gripper's), the centre-of-mass offset, and how
  // many outlines were drawn (0: the shape does not vary; `simulate --shape-sample` redraws it).
  double friction = std::numeric_limits<double>::quiet_NaN();
  double com_offset_x = 0, com_offset_y = 0;
  int shape_draws = 0;
  Outcome outcome = Outcome::kNotSettled;
  MeasureValues measures = kNoMeasures;  // if QualityOptions::measures and the sample succeeded
  bool tip_pinch = false;  // force closure pinched on a jaw tip with the centre of mass outside (lift.h)
  int lift_held = -1;      // force closure with the lift known: 1 held when lifted, 0 not; else -1
};

// The most samples (their one documented range, in the CLI and the YAML alike): a trillion samples is
// ~4 months of one core.
inline constexpr std::int64_t kMaxSamples = 1'000'000'000'000;

struct QualityOptions {
  std::int64_t samples = 100;                // samples per grasp (per cell of a grid), 1..kMaxSamples
  std::uint64_t seed = 1;                    // seed of the pose-error stream
  std::uint64_t stream = kEvaluationStream;  // purpose id; same stream = common random numbers
  Sampler sampler = Sampler::kRandom;
  Estimator estimator = Estimator::kMean;  // which estimate `quality` reports
  // Also the graded measures of every successful sample (grasp_measures.h), summarised per grasp in
  // QualityResult::measures. Keeps at most kExactMeasureSamples of them per grasp (MeasureAccumulator).
  bool measures = false;
  // Optional: every sample, in (cell, index) order, called from one thread at a time, on the root
  // process only (processes.h; the root's sink decides whether records are gathered). Costs a buffer
  // of a fixed number of records (memory stays flat in the sample count).
  std::function<void(const SampleRecord&)> sample_sink;
  // Optional: a cell stops at the end of the first block (in sample order) after which more than
  // this many of its samples have failed the success it counts (QualityResult::success); its result
  // then covers the samples up to there. For a pass/fail question on `samples` samples, past that many
  // failures the answer cannot change. −1: every sample is evaluated.
  std::int64_t failure_limit = -1;

  // The first invalid field and its valid range; empty if valid.
  FieldError Validate() const;
};

// Running sums of one evaluation. Integer counts; the floating sums are bit-identical only if tallies
// are merged in a fixed order (the evaluator merges fixed-size blocks in block order).
struct QualityTally {
  std::array<std::int64_t, kAllOutcomes.size()> counts{};  // indexed by Outcome
  double weight_sum = 0;                                   // Σ p(δi)/p(0)
  double weight_sq_sum = 0;       // Σ (p(δi)/p(0))², for the effective sample size
  double weighted_successes = 0;  // Σ p(δi)/p(0)·s_i
  VariationCounts variation;      // what the shape draws cost
  std::int64_t fallbacks = 0;     // samples the event engine handed to Box2D (Simulator::FellBack)
  std::int64_t tip_pinches = 0;   // force-closure samples that are tip pinches (lift.h)
  std::int64_t lift_held = 0;     // force-closure samples held when lifted (lift known only)

  void Add(Outcome outcome, double weight);
  void Merge(const QualityTally& other);
  std::int64_t samples() const;
  std::int64_t successes() const { return counts[static_cast<int>(Outcome::kForceClosure)]; }
  // The samples that fail `success`: not force closure, or (kLift) not held when lifted.
  std::int64_t failures(Success success) const {
    return samples() - (success == Success::kLift ? lift_held : successes());
  }
};

// Starts "not evaluated": samples 0 and NaN estimates.
struct QualityResult {
  Estimator estimator = Estimator::kMean;
  double quality = kNotEvaluated;  // `mean` or `pdf_weighted`, as `estimator` says
  // Wilson 95% interval of `quality`; for pdf_weighted, at the effective sample size.
  double ci_low = kNotEvaluated;
  double ci_high = kNotEvaluated;
  double mean = kNotEvaluated;  // successes / samples
  // Σ p(δi)·s_i / Σ p(δi). With δ drawn from p it estimates ∫p²s / ∫p², the success rate under a
  // Gaussian narrower by √2: kept to reproduce the paper, not a probability of success under p.
  double pdf_weighted = kNotEvaluated;
  double effective_samples = 0;  // Kish's (Σw)² / Σw² of the pdf weights
  std::array<std::int64_t, kAllOutcomes.size()> outcome_counts{};  // indexed by Outcome
  VariationCounts variation;  // shape redraws, rejections and fresh decompositions over the samples
  std::int64_t fallbacks = 0;  // samples the event engine handed to Box2D from the start
  // Force-closure samples pinched on a jaw tip with the centre of mass outside the jaws (lift.h): in
  // the plane held, lifted they swing out. Counted whether or not the lift is known.
  std::int64_t tip_pinches = 0;
  // The lift (lift.h), when the part has mass properties; else lift_known is false and the rest NaN.
  bool lift_known = false;
  std::int64_t lift_successes = 0;      // force closure and held when lifted
  double lift_quality = kNotEvaluated;  // lift_successes / samples
  double lift_ci_low = kNotEvaluated;   // its Wilson 95% interval
  double lift_ci_high = kNotEvaluated;
  // What rank, plan and tradeoff maximise for this scene (SuccessIn, lift.h), and its success count,
  // rate and interval: force closure's (successes, mean, ci_low, ci_high) or the lift's.
  Success success = Success::kForceClosure;
  std::int64_t chosen_successes() const { return success == Success::kLift ? lift_successes : successes; }
  double chosen_rate() const { return success == Success::kLift ? lift_quality : mean; }
  Interval chosen_interval() const {
    return success == Success::kLift ? Interval{lift_ci_low, lift_ci_high} : Interval{ci_low, ci_high};
  }
  // Over the successful samples, indexed by Measure; count 0 unless QualityOptions::measures.
  std::array<MeasureSummary, kMeasureCount> measures{};
  std::int64_t samples = 0;
  std::int64_t successes = 0;
  int threads = 0;     // worker threads used (per process)
  int processes = 1;   // processes that shared the samples (processes.h)
  double seconds = 0;  // wall time
  double samples_per_second = 0;

  std::int64_t count(Outcome outcome) const { return outcome_counts[static_cast<int>(outcome)]; }
  const MeasureSummary& measure(Measure m) const { return measures[static_cast<int>(m)]; }
  std::string FullReport() const;  // a few lines: estimates, interval, every outcome, timing
  // One line on the lift (lift.h) for reports: the lift quality and its interval when known, else the
  // tip pinches if there are any; empty otherwise.
  std::string LiftReport() const;
};

// The estimates from a tally (timing fields left 0); the lift's too if `lift_known`.
QualityResult Summarize(const QualityTally& tally, Estimator estimator, bool lift_known = false);

// The quality of `grasp` under `uncertainty`: options.samples push-grasps, sample i with the pose error
// of (options.seed, options.stream, i), on context.threads threads. Throws InputError if the options,
// the context or the uncertainty are invalid, Cancelled once context.cancel reads true (polled between
// samples). context.progress gets ("evaluate", samples done, samples in all) on the calling thread,
// on the root process only (with several processes `done` is the root's share scaled up, an estimate).
// Under MPI a collective: every process calls it with the same inputs, the blocks of samples are split
// among them, and every process gets the same result, bit for bit that of one process.
QualityResult EvaluateQuality(const Scene& scene, const Grasp& grasp, const Uncertainty& uncertainty,
                              const QualityOptions& options, const ExecutionContext& context = {});

// Every std multiplied by `factor` (robustness to more error: with the same stream, sample i at k×
// the uncertainty has the same normal deviates, k times larger).
Uncertainty ScaledUncertainty(const Uncertainty& uncertainty, double factor);

struct QualityGridResult {
  std::vector<QualityResult> cells;  // one per uncertainty, in order (their timing fields are 0)
  std::int64_t samples = 0;          // over all cells
  int threads = 0;                   // per process
  int processes = 1;
  double seconds = 0;
  double samples_per_second = 0;
};

// Many uncertainties of one grasp as one parallel job (a loop over cell × block). Every cell uses the
// same stream, so sample i of every cell has the same normal deviates scaled by its stds, and each
// cell's result equals EvaluateQuality's for that uncertainty bit for bit. A collective like
// EvaluateQuality: the cells' blocks are split among the processes.
QualityGridResult EvaluateQualityGrid(const Scene& scene, const Grasp& grasp,
                                      const std::vector<Uncertainty>& cells, const QualityOptions& options,
                                      const ExecutionContext& context = {});

}  // namespace pushgrasp
