// Tests of the planner: the bandit policies on synthetic Bernoulli arms with known means (finding the
// best arm, the certified stop's error rate, uniform's spread, pruning's drops, determinism across
// thread counts), the simulator-backed arms, and `pushgrasp rank` end to end.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "pushgrasp/scenario/config.h"
#include "pushgrasp/candidates/candidate_csv.h"
#include "pushgrasp/candidates/generator.h"
#include "pushgrasp/evaluator/error.h"
#include "pushgrasp/evaluator/quality.h"
#include "pushgrasp/planner/bandit.h"
#include "pushgrasp/planner/plan.h"
#include "pushgrasp/planner/posterior.h"
#include "pushgrasp/planner/simulator_arms.h"
#include "planner/src/policies.h"  // internal: Certified
#include "planner/src/ties.h"  // internal: TiedArms

#include "cli_runner.h"

namespace pushgrasp {
namespace {

namespace fs = std::filesystem;
using pushgrasp::testing::CliRun;
using pushgrasp::testing::Pushgrasp;
using pushgrasp::testing::Quote;
using ::testing::HasSubstr;
using ::testing::Not;

constexpr Policy kAllPolicies[] = {Policy::kUniform, Policy::kPruning, Policy::kUcb1,
                                   Policy::kBayesUcb, Policy::kThompson, Policy::kLucb,
                                   Policy::kTopTwo, Policy::kNeighbourThompson};

// Arm 3 is best by 0.05.
const std::vector<double> kMeans = {0.5, 0.6, 0.7, 0.85, 0.8, 0.65, 0.3, 0.75};

// Smooth arms for the neighbour-sharing policy: `count` arms 0.4 apart on a line, their means a bump
// of width 3 (in coordinate units) peaking at 0.95 at arm `peak`, on a floor of 0.2.
std::vector<double> BumpMeans(int count, int peak) {
  std::vector<double> means;
  for (int k = 0; k < count; ++k) {
    const double x = 0.4 * (k - peak);
    means.push_back(0.2 + 0.75 * std::exp(-x * x / (2 * 3.0 * 3.0)));
  }
  return means;
}
std::vector<std::vector<double>> LineCoordinates(int count) {
  std::vector<std::vector<double>> at;
  for (int k = 0; k < count; ++k) at.push_back({0.4 * k});
  return at;
}

void ExpectSameRanking(const RankSummary& a, const RankSummary& b, const std::string& what) {
  EXPECT_EQ(a.samples, b.samples) << what;
  EXPECT_EQ(a.recommended, b.recommended) << what;
  EXPECT_EQ(a.stop_reason, b.stop_reason) << what;
  ASSERT_EQ(a.ranking.size(), b.ranking.size());
  for (std::size_t i = 0; i < a.ranking.size(); ++i) {
    EXPECT_EQ(a.ranking[i].arm, b.ranking[i].arm) << what;
    EXPECT_EQ(a.ranking[i].pulls, b.ranking[i].pulls) << what;
    EXPECT_EQ(a.ranking[i].successes, b.ranking[i].successes) << what;
    EXPECT_EQ(a.ranking[i].mean, b.ranking[i].mean) << what;
    EXPECT_EQ(a.ranking[i].pruned_at, b.ranking[i].pruned_at) << what;
  }
}

PlannerOptions Options(Policy policy, std::int64_t budget) {
  PlannerOptions options;
  options.policy = policy;
  options.budget = budget;
  return options;
}

TEST(PlannerOptions, ValidateNamesTheField) {
  EXPECT_FALSE(PlannerOptions{}.Validate());
  PlannerOptions o;
  o.delta = 1;
  EXPECT_EQ(o.Validate().field, "delta");
  o = {};
  o.delta = 0;
  EXPECT_EQ(o.Validate().field, "delta");
  o = {};
  o.epsilon = -0.1;
  EXPECT_EQ(o.Validate().field, "epsilon");
  o = {};
  o.batch = 0;
  EXPECT_EQ(o.Validate().field, "batch");
  o = {};
  o.prune_fraction = 1;
  EXPECT_EQ(o.Validate().field, "prune_fraction");
  o = {};
  o.neighbour_weight = -1;
  EXPECT_EQ(o.Validate().field, "neighbour_weight");
  o.neighbour_weight = std::numeric_limits<double>::infinity();
  EXPECT_EQ(o.Validate().field, "neighbour_weight");
  o = {};
  o.twin_weight = 1.5;
  EXPECT_EQ(o.Validate().field, "twin_weight");
  o.twin_weight = -0.5;
  EXPECT_EQ(o.Validate().field, "twin_weight");
  o = Options(Policy::kUcb1, 5);
  EXPECT_EQ(o.Validate(8).field, "budget");
  for (Policy p : {Policy::kThompson, Policy::kTopTwo, Policy::kNeighbourThompson}) {  // need no pull per arm
    o.policy = p;
    EXPECT_FALSE(o.Validate(8)) << ToString(p);
  }
  EXPECT_THROW(Rank(BernoulliArms(kMeans, 1), Options(Policy::kLucb, 5)), InputError);
}

TEST(RankTieRule, ArmsWhoseIntervalOverlapsTheRecommendedAreTied) {
  // Three perfect arms, two far worse: the perfect ones end with overlapping intervals near 1.
  const std::vector<double> means = {0.3, 1.0, 0.5, 1.0, 1.0};
  const RankSummary s = Rank(BernoulliArms(means, 4), Options(Policy::kUniform, 500));
  std::vector<int> tied = TiedArms(s, 5);
  ASSERT_FALSE(tied.empty());
  EXPECT_EQ(tied.front(), s.recommended);
  std::sort(tied.begin(), tied.end());
  EXPECT_EQ(tied, (std::vector<int>{1, 3, 4}));
  // At most `most` of the ranking's first entries are looked at; the recommended arm always counts.
  EXPECT_EQ(TiedArms(s, 1), (std::vector<int>{s.recommended}));
  // An arm never pulled has the interval [0, 1] of its prior: it overlaps everything, yet is no rival.
  const RankSummary few = Rank(BernoulliArms({1.0, 1.0, 1.0}, 2), Options(Policy::kThompson, 40));
  for (int arm : TiedArms(few, 3))
    EXPECT_GT(std::find_if(few.ranking.begin(), few.ranking.end(), [&](const ArmSummary& a) { return a.arm == arm; })->pulls, 0);
  EXPECT_TRUE(TiedArms(RankSummary{}, 3).empty());
}

TEST(PlannerPolicy, NamesRoundTrip) {
  for (Policy p : kAllPolicies) EXPECT_EQ(PolicyFromString(ToString(p)), p);
  EXPECT_FALSE(PolicyFromString("best"));
}

TEST(Posterior, QuantilesDrawsAndKlBounds) {
  const BetaPosterior p = BetaPosterior::From(8, 10);
  EXPECT_DOUBLE_EQ(p.Mean(), 9.0 / 12);
  EXPECT_LT(p.Quantile(0.025), p.Mean());
  EXPECT_GT(p.Quantile(0.975), p.Mean());
  // The draws' mean matches the posterior's, and a key gives the same draw.
  double sum = 0;
  for (int i = 0; i < 20000; ++i) sum += DrawBeta(p.alpha, p.beta, 7, 3, i, 0);
  EXPECT_NEAR(sum / 20000, p.Mean(), 0.005);
  EXPECT_EQ(DrawBeta(3, 4, 1, 2, 3, 4), DrawBeta(3, 4, 1, 2, 3, 4));
  const double upper = KlUpperBound(0.8, 100, 2), lower = KlLowerBound(0.8, 100, 2);
  EXPECT_NEAR(100 * BernoulliKl(0.8, upper), 2, 1e-9);
  EXPECT_NEAR(100 * BernoulliKl(0.8, lower), 2, 1e-9);
  EXPECT_LT(lower, 0.8);
  EXPECT_GT(upper, 0.8);
  EXPECT_EQ(KlUpperBound(1, 50, 3), 1);
}

// No draw exceeds BetaDrawUpperBound (Thompson sampling skips the arms whose bound is below the best
// draw so far, so a draw above it would change a pick), and the bound is tight enough to skip a poor arm.
TEST(Posterior, DrawsStayBelowTheirUpperBound) {
  for (const double alpha : {1.0, 1.5, 3.0, 20.0, 400.0})
    for (const double beta : {1.0, 2.0, 9.0, 50.0, 3000.0}) {
      const double bound = BetaDrawUpperBound(alpha, beta);
      EXPECT_LE(bound, 1.0);
      for (int i = 0; i < 2000; ++i) ASSERT_LE(DrawBeta(alpha, beta, 11, 5, i, 0), bound) << alpha << ", " << beta;
    }
  EXPECT_LT(BetaDrawUpperBound(2, 200), 0.5);   // a success rate near 0.01 never draws above 0.5
  EXPECT_EQ(BetaDrawUpperBound(1, 1), 1.0);     // no evidence: any draw is possible
}

// Each policy recommends the best arm given enough budget, on several arm seeds.
TEST(PlannerPolicy, EveryPolicyFindsTheBestArm) {
  for (Policy policy : kAllPolicies) {
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      PlannerOptions options = Options(policy, 16000);
      options.prune_interval = 1600;
      options.seed = seed;
      options.epsilon = 0;  // lucb: certify the best arm itself
      const RankSummary s = Rank(BernoulliArms(kMeans, seed), options);
      EXPECT_EQ(s.recommended, 3) << ToString(policy) << " seed " << seed << ": " << s.BriefReport();
      EXPECT_EQ(s.ranking.front().arm, s.recommended);
      EXPECT_LE(s.samples, 16000);
      if (policy != Policy::kPruning && policy != Policy::kLucb && policy != Policy::kTopTwo) {
        EXPECT_EQ(s.stop_reason, StopReason::kBudget);
      }
    }
  }
}

// recommend_lower_bound: the recommendation (ranking[0]) has the highest ci_low, and the ranking follows it.
TEST(PlannerPolicy, LowerBoundRecommendation) {
  PlannerOptions options = Options(Policy::kThompson, 3000);
  options.recommend_lower_bound = true;
  const RankSummary s = Rank(BernoulliArms(kMeans, 6), options);
  EXPECT_EQ(s.ranking.front().arm, s.recommended);
  for (std::size_t i = 1; i < s.ranking.size(); ++i) EXPECT_GE(s.ranking[i - 1].ci_low, s.ranking[i].ci_low);
  EXPECT_EQ(s.recommended, 3);
}

// Adaptive policies spend most of their pulls on the contenders (arms 3 and 4).
TEST(PlannerPolicy, AdaptivePoliciesFocusOnTheContenders) {
  for (Policy policy : {Policy::kUcb1, Policy::kBayesUcb, Policy::kThompson}) {
    const RankSummary s = Rank(BernoulliArms(kMeans, 5), Options(policy, 16000));
    std::int64_t top = 0;
    for (const ArmSummary& a : s.ranking)
      if (a.arm == 3 || a.arm == 4) top += a.pulls;
    EXPECT_GT(top, 16000 / 2) << ToString(policy);
  }
}

// The certificate's promise: the recommendation is within ε of the best with probability >= 1 − δ.
// Over 200 seeds at δ = 0.1 the number of wrong answers is Binomial(200, p <= 0.1): at most 20 on
// average and at most 31 with probability > 99.5% (the binomial's upper tail) — we allow 31. The union
// bound makes the actual rate much lower (expected 0 here), so a rise is a real regression.
TEST(PlannerLucb, CertifiedStopErrsAtMostDelta) {
  const std::vector<double> means = {0.5, 0.44, 0.42, 0.35, 0.2};
  int wrong = 0, certified = 0;
  std::int64_t samples = 0;
  for (std::uint64_t seed = 1; seed <= 200; ++seed) {
    PlannerOptions options = Options(Policy::kLucb, 2000000);
    options.epsilon = 0.02;
    options.delta = 0.1;
    options.batch = 32;
    const RankSummary s = Rank(BernoulliArms(means, seed), options);
    certified += s.stop_reason == StopReason::kCertified;
    wrong += means[0] - means[s.recommended] > options.epsilon;
    samples += s.samples;
  }
  EXPECT_EQ(certified, 200);
  EXPECT_LE(wrong, 31);
  RecordProperty("wrong", wrong);
  RecordProperty("mean_samples", static_cast<int>(samples / 200));
}

// Top-two Thompson stops on the same certificate, without a pull per arm first; over 40 seeds at
// δ = 0.1 its wrong answers (arms 1 and 2, more than ε below arm 0) stay within Binomial(40, 0.1)'s
// 99.5% bound (10).
TEST(PlannerTopTwo, CertifiedStopErrsAtMostDelta) {
  const std::vector<double> means = {0.6, 0.5, 0.3};
  int wrong = 0, certified = 0;
  for (std::uint64_t seed = 1; seed <= 40; ++seed) {
    PlannerOptions options = Options(Policy::kTopTwo, 2000000);
    options.epsilon = 0.05;
    options.delta = 0.1;
    options.batch = 32;
    options.seed = seed;
    const RankSummary s = Rank(BernoulliArms(means, seed), options);
    certified += s.stop_reason == StopReason::kCertified;
    wrong += means[0] - means[s.recommended] > options.epsilon;
  }
  EXPECT_EQ(certified, 40);
  EXPECT_LE(wrong, 10);
}

// Top-two splits the pulls between the leader and its rivals: the best arm gets about half, and far
// more than under Thompson, which keeps pulling the leader.
TEST(PlannerTopTwo, LeaderGetsAboutHalfThePulls) {
  const std::vector<double> means = {0.5, 0.6, 0.9, 0.85, 0.3};
  const RankSummary s = Rank(BernoulliArms(means, 3), Options(Policy::kTopTwo, 20000));
  ASSERT_EQ(s.recommended, 2);
  const double share = static_cast<double>(s.ranking.front().pulls) / s.samples;
  EXPECT_GT(share, 0.4);
  EXPECT_LT(share, 0.65);
}

// Borrowing the neighbours' evidence: on 200 smooth arms with a budget of 160 pulls (fewer than the
// arms), neighbour_thompson ends nearer the best arm than plain Thompson (averaged over 10 seeds) and
// tries fewer arms; without coordinates or with neighbour_weight 0 it is plain
// Thompson, pull for pull.
TEST(PlannerNeighbourThompson, SharesEvidenceBetweenNeighbours) {
  const int count = 200;
  double regret_neighbours = 0, regret_plain = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    const std::vector<double> means = BumpMeans(count, 37 + 13 * static_cast<int>(seed));
    const double best = *std::max_element(means.begin(), means.end());
    const BernoulliArms arms(means, seed, LineCoordinates(count));
    PlannerOptions options = Options(Policy::kNeighbourThompson, 160);
    options.seed = seed;
    const RankSummary shared = Rank(arms, options);
    regret_neighbours += best - means[shared.recommended];
    options.policy = Policy::kThompson;
    const RankSummary alone = Rank(arms, options);
    regret_plain += best - means[alone.recommended];
    int pulled_shared = 0, pulled_alone = 0;
    for (const ArmSummary& a : shared.ranking) pulled_shared += a.pulls > 0;
    for (const ArmSummary& a : alone.ranking) pulled_alone += a.pulls > 0;
    EXPECT_LT(pulled_shared, pulled_alone) << seed;  // it need not try every arm
  }
  EXPECT_LT(regret_neighbours / 10, 0.02);
  EXPECT_GT(regret_plain / 10, 2 * regret_neighbours / 10);

