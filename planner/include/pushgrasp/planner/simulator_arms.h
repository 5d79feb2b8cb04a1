// Arms backed by the quasi-static simulator: arm k is candidate grasp k, pull j runs the push-grasp
// with pose error j of one (seed, stream) — the same error j for every arm (common random numbers,
// docs/design.md) — and rewards a success under SuccessIn(scene) (lift.h): force closure, or with
// the lift chosen force closure that also holds when lifted.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "pushgrasp/evaluator/sampling.h"
#include "pushgrasp/evaluator/scenario.h"
#include "pushgrasp/evaluator/simulator.h"
#include "pushgrasp/planner/arms.h"

namespace pushgrasp {

// Pull(k, j) equals sample j of EvaluateQuality(scene, grasps[k], uncertainty, {seed, stream, sampler})
// being a success (SampleRecord: force closure, or with the lift chosen lift_held 1). Keeps one Simulator and one PoseSampler per worker thread. `scene` must outlive it.
class SimulatorArms : public Arms {
 public:
  SimulatorArms(const Scene& scene, std::vector<Grasp> grasps, const Uncertainty& uncertainty,
                Sampler sampler, std::uint64_t seed, std::uint64_t stream = kEvaluationStream);
  ~SimulatorArms() override;
  int size() const override;
  bool Pull(int arm, std::int64_t pull) const override;
  std::vector<double> Coordinates(int arm) const override;      // GraspCoordinates of the grasp
  std::vector<double> TwinCoordinates(int arm) const override;  // of the grasp turned by 180°
  std::int64_t Fallbacks() const override;                      // summed over the worker threads

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Where `grasp` sits among the candidates, for the policies that share evidence between neighbours
// (Arms::Coordinates): its lateral offset from the centroid across the closing axis in position stds,
// and its closing angle on a circle of radius 1 / orientation_std (chord ≈ angle in orientation stds).
// A lateral pose error moves only the first and a rotation about the centroid only the second, and a
// quality averages over those errors, so it changes little within about one std. A zero std counts as
// 1e-9 (no sharing along that axis).
std::vector<double> GraspCoordinates(const Vec2& centroid, const Grasp& grasp, const Uncertainty& uncertainty);
// The GraspCoordinates of the grasp's twin (Arms::TwinCoordinates): the gripper turned by 180°.
std::vector<double> TwinGraspCoordinates(const Vec2& centroid, const Grasp& grasp, const Uncertainty& uncertainty);

}  // namespace pushgrasp
