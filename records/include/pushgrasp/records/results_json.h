// The JSON the commands print (`--json`, plan.json, tradeoff.json): one function per result, shared by
// the CLI and the Python module so that both give the same keys and values; for tradeoff also the
// levels, the fixed grasp and the times per pick that its JSON states.
#pragma once

#include <nlohmann/json.hpp>

#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "pushgrasp/scenario/config.h"
#include "pushgrasp/candidates/candidate.h"
#include "pushgrasp/candidates/generator.h"
#include "pushgrasp/evaluator/quality.h"
#include "pushgrasp/evaluator/simulator.h"
#include "pushgrasp/planner/bandit.h"
#include "pushgrasp/planner/plan.h"
#include "pushgrasp/planner/tradeoff.h"

namespace pushgrasp {

// The graded measures of a quality result, the same in `evaluate`, `rank` and `plan`.
nlohmann::ordered_json MeasuresJson(const QualityResult& result);

// With simulation.collision_tolerance > 0, every command's JSON says what the jaws touched: adds
// `collision_outline` (tolerance [diameters], vertices of the simplified and of the real outline,
// convex pieces, the largest distance between them [part units]); without it adds nothing.
void AddCollisionOutline(const Scene& scene, nlohmann::ordered_json* json);
// ... and the commands say so on stderr, once (empty text when off).
std::string CollisionOutlineNote(const Scene& scene, const std::string& units);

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

// `rank --json`: the ranking, and the choice the tie rule made from it (ChooseFromRanking with `tie`),
// both run with `simulation`.
nlohmann::ordered_json RankJson(const RankSummary& summary, const PlannerOptions& options,
                                const std::vector<Candidate>& candidates, const RankChoice& choice,
                                const PlanOptions& tie, const SimulationOptions& simulation);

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

// The complete effective scenario: every declared key's value after the file and its overrides, in
// the file's own key names and units, the part as its vertices and holes (also a drawing's), plus the
// derived keys (part.outline, part.centroid, ..., seed) that ScenarioFromRecord ignores. Read back by
// ScenarioFromRecord it gives the same Scenario.
nlohmann::ordered_json EffectiveJson(const Scenario& scenario);
// plan.json's `effective`: the above with the plan's own options (after --budget, --seed, ...).
nlohmann::ordered_json EffectiveJson(const Scenario& scenario, const PlanOptions& options);

// plan.json: `candidates` is how many were planned over, `source` where they came from.
nlohmann::ordered_json PlanJson(const Scenario& scenario, const PlanOptions& options, const PlanResult& result,
                                int candidates, const std::string& source, const std::string& command_line,
                                const std::string& version);

// `tradeoff`'s cap on the ranking pulls per level unless asked otherwise: each level ranks until the
// (epsilon, delta) certificate holds, at most this many pulls (benchmarked: bench/RESULTS.md).
inline constexpr std::int64_t kTradeoffBudget = 2000;

// How a tradeoff was asked: what tradeoff.json states beside the result.
struct TradeoffSetup {
  int candidates = 0;                // how many were planned over
  std::string candidates_from;       // the CSV file, or "the config's candidates settings"
  std::string sensors;               // the sensors file; empty: the levels are the grid below
  std::vector<double> positions, orientations_deg;  // the grid's axes, position-major
  double pick_time_s = 0, retry_time_s = 0;         // the sensors file's, for the time per pick
  bool fixed_given = false;          // the fixed grasp was asked for (--grasp), not the most accurate level's best
  ScaleAxis target_axis = ScaleAxis::kRay;  // of the inverse queries
  double epsilon = 0, delta = 0;     // the ranking's certificate (planner.epsilon, planner.delta)
  std::int64_t cap = 0;              // the ranking's most pulls per level
  bool Grid() const { return sensors.empty(); }
};
// The levels of a grid, position-major (level k = positions[k / m], orientations[k % m]), named
// "p<position>_o<orientation>"; or of a sensors file, in its order. The other stds as in `base`.
std::vector<AccuracyLevel> GridLevels(const Uncertainty& base, const std::vector<double>& positions,
                                      const std::vector<double>& orientations_deg);
std::vector<AccuracyLevel> SensorLevels(const Uncertainty& base, const SensorsFile& sensors);
// The fixed grasp asked for as `given`: "config" (the scenario's grasp) or a candidate's id; an
// InputError names `field` otherwise.
Candidate FixedGrasp(const std::string& field, const std::string& given, const Scenario& scenario,
                     const std::vector<Candidate>& candidates);
// Throws an InputError naming `field` if scaling the scenario's uncertainty along `axis` changes
// nothing (every std along it is 0), so that an inverse query would have nothing to scale.
void RequireScalable(const std::string& field, const Scenario& scenario, ScaleAxis axis);
// A level's expected time per successful pick at quality q.quality (sensors only).
double TimePerPick(const TradeoffSetup& setup, const LevelResult& level, const QualityResult& q);
// The level indices by the re-planned best's time per pick (sensors; ties: the given order), else in order.
std::vector<std::size_t> LevelsByTimePerPick(const TradeoffSetup& setup, const TradeoffResult& result);
// tradeoff.json: the setup, `levels` in the order given, `targets` the inverse queries.
nlohmann::ordered_json TradeoffJson(const Scenario& scenario, const TradeoffOptions& options,
                                    const TradeoffSetup& setup, const TradeoffResult& result);
// tradeoff.csv: one row per level in the order given.
void WriteTradeoffCsv(std::ostream& csv, const TradeoffSetup& setup, const TradeoffResult& result);
// The terminal's summary: the table (sensors by time per pick), the inverse queries, the ranking's
// certificates, the cross-validation and the time.
std::string TradeoffSummary(const Scenario& scenario, const TradeoffSetup& setup, const TradeoffResult& result);

}  // namespace pushgrasp
