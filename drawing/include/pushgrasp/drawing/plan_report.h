// The plan report: one self-contained HTML page (every picture a PNG in a data: URI, no outside
// resource) with the best grasp, its runner-ups, the grasp map, an outcome strip and the settings.
#pragma once

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "pushgrasp/drawing/scene_pictures.h"
#include "pushgrasp/evaluator/grasp_measures.h"
#include "pushgrasp/evaluator/part.h"
#include "pushgrasp/evaluator/scenario.h"
#include "pushgrasp/evaluator/push_grasp_runs.h"

namespace pushgrasp {

// A quality (or an interval's bound) estimated from `samples` pose errors, with the digits that count
// supports (one more digit per factor 10, at least two: 1999/2000 is 0.9995, 97/100 is 0.97) and more
// if needed so that only exactly 1 reads as 1.000… and only exactly 0 as 0.000…
std::string QualityText(double quality, std::int64_t samples);

// `value` or 0 if it is a rounding residue next to `scale` (|value| <= 1e-9·scale): a coordinate on
// an axis through the origin prints as 0, not -2.816e-15.
inline double ZeroIfNegligible(double value, double scale) { return std::abs(value) <= 1e-9 * scale ? 0 : value; }

// The grasp as the robot programmer needs it (plan.json's best.robot; docs/plan.md, "Executing the
// plan"), over the best grasp's successful validation samples.
struct ReportRobot {
  MeasureSummary push_stroke;                     // jaw 1's travel
  MeasureSummary final_x, final_y, final_turn_deg;  // the part's final pose in the gripper frame
  MeasureSummary jaw_separation;                  // at the end
  MeasureSummary com_offset;                      // the centroid's distance from the grip line
  double diameter = 1;                            // the part's, for the offset in diameters
  // The share of samples that also hold when lifted (docs/physics.md, "The lift"); NaN: not evaluated (the
  // scenario gives no mass properties).
  double lift_quality = NAN;
  std::int64_t lift_samples = 0;
};

// A grasp with its estimated quality.
struct ReportGrasp {
  std::string id;  // e.g. the candidate's id, or "refined"
  Grasp grasp;
  double quality = 0;                // estimated success probability
  double ci_low = 0, ci_high = 1;    // its 95% interval
  std::int64_t samples = 0;          // samples behind the estimate
  std::string tie;                   // empty, or how it fared in the tie-break, e.g. "tied; robustness 0.974"
};

struct PlanReportInput {
  std::string title;          // e.g. the scenario file
  std::string units = "mm";   // the length unit of every length here
  Part part;
  Gripper gripper;
  Uncertainty uncertainty;       // the pose uncertainty planned for
  std::uint64_t seed = 1;        // the outcome strip shows samples 0 … K−1 of this seed's evaluation stream
  ReportGrasp best;
  ReportRobot robot;             // the best grasp in robot terms
  std::string lift;  // the best grasp's line on the lift (QualityResult::LiftReport); empty: none
  // The best grasp's push-grasps (SimulatePushGraspRuns): at the nominal pose, and the outcome strip on
  // samples 0 … K−1 of `seed` (K >= 1, successes first).
  PushGraspRun nominal;
  std::vector<PushGraspRun> outcomes;
  bool refined = false;          // the best grasp came out of the refiner (not a candidate as generated)
  std::string choice;            // how the best was chosen, e.g. "tie-break among 5 grasps, decided by robustness"
  std::vector<ReportGrasp> runner_ups;  // by validated quality, highest first
  std::vector<MappedGrasp> ranked;      // every ranked candidate, value = its posterior mean
  std::string settings;          // shown verbatim, e.g. the YAML of the settings used
};

// The page (report.html's bytes); simulates nothing. Throws InputError if the outcome strip is empty.
std::string PlanReportHtml(const PlanReportInput& input);
// Writes `dir`/report.html (creating `dir`) and returns its path; simulates nothing. Throws InputError
// if the directory or the file cannot be written, or the outcome strip is empty.
std::filesystem::path WritePlanReport(const std::filesystem::path& dir, const PlanReportInput& input);

}  // namespace pushgrasp
