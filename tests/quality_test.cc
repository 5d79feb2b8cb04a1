// Tests of the Monte Carlo quality library: counter-based pose-error streams (determinism, common
// random numbers, independent streams, moments), the estimators and the Wilson interval, bit-identical
// results for any thread count, and agreement of the default simulation with the reference one.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <numbers>
#include <numeric>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "pushgrasp/scenario/config.h"
#include "pushgrasp/evaluator/error.h"
#include "pushgrasp/evaluator/quality.h"
#include "pushgrasp/evaluator/sampling.h"

namespace pushgrasp {
namespace {

using ::testing::HasSubstr;
constexpr double kDegree = std::numbers::pi / 180;

Scenario Load(const std::string& name, const std::vector<std::string>& sets = {}) {
  return LoadScenario(std::string(PUSHGRASP_SOURCE_DIR) + "/configs/" + name, sets);
}

// A wide uncertainty on the default scenario, so that every kind of outcome occurs.
const std::vector<std::string> kWide = {"uncertainty.position_std=40", "uncertainty.orientation_std_deg=30"};

double Mean(const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0) / v.size(); }
double Std(const std::vector<double>& v) {
  const double m = Mean(v);
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / (v.size() - 1));
}
double Correlation(const std::vector<double>& a, const std::vector<double>& b) {
  const double ma = Mean(a), mb = Mean(b);
  double sab = 0, saa = 0, sbb = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
  }
  return sab / std::sqrt(saa * sbb);
}

std::vector<SampleRecord> Records(const Scene& scene, const Grasp& grasp, const Uncertainty& u,
                                  QualityOptions options, QualityResult* result = nullptr, int threads = 0) {
  std::vector<SampleRecord> records;
  options.sample_sink = [&](const SampleRecord& r) { records.push_back(r); };
  const QualityResult r = EvaluateQuality(scene, grasp, u, options, {.threads = threads});
  if (result != nullptr) *result = r;
  return records;
}

void ExpectSameResult(const QualityResult& a, const QualityResult& b) {
  // Bitwise: EXPECT_EQ on doubles compares exactly.
  EXPECT_EQ(a.quality, b.quality);
  EXPECT_EQ(a.mean, b.mean);
  EXPECT_EQ(a.pdf_weighted, b.pdf_weighted);
  EXPECT_EQ(a.ci_low, b.ci_low);
  EXPECT_EQ(a.ci_high, b.ci_high);
  EXPECT_EQ(a.effective_samples, b.effective_samples);
  EXPECT_EQ(a.outcome_counts, b.outcome_counts);
  EXPECT_EQ(a.samples, b.samples);
}

TEST(CounterUniform, DependsOnlyOnItsKey) {
  const double u = CounterUniform(7, 0, 12345, 1);
  EXPECT_EQ(u, CounterUniform(7, 0, 12345, 1));
  EXPECT_GT(u, 0);
  EXPECT_LT(u, 1);
  EXPECT_NE(u, CounterUniform(8, 0, 12345, 1));
  EXPECT_NE(u, CounterUniform(7, 1, 12345, 1));
  EXPECT_NE(u, CounterUniform(7, 0, 12346, 1));
  EXPECT_NE(u, CounterUniform(7, 0, 12345, 2));
}

TEST(CounterUniform, UniformAndStreamsIndependent) {
  constexpr int kN = 20000;
  std::vector<double> s0, s1, next;
  for (int i = 0; i < kN; ++i) {
    s0.push_back(CounterUniform(1, kEvaluationStream, i, 0));
    s1.push_back(CounterUniform(1, kValidationStream, i, 0));
    next.push_back(CounterUniform(1, kEvaluationStream, i + 1, 0));
  }
  EXPECT_NEAR(Mean(s0), 0.5, 0.01);
  EXPECT_NEAR(Std(s0), std::sqrt(1.0 / 12), 0.005);
  // 4.5 standard errors of a correlation of independent samples.
  const double bound = 4.5 / std::sqrt(kN);
  EXPECT_LT(std::abs(Correlation(s0, s1)), bound);
  EXPECT_LT(std::abs(Correlation(s0, next)), bound);
  int equal = 0;
  for (int i = 0; i < kN; ++i) equal += s0[i] == s1[i];
  EXPECT_EQ(equal, 0);
}

