// The plan pipeline (plan.h): rank, refine, validate, with the time and samples of each stage.
#include "pushgrasp/planner/plan.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "pushgrasp/evaluator/error.h"
#include "pushgrasp/planner/simulator_arms.h"
#include "pushgrasp/planner/stop_condition.h"
#include "pushgrasp/planner/tradeoff.h"
#include "nested_options.h"
#include "ties.h"

namespace pushgrasp {
namespace {

using Clock = std::chrono::steady_clock;
double SecondsSince(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

constexpr double kRankShareOfTimeLimit = 0.6;

// A key's value, larger is better: NaN (not measured) is worst.
double Score(const ValidatedGrasp& g, std::string_view key) {
  double v = NAN;
  if (key == "breaking_scale") v = g.breaking.measured() ? g.breaking.scale : NAN;
  if (key == "robustness") v = g.robustness.chosen_rate();
  if (key == "epsilon") v = g.validation.measure(Measure::kEpsilon).q05;
  if (key == "com_offset") v = -g.validation.measure(Measure::kComOffsetDiameters).mean;
  return std::isnan(v) ? -INFINITY : v;
}

// The breaking scale's search: from twice the uncertainty (a tied grasp passes at 1× nearly by
// definition, so a round there would tell nothing) up by doubling or down by halving, then bisected
// to 5%.
constexpr ScaleQuery kBreakingSearch{2, 1.0 / 1024, 1024, 0.05};

}  // namespace

std::string_view ToString(TieBreak rule) {
  switch (rule) {
    case TieBreak::kBreakingScale: return "breaking_scale";
    case TieBreak::kRobustness: return "robustness";
    case TieBreak::kEpsilon: return "epsilon";
    case TieBreak::kComOffset: return "com_offset";
    case TieBreak::kNone: return "none";
  }
  return "?";
}

std::optional<TieBreak> TieBreakFromString(std::string_view name) {
  for (TieBreak r : {TieBreak::kBreakingScale, TieBreak::kRobustness, TieBreak::kEpsilon, TieBreak::kComOffset,
                     TieBreak::kNone})
    if (ToString(r) == name) return r;
  return std::nullopt;
}

std::vector<std::string_view> TieBreakKeys(TieBreak rule) {
  if (rule == TieBreak::kBreakingScale) return {"breaking_scale", "com_offset", "epsilon"};
  std::vector<std::string_view> keys = {"robustness", "epsilon", "com_offset"};
  if (rule == TieBreak::kNone) return {};
  const auto first = std::find(keys.begin(), keys.end(), ToString(rule));
  std::rotate(keys.begin(), first, first + 1);  // the chosen key first, the others in their order
  return keys;
}

std::vector<int> TiedWithBest(const std::vector<ValidatedGrasp>& grasps) {
  int best = 0;
  for (int i = 1; i < static_cast<int>(grasps.size()); ++i)
    if (grasps[i].validation.chosen_rate() > grasps[best].validation.chosen_rate()) best = i;
  std::vector<int> tied = {best};
  const Interval b = grasps[best].validation.chosen_interval();
  for (int i = 0; i < static_cast<int>(grasps.size()); ++i) {
    const Interval q = grasps[i].validation.chosen_interval();
    if (i != best && q.high >= b.low && q.low <= b.high) tied.push_back(i);
  }
  return tied;
}

TieBreakChoice BreakTie(const std::vector<ValidatedGrasp>& grasps, const std::vector<int>& tied, TieBreak rule) {
  std::vector<int> field = tied;
  for (std::string_view key : TieBreakKeys(rule)) {
    double top = -INFINITY;
    for (int i : field) top = std::max(top, Score(grasps[i], key));
    std::erase_if(field, [&](int i) { return Score(grasps[i], key) < top; });
    if (field.size() == 1) return {field.front(), std::string(key)};
  }
  return {field.front(), "quality"};
}

std::vector<BreakingScale> BreakingScales(int grasps, const std::function<QualityResult(int, double)>& evaluate,
                                          double target) {
  std::vector<BreakingScale> found(grasps);
  double best = 0;  // the largest breaking scale found so far
  for (int k = 0; k < grasps; ++k) {
    BreakingScale& b = found[k];
    b.scale = 0;
    b.failing = INFINITY;
    LargestPassingScale(
        [&](double s) {
          if (b.failing <= best) return false;  // it cannot win any more: the rest of its search is free
          const QualityResult q = evaluate(k, s);
          ++b.evaluations;
          b.samples += q.samples;
          b.fallbacks += q.fallbacks;
          const bool passes = q.chosen_interval().low >= target;
          (passes ? b.scale : b.failing) = s;
          return passes;
        },
        kBreakingSearch);
    best = std::max(best, b.scale);
  }
  return found;
}

std::int64_t MostFailuresPassing(std::int64_t samples, double target) {
  std::int64_t failures = -1;
  const double n = static_cast<double>(samples);
  while (failures < samples && WilsonInterval(n - static_cast<double>(failures + 1), n).low >= target) ++failures;
  return failures;
}

std::vector<int> TiedArms(const RankSummary& ranking, int most) {
  const auto recommended = std::find_if(ranking.ranking.begin(), ranking.ranking.end(),
                                        [&](const ArmSummary& a) { return a.arm == ranking.recommended; });
  if (recommended == ranking.ranking.end()) return {};
  std::vector<int> tied = {recommended->arm};
  for (int i = 0; i < std::min<int>(most, static_cast<int>(ranking.ranking.size())); ++i) {
    const ArmSummary& a = ranking.ranking[i];
    if (a.arm != recommended->arm && a.pulls > 0 && a.ci_high >= recommended->ci_low && a.ci_low <= recommended->ci_high)
      tied.push_back(a.arm);
  }
  return tied;
}

TieBreak RankingTieBreak(TieBreak rule) { return rule == TieBreak::kBreakingScale ? TieBreak::kRobustness : rule; }

RankChoice ChooseFromRanking(const Scene& scene, const Uncertainty& uncertainty,
                             const std::vector<Candidate>& candidates, const RankSummary& ranking,
                             const PlanOptions& options, const ExecutionContext& context) {
  const ExecutionContext quiet{context.threads, nullptr, context.cancel};
  std::vector<int> arms = TiedArms(ranking, options.top);
  if (options.tie_break == TieBreak::kNone && !arms.empty()) arms = {arms.front()};
  const TieBreak rule = RankingTieBreak(options.tie_break);
  RankChoice choice;
  const std::int64_t measures = 1 + 2 * (static_cast<std::int64_t>(arms.size()) - 1);  // tied: also robustness
  choice.samples = std::clamp<std::int64_t>(ranking.samples / measures, 100, options.robustness_samples);
  QualityOptions measured;
  measured.samples = choice.samples;
  measured.seed = options.seed;
  measured.stream = kEvaluationStream;  // the ranking's own errors: a choice among its arms, no claim
  measured.measures = true;
  QualityOptions wider = measured;
  wider.measures = false;
  const Uncertainty scaled = ScaledUncertainty(uncertainty, options.robustness_factor);
  for (int arm : arms) {
    ValidatedGrasp g;
    g.candidate = candidates[arm];
    g.validation = EvaluateQuality(scene, g.candidate.ToGrasp(), uncertainty, measured, quiet);
    if (arms.size() > 1) g.robustness = EvaluateQuality(scene, g.candidate.ToGrasp(), scaled, wider, quiet);
    g.rank = *std::find_if(ranking.ranking.begin(), ranking.ranking.end(),
                           [&](const ArmSummary& a) { return a.arm == arm; });
    choice.grasps.push_back(std::move(g));
  }
  if (choice.grasps.size() > 1) {
    std::vector<int> all(choice.grasps.size());
    for (int i = 0; i < static_cast<int>(all.size()); ++i) all[i] = i;
    const TieBreakChoice broken = BreakTie(choice.grasps, all, rule);
    choice.chosen = broken.chosen;
    choice.decided_by = broken.decided_by;
  }
  return choice;
}

FieldError PlanOptions::Validate(int candidates) const {
  static_assert(kMinValidationSamples == 2000, "the range VisitConfigKeys(PlanOptions) declares");
  if (const FieldError error = CheckDeclaredRanges(*this)) return error;
  if (time_limit >= 1e300) return {"time_limit", "must be a finite number >= 0 below 1e300, got " + std::to_string(time_limit)};
  if (const double reachable = WilsonInterval(static_cast<double>(breaking_samples), static_cast<double>(breaking_samples)).low;
      !(target <= reachable)) {
    std::ostringstream out;
    out << "must be a number in (0, " << reachable << "]: the 95% lower bound of " << breaking_samples
        << " successes out of plan.breaking_samples = " << breaking_samples << " is " << reachable << ", got " << target;
    return {"target", out.str()};
  }
  return ValidateNested(seed, rank, refine, candidates, "the plan");
}

PlanResult Plan(const Scene& scene, const Uncertainty& uncertainty, const std::vector<Candidate>& candidates,
                const PlanOptions& options, const ExecutionContext& context) {
  if (candidates.empty()) throw InputError("no feasible candidate grasp to plan with");
  if (const FieldError error = options.Validate(static_cast<int>(candidates.size())))
    throw InputError(error.In("plan"));
  if (const FieldError error = context.Validate()) throw InputError(error);
  const ExecutionContext quiet{context.threads, nullptr, context.cancel};  // the stages this reports itself
  const auto started = Clock::now();
  PlanResult result;

  // Rank.
  PlannerOptions rank = options.rank;
  rank.seed = options.seed;
  const TimeLimit time_limit{options.time_limit, started};
  rank.time_limit = time_limit.ForStage(rank.time_limit, kRankShareOfTimeLimit);
  std::vector<Grasp> grasps;
  for (const Candidate& c : candidates) grasps.push_back(c.ToGrasp());
  const SimulatorArms arms(scene, grasps, uncertainty, Sampler::kRandom, options.seed, kEvaluationStream);
  result.ranking = Rank(arms, rank, context);
  result.stages.push_back({"rank", result.ranking.samples, result.ranking.fallbacks, result.ranking.seconds});

  const auto rank_summary = [&](int arm) {
    return *std::find_if(result.ranking.ranking.begin(), result.ranking.ranking.end(),
                         [&](const ArmSummary& a) { return a.arm == arm; });
  };
  result.recommended.candidate = candidates[result.ranking.recommended];
  result.recommended.rank = rank_summary(result.ranking.recommended);

  // Refine the recommendation.
  const TimeLimit remaining{time_limit.Left()};  // what the ranking left
  const bool refine = options.refine_enabled && (time_limit.none() || !remaining.none());
  if (refine) {
    RefineOptions refine_options = options.refine;
    refine_options.seed = options.seed;
    refine_options.epsilon_tie_break = options.tie_break != TieBreak::kNone;
    refine_options.time_limit = remaining.ForStage(refine_options.time_limit);
    try {
      result.refinement = Refine(scene, uncertainty, result.recommended.candidate, candidates, refine_options, context);
    } catch (const InputError& e) {
      throw InputError(e.field(), e.what() + std::string(" (refining the recommendation ") +
                                      result.recommended.candidate.id + ")");
    }
    result.refinement_ran = true;
    result.refined.candidate = result.refinement.best;
    result.stages.push_back(
        {"refine", result.refinement.samples, result.refinement.fallbacks, result.refinement.seconds});
  }

  // Validate on fresh pose errors: the top of the ranking (the recommendation first), then the refined.
  const auto validate_started = Clock::now();
  QualityOptions validation;
  validation.samples = options.validation_samples;
  validation.seed = options.seed;
  validation.stream = kValidationStream;
  validation.measures = true;  // the tie-break and the grasp in robot terms use them
  const int top = std::min<int>(options.top, static_cast<int>(result.ranking.ranking.size()));
  const std::int64_t total = (top + (refine ? 1 : 0)) * options.validation_samples;
  std::int64_t done = 0, fallbacks = 0;
  const auto validate = [&](const Candidate& c) {
    QualityResult q = EvaluateQuality(scene, c.ToGrasp(), uncertainty, validation, quiet);
    done += q.samples;
    fallbacks += q.fallbacks;
    if (context.progress) context.progress("validate", done, total);
    return q;
  };
  for (int i = 0; i < top; ++i) {
    const ArmSummary& a = result.ranking.ranking[i];
    result.top.push_back({candidates[a.arm], validate(candidates[a.arm]), a, {}, {}});
  }
  const auto listed = std::find_if(result.top.begin(), result.top.end(), [&](const ValidatedGrasp& g) {
    return g.rank.arm == result.ranking.recommended;
  });
  result.recommended.validation =
      listed != result.top.end() ? listed->validation : validate(result.recommended.candidate);
  result.best = result.recommended;
  if (refine) {
    // Unchanged by the refinement: the same grasp, so the same validation.
    result.refined.validation = result.refinement.best == result.recommended.candidate
                                    ? result.recommended.validation
                                    : validate(result.refined.candidate);
    result.refined_won =
        result.refined.validation.chosen_successes() > result.recommended.validation.chosen_successes();
    if (result.refined_won) result.best = result.refined;
  }
  result.best_is_refined = result.refined_won;
  if (options.tie_break != TieBreak::kNone) {
    // Every validated grasp competes: the top of the ranking, the recommendation, the refined grasp.
    std::vector<ValidatedGrasp> field = result.top;
    if (listed == result.top.end()) field.push_back(result.recommended);
    const bool refined_listed = refine && !(result.refined.candidate == result.recommended.candidate);
    if (refined_listed) field.push_back(result.refined);
    const std::vector<int> tied = TiedWithBest(field);
    int chosen = tied.front();
    if (tied.size() > 1 && options.tie_break == TieBreak::kBreakingScale) {
      QualityOptions breaking = validation;
      breaking.samples = options.breaking_samples;
      breaking.measures = false;
      // Past this many failures a scale fails whatever the rest of its samples give: stop there.
      breaking.failure_limit = MostFailuresPassing(options.breaking_samples, options.target);
      const std::vector<BreakingScale> scales = BreakingScales(
          static_cast<int>(tied.size()),
          [&](int k, double scale) {
            return EvaluateQuality(scene, field[tied[k]].candidate.ToGrasp(), ScaledUncertainty(uncertainty, scale),
                                   breaking, quiet);
          },
          options.target);
      for (std::size_t k = 0; k < tied.size(); ++k) {
        field[tied[k]].breaking = scales[k];
        done += scales[k].samples;
        fallbacks += scales[k].fallbacks;
      }
    } else if (tied.size() > 1) {
      QualityOptions robustness = validation;
      robustness.samples = std::min(options.robustness_samples, options.validation_samples);
      robustness.measures = false;
      const Uncertainty wider = ScaledUncertainty(uncertainty, options.robustness_factor);
      for (int i : tied) {
        field[i].robustness = EvaluateQuality(scene, field[i].candidate.ToGrasp(), wider, robustness, quiet);
        done += field[i].robustness.samples;
        fallbacks += field[i].robustness.fallbacks;
      }
    }
    if (tied.size() > 1) {
      const TieBreakChoice choice = BreakTie(field, tied, options.tie_break);
      chosen = choice.chosen;
      result.decided_by = choice.decided_by;
      // The secondary scores stay with the reported grasps (robustness, as before, with the listed only).
      for (int i : tied) {
        for (ValidatedGrasp& g : result.top)
          if (g.candidate == field[i].candidate) g.robustness = field[i].robustness, g.breaking = field[i].breaking;
        for (ValidatedGrasp* g : {&result.recommended, &result.refined})
          if (g->candidate == field[i].candidate) g->breaking = field[i].breaking;
      }
    }
    for (int i : tied) result.tied.push_back(field[i].candidate.id);
    result.best = field[chosen];
    result.best_is_refined = refined_listed && chosen == static_cast<int>(field.size()) - 1;
  }
  result.stages.push_back({"validate", done, fallbacks, SecondsSince(validate_started)});

  for (const StageRecord& s : result.stages) result.samples += s.samples, result.fallbacks += s.fallbacks;
  result.seconds = SecondsSince(started);
  return result;
}

}  // namespace pushgrasp
