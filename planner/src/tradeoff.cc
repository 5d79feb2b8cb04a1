// The trade-off study (tradeoff.h): per-level planning with common random numbers, the warm start
// from the nearest solved level, the scale bisection and the throughput arithmetic.
#include "pushgrasp/planner/tradeoff.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <sstream>

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "pushgrasp/evaluator/error.h"
#include "pushgrasp/planner/simulator_arms.h"
#include "nested_options.h"

namespace pushgrasp {
namespace {

using Clock = std::chrono::steady_clock;
constexpr std::int64_t kMinTradeoffValidationSamples = 100;

// The stds of a level as a point, each divided by its largest value over the levels (1 if all 0).
std::vector<std::vector<double>> NormalisedStds(const std::vector<AccuracyLevel>& levels) {
  std::vector<std::vector<double>> points;
  for (const AccuracyLevel& l : levels)
    points.push_back({l.uncertainty.position_std, l.uncertainty.orientation_std, l.uncertainty.AlongAxisStd()});
  for (std::size_t axis = 0; axis < 3; ++axis) {
    double largest = 0;
    for (const auto& p : points) largest = std::max(largest, p[axis]);
    for (auto& p : points) p[axis] /= largest > 0 ? largest : 1;
  }
  return points;
}

double SquaredDistance(const std::vector<double>& a, const std::vector<double>& b) {
  double sum = 0;
  for (std::size_t k = 0; k < a.size(); ++k) sum += (a[k] - b[k]) * (a[k] - b[k]);
  return sum;
}

}  // namespace

FieldError TradeoffOptions::Validate(int candidates) const {
  if (validation_samples < kMinTradeoffValidationSamples)
    return {"validation_samples", "must be an integer >= " + std::to_string(kMinTradeoffValidationSamples) +
                                      ", got " + std::to_string(validation_samples)};
  return ValidateNested(seed, rank, refine, candidates, "the tradeoff");
}

LevelResult PlanLevel(const Scene& scene, const AccuracyLevel& level, const std::vector<Candidate>& candidates,
                      const std::optional<Candidate>& fixed, const std::optional<Candidate>& incumbent,
                      const TradeoffOptions& options, const ExecutionContext& context,
                      bool fixed_chosen_on_validation) {
  if (const std::string error = ValidateUncertainty(level.uncertainty); !error.empty())
    throw InputError("level " + level.name + ": " + error);
  const ExecutionContext quiet{context.threads, nullptr, context.cancel};
  LevelResult result;
  result.level = level;

  result.found_at = level.name;

  PlannerOptions rank = options.rank;
  rank.seed = options.seed;
  // The budget follows the precision asked: stop once the pick is certified within rank.epsilon of the
  // best (with probability 1 - rank.delta); rank.budget is the cap.
  rank.certify = true;
  std::vector<Grasp> grasps;
  for (const Candidate& c : candidates) grasps.push_back(c.ToGrasp());
  const SimulatorArms arms(scene, grasps, level.uncertainty, Sampler::kRandom, options.seed, kEvaluationStream);
  const RankSummary ranking = Rank(arms, rank, quiet);
  result.samples += ranking.samples;
  result.fallbacks += ranking.fallbacks;
  result.ranking_samples = ranking.samples;
  result.certified = ranking.certified;

  // Contenders in tie order: recommendation (or its refinement), fixed, neighbour's best.
  std::vector<std::pair<Candidate, std::string>> contenders = {{candidates[ranking.recommended], "ranking"}};
  if (options.refine_enabled) {
    RefineOptions refine = options.refine;
    refine.seed = options.seed;
    const RefineResult refined = Refine(scene, level.uncertainty, contenders[0].first, candidates, refine, quiet);
    result.samples += refined.samples;
    result.fallbacks += refined.fallbacks;
    if (!(refined.best == contenders[0].first)) contenders.push_back({refined.best, "refined"});
  }
  if (fixed) contenders.push_back({*fixed, "fixed"});
  if (incumbent) contenders.push_back({*incumbent, "neighbour"});

  QualityOptions validation;
  validation.samples = options.validation_samples;
  validation.seed = options.seed;
  validation.stream = kValidationStream;
  // One distinct grasp has nothing to be compared with: it wins without validation.
  const bool alone = std::all_of(contenders.begin(), contenders.end(),
                                 [&](const auto& c) { return c.first == contenders[0].first; });
  std::vector<QualityResult> qualities;
  for (std::size_t i = 0; i < contenders.size() && !alone; ++i) {
    const auto same = std::find_if(contenders.begin(), contenders.begin() + static_cast<std::ptrdiff_t>(i),
                                   [&](const auto& c) { return c.first == contenders[i].first; });
    if (same != contenders.begin() + static_cast<std::ptrdiff_t>(i)) {  // the same grasp: the same samples
      qualities.push_back(qualities[static_cast<std::size_t>(same - contenders.begin())]);
      continue;
    }
    qualities.push_back(EvaluateQuality(scene, contenders[i].first.ToGrasp(), level.uncertainty, validation, quiet));
    result.samples += qualities.back().samples;
    result.fallbacks += qualities.back().fallbacks;
    result.validated.push_back({contenders[i].first, qualities.back().successes, qualities.back().samples});
  }
  std::size_t winner = 0;
  for (std::size_t i = 1; i < qualities.size(); ++i)
    if (qualities[i].chosen_successes() > qualities[winner].chosen_successes()) winner = i;
  result.best = contenders[winner].first;
  result.chosen_from = contenders[winner].second;
  // Reported on samples that chose nothing: the validation samples picked the winner here and, being the
  // same normals scaled, at the neighbouring levels too; on them the claims ran up to 0.05 high.
  QualityOptions report = validation;
  report.stream = kReportStream;
  result.quality = EvaluateQuality(scene, result.best.ToGrasp(), level.uncertainty, report, quiet);
  result.samples += result.quality.samples;
  result.fallbacks += result.quality.fallbacks;
  if (!fixed || *fixed == result.best) {
    result.fixed = result.quality;
  } else if (!fixed_chosen_on_validation) {
    // The fixed grasp lost here, so it was validated: those samples chose nothing about which grasp is
    // fixed, and it is reported whether it wins or not, so they are its fresh estimate (docs/tradeoff.md).
    const auto is_fixed = [](const auto& c) { return c.second == "fixed"; };
    result.fixed = qualities[static_cast<std::size_t>(
        std::find_if(contenders.begin(), contenders.end(), is_fixed) - contenders.begin())];
  } else {
    result.fixed = EvaluateQuality(scene, fixed->ToGrasp(), level.uncertainty, report, quiet);
    result.samples += result.fixed.samples;
    result.fallbacks += result.fixed.fallbacks;
  }
  return result;
}

TradeoffResult RunTradeoff(const Scene& scene, const std::vector<AccuracyLevel>& levels,
                           const std::vector<Candidate>& candidates, const std::optional<Candidate>& fixed,
                           const TradeoffOptions& options, const ExecutionContext& context,
                           const TargetQueries& queries) {
  if (levels.empty()) throw InputError("no accuracy level to plan for");
  if (candidates.empty()) throw InputError("no feasible candidate grasp to plan with");
  if (const FieldError error = options.Validate(static_cast<int>(candidates.size())).In("plan")) throw InputError(error);
  if (const FieldError error = context.Validate()) throw InputError(error);
  for (const AccuracyLevel& l : levels)
    if (const std::string error = ValidateUncertainty(l.uncertainty); !error.empty())
      throw InputError("level " + l.name + ": " + error);
  const auto started = Clock::now();
  const std::vector<std::vector<double>> points = NormalisedStds(levels);
  const auto size = [](const std::vector<double>& p) { return p[0] + p[1] + p[2]; };

  // The most accurate level first: without a given fixed grasp, its best becomes the fixed one.
  std::vector<std::size_t> order(levels.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return size(points[a]) < size(points[b]); });