class PoseSamplerTest : public ::testing::TestWithParam<Sampler> {};

TEST_P(PoseSamplerTest, MomentsMatchTheStds) {
  const Uncertainty u{10, 20 * kDegree, 3};
  PoseSampler sampler(u, GetParam(), 5);
  constexpr int kN = 20000;
  std::vector<double> dx, dy, dtheta;
  for (int i = 0; i < kN; ++i) {
    const PoseSample s = sampler.Draw(i);
    dx.push_back(s.error.dx);
    dy.push_back(s.error.dy);
    dtheta.push_back(s.error.dtheta);
    ASSERT_EQ(s.error.dtheta, s.dtheta_deg * kDegree);  // exactly as `simulate` converts degrees
    const double z2 = std::pow(s.error.dx / 3, 2) + std::pow(s.error.dy / 10, 2) +
                      std::pow(s.error.dtheta / (20 * kDegree), 2);
    ASSERT_NEAR(s.weight, std::exp(-0.5 * z2), 1e-12);
  }
  const double se = 4.5 / std::sqrt(kN);  // of a mean in units of its std
  EXPECT_NEAR(Mean(dy) / 10, 0, se);
  EXPECT_NEAR(Mean(dtheta) / (20 * kDegree), 0, se);
  EXPECT_NEAR(Mean(dx) / 3, 0, se);
  EXPECT_NEAR(Std(dy) / 10, 1, 0.03);
  EXPECT_NEAR(Std(dtheta) / (20 * kDegree), 1, 0.03);
  EXPECT_NEAR(Std(dx) / 3, 1, 0.03);
  EXPECT_LT(std::abs(Correlation(dy, dtheta)), se);
  EXPECT_LT(std::abs(Correlation(dy, dx)), se);
}

TEST_P(PoseSamplerTest, ZeroStdsGiveZeroAndTheRestIsUnchanged) {
  PoseSampler paper({10, 20 * kDegree, 0}, GetParam(), 5);
  PoseSampler none({0, 0, 0}, GetParam(), 5);
  for (int i = 0; i < 100; ++i) {
    const PoseSample s = paper.Draw(i);
    EXPECT_EQ(s.error.dx, 0);
    EXPECT_NE(s.error.dy, 0);
    const PoseSample n = none.Draw(i);
    EXPECT_EQ(n.error.dx, 0);
    EXPECT_EQ(n.error.dy, 0);
    EXPECT_EQ(n.error.dtheta, 0);
    EXPECT_EQ(n.weight, 1);
  }
}

TEST_P(PoseSamplerTest, AnyOrderGivesTheSameSamples) {
  const Uncertainty u{10, 20 * kDegree, 0};
  PoseSampler sequential(u, GetParam(), 3);
  std::vector<PoseSample> in_order;
  for (int i = 0; i < 500; ++i) in_order.push_back(sequential.Draw(i));
  std::vector<int> order(500);
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), std::mt19937(1));
  PoseSampler shuffled(u, GetParam(), 3);
  for (int i : order) {
    const PoseSample s = shuffled.Draw(i);
    ASSERT_EQ(s.error.dy, in_order[i].error.dy) << i;
    ASSERT_EQ(s.error.dtheta, in_order[i].error.dtheta) << i;
  }
  EXPECT_EQ(shuffled.Draw(7).error.dy, shuffled.Draw(7).error.dy);  // drawing again repeats
}

