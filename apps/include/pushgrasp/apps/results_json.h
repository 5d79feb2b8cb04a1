// The JSON the commands print (`--json`, plan.json): one function per result, shared by the CLI and
// the Python module so that both give the same keys and values.
#pragma once

#include <nlohmann/json.hpp>

#include <string>
#include <utility>
#include <vector>

#include "pushgrasp/io/config.h"
#include "pushgrasp/candidates/candidate.h"
#include "pushgrasp/candidates/generator.h"
#include "pushgrasp/evaluator/quality.h"
#include "pushgrasp/evaluator/simulator.h"
#include "pushgrasp/planner/bandit.h"
#include "pushgrasp/planner/plan.h"

namespace pushgrasp {

// The graded measures of a quality result, the same in `evaluate`, `rank` and `plan`.
nlohmann::ordered_json MeasuresJson(const QualityResult& result);

// `simulate --json`.
nlohmann::ordered_json SimulationJson(const SimulationResult& result);

// `evaluate --json` (without `robustness`, see RobustnessJson).
nlohmann::ordered_json EvaluationJson(const QualityResult& result, const QualityOptions& options,
                                      const SimulationOptions& simulation, const Uncertainty& uncertainty);
// `evaluate --robustness-factor`'s `robustness` object.
nlohmann::ordered_json RobustnessJson(double factor, const QualityResult& robust);

// `candidates --json`.
nlohmann::ordered_json CandidatesJson(const Scenario& scenario, const CandidateOptions& options,
                                      const CandidateSet& set);

// `rank --json`: the ranking, and the choice the tie rule made from it (ChooseFromRanking with `tie`).
nlohmann::ordered_json RankJson(const RankSummary& summary, const PlannerOptions& options,
                                const std::vector<Candidate>& candidates, const RankChoice& choice,
                                const PlanOptions& tie);

// One cell of a sweep: its stds, its quality and its whole uncertainty (for the axes beyond the pose).
struct SweepCell {
  double position_std = 0, orientation_std_deg = 0, along_axis_std = 0;
  QualityResult result;
  Uncertainty uncertainty;
};
// The axes beyond the pose a sweep lists (given as flags or set in the config; docs/uncertainty.md).
struct SweepBeyondPose {
  bool shape = false, friction = false;
  std::vector<double> shape_tolerances;
  std::vector<std::pair<double, double>> friction_ranges;
};
// The shape tolerance an uncertainty states: its per-vertex std, or its bound.
double ShapeTolerance(const Uncertainty& u);
// sweep.json: the grid's axes, `cells` in the order of sweep.csv, the targets asked for.
nlohmann::ordered_json SweepJson(const Scenario& scenario, const QualityOptions& options,
                                 const SimulationOptions& simulation, const std::vector<double>& positions,
                                 const std::vector<double>& orientations_deg, const std::vector<double>& along,
                                 const std::vector<double>& targets, const std::vector<SweepCell>& cells,
                                 const QualityGridResult& grid, const SweepBeyondPose& beyond = {});

// The scenario as a plan ran it: every setting after the file and its overrides (plan.json's `effective`).
nlohmann::ordered_json EffectiveJson(const Scenario& scenario, const PlanOptions& options);

// plan.json: `candidates` is how many were planned over, `source` where they came from.
nlohmann::ordered_json PlanJson(const Scenario& scenario, const PlanOptions& options, const PlanResult& result,
                                int candidates, const std::string& source, const std::string& command_line,
                                const std::string& version);

}  // namespace pushgrasp