  TradeoffResult result;
  result.levels.resize(levels.size());
  std::vector<bool> solved(levels.size(), false);
  for (std::size_t n = 0; n < order.size(); ++n) {
    const std::size_t k = order[n];
    std::optional<Candidate> incumbent;
    double nearest = std::numeric_limits<double>::infinity();
    for (std::size_t j = 0; j < levels.size(); ++j) {
      if (!solved[j]) continue;
      if (const double d = SquaredDistance(points[j], points[k]); d < nearest) {
        nearest = d;
        incumbent = result.levels[j].best;
      }
    }
    // Without a given fixed grasp, the first (most accurate) level's best becomes it.
    const std::optional<Candidate> fixed_here = fixed ? fixed : n == 0 ? std::nullopt : std::optional(result.fixed);
    // The first level's pick is chosen on validation samples only when the refinement gave a second contender.
    const bool fixed_chosen_on_validation = !fixed && options.refine_enabled;
    LevelResult level =
        PlanLevel(scene, levels[k], candidates, fixed_here, incumbent, options, context, fixed_chosen_on_validation);
    if (n == 0) {
      result.fixed = fixed ? *fixed : level.best;
      result.fixed_found_at = fixed ? "--grasp" : level.level.name;
    }
    result.samples += level.samples;
    result.fallbacks += level.fallbacks;
    result.levels[k] = std::move(level);
    solved[k] = true;
    if (context.progress) context.progress("tradeoff", static_cast<std::int64_t>(n + 1), static_cast<std::int64_t>(order.size()));
  }
  result.seconds = std::chrono::duration<double>(Clock::now() - started).count();
  for (double target : queries.targets)
    result.targets.push_back(PlanForTarget(scene, queries.base, target, queries.axis, candidates, options, context));
  CrossValidate(scene, options, context, &result);
  return result;
}