  PlannerOptions options = Options(Policy::kNeighbourThompson, 3000);
  PlannerOptions plain = options;
  plain.policy = Policy::kThompson;
  const RankSummary reference = Rank(BernoulliArms(kMeans, 2), plain);
  ExpectSameRanking(Rank(BernoulliArms(kMeans, 2), options), reference, "no coordinates");
  options.neighbour_weight = 0;
  std::vector<std::vector<double>> at;
  for (std::size_t k = 0; k < kMeans.size(); ++k) at.push_back({0.1 * static_cast<double>(k)});
  ExpectSameRanking(Rank(BernoulliArms(kMeans, 2, at), options), reference, "neighbour_weight 0");
}

// Arms on a line whose twins are given explicitly (BernoulliArms has none).
class TwinArms : public BernoulliArms {
 public:
  TwinArms(std::vector<double> means, std::uint64_t seed, std::vector<std::vector<double>> at,
           std::vector<std::vector<double>> twins)
      : BernoulliArms(std::move(means), seed, std::move(at)), twins_(std::move(twins)) {}
  std::vector<double> TwinCoordinates(int arm) const override { return twins_[arm]; }

 private:
  std::vector<std::vector<double>> twins_;
};

// Twins (the jaws swapped) as neighbours: two copies of a smooth line of 100 arms, far apart, each arm
// the twin of its copy and with the same mean. Borrowing across twins leaves the policy nearer the best
// at a budget of 120 pulls (averaged over 10 seeds); with twin_weight 0 it is the policy without twins,
// pull for pull.
TEST(PlannerNeighbourThompson, TwinsShareEvidence) {
  const int half = 100;
  double regret_twins = 0, regret_alone = 0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    std::vector<double> means = BumpMeans(half, 20 + 6 * static_cast<int>(seed));
    means.insert(means.end(), means.begin(), means.end());
    const double best = *std::max_element(means.begin(), means.end());
    std::vector<std::vector<double>> at, twins;
    for (int k = 0; k < 2 * half; ++k) {
      const double x = 0.4 * (k % half), far = 1000;
      at.push_back({k < half ? x : far + x});
      twins.push_back({k < half ? far + x : x});
    }
    PlannerOptions options = Options(Policy::kNeighbourThompson, 120);
    options.seed = seed;
    const RankSummary shared = Rank(TwinArms(means, seed, at, twins), options);
    regret_twins += best - means[shared.recommended];
    options.twin_weight = 0;
    const RankSummary alone = Rank(TwinArms(means, seed, at, twins), options);
    regret_alone += best - means[alone.recommended];
    ExpectSameRanking(alone, Rank(BernoulliArms(means, seed, at), options), "twin_weight 0");
  }
  EXPECT_LT(regret_twins, regret_alone);
}

