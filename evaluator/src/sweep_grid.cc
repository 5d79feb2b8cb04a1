// A sweep's uncertainties (sweep_grid.h).
#include "pushgrasp/evaluator/sweep_grid.h"

#include <algorithm>
#include <numbers>

namespace pushgrasp {

std::vector<Uncertainty> SweepVariants(const Uncertainty& base, const SweepAxes& axes) {
  // An empty axis is one value that changes nothing.
  const std::vector<double> along = axes.along_axis_stds.empty() ? std::vector{base.along_axis_std} : axes.along_axis_stds;
  const std::size_t tolerances = std::max<std::size_t>(1, axes.shape_tolerances.size());
  const std::size_t frictions = std::max<std::size_t>(1, axes.friction_ranges.size());
  std::vector<Uncertainty> variants;
  for (double x : along)
    for (std::size_t t = 0; t < tolerances; ++t)
      for (std::size_t f = 0; f < frictions; ++f) {
        Uncertainty u = base;
        u.along_axis_std = x;
        if (!axes.shape_tolerances.empty()) (base.shape_bound > 0 ? u.shape_bound : u.shape_std) = axes.shape_tolerances[t];
        if (!axes.friction_ranges.empty()) {
          u.friction_uniform = true, u.friction_std = 0;
          u.friction_low = axes.friction_ranges[f].first, u.friction_high = axes.friction_ranges[f].second;
        }
        variants.push_back(u);
      }
  return variants;
}

std::vector<Uncertainty> SweepUncertainties(const std::vector<double>& positions,
                                            const std::vector<double>& orientations_deg,
                                            const std::vector<Uncertainty>& variants) {
  constexpr double kDegree = std::numbers::pi / 180;
  std::vector<Uncertainty> cells;
  for (double p : positions)
    for (double o : orientations_deg)
      for (Uncertainty u : variants) {
        u.position_std = p;
        u.orientation_std = o * kDegree;
        cells.push_back(u);
      }
  return cells;
}

}  // namespace pushgrasp
