// Simulator-backed arms: one Simulator and PoseSampler per worker thread (oneTBB thread-local storage).
#include "pushgrasp/planner/simulator_arms.h"

#include <tbb/enumerable_thread_specific.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "pushgrasp/evaluator/lift.h"

namespace pushgrasp {

struct SimulatorArms::Impl {
  struct Worker {
    Simulator simulator;
    PoseSampler sampler;
    VariationSampler variations;
    std::int64_t fallbacks = 0;  // this thread's pulls that ran on Box2D from the start
    SimulationResult detail;     // the last pull's, for the lift check
  };
  const Scene& scene;
  std::vector<Grasp> grasps;
  Uncertainty uncertainty;
  Sampler sampler;
  std::uint64_t seed, stream;
  Success success;  // what a pull rewards (SuccessIn)
  // unique_ptr: a Simulator can be neither copied nor moved.
  tbb::enumerable_thread_specific<std::unique_ptr<Worker>> workers;

  Worker& Local() {
    std::unique_ptr<Worker>& worker = workers.local();
    if (!worker)
      worker.reset(new Worker{Simulator(scene), PoseSampler(uncertainty, sampler, seed, stream),
                              VariationSampler(scene.part(), scene.gripper().friction, uncertainty, seed, stream)});
    return *worker;
  }
};

SimulatorArms::SimulatorArms(const Scene& scene, std::vector<Grasp> grasps, const Uncertainty& uncertainty,
                             Sampler sampler, std::uint64_t seed, std::uint64_t stream)
    : impl_(new Impl{scene, std::move(grasps), uncertainty, sampler, seed, stream, SuccessIn(scene), {}}) {}

SimulatorArms::~SimulatorArms() = default;

int SimulatorArms::size() const { return static_cast<int>(impl_->grasps.size()); }

std::vector<double> SimulatorArms::Coordinates(int arm) const {
  return GraspCoordinates(impl_->scene.part().centroid, impl_->grasps[arm], impl_->uncertainty);
}

std::vector<double> SimulatorArms::TwinCoordinates(int arm) const {
  return TwinGraspCoordinates(impl_->scene.part().centroid, impl_->grasps[arm], impl_->uncertainty);
}

std::vector<double> TwinGraspCoordinates(const Vec2& centroid, const Grasp& grasp, const Uncertainty& uncertainty) {
  Grasp twin = grasp;
  twin.angle += std::numbers::pi;
  return GraspCoordinates(centroid, twin, uncertainty);
}

std::vector<double> GraspCoordinates(const Vec2& centroid, const Grasp& grasp, const Uncertainty& uncertainty) {
  constexpr double kSmallest = 1e-9;
  const Vec2 across(-std::sin(grasp.angle), std::cos(grasp.angle));  // the closing axis' left normal
  const double lateral = (grasp.center - centroid).dot(across) / std::max(uncertainty.position_std, kSmallest);
  const double radius = 1 / std::max(uncertainty.orientation_std, kSmallest);
  return {lateral, radius * std::cos(grasp.angle), radius * std::sin(grasp.angle)};
}

bool SimulatorArms::Pull(int arm, std::int64_t pull) const {
  Impl::Worker& worker = impl_->Local();
  const PoseSample sample = worker.sampler.Draw(static_cast<std::uint64_t>(pull));
  const PartVariation variation = worker.variations.Draw(static_cast<std::uint64_t>(pull));
  const bool lift = impl_->success == Success::kLift;  // only the lift needs the final contacts
  const Outcome outcome = worker.simulator.Run(impl_->grasps[arm], sample.error, lift ? &worker.detail : nullptr, &variation);
  if (worker.simulator.FellBack()) ++worker.fallbacks;
  if (!lift) return outcome == Outcome::kForceClosure;
  return CheckSample(impl_->scene, worker.detail, variation).Counts(Success::kLift);
}

std::int64_t SimulatorArms::Fallbacks() const {
  std::int64_t sum = 0;
  for (const std::unique_ptr<Impl::Worker>& worker : impl_->workers)
    if (worker) sum += worker->fallbacks;
  return sum;
}

}  // namespace pushgrasp