TEST_P(PoseSamplerTest, SeedsAndStreamsGiveFreshSamples) {
  const Uncertainty u{10, 20 * kDegree, 0};
  PoseSampler a(u, GetParam(), 1, kEvaluationStream), b(u, GetParam(), 1, kValidationStream),
      c(u, GetParam(), 2, kEvaluationStream);
  constexpr int kN = 4000;
  std::vector<double> ya, yb, yc;
  for (int i = 0; i < kN; ++i) {
    ya.push_back(a.Draw(i).error.dy);
    yb.push_back(b.Draw(i).error.dy);
    yc.push_back(c.Draw(i).error.dy);
    ASSERT_NE(ya.back(), yb.back());
    ASSERT_NE(ya.back(), yc.back());
  }
  if (GetParam() == Sampler::kRandom) {  // Sobol sets differ only by their shifts: correlated by design
    EXPECT_LT(std::abs(Correlation(ya, yb)), 4.5 / std::sqrt(kN));
    EXPECT_LT(std::abs(Correlation(ya, yc)), 4.5 / std::sqrt(kN));
  }
}

TEST_P(PoseSamplerTest, CellsShareTheNormalDeviates) {
  PoseSampler sampler({10, 20 * kDegree, 0}, GetParam(), 9);
  std::vector<PoseSample> first;
  for (int i = 0; i < 100; ++i) first.push_back(sampler.Draw(i));
  sampler.SetUncertainty({30, 5 * kDegree, 0});
  for (int i = 0; i < 100; ++i) {
    const PoseSample s = sampler.Draw(i);
    EXPECT_NEAR(s.error.dy / 30, first[i].error.dy / 10, 1e-13);
    EXPECT_NEAR(s.error.dtheta / 5, first[i].error.dtheta / 20, 1e-13);
  }
}

INSTANTIATE_TEST_SUITE_P(Samplers, PoseSamplerTest, ::testing::Values(Sampler::kRandom, Sampler::kSobol),
                         [](const auto& info) { return std::string(ToString(info.param)); });

TEST(PoseSampler, SobolHasLowerErrorThanRandom) {
  // The mean of δy over 4096 points: random's standard error is 0.0156·σ; a shifted Sobol set does far
  // better for a smooth integrand.
  const Uncertainty u{1, 20 * kDegree, 0};
  for (std::uint64_t seed : {1, 2, 3}) {
    PoseSampler sobol(u, Sampler::kSobol, seed);
    double sum = 0, sum_sq = 0;
    for (int i = 0; i < 4096; ++i) {
      const double y = sobol.Draw(i).error.dy;
      sum += y;
      sum_sq += y * y;
    }
    EXPECT_LT(std::abs(sum / 4096), 0.002) << seed;
    EXPECT_NEAR(sum_sq / 4096, 1, 0.01) << seed;
  }
}

TEST(SamplerNames, RoundTrip) {
  for (Sampler s : {Sampler::kRandom, Sampler::kSobol}) EXPECT_EQ(SamplerFromString(ToString(s)), s);
  for (Estimator e : {Estimator::kMean, Estimator::kPdfWeighted})
    EXPECT_EQ(EstimatorFromString(ToString(e)), e);
  EXPECT_FALSE(SamplerFromString("halton"));
  EXPECT_FALSE(EstimatorFromString("median"));
}

TEST(WilsonInterval, KnownValues) {
  // z = 1.96: 0/10 → [0, 0.2775], 5/10 → [0.2366, 0.7634], 100/100 → [0.9630, 1].
  const Interval none = WilsonInterval(0, 10);
  EXPECT_EQ(none.low, 0);
  EXPECT_NEAR(none.high, 0.27753, 1e-5);
  const Interval half = WilsonInterval(5, 10);
  EXPECT_NEAR(half.low, 0.23659, 1e-5);
  EXPECT_NEAR(half.high, 0.76341, 1e-5);
  const Interval all = WilsonInterval(100, 100);
  EXPECT_NEAR(all.low, 0.96301, 1e-5);
  EXPECT_EQ(all.high, 1);
  const Interval few = WilsonInterval(1, 20);
  EXPECT_NEAR(few.low, 0.00889, 1e-5);
  EXPECT_NEAR(few.high, 0.23613, 1e-5);
  const Interval empty = WilsonInterval(0, 0);
  EXPECT_EQ(empty.low, 0);
  EXPECT_EQ(empty.high, 1);
}