// Borrowed evidence must not hide a good arm among poor neighbours for good: on a line of 40 arms at
// 0.7 where arm 20 (0.8) sits among poor ones (0.2, arms 14 to 26), neighbour_thompson still ends on
// arm 20, thanks to its share of draws from the arms' own posteriors (without them it never does).
TEST(PlannerNeighbourThompson, FindsAPeakAmongPoorNeighbours) {
  std::vector<double> means(40, 0.7);
  for (int k = 14; k <= 26; ++k) means[k] = 0.2;
  means[20] = 0.8;
  std::vector<std::vector<double>> at;
  for (int k = 0; k < 40; ++k) at.push_back({0.3 * k});
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    PlannerOptions options = Options(Policy::kNeighbourThompson, 20000);
    options.seed = seed;
    const RankSummary summary = Rank(BernoulliArms(means, seed, at), options);
    EXPECT_EQ(summary.recommended, 20) << "seed " << seed;
  }
}

// The certificate works as a stop rule for any policy, and never certifies a clearly worse arm.
TEST(PlannerLucb, CertificateStopsOtherPolicies) {
  // Uniform samples every rival enough to certify; Thompson would starve them (by design).
  PlannerOptions options = Options(Policy::kUniform, 200000);
  options.certify = true;
  options.epsilon = 0.05;
  options.delta = 0.05;
  const RankSummary s = Rank(BernoulliArms(kMeans, 2), options);
  EXPECT_EQ(s.stop_reason, StopReason::kCertified);
  EXPECT_TRUE(s.certified);
  EXPECT_GE(kMeans[s.recommended], 0.8);
  EXPECT_LT(s.samples, 200000);
  // Clear cases of the rule itself.
  EXPECT_TRUE(Certified({10000, 10000}, {9000, 5000}, 0, 0, 0.05));
  EXPECT_FALSE(Certified({10000, 10000}, {9000, 5000}, 1, 0, 0.05));
  EXPECT_FALSE(Certified({10, 10}, {9, 5}, 0, 0, 0.05));
}

