// The statistics the policies share: Beta-Bernoulli posteriors, their quantiles and counter-based
// draws, and KL confidence bounds for Bernoulli means (the certified stop).
#pragma once

#include <cstdint>

namespace pushgrasp {

// Beta(1 + successes, 1 + failures): the posterior of a success probability under a uniform prior.
struct BetaPosterior {
  double alpha = 1, beta = 1;

  static BetaPosterior From(double successes, double pulls) { return {1 + successes, 1 + pulls - successes}; }
  double Mean() const { return alpha / (alpha + beta); }
  double Quantile(double p) const;  // the p-quantile, p in [0, 1]
};

// A Beta(alpha, beta) draw (alpha, beta >= 1) from counter-based uniforms keyed by (seed, stream,
// index) and dimensions from `dimension` on (up to dimension + 2000): the same key, the same draw.
double DrawBeta(double alpha, double beta, std::uint64_t seed, std::uint64_t stream, std::uint64_t index,
                std::uint64_t dimension);
// A bound no DrawBeta(alpha, beta, ...) exceeds, whatever its key: an arm whose bound is below the best
// draw so far cannot win an argmax of draws, and need not be drawn.
double BetaDrawUpperBound(double alpha, double beta);

// kl(p, q) = p log(p/q) + (1-p) log((1-p)/(1-q)), the Bernoulli Kullback–Leibler divergence.
double BernoulliKl(double p, double q);
// The largest (smallest) q with pulls · kl(mean, q) <= level: the Chernoff confidence bounds of a
// Bernoulli mean, tighter than Hoeffding's near 0 and 1. [0, 1] for no pulls.
double KlUpperBound(double mean, double pulls, double level);
double KlLowerBound(double mean, double pulls, double level);

}  // namespace pushgrasp
