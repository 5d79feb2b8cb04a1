// Counter-based pose-error streams: splitmix64-hashed uniforms or a shifted Sobol sequence, turned
// into Gaussian deviates by the inverse CDF.
#include "pushgrasp/evaluator/sampling.h"

#include <array>
#include <boost/math/special_functions/erf.hpp>
#include <boost/random/sobol.hpp>
#include <cmath>
#include <limits>
#include <numbers>

namespace pushgrasp {
namespace {

constexpr double kDegree = std::numbers::pi / 180;  // the same constant `simulate` converts with
constexpr int kUniformBits = 52;
constexpr double kCell = 0x1p-52;  // width of one of the 2^52 cells of (0, 1)

// The three pose-error components in a fixed order: the order of Sobol dimensions (the paper's two
// first), and the dimension ids of the random sampler (fixed, so that turning δx on keeps δy, δθ).
enum Component { kDy = 0, kDtheta = 1, kDx = 2 };
constexpr int kComponents = 3;

// Keys of the Cranley–Patterson shifts: an index no sample uses, dimensions past the components.
constexpr std::uint64_t kShiftIndex = std::numeric_limits<std::uint64_t>::max();
constexpr std::uint64_t kShiftDimension = 1000;

// splitmix64's finaliser (Steele, Lea, Flood 2014): a bijection with full avalanche.
std::uint64_t Mix(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

std::uint64_t KeyHash(std::uint64_t seed, std::uint64_t stream, std::uint64_t index,
                      std::uint64_t dimension) {
  return Mix(Mix(Mix(Mix(seed) ^ stream) ^ index) ^ dimension);
}

// Cell k of 2^52 → its midpoint, in (0, 1) and exact.
double CellMidpoint(std::uint64_t k) { return (static_cast<double>(k) + 0.5) * kCell; }

std::array<double, kComponents> Stds(const Uncertainty& u) {
  return {u.position_std, u.orientation_std, u.AlongAxisStd()};
}

}  // namespace

std::string_view ToString(Sampler sampler) {
  switch (sampler) {
    case Sampler::kRandom: return "random";
    case Sampler::kSobol: return "sobol";
  }
  return "?";
}

std::optional<Sampler> SamplerFromString(std::string_view name) {
  for (Sampler s : {Sampler::kRandom, Sampler::kSobol})
    if (ToString(s) == name) return s;
  return std::nullopt;
}

double CounterUniform(std::uint64_t seed, std::uint64_t stream, std::uint64_t index,
                      std::uint64_t dimension) {
  return CellMidpoint(KeyHash(seed, stream, index, dimension) >> (64 - kUniformBits));
}

double NormalQuantile(double u) { return -std::numbers::sqrt2 * boost::math::erfc_inv(2 * u); }

// The Sobol engine over the active components, where it stands, and the seed's shifts.
struct PoseSampler::Sobol {
  explicit Sobol(int dimensions) : engine(dimensions) {}
  boost::random::sobol engine;
  std::uint64_t next = 0;  // the index the engine's next point has
  int dimensions = 0;
  std::array<int, kComponents> component{};        // Sobol dimension → component
  std::array<std::uint64_t, kComponents> shift{};  // per Sobol dimension, in cells of 2^-52
};

PoseSampler::PoseSampler(const Uncertainty& uncertainty, Sampler sampler, std::uint64_t seed,
                         std::uint64_t stream)
    : sampler_(sampler), seed_(seed), stream_(stream) {
  SetUncertainty(uncertainty);
}
PoseSampler::~PoseSampler() = default;
PoseSampler::PoseSampler(PoseSampler&&) noexcept = default;
PoseSampler& PoseSampler::operator=(PoseSampler&&) noexcept = default;

void PoseSampler::SetUncertainty(const Uncertainty& uncertainty) {
  uncertainty_ = uncertainty;
  if (sampler_ != Sampler::kSobol) return;
  const auto stds = Stds(uncertainty);
  std::array<int, kComponents> active{};
  int dimensions = 0;
  for (int c = 0; c < kComponents; ++c)
    if (stds[c] > 0) active[dimensions++] = c;
  if (dimensions == 0) {
    sobol_.reset();
    return;
  }
  if (!sobol_ || sobol_->dimensions != dimensions) {
    sobol_ = std::make_unique<Sobol>(dimensions);
    sobol_->dimensions = dimensions;
    for (int k = 0; k < dimensions; ++k)
      sobol_->shift[k] = KeyHash(seed_, stream_, kShiftIndex, kShiftDimension + k) >> (64 - kUniformBits);
  }
  sobol_->component = active;
}

PoseSample PoseSampler::Draw(std::uint64_t index) {
  std::array<double, kComponents> z{};  // standard normal deviates, 0 for inactive components
  const auto stds = Stds(uncertainty_);
  if (sampler_ == Sampler::kRandom) {
    for (int c = 0; c < kComponents; ++c)
      if (stds[c] > 0) z[c] = NormalQuantile(CounterUniform(seed_, stream_, index, c));
  } else if (sobol_) {
    // Jump only when not continuing the Gray-code walk (a new block); boost's seed(i) is point i.
    if (index != sobol_->next) sobol_->engine.seed(index);
    for (int k = 0; k < sobol_->dimensions; ++k) {
      const std::uint64_t point = sobol_->engine() >> (64 - kUniformBits);
      const std::uint64_t shifted = (point + sobol_->shift[k]) & ((1ULL << kUniformBits) - 1);
      z[sobol_->component[k]] = NormalQuantile(CellMidpoint(shifted));
    }
    sobol_->next = index + 1;
  }
  PoseSample sample;
  sample.error.dy = z[kDy] * uncertainty_.position_std;
  sample.error.dx = z[kDx] * uncertainty_.AlongAxisStd();
  sample.dtheta_deg = z[kDtheta] * (uncertainty_.orientation_std / kDegree);
  sample.error.dtheta = sample.dtheta_deg * kDegree;
  sample.weight = std::exp(-0.5 * (z[0] * z[0] + z[1] * z[1] + z[2] * z[2]));
  return sample;
}

}  // namespace pushgrasp
