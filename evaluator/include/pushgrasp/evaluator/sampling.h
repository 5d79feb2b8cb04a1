// Pose-error sampling for the Monte Carlo quality: counter-based streams, so that the pose error of
// sample i depends only on (seed, stream, i) — never on the thread count, the order of evaluation or
// the grasp (docs/design.md, "Random streams and reproducibility").
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "pushgrasp/evaluator/scenario.h"
#include "pushgrasp/evaluator/streams.h"

namespace pushgrasp {

enum class Sampler {
  kRandom,  // pseudo-random: every component of every sample hashed from its key
  kSobol,   // quasi-random: Boost.Random's Sobol sequence, randomised by a seed-keyed shift
};
std::string_view ToString(Sampler sampler);
std::optional<Sampler> SamplerFromString(std::string_view name);

// A uniform number in (0, 1), a function of its key only (splitmix64 of the key): 52 random bits,
// centred in their cell so that neither 0 nor 1 occurs.
double CounterUniform(std::uint64_t seed, std::uint64_t stream, std::uint64_t index, std::uint64_t dimension);

// The standard normal quantile Φ⁻¹(u) for u in (0, 1) (Boost.Math's inverse erfc).
double NormalQuantile(double u);

// One drawn pose error.
struct PoseSample {
  PoseError error;
  // error.dtheta == dtheta_deg * (π/180) exactly, as `simulate --pose-error` computes it from degrees,
  // so that a sample printed in degrees with 17 digits reproduces bit for bit.
  double dtheta_deg = 0;
  // p(δ)/p(0) = exp(−½ Σ (δ_k/σ_k)²) over the components with σ_k > 0: the Gaussian density relative
  // to its peak (the constant cancels in the pdf-weighted estimate). 1 when every σ is 0.
  double weight = 1;
};

// Draws the pose errors of one (seed, stream) for an uncertainty. Per-thread mutable state (the Sobol
// engine's position), like a Simulator: give each thread its own. Any call order gives the same
// values; consecutive indices are cheapest for Sobol. Components with σ = 0 are exactly 0.
class PoseSampler {
 public:
  PoseSampler(const Uncertainty& uncertainty, Sampler sampler, std::uint64_t seed,
              std::uint64_t stream = kEvaluationStream);
  ~PoseSampler();
  PoseSampler(PoseSampler&&) noexcept;
  PoseSampler& operator=(PoseSampler&&) noexcept;

  // Changes the stds, keeping the underlying uniforms: sample i of every uncertainty uses the same
  // normal deviates (common random numbers across a sweep's cells). Allocates only when the number
  // of non-zero stds changes under Sobol.
  void SetUncertainty(const Uncertainty& uncertainty);
  const Uncertainty& uncertainty() const { return uncertainty_; }

  PoseSample Draw(std::uint64_t index);

 private:
  struct Sobol;
  Uncertainty uncertainty_;
  Sampler sampler_;
  std::uint64_t seed_, stream_;
  std::unique_ptr<Sobol> sobol_;  // only for Sampler::kSobol
};

}  // namespace pushgrasp
