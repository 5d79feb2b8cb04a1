// Time of one push-grasp of the bundled default scenario, at both accuracies.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include "pushgrasp/apps/config.h"
#include "pushgrasp/evaluator/simulator.h"

namespace {

using namespace pushgrasp;

const Scenario& DefaultScenario() {
  static const Scenario scenario = LoadScenario(PUSHGRASP_SOURCE_DIR "/configs/default.yaml");
  return scenario;
}

// Pose errors drawn once from the scenario's uncertainty, cycled through by the benchmark loop.
std::vector<PoseError> Errors(const Uncertainty& u, int count) {
  std::mt19937_64 rng(1);
  std::normal_distribution<double> unit(0, 1);
  std::vector<PoseError> errors;
  for (int i = 0; i < count; ++i)
    errors.push_back({u.along_axis_std * unit(rng), u.position_std * unit(rng), u.orientation_std * unit(rng)});
  return errors;
}

void RunPushGrasps(benchmark::State& state, Accuracy accuracy, bool nominal) {
  const Scenario& sc = DefaultScenario();
  SimulationOptions options = sc.simulation;
  options.accuracy = accuracy;
  const Scene scene(sc.part, sc.gripper, options);
  Simulator simulator(scene);
  const std::vector<PoseError> errors = nominal ? std::vector<PoseError>{{}} : Errors(sc.uncertainty, 1000);
  size_t i = 0, successes = 0;
  for (auto _ : state) {
    const Outcome o = simulator.Run(sc.grasp, errors[i++ % errors.size()]);
    successes += o == Outcome::kForceClosure;
    benchmark::DoNotOptimize(o);
  }
  state.counters["success_rate"] = static_cast<double>(successes) / static_cast<double>(i);
}

void BM_PushGraspNominal(benchmark::State& state) { RunPushGrasps(state, Accuracy::kDefault, true); }
void BM_PushGraspSampled(benchmark::State& state) { RunPushGrasps(state, Accuracy::kDefault, false); }
void BM_PushGraspSampledReference(benchmark::State& state) { RunPushGrasps(state, Accuracy::kReference, false); }

BENCHMARK(BM_PushGraspNominal)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PushGraspSampled)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_PushGraspSampledReference)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