TEST(QualityTally, EstimatesByHand) {
  QualityTally tally;
  tally.Add(Outcome::kForceClosure, 0.5);
  tally.Add(Outcome::kPushedOut, 1.0);
  tally.Add(Outcome::kForceClosure, 0.25);
  QualityTally more;
  more.Add(Outcome::kNotSettled, 0.125);
  tally.Merge(more);
  const QualityResult mean = Summarize(tally, Estimator::kMean);
  EXPECT_EQ(mean.samples, 4);
  EXPECT_EQ(mean.successes, 2);
  EXPECT_EQ(mean.count(Outcome::kPushedOut), 1);
  EXPECT_EQ(mean.count(Outcome::kNotSettled), 1);
  EXPECT_DOUBLE_EQ(mean.mean, 0.5);
  EXPECT_DOUBLE_EQ(mean.quality, 0.5);
  EXPECT_DOUBLE_EQ(mean.pdf_weighted, 0.75 / 1.875);
  EXPECT_DOUBLE_EQ(mean.effective_samples, 1.875 * 1.875 / (0.25 + 1 + 0.0625 + 0.015625));
  EXPECT_DOUBLE_EQ(mean.ci_low, WilsonInterval(2, 4).low);
  const QualityResult weighted = Summarize(tally, Estimator::kPdfWeighted);
  EXPECT_DOUBLE_EQ(weighted.quality, 0.75 / 1.875);
  EXPECT_LE(weighted.ci_low, weighted.quality);
  EXPECT_GE(weighted.ci_high, weighted.quality);
  EXPECT_TRUE(std::isnan(QualityResult{}.quality));  // "not evaluated" until summarised
  tally.lift_held = 1;  // one of the two force-closure samples held when lifted
  EXPECT_EQ(tally.failures(Success::kForceClosure), 2);
  EXPECT_EQ(tally.failures(Success::kLift), 3);
}

TEST(QualityTally, PdfWeightedIsTheRateUnderANarrowerGaussian) {
  // Success iff |δy| < σ. Under p the rate is P(|z| < 1) = 0.6827; the pdf-weighted average
  // estimates it under σ/√2: P(|z| < √2) = erf(1) = 0.8427 (docs/design.md).
  for (Sampler kind : {Sampler::kRandom, Sampler::kSobol}) {
    PoseSampler sampler({10, 0, 0}, kind, 11);
    QualityTally tally;
    for (int i = 0; i < 20000; ++i) {
      const PoseSample s = sampler.Draw(i);
      tally.Add(std::abs(s.error.dy) < 10 ? Outcome::kForceClosure : Outcome::kPushedOut, s.weight);
    }
    const QualityResult r = Summarize(tally, Estimator::kPdfWeighted);
    EXPECT_NEAR(r.mean, std::erf(1 / std::numbers::sqrt2), 0.012) << ToString(kind);
    EXPECT_NEAR(r.pdf_weighted, std::erf(1.0), 0.012) << ToString(kind);
    EXPECT_NEAR(r.effective_samples / 20000, std::sqrt(3.0) / 2, 0.01);  // (E w)²/E w² = (1/2)/(1/√3)
  }
}

