// The bandit run: validation, the batch loop with its stopping rules, pruning, and the summary. Each
// batch's pulls are split among the processes (processes.h); every process runs the same policy state.
#include "pushgrasp/planner/bandit.h"

#include <tbb/blocked_range.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numeric>

#include "policies.h"
#include "pushgrasp/evaluator/error.h"
#include "pushgrasp/evaluator/processes.h"
#include "pushgrasp/planner/posterior.h"

namespace pushgrasp {

namespace {

constexpr std::array<std::pair<Policy, std::string_view>, 8> kPolicyNames = {
    {{Policy::kUniform, "uniform"},
     {Policy::kPruning, "pruning"},
     {Policy::kUcb1, "ucb1"},
     {Policy::kBayesUcb, "bayes_ucb"},
     {Policy::kThompson, "thompson"},
     {Policy::kLucb, "lucb"},
     {Policy::kTopTwo, "top_two"},
     {Policy::kNeighbourThompson, "neighbour_thompson"}}};


// The recommendation rule of bandit.h, over the active arms.
int Recommend(const BanditState& s) {
  int best = -1;
  double best_score = -1;
  for (int k = 0; k < s.size(); ++k) {
    if (!s.active[k] || (s.pulls[k] == 0 && s.samples > 0)) continue;
    const double score = s.score[k];
    if (best < 0 || score > best_score || (score == best_score && s.pulls[k] > s.pulls[best]))
      best = k, best_score = score;
  }
  return best;
}

// Drops the worst prune_fraction of the active arms (at least one, never the last): lowest posterior
// mean first; among equal means fewer pulls, then the higher index.
void Prune(BanditState& s, double fraction, std::vector<std::int64_t>& pruned_at) {
  std::vector<int> alive;
  for (int k = 0; k < s.size(); ++k)
    if (s.active[k]) alive.push_back(k);
  const int count = static_cast<int>(alive.size());
  const int drop = std::min(count - 1, std::max(1, static_cast<int>(std::floor(fraction * count))));
  std::sort(alive.begin(), alive.end(), [&](int a, int b) {
    const double ma = s.PosteriorMean(a), mb = s.PosteriorMean(b);
    if (ma != mb) return ma < mb;
    if (s.pulls[a] != s.pulls[b]) return s.pulls[a] < s.pulls[b];
    return a > b;
  });
  for (int i = 0; i < drop; ++i) {
    s.active[alive[i]] = 0;
    pruned_at[alive[i]] = s.samples;
  }
}

// The recommendation's score of arm k: the mean of the policy's posterior, or its 2.5% quantile
// (recommend_lower_bound).
double Score(const BanditState& s, const Selector& selector, int k, bool lower_bound) {
  const BetaPosterior p = selector.Posterior(s, k);
  return lower_bound ? p.Quantile(0.025) : p.Mean();
}

// What every process must agree on (threads aside: each process may use its own).
std::uint64_t JobFingerprint(int arms, const PlannerOptions& o) {
  using processes::Fingerprint;
  std::uint64_t h = Fingerprint(processes::kFingerprintStart, arms);
  VisitConfigKeys(o, [&h](const FieldSpec&, const auto& field) { h = Fingerprint(h, field); });
  return Fingerprint(h, o.seed);  // evaluation.seed's, not a planner key
}

}  // namespace

std::string_view ToString(Policy policy) {
  for (const auto& [p, name] : kPolicyNames)
    if (p == policy) return name;
  return "unknown";
}

std::optional<Policy> PolicyFromString(std::string_view name) {
  for (const auto& [p, n] : kPolicyNames)
    if (n == name) return p;
  return std::nullopt;
}

std::string PolicyNames() {
  std::string names;
  for (const auto& [p, name] : kPolicyNames) names += (names.empty() ? "" : ", ") + std::string(name);
  return names;
}

bool NeedsPullPerArm(Policy policy) {
  return policy != Policy::kThompson && policy != Policy::kTopTwo && policy != Policy::kNeighbourThompson;
}

bool StopsOnCertificate(const PlannerOptions& options) {
  return options.certify || options.policy == Policy::kLucb || options.policy == Policy::kTopTwo;
}

FieldError PlannerOptions::Validate(int arms) const {
  if (const FieldError error = CheckDeclaredRanges(*this)) return error;
  if (arms > 0 && NeedsPullPerArm(policy) && budget < arms)
    return {"budget", "must be >= the number of arms (" + std::to_string(arms) + ") for policy " +
                          std::string(ToString(policy)) + ", got " + std::to_string(budget)};
  return {};
}

bool Certified(const std::vector<std::int64_t>& pulls, const std::vector<std::int64_t>& successes, int leader,
               double epsilon, double delta) {
  const int arms = static_cast<int>(pulls.size());
  if (arms == 1) return pulls[0] > 0;
  const auto bound = [&](int k, bool upper) {
    if (pulls[k] == 0) return upper ? 1.0 : 0.0;
    const double n = static_cast<double>(pulls[k]);
    const double mean = successes[k] / n, level = CertificateLevel(arms, n, delta);
    return upper ? KlUpperBound(mean, n, level) : KlLowerBound(mean, n, level);
  };
  const double low = bound(leader, false);
  for (int k = 0; k < arms; ++k)
    if (k != leader && !(low > bound(k, true) - epsilon)) return false;
  return true;
}

namespace {

std::unique_ptr<Selector> MakeSelector(const PlannerOptions& options, const Arms& arms) {
  switch (options.policy) {
    case Policy::kUniform:
    case Policy::kPruning: return MakeRoundRobin();
    case Policy::kUcb1: return MakeUcb1();
    case Policy::kBayesUcb: return MakeBayesUcb();
    case Policy::kThompson: return MakeThompson(options.seed, false, arms.size());
    case Policy::kLucb: return MakeLucb(options.delta);
    case Policy::kTopTwo: return MakeThompson(options.seed, true, arms.size());
    case Policy::kNeighbourThompson:
      return MakeNeighbourThompson(options.seed, arms, options.twin_weight, options.neighbour_weight);
  }
  return nullptr;
}

}  // namespace

RankSummary Rank(const Arms& arms, const PlannerOptions& options, const ExecutionContext& context) {
  const int count = arms.size();
  if (count < 1) throw InputError("no arms to rank");
  if (const FieldError error = options.Validate(count)) throw InputError(error.In("planner"));
  if (const FieldError error = context.Validate()) throw InputError(error);
  const auto start = std::chrono::steady_clock::now();
  const auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };

