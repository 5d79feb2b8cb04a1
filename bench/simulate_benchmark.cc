// Time of one push-grasp of the bundled default scenario, at both accuracies; and how scene set-up and
// one push-grasp scale with the part's vertex count.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "pushgrasp/scenario/config.h"
#include "pushgrasp/evaluator/part.h"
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

// A gear-like outline of n vertices about the origin, 60 across: radius 30·(1 + 0.15·cos(t·φ)) with
// t = n/8 waves (a square at n = 4, a finely sampled wavy profile with reflex vertices from n = 16).
Polygon WavyOutline(int n) {
  const int waves = n / 8;
  Polygon outline;
  for (int i = 0; i < n; ++i) {
    const double phi = 2 * 3.141592653589793 * i / n + 0.25 * 3.141592653589793;
    outline.emplace_back(Direction(phi) * 30 * (1 + 0.15 * std::cos(waves * phi)));
  }
  return outline;
}

// Part validation, convex decomposition, Scene and Simulator: what one evaluation pays once.
void BM_SceneSetup(benchmark::State& state) {
  const Polygon outline = WavyOutline(static_cast<int>(state.range(0)));
  const Gripper gripper = DefaultScenario().gripper;
  size_t pieces = 0;
  for (auto _ : state) {
    const Scene scene(MakePart("wavy", outline), gripper, DefaultScenario().simulation);
    Simulator simulator(scene);
    pieces = scene.part().pieces.size();
    benchmark::DoNotOptimize(simulator);
  }
  state.counters["pieces"] = static_cast<double>(pieces);
}

// One push-grasp through the centroid across the closing axis at angle 0, under the default
// scenario's uncertainty.
void BM_PushGraspVertices(benchmark::State& state) {
  const Scenario& sc = DefaultScenario();
  const Scene scene(MakePart("wavy", WavyOutline(static_cast<int>(state.range(0)))), sc.gripper, sc.simulation);
  Simulator simulator(scene);
  const Grasp grasp{scene.part().centroid, 0, std::min(sc.gripper.max_opening, Width(scene.part().hull, Vec2(1, 0)) + 20)};
  const std::vector<PoseError> errors = Errors(sc.uncertainty, 1000);
  size_t i = 0, successes = 0;
  for (auto _ : state) {
    const Outcome o = simulator.Run(grasp, errors[i++ % errors.size()]);
    successes += o == Outcome::kForceClosure;
    benchmark::DoNotOptimize(o);
  }
  state.counters["success_rate"] = static_cast<double>(successes) / static_cast<double>(i);
  state.counters["pieces"] = static_cast<double>(scene.part().pieces.size());
}

// 20, 30 and 64 for choosing kOptimalPartitionLimit (bench/RESULTS.md).
BENCHMARK(BM_SceneSetup)->Arg(4)->Arg(14)->Arg(20)->Arg(30)->Arg(40)->Arg(64)->Arg(200)->Arg(1000)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PushGraspVertices)->Arg(4)->Arg(14)->Arg(20)->Arg(30)->Arg(40)->Arg(64)->Arg(200)->Arg(1000)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