namespace {

// Pulls of one grasp on the validation stream run in chunks of this many: the stop is checked between
// chunks, so where a grasp stops does not depend on the thread count.
constexpr std::int64_t kRaceChunk = 32;
// A contender also stops once its Wilson upper bound at this z (a one-sided error of 3e-5 per check)
// is below the leader's success rate: at a level of quality 0.5 the exact rule alone ran most
// contenders to ~700 of 1000 samples, which made the cross-validation cost more than the ranking.
constexpr double kRaceZ = 4;

// The grasp's successes on the first validation samples at `uncertainty`, stopped between chunks once
// it can no longer end with more successes than the leader's `leader_successes` (its failures reach the
// leader's), or almost surely will not (the bound above).
LevelValidation Race(const Scene& scene, const Candidate& grasp, const Uncertainty& uncertainty,
                     std::int64_t leader_successes, const TradeoffOptions& options, const ExecutionContext& context,
                     tbb::task_arena& arena, std::int64_t* fallbacks) {
  const SimulatorArms arms(scene, {grasp.ToGrasp()}, uncertainty, Sampler::kRandom, options.seed, kValidationStream);
  const std::int64_t n = options.validation_samples;
  const double leader_rate = static_cast<double>(leader_successes) / static_cast<double>(n);
  const auto hopeless = [&](const LevelValidation& v) {
    if (v.samples - v.successes >= n - leader_successes) return true;
    return v.samples > 0 && WilsonInterval(static_cast<double>(v.successes), static_cast<double>(v.samples), kRaceZ).high <
                                leader_rate;
  };
  LevelValidation v{grasp, 0, 0};
  std::vector<char> success(static_cast<std::size_t>(kRaceChunk));
  while (v.samples < n && !hopeless(v)) {
    if (context.Cancelling()) throw Cancelled();
    const std::int64_t first = v.samples, count = std::min(kRaceChunk, n - first);
    arena.execute([&] {
      tbb::parallel_for(std::int64_t{0}, count, [&](std::int64_t i) {
        success[static_cast<std::size_t>(i)] = arms.Pull(0, first + i) ? 1 : 0;
      });
    });
    for (std::int64_t i = 0; i < count; ++i) v.successes += success[static_cast<std::size_t>(i)];
    v.samples += count;
  }
  *fallbacks += arms.Fallbacks();
  return v;
}

}  // namespace

void CrossValidate(const Scene& scene, const TradeoffOptions& options, const ExecutionContext& context,
                   TradeoffResult* result) {
  const auto started = Clock::now();
  const ExecutionContext quiet{context.threads, nullptr, context.cancel};
  // The study's grasps in its order, each with where it was chosen first.
  std::vector<std::pair<Candidate, std::string>> study;
  const auto add = [&](const Candidate& c, const std::string& where) {
    if (std::none_of(study.begin(), study.end(), [&](const auto& s) { return s.first == c; }))
      study.push_back({c, where});
  };
  add(result->fixed, result->fixed_found_at);
  for (const LevelResult& l : result->levels) add(l.best, l.found_at);
  for (const TargetAnswer& t : result->targets) {
    char where[64];
    std::snprintf(where, sizeof where, "target %g", t.target);
    if (t.at) add(t.at->best, where);
  }
  CrossValidationSummary& summary = result->cross;
  summary.grasps = static_cast<int>(study.size());
  tbb::task_arena arena(context.threads > 0 ? context.threads : tbb::info::default_concurrency());
  const std::int64_t n = options.validation_samples;
  for (LevelResult& l : result->levels) {
    const auto full = [&](const Candidate& c) {
      return std::find_if(l.validated.begin(), l.validated.end(),
                          [&](const LevelValidation& v) { return v.grasp == c && v.samples == n; });
    };
    std::int64_t samples = 0, fallbacks = 0;
    if (full(l.best) == l.validated.end()) {  // it won alone, unvalidated
      l.validated.push_back(Race(scene, l.best, l.level.uncertainty, -1, options, quiet, arena, &fallbacks));
      samples += n;
    }
    LevelValidation leader = *full(l.best);
    std::string leader_found_at;  // empty: the level's own winner
    for (const auto& [grasp, where] : study) {
      if (full(grasp) != l.validated.end()) continue;  // validated here already
      l.validated.push_back(Race(scene, grasp, l.level.uncertainty, leader.successes, options, quiet, arena, &fallbacks));
      const LevelValidation& v = l.validated.back();
      samples += v.samples;
      if (v.samples == n && v.successes > leader.successes) leader = v, leader_found_at = where;
    }
    if (!leader_found_at.empty()) {
      // A grasp found elsewhere beats the level's own: reported on fresh samples, as PlanLevel reports.
      ++summary.replaced;
      l.best = leader.grasp;
      l.chosen_from = "study";
      l.found_at = leader_found_at;
      QualityOptions report;
      report.samples = n;
      report.seed = options.seed;
      report.stream = kReportStream;
      l.quality = EvaluateQuality(scene, l.best.ToGrasp(), l.level.uncertainty, report, quiet);
      samples += l.quality.samples;
      fallbacks += l.quality.fallbacks;
      if (l.best == result->fixed) l.fixed = l.quality;
    }
    l.samples += samples;
    l.fallbacks += fallbacks;
    summary.samples += samples;
    summary.fallbacks += fallbacks;
  }
  result->samples += summary.samples;
  result->fallbacks += summary.fallbacks;
  summary.seconds = std::chrono::duration<double>(Clock::now() - started).count();
}

