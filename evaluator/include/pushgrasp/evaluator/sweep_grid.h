// The uncertainties of a sweep (the paper's Fig. 2 and its axes beyond the pose): the grid that
// EvaluateQualityGrid evaluates, in the order sweep.csv lists it.
#pragma once

#include <utility>
#include <vector>

#include "pushgrasp/evaluator/scenario.h"

namespace pushgrasp {

// The axes beyond the pose a sweep varies (docs/uncertainty.md); an empty axis keeps the base's value.
struct SweepAxes {
  std::vector<double> along_axis_stds;                   // [length]
  std::vector<double> shape_tolerances;                  // [length]: a per-vertex std, or a bound
  std::vector<std::pair<double, double>> friction_ranges;  // μ uniform in [low, high]
};

// Every combination of the axes as a variant of `base`, the along-axis std slowest and the friction
// range fastest. A shape tolerance sets base's shape std, or its bound if base gives a bound; a
// friction range makes μ uniform in it (and drops a friction std).
std::vector<Uncertainty> SweepVariants(const Uncertainty& base, const SweepAxes& axes);

// The grid's cells, position-major and variants fastest: cell k has position std
// positions[k / (m·a)], orientation std orientations_deg[(k / a) % m] and the rest of variants[k % a]
// (m orientations, a variants).
std::vector<Uncertainty> SweepUncertainties(const std::vector<double>& positions,
                                            const std::vector<double>& orientations_deg,
                                            const std::vector<Uncertainty>& variants);

}  // namespace pushgrasp
