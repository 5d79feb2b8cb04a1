// The tradeoff report's numbers (tradeoff_report_input.h), moved here from the CLI so that the
// workbench draws the same frontier and states the same recommendation.
#include "pushgrasp/records/tradeoff_report_input.h"

#include <limits>
#include <numbers>
#include <string>

#include "pushgrasp/records/grid_args.h"  // Printf, DigitsFor

namespace pushgrasp {

TradeoffReportInput TradeoffReportOf(const Scenario& scenario, const TradeoffOptions& options,
                                     const TradeoffSetup& setup, const TradeoffResult& result,
                                     const std::vector<double>& targets) {
  constexpr double kDegree = std::numbers::pi / 180;
  TradeoffReportInput in;
  in.title = scenario.path;
  in.part_name = scenario.part.name;
  in.units = scenario.units;
  in.diameter = scenario.part.diameter;
  in.settings = Printf("%d candidates, ranking until certified within %g (delta %g), at most %lld pulls per level, %lld "
                       "validation samples, seed %llu%s",
                       setup.candidates, options.rank.epsilon, options.rank.delta, static_cast<long long>(setup.cap),
                       static_cast<long long>(options.validation_samples), static_cast<unsigned long long>(options.seed),
                       scenario.uncertainty.isotropic ? ", isotropic position error" : "");
  if (!result.levels.empty() && result.levels.front().quality.success == Success::kLift)
    in.settings += "; every quality is the lift's: held when lifted";
  in.fixed_id = result.fixed.id;
  in.fixed_from = setup.fixed_given ? "given by --grasp" : "the most accurate level's best";
  in.positions = setup.positions;
  in.orientations_deg = setup.orientations_deg;
  in.table_order = LevelsByTimePerPick(setup, result);
  in.contours = targets;
  in.digits = DigitsFor(targets);
  // Every quality in the report is the success the study maximises (with mass properties, held in the
  // lift), the one its time per pick counts.
  for (const LevelResult& l : result.levels) {
    const Uncertainty& u = l.level.uncertainty;
    const Interval best = l.quality.chosen_interval(), fixed = l.fixed.chosen_interval();
    in.levels.push_back({l.level.name, u.position_std, u.orientation_std / kDegree, u.AlongAxisStd(), l.best.id,
                         l.found_at, l.quality.chosen_rate(), best.low, best.high, l.fixed.chosen_rate(), fixed.low,
                         fixed.high,
                         setup.Grid() ? std::numeric_limits<double>::quiet_NaN() : TimePerPick(setup, l, l.quality)});
  }
  for (const TargetAnswer& inv : result.targets)
    in.targets.push_back(
        inv.at ? Printf("Target %g: reached up to scale %.4g of the configured uncertainty along %s (position std %.4g "
                        "%s, orientation std %.4g deg): grasp %s, quality %.4f [%.4f, %.4f].",
                        inv.target, inv.answer.scale, std::string(ToString(setup.target_axis)).c_str(),
                        inv.at->level.uncertainty.position_std, scenario.units.c_str(),
                        inv.at->level.uncertainty.orientation_std / kDegree, inv.at->best.id.c_str(),
                        inv.at->quality.chosen_rate(), inv.at->quality.chosen_interval().low,
                        inv.at->quality.chosen_interval().high)
               : Printf("Target %g: not reached at any scale searched.", inv.target));
  return in;
}

}  // namespace pushgrasp
