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
#include "pushgrasp/evaluator/sweep_grid.h"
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

// The grid's axes and the heatmaps' settings, from the flags and the scenario.
struct SweepSetup {
  std::vector<double> targets, positions, orientations, along;
  std::pair<double, double> range{0, 1};  // of the colour scale
  SweepAxes axes;                         // beyond the pose, as the flags give them
  std::vector<Uncertainty> variants;      // of the scenario's uncertainty, one heatmap each
  BeyondPose beyond;                      // what sweep.csv and sweep.json list beyond the pose
  bool beyond_axes = false;               // an axis beyond the pose was given (the heatmaps' names)
};

// The axes the flags give, checked before the scenario is read.
SweepSetup MakeSweepSetup(const SweepArgs& args) {
  const auto given = [&](const char* flag) { return args.quality.Given(flag); };
  SweepSetup setup;
  if (given("--target")) setup.targets = ParseTargets(args.targets);
  if (given("--range")) setup.range = ParseRange(args.range);
  if (given("--along-axis")) setup.along = ParseGrid("--along-axis", args.along);
  if (args.positions_given) setup.positions = ParseGrid("--positions", args.positions);
  setup.orientations = args.orientations_given ? ParseGrid("--orientations-deg", args.orientations)
                                               : Linspace(kPaperOrientationLow, kPaperOrientationHigh, kPaperSteps);
  return setup;
}

// The axes after the scenario is read: the defaults that depend on it, the variants and their checks.
void CompleteSweepSetup(const SweepArgs& args, const Scenario& scenario, SweepSetup* setup) {
  const auto given = [&](const char* flag) { return args.quality.Given(flag); };
  const Uncertainty& base = scenario.uncertainty;
  const double d = scenario.part.diameter;
  if (!args.positions_given) setup->positions = Linspace(kPaperPositionLow * d, kPaperPositionHigh * d, kPaperSteps);
  if (given("--along-axis") && base.isotropic)
    throw InputError("--along-axis: " + scenario.path + " says uncertainty.isotropic: true (the along-axis std is the "
                     "position std); drop one of them");
  if (!given("--along-axis")) setup->along = {base.along_axis_std};
  SweepAxes& axes = setup->axes;
  axes.along_axis_stds = setup->along;
  if (given("--shape-tolerance")) axes.shape_tolerances = ParseGrid("--shape-tolerance", args.tolerances);
  if (given("--friction-range")) axes.friction_ranges = ParseFrictionRanges(args.friction_ranges);
  const std::size_t tolerances = std::max<std::size_t>(1, axes.shape_tolerances.size());
  const std::size_t frictions = std::max<std::size_t>(1, axes.friction_ranges.size());
  if (setup->along.size() * tolerances * frictions > static_cast<std::size_t>(kMaxGridValues))
    throw InputError("--along-axis x --shape-tolerance x --friction-range: at most " + std::to_string(kMaxGridValues) +
                     " combinations (one heatmap each)");
  if (given("--shape-tolerance")) {
    const double thinnest = ThinnestFeature(scenario.part.outline);
    for (double t : axes.shape_tolerances)
      if (t > 0.5 * thinnest)
        throw InputError(Printf("--shape-tolerance: %g is more than half the part's thinnest feature (%g); a "
                                "larger tolerance folds the outline",
                                t, thinnest));
  }
  setup->variants = SweepVariants(base, axes);
  setup->beyond = {given("--shape-tolerance") || base.VariesShape(), given("--friction-range") || base.friction_uniform,
                   axes.shape_tolerances.empty() ? std::vector{ShapeTolerance(base)} : axes.shape_tolerances,
                   axes.friction_ranges.empty() ? std::vector{std::pair{base.friction_low, base.friction_high}}
                                                : axes.friction_ranges};
  setup->beyond_axes = given("--shape-tolerance") || given("--friction-range");
}

