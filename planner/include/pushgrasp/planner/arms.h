// The bandit's view of the candidates: an arm is "pull j of arm k -> 0 or 1", plus optional
// coordinates for the policies that share evidence between neighbours, so that policies can be tested
// on synthetic arms with known means and run unchanged on the simulator.
#pragma once

#include <cstdint>
#include <vector>

namespace pushgrasp {

// A set of arms. Pull(k, j) must be thread-safe and a function of (k, j) only: the planner calls it
// from worker threads in any order, and relies on that for results independent of the thread count.
class Arms {
 public:
  virtual ~Arms() = default;
  virtual int size() const = 0;
  // The reward of pull j (0-based, the arm's own count) of arm k: true for a success.
  virtual bool Pull(int arm, std::int64_t pull) const = 0;
  // The arm's coordinates in a space where arms about 1 apart have similar means (the same length for
  // every arm), or empty: no structure known, every arm stands alone. Used by `neighbour_thompson`.
  virtual std::vector<double> Coordinates(int /*arm*/) const { return {}; }
  // Where the arm's twin would sit in that space, or empty: none. For a grasp, the twin is the same
  // closing line and opening with the jaws swapped (the gripper turned by 180°), so the other jaw
  // pushes; its quality is often close. `neighbour_thompson` counts arms near the twin as neighbours too,
  // weighted by PlannerOptions::twin_weight.
  virtual std::vector<double> TwinCoordinates(int /*arm*/) const { return {}; }
  // Pulls on this process so far that the event engine handed to Box2D (SimulationResult::fell_back);
  // 0 for arms that simulate nothing. A sum over the pulls run, so the same at any thread count.
  virtual std::int64_t Fallbacks() const { return 0; }
};

// Synthetic Bernoulli arms with known success probabilities. Pull j of arm k succeeds iff
// u(seed, k, j) < means[k] with u a counter-based uniform: deterministic, independent across arms.
class BernoulliArms : public Arms {
 public:
  BernoulliArms(std::vector<double> means, std::uint64_t seed, std::vector<std::vector<double>> coordinates = {})
      : means_(std::move(means)), seed_(seed), coordinates_(std::move(coordinates)) {}
  int size() const override { return static_cast<int>(means_.size()); }
  bool Pull(int arm, std::int64_t pull) const override;
  std::vector<double> Coordinates(int arm) const override {
    return coordinates_.empty() ? std::vector<double>{} : coordinates_[arm];
  }
  const std::vector<double>& means() const { return means_; }

 private:
  std::vector<double> means_;
  std::uint64_t seed_;
  std::vector<std::vector<double>> coordinates_;  // per arm, or empty
};

}  // namespace pushgrasp
