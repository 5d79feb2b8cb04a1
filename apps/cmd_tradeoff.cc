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
#include "pushgrasp/candidates/candidate_csv.h"
#include "pushgrasp/candidates/generator.h"
#include "pushgrasp/drawing/heatmap.h"
#include "pushgrasp/drawing/line_chart.h"
#include "pushgrasp/evaluator/error.h"
#include "pushgrasp/planner/tradeoff.h"
#include "quality_args.h"

namespace pushgrasp {
namespace {

namespace fs = std::filesystem;
constexpr double kDegree = std::numbers::pi / 180;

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

std::string Base64(const std::string& bytes) {
  static const char* kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::size_t n = std::min<std::size_t>(3, bytes.size() - i);
    std::uint32_t v = 0;
    for (std::size_t k = 0; k < 3; ++k) v = (v << 8) | (k < n ? static_cast<unsigned char>(bytes[i + k]) : 0);
    for (std::size_t k = 0; k < 4; ++k) out += k <= n ? kAlphabet[(v >> (18 - 6 * k)) & 63] : '=';
  }
  return out;
}

std::string PngImage(const fs::path& path, const std::string& alt) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream bytes;
  bytes << in.rdbuf();
  return "<p><img alt=\"" + alt + "\" style=\"max-width:100%\" src=\"data:image/png;base64," + Base64(bytes.str()) +
         "\"></p>\n";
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
                      sensors.retry_time_s, given_fixed.has_value(), axis};
  if (grid) setup.positions = positions, setup.orientations_deg = orientations;
  const bool throughput = !grid;
  if (!targets.empty()) RequireScalable("--target-axis", scenario, axis);

  fs::path out(args.out);
  if (WritesOutput()) PrepareOutputDirectory("--out", args.out);  // before the work, so that a bad --out fails at once

  const Scene scene(scenario.part, scenario.gripper, scenario.simulation);
  if (WritesOutput()) std::fputs(CollisionOutlineNote(scene, scenario.units).c_str(), stderr);
  ProgressLine progress("tradeoff", "levels");
  ExecutionContext with_progress = context;
  with_progress.progress = progress.Callback();
  const TradeoffResult result = pushgrasp::RunTradeoff(scene, levels, candidates, given_fixed, options, with_progress);
  progress.Finish();

  // The inverse queries: re-plan at scaled copies of the configured uncertainty.
  std::vector<TargetAnswer> inverses;
  for (double target : targets)
    inverses.push_back(PlanForTarget(scene, scenario.uncertainty, target, axis, candidates, options, context));
  if (!WritesOutput()) return kExitOk;

  const auto time_per_pick = [&](const LevelResult& l, const QualityResult& q) { return TimePerPick(setup, l, q); };

  OutputSet outputs(scenario.InputFiles({args.sensors, args.candidates}));  // replaced together
  // tradeoff.csv
  {
    std::ostream& csv = outputs.Open("--out", (out / "tradeoff.csv").string());
    csv << "level,name,position_std,orientation_std_deg,along_axis_std,best_id,best_center_x,best_center_y,"
           "best_angle_deg,best_opening,quality,ci_low,ci_high,successes,samples,chosen_from,fixed_id,"
           "fixed_quality,fixed_ci_low,fixed_ci_high,sensing_time_s,time_per_pick_s,fixed_time_per_pick_s\n";
    for (std::size_t k = 0; k < result.levels.size(); ++k) {
      const LevelResult& l = result.levels[k];
      const Uncertainty& u = l.level.uncertainty;
      const Candidate& b = l.best;
      csv << k << ',' << l.level.name << ',' << Number(u.position_std) << ',' << Number(u.orientation_std / kDegree)
          << ',' << Number(u.AlongAxisStd()) << ',' << b.id << ',' << Number(b.center.x()) << ','
          << Number(b.center.y()) << ',' << Number(b.angle_deg) << ',' << Number(b.opening) << ','
          << Number(l.quality.mean) << ',' << Number(l.quality.ci_low) << ',' << Number(l.quality.ci_high) << ','
          << l.quality.successes << ',' << l.quality.samples << ',' << l.chosen_from << ',' << result.fixed.id << ','
          << Number(l.fixed.mean) << ',' << Number(l.fixed.ci_low) << ',' << Number(l.fixed.ci_high) << ','
          << Number(l.level.sensing_time_s) << ','
          << (throughput ? Number(time_per_pick(l, l.quality)) : "") << ','
          << (throughput ? Number(time_per_pick(l, l.fixed)) : "") << '\n';
    }
  }

  // The sensors ranked by time per successful pick (ties: the given order).
  const std::vector<std::size_t> by_time = LevelsByTimePerPick(setup, result);

  // tradeoff.json
  nlohmann::ordered_json json = TradeoffJson(scenario, options, setup, result, inverses);
  AddCollisionOutline(scene, &json);
  json["record"] = Record(scenario, options.seed, scenario.simulation,
                          {{"--candidates", args.candidates}, {"--sensors", args.sensors}});
  outputs.Open("--out", (out / "tradeoff.json").string()) << json.dump(2) << "\n";

  // Pictures.
  const std::string units = scenario.units;
  const std::string settings = Printf("%zu candidates, ranking %lld pulls per level, %lld validation samples, seed %llu%s",
                                      candidates.size(), static_cast<long long>(budget),
                                      static_cast<long long>(options.validation_samples),
                                      static_cast<unsigned long long>(options.seed),
                                      scenario.uncertainty.isotropic ? ", isotropic position error" : "");
  const auto series = [&](const std::string& name, const std::vector<std::size_t>& ks, auto x, bool fixed) {
    LineSeries s;
    s.name = name;
    for (std::size_t k : ks) {
      const QualityResult& q = fixed ? result.levels[k].fixed : result.levels[k].quality;
      s.x.push_back(x(result.levels[k]));
      s.y.push_back(q.mean);
      s.low.push_back(q.ci_low);
      s.high.push_back(q.ci_high);
    }
    return s;
  };
  const auto position_of = [](const LevelResult& l) { return l.level.uncertainty.position_std; };
  const auto orientation_of = [](const LevelResult& l) { return l.level.uncertainty.orientation_std / kDegree; };
  LineChart frontier;
  frontier.title = scenario.part.name + ": quality per sensing accuracy, re-planned vs fixed grasp";
  frontier.subtitle = settings + "; bands: 95% intervals";
  const std::string fixed_name = "fixed grasp " + result.fixed.id;
  if (grid) {
    const std::size_t m = orientations.size();
    std::vector<std::size_t> row, column;
    for (std::size_t i = 0; i < positions.size(); ++i) row.push_back(i * m);
    for (std::size_t j = 0; j < m; ++j) column.push_back(j);
    ChartPanel a{Printf("orientation std %g deg", orientations[0]), "position std [" + units + "]", "quality", false, false, {}};
    a.series = {series("re-planned best", row, position_of, false), series(fixed_name, row, position_of, true)};
    ChartPanel b{Printf("position std %.4g %s", positions[0], units.c_str()), "orientation std [deg]", "quality", false, false, {}};
    b.series = {series("re-planned best", column, orientation_of, false), series(fixed_name, column, orientation_of, true)};
    frontier.panels = {a, b};
  } else {
    std::vector<std::size_t> ks(result.levels.size());
    for (std::size_t k = 0; k < ks.size(); ++k) ks[k] = k;
    std::stable_sort(ks.begin(), ks.end(), [&](std::size_t x, std::size_t y) {
      return position_of(result.levels[x]) < position_of(result.levels[y]);
    });
    ChartPanel a{"sensors, by position std", "position std [" + units + "]", "quality", false, false, {}};
    a.series = {series("re-planned best", ks, position_of, false), series(fixed_name, ks, position_of, true)};
    frontier.panels = {a};
  }
  std::vector<std::string> written = {"tradeoff.csv", "tradeoff.json"};
  std::map<std::string, std::string> staged;  // picture name → its temporary, read back by tradeoff.html
  const auto picture = [&](const std::string& name) {
    return staged[name] = outputs.Add("--out", (out / name).string());
  };
  for (const char* ext : {".svg", ".png"}) WriteLineChart(frontier, picture("tradeoff_frontier" + std::string(ext)));
  written.push_back("tradeoff_frontier.svg/.png");

  std::map<std::string, int> winner_index;  // grasp id → category, by first appearance
  if (grid) {
    Heatmap map;
    map.title = scenario.part.name + ": quality of the re-planned best grasp";
    map.subtitle = settings;
    map.x_label = Printf("position std across the closing axis [%s]  (second line: in part diameters, d = %.4g %s)",
                         units.c_str(), d, units.c_str());
    map.y_label = "orientation std [deg]";
    map.scale_label = "validated quality (success rate)";
    map.columns = static_cast<int>(positions.size());
    map.rows = static_cast<int>(orientations.size());
    for (double p : positions) map.x_ticks.push_back(Printf("%.3g\n%.3gd", p, p / d));
    for (double o : orientations) map.y_ticks.push_back(Printf("%.3g", o));
    for (const LevelResult& l : result.levels) map.values.push_back(l.quality.mean);
    map.annotate = map.columns <= 20 && map.rows <= 30;
    map.digits = DigitsFor(targets);
    map.contours = targets;
    for (const char* ext : {".svg", ".png"}) WriteHeatmap(map, picture("tradeoff_heatmap" + std::string(ext)));
    written.push_back("tradeoff_heatmap.svg/.png");

    Heatmap winners = map;
    winners.title = scenario.part.name + ": which grasp wins where";
    winners.scale_label = "";
    winners.contours.clear();
    for (const LevelResult& l : result.levels) {
      winner_index.emplace(l.best.id, static_cast<int>(winner_index.size()));
      winners.categories.push_back(winner_index.at(l.best.id));
      winners.labels.push_back(l.best.id);
    }
    for (const char* ext : {".svg", ".png"}) WriteHeatmap(winners, picture("tradeoff_winners" + std::string(ext)));
    written.push_back("tradeoff_winners.svg/.png");
  }

  // tradeoff.html: the pictures and the numbers, self-contained.
  {
    std::ostream& html = outputs.Open("--out", (out / "tradeoff.html").string());
    html << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>tradeoff " << scenario.path
         << "</title></head>\n<body style=\"font-family:sans-serif;max-width:1100px\">\n<h1>Sensing accuracy trade-off: "
         << scenario.part.name << "</h1>\n<p>" << scenario.path << "; " << settings << ". Fixed grasp " << result.fixed.id
         << " (" << (given_fixed ? "given by --grasp" : "the most accurate level's best") << ").</p>\n";
    for (const TargetAnswer& inv : inverses) {
      html << "<p><b>Target " << inv.target << "</b>: ";
      if (inv.at)
        html << Printf("reached up to scale %.4g of the configured uncertainty along %s (position std %.4g %s, "
                       "orientation std %.4g deg): grasp %s, quality %.4f [%.4f, %.4f].",
                       inv.answer.scale, args.target_axis.c_str(), inv.at->level.uncertainty.position_std, units.c_str(),
                       inv.at->level.uncertainty.orientation_std / kDegree, inv.at->best.id.c_str(), inv.at->quality.mean,
                       inv.at->quality.ci_low, inv.at->quality.ci_high);
      else
        html << "not reached at any scale searched.";
      html << "</p>\n";
    }
    html << "<h2>Frontier</h2>\n" << PngImage(staged.at("tradeoff_frontier.png"), "frontier");
    if (grid)
      html << "<h2>Best quality</h2>\n" << PngImage(staged.at("tradeoff_heatmap.png"), "heatmap")
           << "<h2>Which grasp wins where</h2>\n" << PngImage(staged.at("tradeoff_winners.png"), "winners");
    html << "<h2>Levels</h2>\n<table border=\"1\" cellpadding=\"3\" style=\"border-collapse:collapse\">\n<tr><th>level"
            "</th><th>position std</th><th>orientation std [deg]</th><th>best</th><th>quality [95%]</th><th>fixed "
         << result.fixed.id << "</th>" << (throughput ? "<th>time per pick [s]</th>" : "") << "</tr>\n";
    for (std::size_t k : by_time) {
      const LevelResult& l = result.levels[k];
      html << "<tr><td>" << l.level.name << "</td><td>" << Printf("%.4g", l.level.uncertainty.position_std) << "</td><td>"
           << Printf("%.4g", l.level.uncertainty.orientation_std / kDegree) << "</td><td>" << l.best.id << "</td><td>"
           << Printf("%.4f [%.4f, %.4f]", l.quality.mean, l.quality.ci_low, l.quality.ci_high) << "</td><td>"
           << Printf("%.4f [%.4f, %.4f]", l.fixed.mean, l.fixed.ci_low, l.fixed.ci_high) << "</td>"
           << (throughput ? "<td>" + Printf("%.4g", time_per_pick(l, l.quality)) + "</td>" : "") << "</tr>\n";
    }
    html << "</table>\n</body></html>\n";
    written.push_back("tradeoff.html");
  }

  outputs.Commit();

  // The summary.
  std::printf("tradeoff %s: %zu levels (%s), %zu candidates, fixed grasp %s\n", scenario.path.c_str(),
              result.levels.size(), grid ? "grid" : args.sensors.c_str(), candidates.size(), result.fixed.id.c_str());
  std::printf("%-16s %10s %8s %-7s %24s %24s%s\n", "level", "pos_std", "ori_deg", "best", "quality [95%]",
              "fixed [95%]", throughput ? "  time/pick s" : "");
  for (std::size_t k : by_time) {
    const LevelResult& l = result.levels[k];
    std::printf("%-16s %10.4g %8.4g %-7s %8.4f [%.4f, %.4f] %8.4f [%.4f, %.4f]", l.level.name.c_str(),
                l.level.uncertainty.position_std, l.level.uncertainty.orientation_std / kDegree, l.best.id.c_str(),
                l.quality.mean, l.quality.ci_low, l.quality.ci_high, l.fixed.mean, l.fixed.ci_low, l.fixed.ci_high);
    if (throughput) std::printf("  %11.4g", time_per_pick(l, l.quality));
    std::printf("\n");
  }
  for (const TargetAnswer& inv : inverses) {
    if (!inv.at) {
      std::printf("target %g: not reached at any scale down to %g of the configured uncertainty (%d plans)\n",
                  inv.target, ScaleQuery{}.smallest, inv.answer.evaluations);
      continue;
    }
    const Uncertainty& u = inv.at->level.uncertainty;
    const Candidate& b = inv.at->best;
    std::printf("target %g: largest scale %.4g along %s (fails at %s): position std %.4g %s, orientation std %.4g deg, "
                "along-axis std %.4g %s; grasp %s center (%.6g, %.6g) angle %.6g deg opening %.6g, quality %.4f "
                "[%.4f, %.4f] (%d plans, %.1f s)\n",
                inv.target, inv.answer.scale, args.target_axis.c_str(),
                std::isinf(inv.answer.failing) ? "no scale searched" : Printf("%.4g", inv.answer.failing).c_str(),
                u.position_std, units.c_str(), u.orientation_std / kDegree, u.AlongAxisStd(), units.c_str(),
                b.id.c_str(), b.center.x(), b.center.y(), b.angle_deg, b.opening, inv.at->quality.mean,
                inv.at->quality.ci_low, inv.at->quality.ci_high, inv.answer.evaluations, inv.seconds);
  }
  std::printf("time  %.2f s for the levels, %lld samples\n", result.seconds, static_cast<long long>(result.samples));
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
                      "orientation_std_deg, along_axis_std, sensing_time_s; pick_time_s, retry_time_s")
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
  command->add_option("--budget", args->budget, "ranking pulls per level, >= 1 (default: 1000)")->type_name("N");
  command->add_option("--validation-samples", args->validation_samples,
                      "fresh pose errors per validated grasp per level, >= 100 (default: 1000)")
      ->type_name("N");
  command->add_option("--seed", args->seed, "seed of every stream (default: evaluation.seed)")->type_name("S");
  command->add_option("--threads", args->threads, "worker threads, >= 1 (default: every core)")->type_name("T");
  command->callback([args, action] { *action = [args] { return RunTradeoff(*args); }; });
}

}  // namespace pushgrasp