TEST(QualityOptions, ValidateNamesTheField) {
  QualityOptions options;
  EXPECT_FALSE(options.Validate());
  options.failure_limit = -2;
  EXPECT_EQ(options.Validate().field, "failure_limit");
  options.failure_limit = 0;
  EXPECT_FALSE(options.Validate());
  options.samples = 0;
  EXPECT_EQ(options.Validate().field, "samples");
  EXPECT_EQ(options.Validate().message(), "samples must be an integer from 1 to 1000000000000, got 0");
  EXPECT_EQ((ExecutionContext{.threads = -1}.Validate().field), "threads");
  EXPECT_EQ((ExecutionContext{.threads = kMaxThreads + 1}.Validate().field), "threads");
  EXPECT_THAT(ValidateUncertainty({NAN, 0, 0}), HasSubstr("position_std"));
  EXPECT_THAT(ValidateUncertainty({1, -0.1, 0}), HasSubstr("orientation_std"));
  EXPECT_THAT(ValidateUncertainty({1, 0.1, INFINITY}), HasSubstr("along_axis_std"));
  EXPECT_EQ(ValidateUncertainty({0, 0, 0}), "");

  const Scenario sc = Load("default.yaml");
  const Scene scene(sc.part, sc.gripper, sc.simulation);
  EXPECT_THROW(EvaluateQuality(scene, sc.grasp, {-1, 0, 0}, {}), InputError);
  QualityOptions bad;
  bad.samples = -3;
  EXPECT_THROW(EvaluateQuality(scene, sc.grasp, sc.uncertainty, bad), InputError);
}

class EvaluateQualityTest : public ::testing::TestWithParam<Sampler> {};

TEST_P(EvaluateQualityTest, BitIdenticalForAnyThreadCount) {
  const Scenario sc = Load("default.yaml", kWide);
  const Scene scene(sc.part, sc.gripper, sc.simulation);
  QualityOptions options;
  options.samples = 300;
  options.sampler = GetParam();
  QualityResult one, two, three;
  const std::vector<SampleRecord> r1 = Records(scene, sc.grasp, sc.uncertainty, options, &one, 1);
  const std::vector<SampleRecord> r2 = Records(scene, sc.grasp, sc.uncertainty, options, &two, 2);
  const std::vector<SampleRecord> r3 = Records(scene, sc.grasp, sc.uncertainty, options, &three, 3);
  EXPECT_EQ(one.threads, 1);
  EXPECT_EQ(two.threads, 2);
  ExpectSameResult(one, two);
  ExpectSameResult(one, three);
  ASSERT_EQ(r1.size(), 300u);
  ASSERT_EQ(r2.size(), 300u);
  for (std::size_t i = 0; i < r1.size(); ++i) {
    ASSERT_EQ(r1[i].index, i);  // the sink sees index order
    ASSERT_EQ(r2[i].index, i);
    EXPECT_EQ(r1[i].outcome, r2[i].outcome) << i;
    EXPECT_EQ(r1[i].sample.error.dy, r2[i].sample.error.dy) << i;
    EXPECT_EQ(r1[i].outcome, r3[i].outcome) << i;
  }
  // The wide uncertainty makes this a real test: failures of several kinds occur.
  EXPECT_GT(one.successes, 30);
  EXPECT_GT(one.count(Outcome::kPushedOut), 10);
  EXPECT_GT(one.count(Outcome::kNoForceClosure) + one.count(Outcome::kMissed), 10);
}

TEST_P(EvaluateQualityTest, CommonRandomNumbersAcrossGrasps) {
  const Scenario sc = Load("default.yaml", kWide);
  const Scene scene(sc.part, sc.gripper, sc.simulation);
  Grasp other = sc.grasp;
  other.center += Vec2(5, -3);
  other.angle = 10 * kDegree;
  QualityOptions options;
  options.samples = 100;
  options.sampler = GetParam();
  const std::vector<SampleRecord> a = Records(scene, sc.grasp, sc.uncertainty, options);
  const std::vector<SampleRecord> b = Records(scene, other, sc.uncertainty, options);
  ASSERT_EQ(a.size(), b.size());
  int different_outcomes = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].sample.error.dy, b[i].sample.error.dy) << i;
    EXPECT_EQ(a[i].sample.error.dtheta, b[i].sample.error.dtheta) << i;
    different_outcomes += a[i].outcome != b[i].outcome;
  }
  EXPECT_GT(different_outcomes, 0);  // the grasps do differ

  options.stream = kValidationStream;  // a fresh set: every sample differs
  const std::vector<SampleRecord> c = Records(scene, sc.grasp, sc.uncertainty, options);
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_NE(a[i].sample.error.dy, c[i].sample.error.dy) << i;
}