TEST(PlannerUniform, SpreadsPullsEvenly) {
  for (std::int64_t budget : {7, 100, 1001}) {
    PlannerOptions options = Options(Policy::kUniform, budget);
    options.batch = 16;
    const RankSummary s = Rank(BernoulliArms({0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7}, 1), options);
    std::int64_t low = budget, high = 0, total = 0;
    for (const ArmSummary& a : s.ranking) low = std::min(low, a.pulls), high = std::max(high, a.pulls), total += a.pulls;
    EXPECT_LE(high - low, 1) << budget;
    EXPECT_EQ(total, budget);
    EXPECT_EQ(s.stop_reason, StopReason::kBudget);
  }
}

// Every prune_interval pulls, floor(M · survivors) (at least one) of the worst survivors go; the ones
// that go at the first prune are the lowest posterior means after prune_interval round-robin pulls.
TEST(PlannerPruning, DropsTheWorstFractionAtEachInterval) {
  std::vector<double> means;
  for (int k = 0; k < 10; ++k) means.push_back(0.05 + 0.09 * ((k * 7) % 10));  // a permutation
  const BernoulliArms arms(means, 3);
  PlannerOptions options = Options(Policy::kPruning, 100000);
  options.prune_interval = 100;
  options.prune_fraction = 0.3;
  options.batch = 16;  // not a divisor of 100: the batch is cut at the interval
  const RankSummary s = Rank(arms, options);
  std::map<std::int64_t, int> dropped;
  for (const ArmSummary& a : s.ranking)
    if (a.pruned_at >= 0) ++dropped[a.pruned_at];
  // 10 → 7 → 5 → 4 → 3 → 2 → 1 survivors.
  const std::map<std::int64_t, int> expected = {{100, 3}, {200, 2}, {300, 1}, {400, 1}, {500, 1}, {600, 1}};
  EXPECT_EQ(dropped, expected);
  EXPECT_EQ(s.stop_reason, StopReason::kSingleArm);
  EXPECT_EQ(s.samples, 600);
  EXPECT_EQ(s.ranking.front().pruned_at, -1);

  const RankSummary first = Rank(arms, Options(Policy::kUniform, 100));  // the same first 100 pulls
  std::vector<int> lowest;
  for (int i = 9; i >= 7; --i) lowest.push_back(first.ranking[i].arm);
  for (const ArmSummary& a : s.ranking) {
    const bool in_lowest = std::find(lowest.begin(), lowest.end(), a.arm) != lowest.end();
    EXPECT_EQ(a.pruned_at == 100, in_lowest) << "arm " << a.arm;
    if (a.pruned_at == 100) {
      EXPECT_EQ(a.pulls, 10);  // no pulls after it was dropped
    }
  }
}

