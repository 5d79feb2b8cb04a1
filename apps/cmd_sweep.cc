// `pushgrasp sweep`: the grasp's quality over a grid of position × orientation uncertainties (the
// paper's Fig. 2) as one parallel job; writes sweep.csv, sweep.json and a heatmap (SVG and PNG).
#include <nlohmann/json.hpp>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <numbers>
#include <string>
#include <system_error>
#include <vector>

#include "cli.h"
#include "pushgrasp/records/grid_args.h"
#include "output_files.h"
#include "pushgrasp/records/results_json.h"
#include "pushgrasp/drawing/heatmap.h"
#include "pushgrasp/evaluator/error.h"
#include "pushgrasp/evaluator/quality.h"
#include "quality_args.h"

namespace pushgrasp {
namespace {

namespace fs = std::filesystem;
constexpr double kDegree = std::numbers::pi / 180;

constexpr std::int64_t kPaperSamples = 100;  // samples per cell, the paper's

struct SweepArgs {
  ScenarioArgs scenario;
  QualityArgs quality;
  std::string out, positions, orientations, along, range, targets;
  std::string tolerances, friction_ranges;  // axes beyond the pose (docs/uncertainty.md)
  bool positions_given = false, orientations_given = false;  // an empty value is an error, not the default
};

// "lo:hi", 0 <= lo < hi <= 1: the colour scale's range.
std::pair<double, double> ParseRange(const std::string& text) {
  const std::vector<std::string> parts = Split(text, ':');
  const auto number = [](const std::string& piece) {  // NaN unless the whole piece is a number
    double value = std::numeric_limits<double>::quiet_NaN();
    const char* end = piece.data() + piece.size();
    if (const auto [stop, error] = std::from_chars(piece.data(), end, value); error != std::errc() || stop != end)
      return std::numeric_limits<double>::quiet_NaN();
    return value;
  };
  const double lo = parts.size() == 2 ? number(parts[0]) : -1, hi = parts.size() == 2 ? number(parts[1]) : -1;
  if (!(lo >= 0 && lo < hi && hi <= 1))
    throw InputError("--range '" + text + "': expected lo:hi with 0 <= lo < hi <= 1, e.g. 0.9:1");
  return {lo, hi};
}

// "lo:hi,lo:hi...": friction ranges, each 0 <= lo <= hi.
std::vector<std::pair<double, double>> ParseFrictionRanges(const std::string& text) {
  std::vector<std::pair<double, double>> ranges;
  for (const std::string& piece : Split(text, ',')) {
    const std::vector<std::string> ends = Split(piece, ':');
    double lo = -1, hi = -1;
    const auto read = [](const std::string& t, double* v) {
      const auto [stop, error] = std::from_chars(t.data(), t.data() + t.size(), *v);
      return !t.empty() && error == std::errc() && stop == t.data() + t.size() && std::isfinite(*v);
    };
    if (ends.size() != 2 || !read(ends[0], &lo) || !read(ends[1], &hi) || !(0 <= lo && lo <= hi))
      throw InputError("--friction-range '" + text + "': expected lo:hi pairs with 0 <= lo <= hi, comma-separated, "
                       "e.g. 0.4:0.5,0.3:0.6");
    ranges.emplace_back(lo, hi);
  }
  if (ranges.size() > static_cast<std::size_t>(kMaxGridValues))
    throw InputError("--friction-range: at most " + std::to_string(kMaxGridValues) + " ranges");
  return ranges;
}

using Cell = SweepCell;
using BeyondPose = SweepBeyondPose;

void WriteCsv(std::ostream& csv, const std::vector<Cell>& cells, BeyondPose beyond) {
  csv << "position_std,orientation_std_deg,quality,ci_low,ci_high,mean,pdf_weighted,samples,along_axis_std"
      << (beyond.shape ? ",shape_tolerance" : "") << (beyond.friction ? ",friction_low,friction_high" : "") << "\n";
  for (const Cell& c : cells) {
    csv << Number(c.position_std) << ',' << Number(c.orientation_std_deg) << ',' << Number(c.result.quality)
        << ',' << Number(c.result.ci_low) << ',' << Number(c.result.ci_high) << ',' << Number(c.result.mean)
        << ',' << Number(c.result.pdf_weighted) << ',' << c.result.samples << ',' << Number(c.along_axis_std);
    if (beyond.shape) csv << ',' << Number(ShapeTolerance(c.uncertainty));
    if (beyond.friction) csv << ',' << Number(c.uncertainty.friction_low) << ',' << Number(c.uncertainty.friction_high);
    csv << '\n';
  }
}

int RunSweep(const SweepArgs& args) {
  CheckQualityArgs(args.quality);
  const auto given = [&](const char* flag) { return args.quality.Given(flag); };
  const std::vector<double> targets = given("--target") ? ParseTargets(args.targets) : std::vector<double>{};
  const auto [range_lo, range_hi] = given("--range") ? ParseRange(args.range) : std::pair{0.0, 1.0};
  const std::vector<double> given_along = given("--along-axis") ? ParseGrid("--along-axis", args.along) : std::vector<double>{};
  const std::vector<double> given_positions =
      args.positions_given ? ParseGrid("--positions", args.positions) : std::vector<double>{};
  const std::vector<double> orientations =
      args.orientations_given ? ParseGrid("--orientations-deg", args.orientations)
                              : Linspace(kPaperOrientationLow, kPaperOrientationHigh, kPaperSteps);
  const Scenario scenario = args.scenario.Load();
  const double d = scenario.part.diameter;
  const std::vector<double> positions =
      args.positions_given ? given_positions
                           : Linspace(kPaperPositionLow * d, kPaperPositionHigh * d, kPaperSteps);
  if (given("--along-axis") && scenario.uncertainty.isotropic)
    throw InputError("--along-axis: " + scenario.path + " says uncertainty.isotropic: true (the along-axis std is the "
                     "position std); drop one of them");
  const std::vector<double> along = given("--along-axis") ? given_along : std::vector{scenario.uncertainty.along_axis_std};
  // The axes beyond the pose: each value a variant of the config's uncertainty.
  std::vector<Uncertainty> variants;
  const std::vector<double> tolerances = given("--shape-tolerance") ? ParseGrid("--shape-tolerance", args.tolerances)
                                                                    : std::vector{ShapeTolerance(scenario.uncertainty)};
  const std::vector<std::pair<double, double>> frictions =
      given("--friction-range") ? ParseFrictionRanges(args.friction_ranges)
                                : std::vector{std::pair{scenario.uncertainty.friction_low, scenario.uncertainty.friction_high}};
  if (along.size() * tolerances.size() * frictions.size() > static_cast<std::size_t>(kMaxGridValues))
    throw InputError("--along-axis x --shape-tolerance x --friction-range: at most " + std::to_string(kMaxGridValues) +
                     " combinations (one heatmap each)");
  const double thinnest = given("--shape-tolerance") ? ThinnestFeature(scenario.part.outline) : 0;
  for (double x : along)
    for (double t : tolerances)
      for (const auto& [lo, hi] : frictions) {
        Uncertainty u = scenario.uncertainty;
        u.along_axis_std = x;
        if (given("--shape-tolerance")) {
          if (t > 0.5 * thinnest)
            throw InputError(Printf("--shape-tolerance: %g is more than half the part's thinnest feature (%g); a "
                                    "larger tolerance folds the outline",
                                    t, thinnest));
          (scenario.uncertainty.shape_bound > 0 ? u.shape_bound : u.shape_std) = t;
        }
        if (given("--friction-range")) {
          u.friction_uniform = true, u.friction_std = 0;
          u.friction_low = lo, u.friction_high = hi;
        }
        variants.push_back(u);
      }
  const BeyondPose beyond{given("--shape-tolerance") || scenario.uncertainty.VariesShape(),
                          given("--friction-range") || scenario.uncertainty.friction_uniform, tolerances, frictions};
  QualityOptions options = MakeQualityOptions(args.quality, scenario, kPaperSamples);
  for (double t : targets)  // all successes must be able to clear the target
    if (const Interval best = WilsonInterval(options.samples, options.samples); best.low < t)
      std::fprintf(stderr,
                   "sweep: warning: %lld samples per cell cannot resolve the target %g: even %lld/%lld successes has "
                   "a 95%% lower bound of %.3f; use --samples %lld or more\n",
                   static_cast<long long>(options.samples), t, static_cast<long long>(options.samples),
                   static_cast<long long>(options.samples), best.low, static_cast<long long>(SamplesToResolve(t)));
  const SimulationOptions simulation = MakeSimulationOptions(args.quality, scenario);

  if (WritesOutput()) PrepareOutputDirectory("--out", args.out);  // before the work, so that a bad --out fails at once

  // Cells position-major, variants fastest: row k of sweep.csv is (positions[k / (m·a)],
  // orientations[(k / a) % m], variants[k % a]), m orientations and a variants (along-axis std,
  // then shape tolerance, then friction range, the last fastest).
  std::vector<Uncertainty> uncertainties;
  for (double p : positions)
    for (double o : orientations)
      for (Uncertainty u : variants) {
        u.position_std = p;
        u.orientation_std = o * kDegree;
        uncertainties.push_back(u);
      }
  ProgressLine progress("sweep");
  const ExecutionContext context{.threads = ThreadsFlag(args.quality), .progress = progress.Callback()};
  const Scene scene(scenario.part, scenario.gripper, simulation);
  if (WritesOutput()) std::fputs(CollisionOutlineNote(scene, scenario.units).c_str(), stderr);
  const QualityGridResult grid = EvaluateQualityGrid(scene, scenario.grasp, uncertainties, options, context);
  progress.Finish();
  if (!WritesOutput()) return kExitOk;  // the root writes the result every process has

  std::vector<Cell> cells;
  std::size_t lo = 0, hi = 0;
  const std::size_t m = orientations.size(), a = variants.size();
  for (std::size_t k = 0; k < grid.cells.size(); ++k) {
    cells.push_back({positions[k / (m * a)], orientations[(k / a) % m], uncertainties[k].AlongAxisStd(), grid.cells[k],
                     uncertainties[k]});
    if (grid.cells[k].quality < grid.cells[lo].quality) lo = k;
    if (grid.cells[k].quality > grid.cells[hi].quality) hi = k;
  }

  const fs::path out(args.out);
  OutputSet outputs(scenario.InputFiles());  // every file replaced together
  WriteCsv(outputs.Open("--out", (out / "sweep.csv").string()), cells, beyond);

  const std::string units = scenario.units, estimator(ToString(options.estimator));
  const Grasp& g = scenario.grasp;
  nlohmann::ordered_json json =
      SweepJson(scenario, options, simulation, positions, orientations, along, targets, cells, grid, beyond);
  AddCollisionOutline(scene, &json);
  json["record"] = Record(scenario, options.seed, simulation);
  outputs.Open("--out", (out / "sweep.json").string()) << json.dump(2) << "\n";

  Heatmap map;
  map.title = scenario.part.name + ": push-grasp quality under pose uncertainty";
  map.subtitle = Printf(
      "grasp center (%g, %g) %s, angle %g°, opening %g %s  ·  %lld samples per cell, %s, "
      "%s sampler, seed %llu, %s accuracy",
      g.center.x(), g.center.y(), units.c_str(), g.angle / kDegree, g.opening, units.c_str(),
      static_cast<long long>(options.samples), estimator.c_str(),
      std::string(ToString(options.sampler)).c_str(), static_cast<unsigned long long>(options.seed),
      std::string(ToString(simulation.accuracy)).c_str());
  if (scenario.uncertainty.isotropic) map.subtitle += ", isotropic position error";
  map.x_label =
      Printf("position std across the closing axis [%s]  (second line: in part diameters, d = %.4g %s)",
             units.c_str(), d, units.c_str());
  map.y_label = "orientation std [deg]";
  map.scale_label = "quality (" + estimator + ")";
  map.columns = static_cast<int>(positions.size());
  map.rows = static_cast<int>(orientations.size());
  for (double p : positions) map.x_ticks.push_back(Printf("%.3g\n%.3gd", p, p / d));
  for (double o : orientations) map.y_ticks.push_back(Printf("%.3g", o));
  map.annotate = map.columns <= 20 && map.rows <= 30;
  map.lo = range_lo;
  map.hi = range_hi;
  map.digits = DigitsFor(targets);
  map.contours = targets;
  // One map per variant: sweep.svg/png for the first, sweep_along<i>.svg/png for the others
  // (sweep_<i> when the axes beyond the pose are swept).
  const bool beyond_axes = given("--shape-tolerance") || given("--friction-range");
  const std::string base_subtitle = map.subtitle;
  for (std::size_t i = 0; i < a; ++i) {
    map.values.clear();
    for (std::size_t k = i; k < cells.size(); k += a) map.values.push_back(cells[k].result.quality);
    map.subtitle = base_subtitle;
    const Uncertainty& v = variants[i];
    if (!scenario.uncertainty.isotropic && v.along_axis_std > 0)
      map.subtitle += Printf(", along-axis std %g %s", v.along_axis_std, units.c_str());
    if (v.VariesShape())
      map.subtitle += Printf(", shape tolerance %s %g %s", v.shape_std > 0 ? "std" : "bound", ShapeTolerance(v), units.c_str());
    if (v.friction_uniform) map.subtitle += Printf(", friction in [%g, %g]", v.friction_low, v.friction_high);
    const std::string stem = i == 0 ? "sweep" : Printf(beyond_axes ? "sweep_%zu" : "sweep_along%zu", i);
    WriteHeatmap(map, outputs.Add("--out", (out / (stem + ".svg")).string()));
    WriteHeatmap(map, outputs.Add("--out", (out / (stem + ".png")).string()));
  }
  outputs.Commit();

  if (args.quality.json) {
    std::cout << json.dump() << "\n";
    return kExitOk;
  }
  const auto describe = [&](const char* what, const Cell& c) {
    std::printf("%s  quality %.3f [%.3f, %.3f] at position_std %.4g %s (%.3g d), orientation_std %.3g deg\n",
                what, c.result.quality, c.result.ci_low, c.result.ci_high, c.position_std, units.c_str(),
                c.position_std / d, c.orientation_std_deg);
  };
  std::printf(
      "sweep %s: %zu position stds x %zu orientation stds x %zu along-axis stds%s, %lld samples each (%s, %s "
      "sampler, seed %llu, %s accuracy)\n",
      scenario.path.c_str(), positions.size(), orientations.size(), along.size(),
      beyond_axes ? Printf(" x %zu shape tolerances x %zu friction ranges", tolerances.size(), frictions.size()).c_str() : "",
      static_cast<long long>(options.samples),
      estimator.c_str(), std::string(ToString(options.sampler)).c_str(),
      static_cast<unsigned long long>(options.seed), std::string(ToString(simulation.accuracy)).c_str());
  describe("max", cells[hi]);
  describe("min", cells[lo]);
  std::printf("time  %.3f s for %lld samples on %s%d threads (%.0f samples/s)\n", grid.seconds,
              static_cast<long long>(grid.samples),
              grid.processes > 1 ? Printf("%d processes x ", grid.processes).c_str() : "", grid.threads,
              grid.samples_per_second);
  std::printf("wrote %s, sweep.json, sweep.svg, sweep.png%s\n", (out / "sweep.csv").string().c_str(),
              a > 1 ? Printf(beyond_axes ? ", sweep_1..%zu.svg/.png" : ", sweep_along1..%zu.svg/.png", a - 1).c_str() : "");
  return kExitOk;
}

}  // namespace

void AddSweepCommand(CLI::App& app, Action* action) {
  auto args = std::make_shared<SweepArgs>();
  CLI::App* command = app.add_subcommand(
      "sweep", "quality over a grid of position x orientation uncertainties (the paper's Fig. 2)");
  AddScenarioArgs(command, &args->scenario);
  command->add_option("--out", args->out, "directory for sweep.csv, sweep.json, sweep.svg and sweep.png")
      ->type_name("DIR")
      ->required();
  CLI::Option* positions =
      command
          ->add_option("--positions", args->positions,
                       "position stds in the config's unit: a list 1,2,5 or a:b:n, n values from a to b "
                       "(default: 10 from 0.055 d to 1.11 d, d = the part's diameter)")
          ->type_name("LIST|a:b:n");
  CLI::Option* orientations =
      command
          ->add_option("--orientations-deg", args->orientations,
                       "orientation stds in degrees: a list or a:b:n (default: 5:60:10)")
          ->type_name("LIST|a:b:n");
  command->add_option("--along-axis", args->along,
                      "along-axis stds in the config's unit, a third sweep axis: a list or a:b:n (default: the "
                      "config's uncertainty.along_axis_std); one heatmap per value")
      ->type_name("LIST|a:b:n");
  command->add_option("--shape-tolerance", args->tolerances,
                      "shape tolerances in the config's unit, an axis: a list or a:b:n, each at most half the part's "
                      "thinnest feature (a per-vertex std, or a bound if the config's uncertainty.shape_tolerance "
                      "gives one); one heatmap per value")
      ->type_name("LIST|a:b:n");
  command->add_option("--friction-range", args->friction_ranges,
                      "friction ranges, an axis: mu uniform in each lo:hi (e.g. 0.45:0.55,0.3:0.7); one heatmap per range")
      ->type_name("lo:hi[,lo:hi...]");
  command->add_option("--target", args->targets,
                      "target qualities in (0, 1): contours on the heatmap, labels with the digits they need, "
                      "and a warning if the samples per cell cannot resolve them")
      ->type_name("Q[,Q...]");
  command->add_option("--range", args->range, "the colour scale's range lo:hi within [0, 1] (default 0:1), e.g. 0.9:1")
      ->type_name("lo:hi");
  AddQualityArgs(command, &args->quality, "samples per cell, >= 1 (default: 100, the paper's)");
  command->callback([args, action, positions, orientations] {
    args->positions_given = positions->count() > 0;
    args->orientations_given = orientations->count() > 0;
    *action = [args] { return RunSweep(*args); };
  });
}

}  // namespace pushgrasp
