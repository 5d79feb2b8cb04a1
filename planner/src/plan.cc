// The plan pipeline (plan.h): rank, refine, validate, with the time and samples of each stage.
#include "pushgrasp/planner/plan.h"

#include <algorithm>
#include <chrono>
#include <sstream>

#include "pushgrasp/evaluator/error.h"
#include "pushgrasp/evaluator/processes.h"
#include "pushgrasp/planner/simulator_arms.h"

namespace pushgrasp {
namespace {

using Clock = std::chrono::steady_clock;
double SecondsSince(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

constexpr double kRankShareOfTimeLimit = 0.6;

}  // namespace

std::string PlanOptions::Validate(int candidates) const {
  std::ostringstream out;
  if (validation_samples < kMinValidationSamples)
    out << "validation_samples must be an integer >= " << kMinValidationSamples << ", got " << validation_samples;
  else if (top < 1)
    out << "top must be an integer >= 1, got " << top;
  else if (!(time_limit >= 0 && time_limit < 1e300))
    out << "time_limit must be a number >= 0, got " << time_limit;
  else if (threads < 0)
    out << "threads must be >= 0, got " << threads;
  if (!out.str().empty()) return out.str();
  if (std::string e = rank.Validate(candidates); !e.empty()) return "planner." + e;
  if (std::string e = refine.Validate(); !e.empty()) return "refine." + e;
  return "";
}

PlanResult Plan(const Scene& scene, const Uncertainty& uncertainty, const std::vector<Candidate>& candidates,
                const PlanOptions& options) {
  if (candidates.empty()) throw InputError("no feasible candidate grasp to plan with");
  if (const std::string error = options.Validate(static_cast<int>(candidates.size())); !error.empty())
    throw InputError(error);
  const auto started = Clock::now();
  PlanResult result;

  // Rank.
  PlannerOptions rank = options.rank;
  rank.seed = options.seed;
  rank.threads = options.threads;
  if (options.time_limit > 0)
    rank.time_limit = rank.time_limit > 0 ? std::min(rank.time_limit, kRankShareOfTimeLimit * options.time_limit)
                                          : kRankShareOfTimeLimit * options.time_limit;
  if (options.progress) rank.progress = [&](std::int64_t done, std::int64_t total) { options.progress("rank", done, total); };
  std::vector<Grasp> grasps;
  for (const Candidate& c : candidates) grasps.push_back(c.ToGrasp());
  const SimulatorArms arms(scene, grasps, uncertainty, Sampler::kRandom, options.seed, kEvaluationStream);
  result.ranking = Rank(arms, rank);
  result.stages.push_back({"rank", result.ranking.samples, result.ranking.seconds});

  const auto rank_summary = [&](int arm) {
    return *std::find_if(result.ranking.ranking.begin(), result.ranking.ranking.end(),
                         [&](const ArmSummary& a) { return a.arm == arm; });
  };
  result.recommended.candidate = candidates[result.ranking.recommended];
  result.recommended.rank = rank_summary(result.ranking.recommended);

  // Refine the recommendation.
  // The root's clock decides for every process (processes.h).
  const double remaining =
      processes::BroadcastFromRoot(options.time_limit > 0 ? options.time_limit - SecondsSince(started) : 0.0);
  const bool refine = options.refine_enabled && (options.time_limit == 0 || remaining > 0);
  if (refine) {
    RefineOptions refine_options = options.refine;
    refine_options.seed = options.seed;
    refine_options.threads = options.threads;
    if (options.time_limit > 0)
      refine_options.time_limit = refine_options.time_limit > 0 ? std::min(refine_options.time_limit, remaining) : remaining;
    if (options.progress)
      refine_options.progress = [&](int done, int total) { options.progress("refine", done, total); };
    try {
      result.refinement = Refine(scene, uncertainty, result.recommended.candidate, candidates, refine_options);
    } catch (const InputError& e) {
      throw InputError("refine." + std::string(e.what()) + " (refining the recommendation " +
                       result.recommended.candidate.id + ")");
    }
    result.refinement_ran = true;
    result.refined.candidate = result.refinement.best;
    result.stages.push_back({"refine", result.refinement.samples, result.refinement.seconds});
  }

  // Validate on fresh pose errors: the top of the ranking (the recommendation first), then the refined.
  const auto validate_started = Clock::now();
  QualityOptions validation;
  validation.samples = options.validation_samples;
  validation.seed = options.seed;
  validation.stream = kValidationStream;
  validation.threads = options.threads;
  const int top = std::min<int>(options.top, static_cast<int>(result.ranking.ranking.size()));
  const std::int64_t total = (top + (refine ? 1 : 0)) * options.validation_samples;
  std::int64_t done = 0;
  const auto validate = [&](const Candidate& c) {
    QualityResult q = EvaluateQuality(scene, c.ToGrasp(), uncertainty, validation);
    done += q.samples;
    if (options.progress) options.progress("validate", done, total);
    return q;
  };
  for (int i = 0; i < top; ++i) {
    const ArmSummary& a = result.ranking.ranking[i];
    result.top.push_back({candidates[a.arm], validate(candidates[a.arm]), a});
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
    result.refined_won = result.refined.validation.successes > result.recommended.validation.successes;
    if (result.refined_won) result.best = result.refined;
  }
  result.stages.push_back({"validate", done, SecondsSince(validate_started)});

  for (const StageRecord& s : result.stages) result.samples += s.samples;
  result.seconds = SecondsSince(started);
  return result;
}

}  // namespace pushgrasp
