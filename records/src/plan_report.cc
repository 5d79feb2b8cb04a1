// report.html of a plan (plan_report.h): the plan's numbers into drawing's PlanReportInput.
#include "pushgrasp/records/plan_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "pushgrasp/drawing/plan_report.h"
#include "pushgrasp/evaluator/push_grasp_runs.h"
#include "pushgrasp/records/grid_args.h"  // Printf
#include "pushgrasp/records/results_json.h"

namespace pushgrasp {
namespace {

ReportGrasp ToReportGrasp(const ValidatedGrasp& g, const PlanResult& r) {
  ReportGrasp report{g.candidate.id, g.candidate.ToGrasp(), g.validation.mean, g.validation.ci_low,
                     g.validation.ci_high, g.validation.samples, ""};
  if (std::find(r.tied.begin(), r.tied.end(), g.candidate.id) != r.tied.end() && r.tied.size() > 1) {
    char text[160];
    if (g.breaking.measured())
      std::snprintf(text, sizeof text, "tied; breaking scale %s, com offset %.3g d, epsilon q05 %.3f",
                    BreakingText(g.breaking).c_str(), g.validation.measure(Measure::kComOffsetDiameters).mean,
                    g.validation.measure(Measure::kEpsilon).q05);
    else
      std::snprintf(text, sizeof text, "tied; robustness %s, epsilon q05 %.3f",
                    QualityText(g.robustness.mean, g.robustness.samples).c_str(),
                    g.validation.measure(Measure::kEpsilon).q05);
    report.tie = text;
  }
  return report;
}

}  // namespace

std::string BreakingText(const BreakingScale& b) {
  char text[64];
  if (std::isinf(b.failing)) std::snprintf(text, sizeof text, "%.3g (never failed)", b.scale);
  else std::snprintf(text, sizeof text, "%.3g (fails at %.3g)", b.scale, b.failing);
  return text;
}

std::string PlanSettingsText(const Scenario& scenario, const PlanOptions& options, const std::string& command_line) {
  std::ostringstream out;
  out << "# " << command_line << "\n";
  out << "# the scenario " << scenario.path << " as it ran, every --set applied (plan.json's record.effective):\n"
      << EffectiveJson(scenario, options).dump(2) << "\n";
  out << "# effective: policy " << ToString(options.rank.policy) << ", budget " << options.rank.budget
      << ", refine " << (options.refine_enabled ? options.refine.algorithm : "off") << " (" << options.refine.max_evaluations
      << " evaluations of " << options.refine.samples << " samples), validation " << options.validation_samples
      << " samples, seed " << options.seed << "\n";
  return out.str();
}

std::string PlanReport(const Scenario& scenario, const PlanOptions& options, const PlanResult& r,
                       const std::vector<Candidate>& candidates, const std::string& command_line) {
  PlanReportInput input;
  input.title = scenario.path;
  input.units = scenario.units;
  input.part = scenario.part;
  input.gripper = scenario.gripper;
  input.uncertainty = scenario.uncertainty;
  input.seed = options.seed;
  input.best = ToReportGrasp(r.best, r);
  const QualityResult& v = r.best.validation;
  input.robot = {v.measure(Measure::kPushStroke),    v.measure(Measure::kFinalX),
                 v.measure(Measure::kFinalY),        v.measure(Measure::kFinalThetaDeg),
                 v.measure(Measure::kJawSeparation), v.measure(Measure::kComOffset),
                 scenario.part.diameter};
  if (v.lift_known) {
    input.robot.lift_quality = v.lift_quality;
    input.robot.lift_samples = v.samples;
  }
  const Scene scene(scenario.part, scenario.gripper, scenario.simulation);
  input.nominal = SimulatePushGraspRuns(scene, input.best.grasp, scenario.uncertainty, {}).front();
  PushGraspRunsRequest strip;
  strip.samples = 8;  // one row of columns
  strip.seed = options.seed;
  input.outcomes = SimulatePushGraspRuns(scene, input.best.grasp, scenario.uncertainty, strip);
  input.refined = r.best_is_refined;
  input.lift = r.best.validation.LiftReport();
  if (!r.decided_by.empty()) {
    input.choice = "tie-break among " + std::to_string(r.tied.size()) + " grasps tied on quality, decided by " +
                   r.decided_by;
    if (r.best.breaking.measured())
      input.choice += " (the largest multiple of the uncertainty at which a grasp's 95% lower bound still reaches " +
                      Printf("%g", options.target) + ": " + BreakingText(r.best.breaking) + " for " + r.best.candidate.id + ")";
  }
  for (const ValidatedGrasp& g : r.top)
    if (!(g.candidate == r.best.candidate)) input.runner_ups.push_back(ToReportGrasp(g, r));
  std::stable_sort(input.runner_ups.begin(), input.runner_ups.end(),
                   [](const ReportGrasp& a, const ReportGrasp& b) { return a.quality > b.quality; });
  for (const ArmSummary& a : r.ranking.ranking)
    input.ranked.push_back({candidates[a.arm].id, candidates[a.arm].ToGrasp(), a.mean});
  input.settings = PlanSettingsText(scenario, options, command_line);
  return PlanReportHtml(input);
}

}  // namespace pushgrasp