TEST(PlannerDeterminism, SameRankingAtAnyThreadCount) {
  for (Policy policy : kAllPolicies) {
    PlannerOptions options = Options(policy, 3000);
    options.prune_interval = 400;
    options.seed = 11;
    std::vector<BatchRecord> trace1, trace2;
    options.trace = [&](const BatchRecord& r) { trace1.push_back(r); };
    std::vector<std::vector<double>> at;  // neighbour_thompson shares evidence along this line
    for (std::size_t k = 0; k < kMeans.size(); ++k) at.push_back({0.7 * static_cast<double>(k)});
    const RankSummary one = Rank(BernoulliArms(kMeans, 4, at), options, {.threads = 1});
    options.trace = [&](const BatchRecord& r) { trace2.push_back(r); };
    const RankSummary two = Rank(BernoulliArms(kMeans, 4, at), options, {.threads = 2});
    ExpectSameRanking(one, two, std::string(ToString(policy)));
    ASSERT_EQ(trace1.size(), trace2.size());
    for (std::size_t i = 0; i < trace1.size(); ++i) EXPECT_EQ(trace1[i].recommended, trace2[i].recommended);
  }
}

TEST(PlannerThompson, SeedChangesTheDrawsNotTheResultQuality) {
  PlannerOptions options = Options(Policy::kThompson, 4000);
  const RankSummary a = Rank(BernoulliArms(kMeans, 1), options);
  const RankSummary again = Rank(BernoulliArms(kMeans, 1), options);
  ExpectSameRanking(a, again, "same seed");
  options.seed = 2;
  const RankSummary b = Rank(BernoulliArms(kMeans, 1), options);
  bool differ = false;
  for (std::size_t i = 0; i < a.ranking.size(); ++i) differ |= a.ranking[i].pulls != b.ranking[i].pulls;
  EXPECT_TRUE(differ);
}

