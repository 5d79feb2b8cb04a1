// The graded measures' summaries in bounded memory (MeasureAccumulator): exact up to
// kExactMeasureSamples successes, beyond that a uniform bottom-k subsample by index hash whose
// quantiles keep their stated rank error and do not depend on the order the samples arrive in.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <vector>

#include <nlohmann/json.hpp>

#include "pushgrasp/evaluator/grasp_measures.h"
#include "pushgrasp/evaluator/quality.h"
#include "pushgrasp/scenario/config.h"
#include "cli_runner.h"

namespace pushgrasp {
namespace {

// Sample i's values: measure m is i·(m + 1) (distinct and monotone in the index), and a NaN for
// every seventh sample's epsilon (a success without that measure).
MeasureValues Values(std::uint64_t i) {
  MeasureValues v{};
  for (int m = 0; m < kMeasureCount; ++m) v[m] = static_cast<double>(i) * (m + 1);
  if (i % 7 == 0) v[static_cast<int>(Measure::kEpsilon)] = NAN;
  return v;
}

std::vector<double> Column(const std::vector<std::uint64_t>& indices, Measure m) {
  std::vector<double> column;
  for (std::uint64_t i : indices) column.push_back(Get(Values(i), m));
  return column;
}

void ExpectSame(const MeasureSummary& a, const MeasureSummary& b, const std::string& what) {
  EXPECT_EQ(a.count, b.count) << what;
  EXPECT_EQ(a.quantiles_from, b.quantiles_from) << what;
  EXPECT_EQ(a.mean, b.mean) << what;
  EXPECT_EQ(a.q05, b.q05) << what;
  EXPECT_EQ(a.median, b.median) << what;
  EXPECT_EQ(a.q95, b.q95) << what;
}

TEST(MeasureAccumulator, UpToItsSizeExactlyTheSummaryOfEveryValue) {
  // At the default size and at exactly that many samples: bit for bit what sorting them all gives,
  // as before the accumulator (so runs up to 2^16 successes are unchanged).
  for (std::int64_t n : {std::int64_t{1000}, kExactMeasureSamples}) {
    std::vector<std::uint64_t> indices(static_cast<std::size_t>(n));
    std::iota(indices.begin(), indices.end(), 5);
    std::shuffle(indices.begin(), indices.end(), std::mt19937(3));  // any order
    MeasureAccumulator accumulator(1, 0);
    for (std::uint64_t i : indices) accumulator.Add(i, Values(i));
    accumulator.Add(7, kNoMeasures);  // a failure adds nothing
    const auto summaries = accumulator.Summarize();
    for (Measure m : kAllMeasures) {
      const MeasureSummary expected = SummarizeMeasure(Column(indices, m));
      ExpectSame(summaries[static_cast<int>(m)], expected, std::string(ToString(m)) + " n " + std::to_string(n));
      EXPECT_FALSE(summaries[static_cast<int>(m)].Subsampled());
    }
  }
}

TEST(MeasureAccumulator, BeyondItsSizeAUniformSubsampleWithinTheStatedRankError) {
  // 200,000 successes kept in 4,096: the values are the index (times m + 1), so a subsample that
  // favoured any range of indices would move the quantiles. Each must be within 4 standard errors
  // of rank, √(p(1−p)/k), of the true quantile of all the values.
  constexpr std::int64_t n = 200'000, keep = 4096;
  MeasureAccumulator accumulator(42, 0, keep);
  for (std::int64_t i = 0; i < n; ++i) accumulator.Add(static_cast<std::uint64_t>(i), Values(i));
  const auto summaries = accumulator.Summarize();
  for (Measure m : {Measure::kFrictionMargin, Measure::kJawSeparation}) {
    const MeasureSummary& s = summaries[static_cast<int>(m)];
    const double scale = static_cast<int>(m) + 1.0;
    EXPECT_EQ(s.count, n);
    EXPECT_EQ(s.quantiles_from, keep);
    EXPECT_TRUE(s.Subsampled());
    EXPECT_NEAR(s.mean, scale * (n - 1) / 2.0, 1e-9 * scale * n);  // over every value, not the subsample
    for (const auto& [p, value] : {std::pair{0.05, s.q05}, {0.5, s.median}, {0.95, s.q95}}) {
      const double rank = value / scale / n;
      EXPECT_NEAR(rank, p, 4 * std::sqrt(p * (1 - p) / keep)) << ToString(m) << " p " << p;
    }
  }
  // Epsilon is NaN for every seventh sample: counted out of both the values and the subsample.
  const MeasureSummary& epsilon = summaries[static_cast<int>(Measure::kEpsilon)];
  EXPECT_EQ(epsilon.count, n - (n + 6) / 7);
  EXPECT_LT(epsilon.quantiles_from, keep);
  EXPECT_GT(epsilon.quantiles_from, keep * 6 / 7 - 4 * 64);
}

TEST(MeasureAccumulator, TheSubsampleDoesNotDependOnTheOrderOrTheSeedsOtherStreams) {
  // The kept set is the k smallest index hashes: the same whatever order the samples arrive in (the
  // quantiles bit-identical; the mean, a sum in arrival order, to rounding). Another seed keeps
  // another subsample.
  constexpr std::int64_t n = 20'000, keep = 512;
  std::vector<std::uint64_t> indices(n);
  std::iota(indices.begin(), indices.end(), 0);
  MeasureAccumulator in_order(9, 0, keep), shuffled(9, 0, keep), other_seed(10, 0, keep);
  for (std::uint64_t i : indices) in_order.Add(i, Values(i)), other_seed.Add(i, Values(i));
  std::shuffle(indices.begin(), indices.end(), std::mt19937(1));
  for (std::uint64_t i : indices) shuffled.Add(i, Values(i));
  const auto a = in_order.Summarize(), b = shuffled.Summarize(), c = other_seed.Summarize();
  for (int m = 0; m < kMeasureCount; ++m) {
    EXPECT_EQ(a[m].q05, b[m].q05);
    EXPECT_EQ(a[m].median, b[m].median);
    EXPECT_EQ(a[m].q95, b[m].q95);
    EXPECT_NEAR(a[m].mean, b[m].mean, 1e-12 * std::abs(a[m].mean));
  }
  EXPECT_NE(a[0].median, c[0].median);
}

TEST(QualityMeasures, BeyondTheExactSizeTheSameSubsampleAtAnyThreadCount) {
  // 66,000 samples of the bundled scenario (~99.96% succeed): more successes than are kept exactly.
  // The summaries are bit-identical at 1 and 2 threads, and are the accumulator's over the samples'
  // own records, fed in index order.
  const Scenario sc = LoadScenario(std::string(PUSHGRASP_SOURCE_DIR) + "/configs/default.yaml");
  const Scene scene(sc.part, sc.gripper, sc.simulation);
  QualityOptions options;
  options.samples = 66'000;
  options.seed = 5;
  options.measures = true;
  MeasureAccumulator replay(options.seed, options.stream);
  options.sample_sink = [&](const SampleRecord& r) { replay.Add(r.index, r.measures); };
  const QualityResult two = EvaluateQuality(scene, sc.grasp, sc.uncertainty, options, {.threads = 2});
  options.sample_sink = nullptr;
  const QualityResult one = EvaluateQuality(scene, sc.grasp, sc.uncertainty, options, {.threads = 1});
  ASSERT_GT(one.successes, kExactMeasureSamples);
  const auto replayed = replay.Summarize();
  for (Measure m : kAllMeasures) {
    const std::string name(ToString(m));
    ExpectSame(one.measure(m), two.measure(m), name);
    ExpectSame(one.measure(m), replayed[static_cast<int>(m)], name + " replayed");
    EXPECT_EQ(one.measure(m).count, one.successes) << name;
    EXPECT_EQ(one.measure(m).quantiles_from, kExactMeasureSamples) << name;
    EXPECT_LE(one.measure(m).q05, one.measure(m).median) << name;
    EXPECT_LE(one.measure(m).median, one.measure(m).q95) << name;
  }
}

#ifdef PUSHGRASP_MPIEXEC
// An Mpi* suite: the sanitizer job runs the mpirun tests (^Mpi) with leak detection off, as Open MPI
// leaks at exit.
TEST(MpiQuality, BeyondTheExactSizeTheSameSubsampleAtAnyProcessCount) {
  // The CLI's JSON of 66,000 samples at 1 process and under mpirun -np 2: the same, bit for bit, with
  // the subsample stated per measure.
  setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 0);
  setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 0);
  const std::vector<std::string> args = {"evaluate", std::string(PUSHGRASP_SOURCE_DIR) + "/configs/default.yaml",
                                         "--samples", "66000", "--seed", "5", "--threads", "1", "--json"};
  const auto json = [](const testing::CliRun& run) {
    nlohmann::json j = nlohmann::json::parse(run.out);
    for (const char* key : {"threads", "processes", "seconds", "samples_per_second"}) j.erase(key);
    return j;
  };
  const testing::CliRun one = testing::RunCommand(testing::PushgraspCommand(args, ""));
  ASSERT_EQ(one.exit_code, 0) << one.err;
  const testing::CliRun two = testing::RunCommand(testing::PushgraspCommand(
      args, "timeout 300 " + testing::Quote(PUSHGRASP_MPIEXEC) + " --oversubscribe -np 2 "));
  ASSERT_EQ(two.exit_code, 0) << two.err;
  EXPECT_EQ(json(one), json(two));
  const nlohmann::json epsilon = json(one)["measures"]["epsilon"];
  EXPECT_EQ(epsilon["quantiles_from"], kExactMeasureSamples);
  EXPECT_EQ(epsilon["values"], json(one)["outcomes"]["force_closure"]);
}
#endif

}  // namespace
}  // namespace pushgrasp