TEST_P(EvaluateQualityTest, GridCellsEqualSeparateEvaluations) {
  const Scenario sc = Load("default.yaml");
  const Scene scene(sc.part, sc.gripper, sc.simulation);
  const std::vector<Uncertainty> cells = {{5, 5 * kDegree, 0}, {40, 30 * kDegree, 0}, {80, 60 * kDegree, 2}};
  QualityOptions options;
  options.samples = 130;  // three blocks, the last one partial
  options.sampler = GetParam();
  std::int64_t last_progress = 0;
  ExecutionContext context{.threads = 2};
  const std::thread::id caller = std::this_thread::get_id();
  context.progress = [&](std::string_view stage, std::int64_t done, std::int64_t total) {
    EXPECT_EQ(stage, "evaluate");
    EXPECT_EQ(std::this_thread::get_id(), caller);  // never from a worker thread
    EXPECT_EQ(total, 390);
    EXPECT_GE(done, last_progress);  // increasing
    last_progress = done;
  };
  const QualityGridResult grid = EvaluateQualityGrid(scene, sc.grasp, cells, options, context);
  EXPECT_EQ(last_progress, 390);
  ASSERT_EQ(grid.cells.size(), 3u);
  EXPECT_EQ(grid.samples, 390);
  for (std::size_t c = 0; c < cells.size(); ++c)
    ExpectSameResult(grid.cells[c], EvaluateQuality(scene, sc.grasp, cells[c], options, {.threads = 1}));
  EXPECT_GT(grid.cells[0].mean, grid.cells[2].mean);  // more position uncertainty, lower quality
}

// With a failure limit the evaluation is the full one's first blocks: up to the end of the first
// 64-sample block after which more samples than the limit have failed, at any thread count.
TEST(EvaluateQualityFailureLimit, StopsAtTheEndOfTheBlockThatPassesTheLimit) {
  const Scenario sc = Load("default.yaml", kWide);
  const Scene scene(sc.part, sc.gripper, sc.simulation);
  QualityOptions options;
  options.samples = 300;  // five blocks, the last one partial
  QualityResult full;
  const std::vector<SampleRecord> all = Records(scene, sc.grasp, sc.uncertainty, options, &full, 1);
  ASSERT_EQ(all.size(), 300u);
  ASSERT_GT(full.samples - full.successes, 40);  // failures to stop on
  const std::int64_t failed = full.samples - full.successes;
  for (const std::int64_t limit : {std::int64_t{0}, std::int64_t{5}, std::int64_t{40}, failed - 1, failed}) {
    std::int64_t end = 0, failures = 0;  // where the limited run must stop
    while (end < options.samples) {
      const std::int64_t block_end = std::min<std::int64_t>(end + 64, options.samples);
      for (; end < block_end; ++end) failures += all[end].outcome != Outcome::kForceClosure;
      if (failures > limit) break;
    }
    std::array<std::int64_t, kAllOutcomes.size()> counts{};
    for (std::int64_t i = 0; i < end; ++i) ++counts[static_cast<int>(all[i].outcome)];
    QualityOptions limited = options;
    limited.failure_limit = limit;
    for (int threads : {1, 2, 3}) {
      QualityResult r;
      const std::vector<SampleRecord> records = Records(scene, sc.grasp, sc.uncertainty, limited, &r, threads);
      EXPECT_EQ(r.samples, end) << "limit " << limit << ", " << threads << " threads";
      EXPECT_EQ(r.outcome_counts, counts) << "limit " << limit;
      ASSERT_EQ(records.size(), static_cast<std::size_t>(end));
      for (std::int64_t i = 0; i < end; ++i) EXPECT_EQ(records[i].outcome, all[i].outcome) << i;
    }
  }
  // Not reached: every sample, the same result as without a limit.
  options.failure_limit = failed;
  QualityResult same;
  Records(scene, sc.grasp, sc.uncertainty, options, &same, 2);
  ExpectSameResult(same, full);

  // In a grid each cell stops on its own failures, as alone.
  const std::vector<Uncertainty> cells = {{2, 1 * kDegree, 0}, sc.uncertainty};
  options.failure_limit = 3;
  const QualityGridResult grid = EvaluateQualityGrid(scene, sc.grasp, cells, options, {.threads = 2});
  ASSERT_EQ(grid.cells.size(), 2u);
  for (std::size_t c = 0; c < cells.size(); ++c)
    ExpectSameResult(grid.cells[c], EvaluateQuality(scene, sc.grasp, cells[c], options, {.threads = 1}));
  EXPECT_EQ(grid.cells[0].samples, 300);  // the narrow cell does not fail 3 times
  EXPECT_LT(grid.cells[1].samples, 300);
  EXPECT_EQ(grid.samples, grid.cells[0].samples + grid.cells[1].samples);
}

