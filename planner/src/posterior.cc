// Beta posteriors (Boost.Math for the quantile), counter-based Beta draws, and KL bounds.
#include "pushgrasp/planner/posterior.h"

#include <boost/math/special_functions/beta.hpp>

#include <algorithm>
#include <cmath>
#include <exception>
#include <numbers>

#include "pushgrasp/evaluator/sampling.h"

namespace pushgrasp {

double BetaPosterior::Quantile(double p) const {
  if (p <= 0) return 0;
  if (p >= 1) return 1;
  try {
    return boost::math::ibeta_inv(alpha, beta, p);
  } catch (const std::exception&) {
    // Boost's Newton iteration gives up on some non-integer shapes: bisect on the CDF instead.
    double low = 0, high = 1;
    for (int i = 0; i < 60; ++i) {
      const double mid = 0.5 * (low + high);
      (boost::math::ibeta(alpha, beta, mid) < p ? low : high) = mid;
    }
    return 0.5 * (low + high);
  }
}

namespace {

// Marsaglia–Tsang for shape a >= 1. Each attempt takes three uniforms (two for a Box–Muller normal, one
// to accept); acceptance is above 95%, so the cap on attempts is never met in practice (then the mean).
double DrawGamma(double a, std::uint64_t seed, std::uint64_t stream, std::uint64_t index, std::uint64_t dim) {
  const double d = a - 1.0 / 3, c = 1 / std::sqrt(9 * d);
  for (int attempt = 0; attempt < 300; ++attempt, dim += 3) {
    const double u1 = CounterUniform(seed, stream, index, dim);
    const double u2 = CounterUniform(seed, stream, index, dim + 1);
    const double z = std::sqrt(-2 * std::log(u1)) * std::cos(2 * std::numbers::pi * u2);
    const double v = 1 + c * z;
    if (v <= 0) continue;
    const double v3 = v * v * v;
    const double u = CounterUniform(seed, stream, index, dim + 2);
    if (std::log(u) < 0.5 * z * z + d - d * v3 + d * std::log(v3)) return d * v3;
  }
  return a;
}

// DrawGamma's normals are bounded: its uniforms are at least 2^-53 (CounterUniform's first cell
// midpoint), so |z| <= sqrt(-2 ln 2^-53) < 8.58, and an accepted draw d·(1 + c·z)³ lies within these.
constexpr double kMaxNormal = 8.58;
double GammaDrawMax(double a) {
  const double d = a - 1.0 / 3, c = 1 / std::sqrt(9 * d);
  return d * std::pow(1 + c * kMaxNormal, 3);
}
double GammaDrawMin(double a) {
  const double d = a - 1.0 / 3, c = 1 / std::sqrt(9 * d);
  return d * std::pow(std::max(0.0, 1 - c * kMaxNormal), 3);
}

}  // namespace

double BetaDrawUpperBound(double alpha, double beta) {
  const double x = GammaDrawMax(alpha), y = GammaDrawMin(beta);
  return std::min(1.0, x / (x + y) * (1 + 1e-12));  // the margin covers rounding
}

double DrawBeta(double alpha, double beta, std::uint64_t seed, std::uint64_t stream, std::uint64_t index,
                std::uint64_t dimension) {
  const double x = DrawGamma(alpha, seed, stream, index, dimension);
  const double y = DrawGamma(beta, seed, stream, index, dimension + 1000);
  return x / (x + y);
}

double BernoulliKl(double p, double q) {
  constexpr double kTiny = 1e-15;
  q = std::clamp(q, kTiny, 1 - kTiny);
  double kl = 0;
  if (p > 0) kl += p * std::log(p / q);
  if (p < 1) kl += (1 - p) * std::log((1 - p) / (1 - q));
  return kl;
}

namespace {

// Bisection on [lo, hi] for the boundary of {q : pulls · kl(mean, q) <= level}; `inside` is the end
// that lies in the set. 50 halvings: well under 1e-12.
double KlBound(double mean, double pulls, double level, double inside, double outside) {
  if (pulls <= 0) return outside;
  if (pulls * BernoulliKl(mean, outside) <= level) return outside;
  for (int i = 0; i < 50; ++i) {
    const double mid = 0.5 * (inside + outside);
    (pulls * BernoulliKl(mean, mid) <= level ? inside : outside) = mid;
  }
  return inside;
}

}  // namespace

double KlUpperBound(double mean, double pulls, double level) { return KlBound(mean, pulls, level, mean, 1); }
double KlLowerBound(double mean, double pulls, double level) { return KlBound(mean, pulls, level, mean, 0); }

}  // namespace pushgrasp
