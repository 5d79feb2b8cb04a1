// `pushgrasp tradeoff`: how accurate must sensing be? The best grasp re-planned at every accuracy level
// (a grid or named sensors), the fixed grasp beside it, the largest uncertainty that still reaches a
// target quality, and the time per successful pick of each sensor (planner/tradeoff.h,
// docs/tradeoff.md). Writes tradeoff.csv, tradeoff.json, the pictures and tradeoff.html.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <memory>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "cli.h"
#include "pushgrasp/records/grid_args.h"
#include "output_files.h"
#include "pushgrasp/records/results_json.h"
#include "pushgrasp/records/tradeoff_report_input.h"
#include "pushgrasp/candidates/candidate_csv.h"
#include "pushgrasp/candidates/generator.h"
#include "pushgrasp/drawing/heatmap.h"
#include "pushgrasp/drawing/line_chart.h"
#include "pushgrasp/drawing/tradeoff_report.h"
#include "pushgrasp/evaluator/error.h"
#include "pushgrasp/planner/tradeoff.h"
#include "quality_args.h"

namespace pushgrasp {
namespace {

namespace fs = std::filesystem;

struct TradeoffArgs {
  ScenarioArgs scenario;
  std::string out, positions, orientations, sensors, targets, target_axis = "ray", grasp, candidates;
  std::string budget, validation_samples, seed, threads;  // empty: the defaults
  bool refine = false;
  const CLI::App* command = nullptr;
  bool Given(const std::string& flag) const { return command != nullptr && command->count(flag) > 0; }
};

ScaleAxis ParseAxis(const std::string& text) {
  if (const auto axis = ScaleAxisFromString(text)) return *axis;
  throw InputError("--target-axis " + text + ": must be ray, position or orientation");
}

std::vector<Candidate> LoadCandidates(const TradeoffArgs& args, const Scenario& scenario, std::string* source) {
  if (!args.candidates.empty()) {
    std::vector<Candidate> candidates = ReadCandidatesCsv(args.candidates, scenario.gripper.max_opening);
    if (candidates.empty()) throw InputError("--candidates " + args.candidates + ": no candidates in the file");
    *source = args.candidates;
    return candidates;
  }
  const CandidateSet set = GenerateCandidates(scenario.part, scenario.gripper, scenario.candidates);
  if (set.candidates.empty())
    throw InputError(scenario.path + ": no feasible candidate grasp: all " + std::to_string(set.generated) +
                     " proposed were filtered; check gripper.max_opening and the candidates section");
  *source = "the config's candidates settings";
  return set.candidates;
}

int RunTradeoff(const TradeoffArgs& args) {
  // The flags that need no scenario first, so that a bad flag is reported before any file is read.
  const std::vector<double> targets = args.Given("--target") ? ParseTargets(args.targets) : std::vector<double>{};
  const ScaleAxis axis = ParseAxis(args.target_axis);
  if (args.Given("--sensors") && (args.Given("--positions") || args.Given("--orientations-deg")))
    throw InputError("--sensors: give either a sensors file or a grid (--positions, --orientations-deg), not both");
  const std::vector<double> given_positions =
      args.Given("--positions") ? ParseGrid("--positions", args.positions) : std::vector<double>{};
  const std::vector<double> orientations =
      args.Given("--orientations-deg") ? ParseGrid("--orientations-deg", args.orientations)
                                       : Linspace(kPaperOrientationLow, kPaperOrientationHigh, kPaperSteps);
  TradeoffOptions options;
  options.refine_enabled = args.refine;
  const std::int64_t budget =
      args.Given("--budget") ? ParseIntegerFlag<std::int64_t>("--budget", args.budget, 1) : kTradeoffBudget;
  if (args.Given("--validation-samples"))
    options.validation_samples = ParseIntegerFlag<std::int64_t>("--validation-samples", args.validation_samples, 100);
  const ExecutionContext context{.threads = ThreadsFlag(args)};

  const Scenario scenario = args.scenario.Load();
  if (args.Given("--grasp") && args.grasp == "config" && !scenario.grasp_given)
    throw InputError("--grasp config: " + scenario.path + " has no grasp section to fix; add one (grasp: {} grasps " +
                     "across the centroid) or give a candidate id");
  const SensorsFile sensors = args.Given("--sensors") ? LoadSensors(args.sensors) : SensorsFile{};
  const double d = scenario.part.diameter;
  const std::vector<double> positions =
      args.Given("--positions") ? given_positions : Linspace(kPaperPositionLow * d, kPaperPositionHigh * d, kPaperSteps);
  options.rank = scenario.planner;
  options.rank.budget = budget;
  options.refine = scenario.refine;
  options.seed = args.Given("--seed") ? ParseIntegerFlag<std::uint64_t>("--seed", args.seed, 0) : scenario.evaluation.seed;
  std::string source;
  const std::vector<Candidate> candidates = LoadCandidates(args, scenario, &source);
  if (const FieldError error = options.Validate(static_cast<int>(candidates.size())).In("plan")) {
    if (error.key() == "planner.budget") throw InputError("--budget " + std::to_string(budget) + ": " + error.message());
    throw InputError(error.key(), scenario.Where(error.key()) + ": " + error.message());
  }
  const std::optional<Candidate> given_fixed =
      args.Given("--grasp") ? std::optional(FixedGrasp("--grasp", args.grasp, scenario, candidates)) : std::nullopt;

  const bool grid = !args.Given("--sensors");
  const std::vector<AccuracyLevel> levels =
      grid ? GridLevels(scenario.uncertainty, positions, orientations) : SensorLevels(scenario.uncertainty, sensors);
  TradeoffSetup setup{static_cast<int>(candidates.size()), source, args.sensors, {}, {}, sensors.pick_time_s,
                      sensors.retry_time_s, given_fixed.has_value(), axis, options.rank.epsilon, options.rank.delta,
                      budget};
  if (grid) setup.positions = positions, setup.orientations_deg = orientations;
  if (!targets.empty()) RequireScalable("--target-axis", scenario, axis);

  fs::path out(args.out);
  if (WritesOutput()) PrepareOutputDirectory("--out", args.out);  // before the work, so that a bad --out fails at once

  const Scene scene(scenario.part, scenario.gripper, scenario.simulation);
  if (WritesOutput()) std::fputs(CollisionOutlineNote(scene, scenario.units).c_str(), stderr);
  ProgressLine progress("tradeoff", "levels");
  ExecutionContext with_progress = context;
  with_progress.progress = progress.Callback();
  const TradeoffResult result = pushgrasp::RunTradeoff(scene, levels, candidates, given_fixed, options, with_progress,
                                                       TargetQueries{targets, axis, scenario.uncertainty});
  progress.Finish();
  if (!WritesOutput()) return kExitOk;

  OutputSet outputs(scenario.InputFiles({args.sensors, args.candidates}));  // replaced together
  WriteTradeoffCsv(outputs.Open("--out", (out / "tradeoff.csv").string()), setup, result);
  nlohmann::ordered_json json = TradeoffJson(scenario, options, setup, result);
  AddCollisionOutline(scene, &json);
  Scenario as_run = scenario;  // the record's scenario is the one that ran: the flags folded in
  if (args.Given("--budget")) as_run.planner.budget = budget;
  as_run.evaluation.seed = options.seed;
  json["record"] = Record(as_run, options.seed, scenario.simulation,
                          {{"--candidates", args.candidates}, {"--sensors", args.sensors}});
  outputs.Open("--out", (out / "tradeoff.json").string()) << json.dump(2) << "\n";

  const TradeoffReportInput report = TradeoffReportOf(scenario, options, setup, result, targets);
  std::vector<std::string> written = {"tradeoff.csv", "tradeoff.json"};
  std::map<std::string, std::string> pngs;  // picture → its temporary, read back by tradeoff.html
  const auto picture = [&](const std::string& name, const std::string& ext) {
    const std::string path = outputs.Add("--out", (out / ("tradeoff_" + name + ext)).string());
    if (ext == ".png") pngs[name] = path;
    return path;
  };
  for (const char* ext : {".svg", ".png"}) WriteLineChart(TradeoffFrontier(report), picture("frontier", ext));
  written.push_back("tradeoff_frontier.svg/.png");
  if (grid) {
    for (const char* ext : {".svg", ".png"}) WriteHeatmap(TradeoffQualityMap(report), picture("heatmap", ext));
    for (const char* ext : {".svg", ".png"}) WriteHeatmap(TradeoffWinnerMap(report), picture("winners", ext));
    written.push_back("tradeoff_heatmap.svg/.png");
    written.push_back("tradeoff_winners.svg/.png");
  }
  WriteTradeoffReport(outputs.Open("--out", (out / "tradeoff.html").string()), report, pngs);
  written.push_back("tradeoff.html");
  outputs.Commit();

  std::fputs(TradeoffSummary(scenario, setup, result).c_str(), stdout);
  std::printf("wrote %s:", out.string().c_str());
  for (const std::string& w : written) std::printf(" %s", w.c_str());
  std::printf("\n");
  return kExitOk;
}

}  // namespace

void AddTradeoffCommand(CLI::App& app, Action* action) {
  auto args = std::make_shared<TradeoffArgs>();
  CLI::App* command = app.add_subcommand(
      "tradeoff", "how accurate must sensing be: the best grasp re-planned per accuracy level, the fixed grasp, "
                  "the inverse query and the time per pick");
  args->command = command;
  AddScenarioArgs(command, &args->scenario, GraspSection::kOptional);  // it finds the grasp
  command->add_option("--out", args->out, "directory for tradeoff.csv, tradeoff.json, the pictures and tradeoff.html")
      ->type_name("DIR")
      ->required();
  command->add_option("--positions", args->positions,
                      "grid: position stds in the config's unit, a list or a:b:n (default: 10 from 0.055 d to 1.11 d)")
      ->type_name("LIST|a:b:n");
  command->add_option("--orientations-deg", args->orientations, "grid: orientation stds in degrees (default: 5:60:10)")
      ->type_name("LIST|a:b:n");
  command->add_option("--sensors", args->sensors,
                      "named sensing options instead of a grid (docs/tradeoff.md): name, position_std, "
                      "orientation_std_deg, along_axis_std (each required), sensing_time_s; pick_time_s, retry_time_s")
      ->type_name("FILE.yaml");
  command->add_option("--target", args->targets,
                      "inverse query: the largest scale of the configured uncertainty at which the best grasp's "
                      "validated lower bound reaches each target, in (0, 1); also the heatmap's contours")
      ->type_name("Q[,Q...]");
  command->add_option("--target-axis", args->target_axis,
                      "what the inverse query scales: ray (every std, the configured ratio; default), position or "
                      "orientation")
      ->type_name("AXIS");
  command->add_option("--grasp", args->grasp,
                      "the fixed grasp evaluated at every level: a candidate id, or config (the scenario's grasp); "
                      "default: the best grasp of the most accurate level")
      ->type_name("ID|config");
  command->add_option("--candidates", args->candidates, "plan over the candidates of this CSV file instead of generating them")
      ->type_name("FILE.csv");
  command->add_flag("--refine", args->refine, "run the NLopt refinement at every level (slower)");
  command->add_option("--budget", args->budget,
                      "the most ranking pulls per level, >= 1; each level ranks until certified within "
                      "planner.epsilon (default: 2000)")
      ->type_name("N");
  command->add_option("--validation-samples", args->validation_samples,
                      "fresh pose errors per validated grasp per level, >= 100 (default: 1000)")
      ->type_name("N");
  command->add_option("--seed", args->seed, "seed of every stream (default: evaluation.seed)")->type_name("S");
  command->add_option("--threads", args->threads, "worker threads, >= 1 (default: every core)")->type_name("T");
  command->callback([args, action] { *action = [args] { return RunTradeoff(*args); }; });
}

}  // namespace pushgrasp