// The context's cancel flag, set from the progress callback (on the calling thread), stops the
// evaluation: Cancelled, long before the 20000 samples (tens of seconds here) would be done.
TEST(ExecutionContextTest, CancelStopsEvaluateQuality) {
  const Scenario sc = Load("default.yaml", kWide);
  const Scene scene(sc.part, sc.gripper, sc.simulation);
  QualityOptions options;
  options.samples = 20000;
  std::atomic<bool> cancel{false};
  std::int64_t reported = 0;
  ExecutionContext context{.threads = 2, .cancel = &cancel};
  context.progress = [&](std::string_view, std::int64_t done, std::int64_t) {
    reported = done;
    cancel = true;
  };
  EXPECT_THROW(EvaluateQuality(scene, sc.grasp, sc.uncertainty, options, context), Cancelled);
  EXPECT_GT(reported, 0);
  EXPECT_LT(reported, options.samples);
  // Set before the call: nothing runs. Cleared: the same call runs to the end.
  options.samples = 100;
  EXPECT_THROW(EvaluateQuality(scene, sc.grasp, sc.uncertainty, options, {.cancel = &cancel}), Cancelled);
  cancel = false;
  EXPECT_EQ(EvaluateQuality(scene, sc.grasp, sc.uncertainty, options, {.cancel = &cancel}).samples, 100);
  EXPECT_THROW(EvaluateQuality(scene, sc.grasp, sc.uncertainty, options, {.threads = -2}), InputError);
}

INSTANTIATE_TEST_SUITE_P(Samplers, EvaluateQualityTest, ::testing::Values(Sampler::kRandom, Sampler::kSobol),
                         [](const auto& info) { return std::string(ToString(info.param)); });

// Fraction of `samples` common samples on which the default and the reference simulation agree.
double AccuracyAgreement(const Scenario& sc, int samples, QualityResult* fast, QualityResult* slow) {
  QualityOptions options;
  options.samples = samples;
  SimulationOptions simulation = sc.simulation;
  simulation.accuracy = Accuracy::kDefault;
  const Scene default_scene(sc.part, sc.gripper, simulation);
  simulation.accuracy = Accuracy::kReference;
  const Scene reference_scene(sc.part, sc.gripper, simulation);
  const std::vector<SampleRecord> a = Records(default_scene, sc.grasp, sc.uncertainty, options, fast);
  const std::vector<SampleRecord> b = Records(reference_scene, sc.grasp, sc.uncertainty, options, slow);
  int agree = 0;
  for (std::size_t i = 0; i < a.size(); ++i) agree += a[i].outcome == b[i].outcome;
  return static_cast<double>(agree) / samples;
}

TEST(AccuracyAgreement, DefaultMatchesReferenceOnBundledScenarios) {
  for (const char* name : {"default.yaml", "l_shape.yaml", "triangle.yaml"}) {
    QualityResult fast, slow;
    const double agreement = AccuracyAgreement(Load(name), 400, &fast, &slow);
    EXPECT_GE(agreement, 0.99) << name << ": quality " << fast.mean << " (default) vs " << slow.mean
                               << " (reference)";
  }
}

}  // namespace
}  // namespace pushgrasp