  processes::CheckSameJob(JobFingerprint(count, options), "rank");
  const int process = processes::Index(), process_count = processes::Count();
  const bool root = processes::IsRoot();

  RankSummary summary;
  const std::int64_t fallbacks_before = arms.Fallbacks();  // arms may have been ranked before
  summary.policy = options.policy;
  summary.threads = context.threads > 0 ? context.threads : tbb::info::default_concurrency();
  summary.processes = process_count;
  tbb::task_arena arena(summary.threads);

  BanditState s;
  s.pulls.assign(count, 0);
  s.successes.assign(count, 0);
  s.active.assign(count, 1);
  std::unique_ptr<Selector> selector = MakeSelector(options, arms);
  s.score.resize(count);
  for (int k = 0; k < count; ++k) s.score[k] = Score(s, *selector, k, options.recommend_lower_bound);
  std::vector<std::int64_t> pruned_at(count, -1);
  const bool pruning = options.policy == Policy::kPruning;
  const bool certify = StopsOnCertificate(options);
  std::int64_t next_prune = options.prune_interval;
  int active = count;
  std::vector<int> picks, rescore;
  std::vector<std::int64_t> pull_index;
  std::vector<char> rewards;

  // Checked before every batch, in this order; the interrupt after every batch, gathered with its rewards.
  const StopCondition stop =
      (certify ? StopCondition::Certificate([&] {
        return s.samples > 0 && Certified(s.pulls, s.successes, Recommend(s), options.epsilon, options.delta);
      })
               : StopCondition()) ||
      StopCondition::Samples(&s.samples, options.budget) || StopCondition::Time({options.time_limit, start}) ||
      (pruning ? StopCondition(StopReason::kSingleArm, [&] { return active == 1; }) : StopCondition());
  const StopCondition interrupt = StopCondition::Interrupt(context);