// An arm that takes a while, for the wall-clock stop.
class SlowArms : public Arms {
 public:
  int size() const override { return 2; }
  bool Pull(int arm, std::int64_t) const override {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
    return arm == 0;
  }
};

TEST(PlannerStop, TimeLimitEndsTheRun) {
  PlannerOptions options = Options(Policy::kUniform, 1000000);
  options.time_limit = 0.1;
  options.batch = 4;
  const RankSummary s = Rank(SlowArms(), options, {.threads = 2});
  EXPECT_EQ(s.stop_reason, StopReason::kTimeLimit);
  EXPECT_LT(s.seconds, 1.0);
  EXPECT_GT(s.samples, 0);
  EXPECT_THAT(s.BriefReport(), HasSubstr("time_limit"));
}

// Rank reports ("rank", pulls, budget) after every batch and stops with Cancelled after the batch in
// which the context's flag was set.
TEST(Rank, ProgressAndCancel) {
  std::atomic<bool> cancel{false};
  std::vector<std::int64_t> reported;
  ExecutionContext context{.threads = 2, .cancel = &cancel};
  context.progress = [&](std::string_view stage, std::int64_t done, std::int64_t total) {
    EXPECT_EQ(stage, "rank");
    EXPECT_EQ(total, 1'000'000);
    reported.push_back(done);
    if (done >= 64) cancel = true;
  };
  EXPECT_THROW(Rank(BernoulliArms(kMeans, 3), Options(Policy::kUniform, 1'000'000), context), Cancelled);
  EXPECT_EQ(reported, (std::vector<std::int64_t>{16, 32, 48, 64}));  // batches of 16; stopped after the next
  EXPECT_THROW(Rank(BernoulliArms(kMeans, 3), Options(Policy::kUniform, 100), {.threads = 300}), InputError);
}

// Pull j of a candidate is sample j of EvaluateQuality with the same seed (common random numbers).
TEST(SimulatorArms, PullsAreTheEvaluationSamples) {
  const Scenario scenario = LoadScenario(std::string(PUSHGRASP_SOURCE_DIR) + "/configs/default.yaml",
                                         {"uncertainty.position_std=25", "uncertainty.orientation_std_deg=20"});
  const Scene scene(scenario.part, scenario.gripper, scenario.simulation);
  const SimulatorArms arms(scene, {scenario.grasp}, scenario.uncertainty, Sampler::kRandom, 9);
  QualityOptions q;
  q.samples = 150;
  q.seed = 9;
  const QualityResult expected = EvaluateQuality(scene, scenario.grasp, scenario.uncertainty, q, {.threads = 1});
  const RankSummary s = Rank(arms, Options(Policy::kUniform, 150), {.threads = 2});
  EXPECT_EQ(s.ranking[0].successes, expected.successes);
  EXPECT_EQ(s.ranking[0].pulls, 150);
}

// The coordinates: the lateral offset from the centroid in position stds, the angle on a circle of
// radius 1 / orientation_std; SimulatorArms gives them for its grasps.
TEST(SimulatorArms, CoordinatesScaleByThePoseUncertainty) {
  Uncertainty uncertainty;
  uncertainty.position_std = 10;
  uncertainty.orientation_std = 0.2;
  const Vec2 centroid(5, 1);
  const Grasp a{{5, 31}, 0, 100}, b{{-25, 1}, std::numbers::pi / 2, 100};  // 30 left of the centroid, -30 ...
  const std::vector<double> ca = GraspCoordinates(centroid, a, uncertainty);
  const std::vector<double> cb = GraspCoordinates(centroid, b, uncertainty);
  ASSERT_EQ(ca.size(), 3u);
  EXPECT_NEAR(ca[0], 3, 1e-12);
  EXPECT_NEAR(cb[0], 3, 1e-12);  // across the axis at 90° is -x: the same lateral offset
  EXPECT_NEAR(std::hypot(ca[1] - cb[1], ca[2] - cb[2]), 2 * std::sin(std::numbers::pi / 4) / 0.2, 1e-12);
  const Scenario scenario = LoadScenario(std::string(PUSHGRASP_SOURCE_DIR) + "/configs/default.yaml");
  const Scene scene(scenario.part, scenario.gripper, scenario.simulation);
  const SimulatorArms arms(scene, {scenario.grasp}, scenario.uncertainty, Sampler::kRandom, 9);
  EXPECT_EQ(arms.Coordinates(0), GraspCoordinates(scenario.part.centroid, scenario.grasp, scenario.uncertainty));
  // The twin, the same line with the jaws swapped: the lateral offset and the angle's point negated.
  const std::vector<double> twin = arms.TwinCoordinates(0), at = arms.Coordinates(0);
  ASSERT_EQ(twin.size(), 3u);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(twin[i], -at[i], 1e-9) << i;
}

// --- pushgrasp rank, end to end ---