void WarnUnresolvableTargets(const std::vector<double>& targets, std::int64_t samples) {
  for (double t : targets)  // all successes must be able to clear the target
    if (const Interval best = WilsonInterval(samples, samples); best.low < t)
      std::fprintf(stderr,
                   "sweep: warning: %lld samples per cell cannot resolve the target %g: even %lld/%lld successes has "
                   "a 95%% lower bound of %.3f; use --samples %lld or more\n",
                   static_cast<long long>(samples), t, static_cast<long long>(samples), static_cast<long long>(samples),
                   best.low, static_cast<long long>(SamplesToResolve(t)));
}

// One heatmap per variant: sweep.svg/png for the first, sweep_along<i>.svg/png for the others
// (sweep_<i> when the axes beyond the pose are swept).
void WriteHeatmaps(const Scenario& scenario, const SweepSetup& setup, const QualityOptions& options,
                   const SimulationOptions& simulation, const std::vector<Cell>& cells, const fs::path& out,
                   OutputSet* outputs) {
  const std::string& units = scenario.units;
  const std::string estimator(ToString(options.estimator));
  const Grasp& g = scenario.grasp;
  const double d = scenario.part.diameter;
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
  map.columns = static_cast<int>(setup.positions.size());
  map.rows = static_cast<int>(setup.orientations.size());
  for (double p : setup.positions) map.x_ticks.push_back(Printf("%.3g\n%.3gd", p, p / d));
  for (double o : setup.orientations) map.y_ticks.push_back(Printf("%.3g", o));
  map.annotate = map.columns <= 20 && map.rows <= 30;
  map.lo = setup.range.first;
  map.hi = setup.range.second;
  map.digits = DigitsFor(setup.targets);
  map.contours = setup.targets;
  const std::string base_subtitle = map.subtitle;
  const std::size_t a = setup.variants.size();
  for (std::size_t i = 0; i < a; ++i) {
    map.values.clear();
    for (std::size_t k = i; k < cells.size(); k += a) map.values.push_back(cells[k].result.quality);
    map.subtitle = base_subtitle;
    const Uncertainty& v = setup.variants[i];
    if (!scenario.uncertainty.isotropic && v.along_axis_std > 0)
      map.subtitle += Printf(", along-axis std %g %s", v.along_axis_std, units.c_str());
    if (v.VariesShape())
      map.subtitle += Printf(", shape tolerance %s %g %s", v.shape_std > 0 ? "std" : "bound", ShapeTolerance(v), units.c_str());
    if (v.friction_uniform) map.subtitle += Printf(", friction in [%g, %g]", v.friction_low, v.friction_high);
    const std::string stem = i == 0 ? "sweep" : Printf(setup.beyond_axes ? "sweep_%zu" : "sweep_along%zu", i);
    WriteHeatmap(map, outputs->Add("--out", (out / (stem + ".svg")).string()));
    WriteHeatmap(map, outputs->Add("--out", (out / (stem + ".png")).string()));
  }
}

void PrintSummary(const Scenario& scenario, const SweepSetup& setup, const QualityOptions& options,
                  const SimulationOptions& simulation, const std::vector<Cell>& cells, const QualityGridResult& grid,
                  const fs::path& out) {
  const std::string& units = scenario.units;
  const double d = scenario.part.diameter;
  std::size_t lo = 0, hi = 0;
  for (std::size_t k = 0; k < cells.size(); ++k) {
    if (cells[k].result.quality < cells[lo].result.quality) lo = k;
    if (cells[k].result.quality > cells[hi].result.quality) hi = k;
  }
  const auto describe = [&](const char* what, const Cell& c) {
    std::printf("%s  quality %.3f [%.3f, %.3f] at position_std %.4g %s (%.3g d), orientation_std %.3g deg\n",
                what, c.result.quality, c.result.ci_low, c.result.ci_high, c.position_std, units.c_str(),
                c.position_std / d, c.orientation_std_deg);
  };
  const std::size_t a = setup.variants.size();
  std::printf(
      "sweep %s: %zu position stds x %zu orientation stds x %zu along-axis stds%s, %lld samples each (%s, %s "
      "sampler, seed %llu, %s accuracy)\n",
      scenario.path.c_str(), setup.positions.size(), setup.orientations.size(), setup.along.size(),
      setup.beyond_axes
          ? Printf(" x %zu shape tolerances x %zu friction ranges", setup.beyond.shape_tolerances.size(),
                   setup.beyond.friction_ranges.size()).c_str()
          : "",
      static_cast<long long>(options.samples), std::string(ToString(options.estimator)).c_str(),
      std::string(ToString(options.sampler)).c_str(), static_cast<unsigned long long>(options.seed),
      std::string(ToString(simulation.accuracy)).c_str());
  describe("max", cells[hi]);
  describe("min", cells[lo]);
  std::printf("time  %.3f s for %lld samples on %s%d threads (%.0f samples/s)\n", grid.seconds,
              static_cast<long long>(grid.samples),
              grid.processes > 1 ? Printf("%d processes x ", grid.processes).c_str() : "", grid.threads,
              grid.samples_per_second);
  std::printf("wrote %s, sweep.json, sweep.svg, sweep.png%s\n", (out / "sweep.csv").string().c_str(),
              a > 1 ? Printf(setup.beyond_axes ? ", sweep_1..%zu.svg/.png" : ", sweep_along1..%zu.svg/.png", a - 1).c_str()
                    : "");
}