  for (;;) {
    if (const std::optional<StopReason> reason = stop.Check()) {
      summary.stop_reason = *reason;
      break;
    }
    std::int64_t n = std::min<std::int64_t>(options.batch, options.budget - s.samples);
    if (pruning) n = std::min(n, next_prune - s.samples);  // prune exactly every prune_interval pulls
    s.leader = Recommend(s);
    picks.clear();
    selector->Select(s, static_cast<int>(n), arena, &picks);

    // Pull j of arm k is the arm's j-th pull: its pose error j (common random numbers).
    pull_index.resize(n);
    {
      std::vector<std::int64_t> taken = s.pulls;
      for (std::int64_t i = 0; i < n; ++i) pull_index[i] = taken[picks[i]]++;
    }
    // This process's pulls are i = process, process + P, ...; every process sends `share` rewards
    // (padded) and receives all of them, so that every one applies the same rewards in batch order.
    // After them, whether it was cancelled: every process stops after the same batch.
    const std::int64_t share = (n + process_count - 1) / process_count;
    std::vector<char> my_rewards(share + 1, 0);
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<std::int64_t>(0, share, 1), [&](const tbb::blocked_range<std::int64_t>& r) {
        for (std::int64_t j = r.begin(); j < r.end(); ++j) {
          const std::int64_t i = process + j * process_count;
          if (i < n) my_rewards[j] = arms.Pull(picks[i], pull_index[i]) ? 1 : 0;
        }
      });
    });
    my_rewards[share] = interrupt.Check() ? 1 : 0;
    const std::vector<char> gathered = processes::AllGather(my_rewards);
    for (int p = 0; p < process_count; ++p)
      if (gathered[p * (share + 1) + share]) throw Cancelled();
    rewards.resize(n);
    for (std::int64_t i = 0; i < n; ++i) rewards[i] = gathered[(i % process_count) * (share + 1) + i / process_count];
    for (std::int64_t i = 0; i < n; ++i) {  // in batch order
      ++s.pulls[picks[i]];
      s.successes[picks[i]] += rewards[i];
    }
    rescore.clear();
    for (std::int64_t i = 0; i < n; ++i) selector->Dependents(picks[i], &rescore);
    std::sort(rescore.begin(), rescore.end());
    rescore.erase(std::unique(rescore.begin(), rescore.end()), rescore.end());
    for (const int k : rescore) s.score[k] = Score(s, *selector, k, options.recommend_lower_bound);
    s.samples += n;
    ++s.batch;
    if (pruning && s.samples >= next_prune) {
      Prune(s, options.prune_fraction, pruned_at);
      active = static_cast<int>(std::count(s.active.begin(), s.active.end(), 1));
      next_prune += options.prune_interval;
    }
    if (options.trace && root) {
      const int best = Recommend(s);
      options.trace({s.batch, s.samples, best, s.PosteriorMean(best)});
    }
    if (context.progress && root) context.progress("rank", s.samples, options.budget);
  }

  summary.samples = s.samples;
  summary.batches = s.batch;
  for (const std::int64_t f : processes::AllGather(std::vector<std::int64_t>{arms.Fallbacks() - fallbacks_before}))
    summary.fallbacks += f;  // every process's share of the pulls
  summary.certified = s.samples > 0 && Certified(s.pulls, s.successes, Recommend(s), options.epsilon, options.delta);
  for (int k = 0; k < count; ++k) {
    const BetaPosterior p = BetaPosterior::From(static_cast<double>(s.successes[k]), static_cast<double>(s.pulls[k]));
    summary.ranking.push_back({k, s.pulls[k], s.successes[k], p.Mean(), p.Quantile(0.025), p.Quantile(0.975), pruned_at[k]});
  }
  // Survivors first (so that ranking[0] is the recommendation), then by the recommendation's order.
  std::stable_sort(summary.ranking.begin(), summary.ranking.end(), [&](const ArmSummary& a, const ArmSummary& b) {
    if ((a.pruned_at < 0) != (b.pruned_at < 0)) return a.pruned_at < 0;
    if (s.score[a.arm] != s.score[b.arm]) return s.score[a.arm] > s.score[b.arm];
    if (a.mean != b.mean) return a.mean > b.mean;
    if (a.pulls != b.pulls) return a.pulls > b.pulls;
    return a.arm < b.arm;
  });
  summary.recommended = summary.ranking.front().arm;
  summary.seconds = elapsed();
  return summary;
}

std::string RankSummary::BriefReport() const {
  char line[256];
  if (ranking.empty()) return std::string(ToString(policy)) + ": not run";
  const ArmSummary& best = ranking.front();
  std::snprintf(line, sizeof line,
                "%s: stopped by %s after %lld samples (%lld batches, %.3f s); recommended arm %d, mean %.4f "
                "[%.4f, %.4f] from %lld/%lld%s",
                std::string(ToString(policy)).c_str(), std::string(ToString(stop_reason)).c_str(),
                static_cast<long long>(samples), static_cast<long long>(batches), seconds, best.arm, best.mean,
                best.ci_low, best.ci_high, static_cast<long long>(best.successes), static_cast<long long>(best.pulls),
                certified ? ", certified" : "");
  return line;
}

}  // namespace pushgrasp