const std::string kDefault = std::string(PUSHGRASP_SOURCE_DIR) + "/configs/default.yaml";

TEST(RankCli, JsonIsIdenticalAcrossThreadCounts) {
  for (const std::string policy : {"thompson", "lucb", "pruning", "neighbour_thompson"}) {
    const std::vector<std::string> args = {"rank", kDefault, "--policy", policy, "--budget", "700",
                                           "--prune-interval", "300", "--json", "--set", "plan.robustness_samples=100"};
    std::vector<std::string> one = args, two = args;
    one.insert(one.end(), {"--threads", "1"});
    two.insert(two.end(), {"--threads", "2"});
    const CliRun a = Pushgrasp(one), b = Pushgrasp(two);
    ASSERT_EQ(a.exit_code, 0) << a.err;
    ASSERT_EQ(b.exit_code, 0) << b.err;
    auto ja = nlohmann::json::parse(a.out), jb = nlohmann::json::parse(b.out);
    EXPECT_EQ(ja["threads"], 1);
    EXPECT_EQ(jb["threads"], 2);
    for (auto* j : {&ja, &jb}) j->erase("threads"), j->erase("seconds"), j->erase("record");  // its argv: --threads
    EXPECT_EQ(ja, jb) << policy;
    EXPECT_EQ(ja["policy"], policy);
    EXPECT_EQ(ja["ranking"][0]["id"], ja["choice"]["bandit_recommended"]);
    EXPECT_EQ(ja["ranking"].size(), ja["candidates"]);
    for (const char* key : {"id", "pulls", "successes", "mean", "ci_low", "ci_high"})
      EXPECT_TRUE(ja["ranking"][0].contains(key)) << key;
    EXPECT_LE(ja["samples"].get<int>(), 700);
    EXPECT_TRUE(ja["stop_reason"] == "budget" || ja["stop_reason"] == "certified" ||
                ja["stop_reason"] == "single_arm");
  }
}

TEST(RankCli, RecommendationUnderTheTieRuleWithItsMeasures) {
  const std::vector<std::string> args = {"rank", kDefault, "--budget", "600", "--json", "--threads", "2",
                                         "--set", "plan.robustness_samples=100"};
  const CliRun run = Pushgrasp(args);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json j = nlohmann::json::parse(run.out);
  const nlohmann::json& choice = j["choice"];
  EXPECT_EQ(choice["tie_break"], "robustness");
  EXPECT_EQ(choice["samples"], 100);
  ASSERT_GE(choice["tied"].size(), 1u);
  EXPECT_EQ(choice["tied"][0], choice["bandit_recommended"]);
  // 600 pulls over the default part's candidates leave several perfect arms tied: a tie-break ran, and
  // it chose among the tied, each measured (ε, offsets, ...) and with its robustness.
  ASSERT_GT(choice["tied"].size(), 1u) << run.out;
  EXPECT_TRUE(choice["decided_by"].is_string());
  EXPECT_NE(std::find(choice["tied"].begin(), choice["tied"].end(), j["recommended"]), choice["tied"].end());
  for (const char* m : {"epsilon", "friction_margin", "com_offset", "push_stroke"}) {
    ASSERT_TRUE(j["measures"].contains(m)) << m;
    EXPECT_LE(j["measures"][m]["q05"].get<double>(), j["measures"][m]["mean"].get<double>()) << m;
  }
  int measured = 0;
  double best_robustness = -1, chosen_robustness = -1;
  for (const nlohmann::json& row : j["ranking"]) {
    if (!row.contains("measures")) continue;
    ++measured;
    EXPECT_TRUE(row.contains("robustness"));
    best_robustness = std::max(best_robustness, row["robustness"].get<double>());
    if (row["id"] == j["recommended"]) chosen_robustness = row["robustness"].get<double>();
  }
  EXPECT_EQ(measured, static_cast<int>(choice["tied"].size()));
  if (choice["decided_by"] == "robustness" || choice["decided_by"] == "epsilon") {
    EXPECT_EQ(chosen_robustness, best_robustness);  // robustness decides first: the chosen holds best at k×
  }
  // Without a tie-break: the bandit's recommendation, still measured.
  std::vector<std::string> none = args;
  none.insert(none.end(), {"--set", "plan.tie_break=none"});
  const CliRun plain = Pushgrasp(none);
  ASSERT_EQ(plain.exit_code, 0) << plain.err;
  const nlohmann::json p = nlohmann::json::parse(plain.out);
  EXPECT_EQ(p["recommended"], p["choice"]["bandit_recommended"]);
  EXPECT_EQ(p["choice"]["tied"].size(), 1u);
  EXPECT_TRUE(p["choice"]["decided_by"].is_null());
  EXPECT_TRUE(p["measures"].contains("epsilon"));
  // The tie rule changes the recommendation, never the bandit's ranking.
  EXPECT_EQ(p["choice"]["bandit_recommended"], choice["bandit_recommended"]);
  ASSERT_EQ(p["ranking"].size(), j["ranking"].size());
  for (std::size_t i = 0; i < p["ranking"].size(); ++i) EXPECT_EQ(p["ranking"][i]["id"], j["ranking"][i]["id"]);
}

