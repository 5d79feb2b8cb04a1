// Per-sample cost under shape tolerance (issue 21): one drawn pose plus, with tolerance, a drawn outline
// (simplicity check, the nominal partition reused or a fresh decomposition, mass properties) and the
// push-grasp on that body, against the same pose samples on the nominal part. Bundled parts up to 40
// vertices, and the decomposition alone: reused diagonals against a fresh convex partition.
#include <benchmark/benchmark.h>

#include <string>
#include <vector>

#include "pushgrasp/scenario/config.h"
#include "pushgrasp/evaluator/decomposition.h"
#include "pushgrasp/evaluator/sampling.h"
#include "pushgrasp/evaluator/simulator.h"
#include "pushgrasp/evaluator/variation.h"

namespace {

using namespace pushgrasp;

const char* const kConfigs[] = {"square", "triangle", "l_shape", "default", "gear"};

const Scenario& Load(int config) {
  static std::vector<Scenario> scenarios = [] {
    std::vector<Scenario> all;
    for (const char* name : kConfigs)
      all.push_back(LoadScenario(std::string(PUSHGRASP_SOURCE_DIR "/configs/") + name + ".yaml"));
    return all;
  }();
  return scenarios[config];
}

// The tolerance of the benchmark: a profile tolerance of 0.5% of the diameter (0.75 mm on the
// 150 mm tape dispenser), within half the thinnest feature of every bundled part.
Uncertainty Toleranced(const Scenario& sc, bool tolerance) {
  Uncertainty u = sc.uncertainty;
  if (tolerance) u.shape_bound = std::min(0.005 * sc.part.diameter, 0.5 * ThinnestFeature(sc.part.outline));
  return u;
}

void BM_Sample(benchmark::State& state) {
  const Scenario& sc = Load(static_cast<int>(state.range(0)));
  const bool tolerance = state.range(1) != 0;
  const Uncertainty u = Toleranced(sc, tolerance);
  const Scene scene(sc.part, sc.gripper, sc.simulation);
  Simulator simulator(scene);
  PoseSampler poses(u, Sampler::kRandom, 1);
  const VariationSampler variations(sc.part, sc.gripper.friction, u, 1, kEvaluationStream);
  std::uint64_t i = 0, successes = 0;
  VariationCounts counts;
  for (auto _ : state) {
    // Cycle through 256 samples: the same pose errors with and without tolerance.
    const std::uint64_t index = i++ % 256;
    const PartVariation v = variations.Draw(index);
    counts.Add(v);
    successes += simulator.Run(sc.grasp, poses.Draw(index).error, nullptr, &v) == Outcome::kForceClosure;
  }
  state.SetLabel(std::string(kConfigs[state.range(0)]) + " (" + std::to_string(sc.part.outline.size()) +
                 " vertices)" + (tolerance ? ", tolerance" : ", nominal"));
  state.counters["success_rate"] = static_cast<double>(successes) / static_cast<double>(i);
  state.counters["repartitioned"] = static_cast<double>(counts.repartitioned) / static_cast<double>(i);
  state.counters["redraws"] = static_cast<double>(counts.shape_redraws) / static_cast<double>(i);
}
BENCHMARK(BM_Sample)
    ->ArgsProduct({{0, 1, 2, 3, 4}, {0, 1}})
    ->Unit(benchmark::kMicrosecond)
    ->MinTime(1.0);

// Only the outline's decomposition: the nominal partition's diagonals reused (arg 1) or CGAL's convex
// partition of the perturbed outline (arg 0), on the gear (36 vertices) and the tape dispenser.
void BM_Decompose(benchmark::State& state) {
  const Scenario& sc = Load(static_cast<int>(state.range(0)));
  const VariationSampler sampler(sc.part, sc.gripper.friction, Toleranced(sc, true), 1, kEvaluationStream);
  std::vector<Polygon> outlines;
  for (std::uint64_t i = 0; i < 64; ++i) outlines.push_back(sampler.Draw(i).outline);
  const std::vector<std::vector<int>> partition = PartitionIndices(sc.part);
  std::size_t i = 0;
  for (auto _ : state) {
    const Polygon& outline = outlines[i++ % outlines.size()];
    std::vector<Polygon> pieces = state.range(1) ? ReusePartition(outline, partition) : ConvexDecomposition(outline);
    if (pieces.empty()) pieces = ConvexDecomposition(outline);
    benchmark::DoNotOptimize(pieces);
  }
  state.SetLabel(std::string(kConfigs[state.range(0)]) + (state.range(1) ? ", reused" : ", fresh"));
}
BENCHMARK(BM_Decompose)->ArgsProduct({{3, 4}, {0, 1}})->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