Uncertainty ScaleUncertainty(const Uncertainty& base, double scale, ScaleAxis axis) {
  Uncertainty u = base;
  if (axis == ScaleAxis::kRay || axis == ScaleAxis::kPosition) {
    u.position_std *= scale;
    u.along_axis_std *= scale;
  }
  if (axis == ScaleAxis::kRay || axis == ScaleAxis::kOrientation) u.orientation_std *= scale;
  return u;
}

ScaleAnswer LargestPassingScale(const std::function<bool(double)>& passes, const ScaleQuery& query) {
  ScaleAnswer answer;
  double pass = 0, fail = std::numeric_limits<double>::infinity();  // the bracket
  const auto test = [&](double s) {
    ++answer.evaluations;
    const bool ok = passes(s);
    (ok ? pass : fail) = s;
    return ok;
  };
  double s = query.start;
  if (test(s)) {
    while (std::isinf(fail) && s * 2 <= query.largest) test(s *= 2);
  } else {
    while (pass == 0 && s / 2 >= query.smallest) test(s /= 2);
  }
  if (pass > 0 && !std::isinf(fail))
    while (fail / pass > 1 + query.relative_tolerance) test(std::sqrt(pass * fail));
  answer.reachable = pass > 0;
  answer.scale = pass;
  answer.failing = fail;
  return answer;
}

double ExpectedTimePerPick(double quality, double sensing_s, double pick_s, double retry_s) {
  if (!(quality > 0)) return std::numeric_limits<double>::infinity();
  return (sensing_s + pick_s) / quality + retry_s * (1 - quality) / quality;
}

std::string_view ToString(ScaleAxis axis) {
  switch (axis) {
    case ScaleAxis::kRay: return "ray";
    case ScaleAxis::kPosition: return "position";
    case ScaleAxis::kOrientation: return "orientation";
  }
  return "?";
}

std::optional<ScaleAxis> ScaleAxisFromString(std::string_view name) {
  for (ScaleAxis a : {ScaleAxis::kRay, ScaleAxis::kPosition, ScaleAxis::kOrientation})
    if (ToString(a) == name) return a;
  return std::nullopt;
}

TargetAnswer PlanForTarget(const Scene& scene, const Uncertainty& base, double target, ScaleAxis axis,
                           const std::vector<Candidate>& candidates, const TradeoffOptions& options,
                           const ExecutionContext& context) {
  const auto started = Clock::now();
  std::map<double, LevelResult> plans;
  std::optional<Candidate> last;
  std::int64_t fallbacks = 0;
  const auto passes = [&](double s) {
    char name[64];
    std::snprintf(name, sizeof name, "scale %g", s);
    const AccuracyLevel level{name, ScaleUncertainty(base, s, axis), 0};
    LevelResult r = PlanLevel(scene, level, candidates, std::nullopt, last, options, context);
    last = r.best;
    fallbacks += r.fallbacks;
    const bool ok = r.quality.chosen_interval().low >= target;
    plans.emplace(s, std::move(r));
    return ok;
  };
  TargetAnswer result{target, LargestPassingScale(passes, ScaleQuery{}), std::nullopt, 0, 0};
  if (result.answer.reachable) result.at = plans.at(result.answer.scale);
  result.fallbacks = fallbacks;
  result.seconds = std::chrono::duration<double>(Clock::now() - started).count();
  return result;
}

}  // namespace pushgrasp