TEST(RankCli, TableTraceAndCandidateFile) {
  const fs::path dir = fs::temp_directory_path() / ("pushgrasp_rank_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const Scenario scenario = LoadScenario(kDefault);
  std::vector<Candidate> some = GenerateCandidates(scenario.part, scenario.gripper, scenario.candidates).candidates;
  some.resize(5);
  WriteCandidatesCsv((dir / "five.csv").string(), some);
  const std::string trace = (dir / "trace.csv").string();
  const CliRun run = Pushgrasp({"rank", kDefault, "--candidates", (dir / "five.csv").string(), "--budget", "100",
                                "--batch", "10", "--policy", "ucb1", "--trace", trace, "--threads", "2"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, HasSubstr("recommended"));
  EXPECT_THAT(run.out, HasSubstr(some[0].id));
  EXPECT_EQ(run.err, "");  // no progress line: stderr is not a terminal
  std::ifstream in(trace);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "batch,samples,recommended,recommended_mean");
  int rows = 0;
  std::string last;
  while (std::getline(in, line)) ++rows, last = line;
  EXPECT_EQ(rows, 10);
  EXPECT_EQ(last.rfind("10,100,", 0), 0u) << last;
  fs::remove_all(dir);
}

TEST(RankCli, CandidateFileOpeningAboveTheGripperExitsTwoAndNoCertificateIsClaimed) {
  const fs::path dir = fs::temp_directory_path() / ("pushgrasp_rank_wide_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const Scenario scenario = LoadScenario(kDefault);
  std::vector<Candidate> some = GenerateCandidates(scenario.part, scenario.gripper, scenario.candidates).candidates;
  some.resize(3);
  WriteCandidatesCsv((dir / "ok.csv").string(), some);
  some[1].opening = scenario.gripper.max_opening + 1;
  WriteCandidatesCsv((dir / "wide.csv").string(), some);
  for (const char* command : {"rank", "plan"}) {
    const CliRun run = Pushgrasp({command, kDefault, "--candidates", (dir / "wide.csv").string(), "--budget", "30"});
    EXPECT_EQ(run.exit_code, 2) << command << run.out;
    EXPECT_THAT(run.err, HasSubstr((dir / "wide.csv").string() + ":3: column 'opening': must be <= gripper.max_opening"))
        << command;
  }
  // Thompson without --epsilon/--delta requests no certificate, so the table must not claim one.
  const CliRun run = Pushgrasp({"rank", kDefault, "--candidates", (dir / "ok.csv").string(), "--budget", "300"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_THAT(run.out, Not(HasSubstr("certified")));
  fs::remove_all(dir);
}

TEST(RankCli, BadSettingsExitTwoNamingTheFlag) {
  const struct {
    std::vector<std::string> args;
    std::string message;
  } cases[] = {
      {{"--policy", "best"}, "--policy best"},
      {{"--delta", "1"}, "--delta 1"},
      {{"--delta", "0"}, "--delta 0"},
      {{"--epsilon", "-0.1"}, "--epsilon -0.1"},
      {{"--budget", "10", "--policy", "uniform"}, "--budget 10"},
      {{"--budget", "10", "--policy", "lucb"}, "--budget 10"},
      {{"--threads", "0"}, "--threads 0"},
      {{"--batch", "0"}, "--batch 0"},
      {{"--budget", "many"}, "--budget many"},
      {{"--set", "planner.policy=best"}, "planner.policy"},
      {{"--set", "planner.delta=1.5"}, "planner.delta"},
      {{"--recommend", "best"}, "--recommend best"},
      {{"--set", "planner.recommend=best"}, "planner.recommend"},
      {{"--neighbour-weight", "-1"}, "--neighbour-weight -1"},
      {{"--set", "planner.neighbour_weight=-1"}, "planner.neighbour_weight"},
      {{"--twin-weight", "1.5"}, "--twin-weight 1.5: must be a finite number in [0, 1]"},
      {{"--set", "planner.twin_weight=2"}, "planner.twin_weight"},
  };
  for (const auto& c : cases) {
    std::vector<std::string> args = {"rank", kDefault};
    args.insert(args.end(), c.args.begin(), c.args.end());
    const CliRun run = Pushgrasp(args);
    EXPECT_EQ(run.exit_code, 2) << c.message << ": " << run.err;
    EXPECT_THAT(run.err, HasSubstr(c.message));
  }
  // Thompson needs no pull per arm: a budget below the number of candidates is fine.
  for (const std::string policy : {"thompson", "top_two", "neighbour_thompson"}) {
    const CliRun ok = Pushgrasp({"rank", kDefault, "--budget", "10", "--policy", policy, "--json"});
    EXPECT_EQ(ok.exit_code, 0) << policy << ": " << ok.err;
  }
}

}  // namespace
}  // namespace pushgrasp