int RunSweep(const SweepArgs& args) {
  CheckQualityArgs(args.quality);
  SweepSetup setup = MakeSweepSetup(args);  // the flags first: a bad one is reported before the file is read
  const Scenario scenario = args.scenario.Load();
  CompleteSweepSetup(args, scenario, &setup);
  const QualityOptions options = MakeQualityOptions(args.quality, scenario, kPaperSamples);
  WarnUnresolvableTargets(setup.targets, options.samples);
  const SimulationOptions simulation = MakeSimulationOptions(args.quality, scenario);
  if (WritesOutput()) PrepareOutputDirectory("--out", args.out);  // before the work, so that a bad --out fails at once

  const std::vector<Uncertainty> uncertainties = SweepUncertainties(setup.positions, setup.orientations, setup.variants);
  ProgressLine progress("sweep");
  const ExecutionContext context{.threads = ThreadsFlag(args.quality), .progress = progress.Callback()};
  const Scene scene(scenario.part, scenario.gripper, simulation);
  if (WritesOutput()) std::fputs(CollisionOutlineNote(scene, scenario.units).c_str(), stderr);
  const QualityGridResult grid = EvaluateQualityGrid(scene, scenario.grasp, uncertainties, options, context);
  progress.Finish();
  if (!WritesOutput()) return kExitOk;  // the root writes the result every process has

  std::vector<Cell> cells;  // in the order of sweep.csv (SweepUncertainties)
  const std::size_t m = setup.orientations.size(), a = setup.variants.size();
  for (std::size_t k = 0; k < grid.cells.size(); ++k)
    cells.push_back({setup.positions[k / (m * a)], setup.orientations[(k / a) % m], uncertainties[k].AlongAxisStd(),
                     grid.cells[k], uncertainties[k]});
  const fs::path out(args.out);
  OutputSet outputs(scenario.InputFiles());  // every file replaced together
  WriteCsv(outputs.Open("--out", (out / "sweep.csv").string()), cells, setup.beyond);
  nlohmann::ordered_json json = SweepJson(scenario, options, simulation, setup.positions, setup.orientations,
                                          setup.along, setup.targets, cells, grid, setup.beyond);
  AddCollisionOutline(scene, &json);
  Scenario as_run = scenario;  // the record's scenario is the one that ran: the flags folded in
  if (args.quality.Given("--samples")) as_run.evaluation.samples = options.samples;  // else the sweep's own default
  as_run.evaluation.seed = options.seed;
  as_run.simulation = simulation;  // --accuracy
  json["record"] = Record(as_run, options.seed, simulation);
  outputs.Open("--out", (out / "sweep.json").string()) << json.dump(2) << "\n";
  WriteHeatmaps(scenario, setup, options, simulation, cells, out, &outputs);
  outputs.Commit();
  if (args.quality.json)
    std::cout << json.dump() << "\n";
  else
    PrintSummary(scenario, setup, options, simulation, cells, grid, out);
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
