// `pushgrasp evaluate`: the Monte Carlo quality of the scenario's grasp under its pose uncertainty,
// printed as a summary or one JSON object; optionally every sample to a CSV file.
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>

#include "cli.h"
#include "pushgrasp/records/results_json.h"
#include "output_files.h"
#include "pushgrasp/evaluator/error.h"
#include "pushgrasp/evaluator/quality.h"
#include "quality_args.h"

namespace pushgrasp {
namespace {

constexpr double kDegree = std::numbers::pi / 180;

struct EvaluateArgs {
  ScenarioArgs scenario;
  QualityArgs quality;
  std::string samples_out;  // CSV path, empty for none
  double robustness_factor = 0;  // also the quality at this multiple of the uncertainty; 0: not
};

// Writes the --samples-out rows; 17 significant digits so that `simulate --pose-error` on a row
// runs the very same pose.
class SampleCsv {
 public:
  // Writes to `temporary` (OutputSet::Add), named `path` in messages.
  SampleCsv(const std::string& path, const std::string& temporary, double nominal_friction)
      : path_(path), nominal_friction_(nominal_friction), file_(std::fopen(temporary.c_str(), "w")) {
    if (file_ == nullptr) throw InputError("--samples-out " + path + ": cannot open the file for writing: " + std::strerror(errno));
    std::string header = "index,dx,dy,dtheta_deg,outcome,weight";
    for (Measure m : kAllMeasures) header += "," + std::string(ToString(m));
    header += ",friction,com_offset_x,com_offset_y,shape_draws";  // drawn beyond the pose
    header += ",tip_pinch,lift_held";  // lift.h: 1 or 0; lift_held empty unless checked
    std::fputs((header + "\n").c_str(), file_);
  }
  ~SampleCsv() {
    if (file_ != nullptr) std::fclose(file_);
  }
  // Closes the file; throws if any row was lost (e.g. a full disk).
  void Close() {
    const bool failed = std::ferror(file_) != 0;
    const bool closed = std::fclose(file_) == 0;
    file_ = nullptr;
    if (failed || !closed) throw WriteError("--samples-out " + path_ + ": cannot write the file: " + std::strerror(errno));
  }
  void operator()(const SampleRecord& r) {
    std::fprintf(file_, "%llu,%.17g,%.17g,%.17g,%s,%.17g", static_cast<unsigned long long>(r.index),
                 r.sample.error.dx, r.sample.error.dy, r.sample.dtheta_deg,
                 std::string(ToString(r.outcome)).c_str(), r.sample.weight);
    for (double v : r.measures) std::isnan(v) ? std::fputs(",", file_) : std::fprintf(file_, ",%.17g", v);
    std::fprintf(file_, ",%.17g,%.17g,%.17g,%d,%d,", std::isnan(r.friction) ? nominal_friction_ : r.friction,
                 r.com_offset_x, r.com_offset_y, r.shape_draws, r.tip_pinch ? 1 : 0);
    if (r.lift_held >= 0) std::fprintf(file_, "%d", r.lift_held);
    std::fputs("\n", file_);
  }

 private:
  std::string path_;
  double nominal_friction_;  // the gripper's μ, for samples that do not draw one
  std::FILE* file_;
};

// The text report: the scenario, what was sampled, the quality and its measures, the robustness.
void PrintReport(const Scenario& scenario, const QualityOptions& options, const SimulationOptions& simulation,
                 const QualityResult& result, double robustness_factor, const QualityResult& robust,
                 const std::string& samples_out) {
  const Uncertainty& u = scenario.uncertainty;
  const char* units = scenario.units.c_str();
  std::printf("scenario     %s (part %s; grasp center (%g, %g) %s, angle %g deg, opening %g %s)\n",
              scenario.path.c_str(), scenario.part.name.c_str(), scenario.grasp.center.x(),
              scenario.grasp.center.y(), units, scenario.grasp.angle / kDegree, scenario.grasp.opening,
              units);
  std::printf("uncertainty  position_std %g %s, orientation_std %g deg, along_axis_std %g %s\n",
              u.position_std, units, u.orientation_std / kDegree, u.AlongAxisStd(), units);
  if (u.friction_uniform) std::printf("friction     uniform in [%g, %g]\n", u.friction_low, u.friction_high);
  if (u.friction_std > 0)
    std::printf("friction     normal, mean %g, std %g, truncated at 0\n", scenario.gripper.friction, u.friction_std);
  if (u.VariesShape())
    std::printf("shape        per-vertex %s %g %s: %lld redraws, %lld rejected, %lld decomposed anew\n",
                u.shape_std > 0 ? "std" : "bound", u.shape_std > 0 ? u.shape_std : u.shape_bound, units,
                static_cast<long long>(result.variation.shape_redraws),
                static_cast<long long>(result.variation.shape_rejected),
                static_cast<long long>(result.variation.repartitioned));
  if (u.com_offset_std > 0) std::printf("com offset   std %g %s per axis\n", u.com_offset_std, units);
  std::printf("sampling     %lld samples, %s sampler, seed %llu, accuracy %s\n",
              static_cast<long long>(result.samples), std::string(ToString(options.sampler)).c_str(),
              static_cast<unsigned long long>(options.seed),
              std::string(ToString(simulation.accuracy)).c_str());
  std::fputs(result.FullReport().c_str(), stdout);
  for (Measure m : kAllMeasures) {
    const MeasureSummary& s = result.measure(m);
    if (s.count > 0)
      std::printf("%-20s mean %.6g, q05 %.6g, median %.6g, q95 %.6g\n", std::string(ToString(m)).c_str(), s.mean,
                  s.q05, s.median, s.q95);
  }
  if (robustness_factor > 0)
    std::printf("robustness   %.4f [%.4f, %.4f] at %gx the uncertainty (%lld/%lld)\n", robust.mean, robust.ci_low,
                robust.ci_high, robustness_factor, static_cast<long long>(robust.successes),
                static_cast<long long>(robust.samples));
  if (!samples_out.empty()) std::printf("wrote        %s\n", samples_out.c_str());
}

int RunEvaluate(const EvaluateArgs& args) {
  CheckQualityArgs(args.quality);
  const Scenario scenario = args.scenario.Load();
  QualityOptions options = MakeQualityOptions(args.quality, scenario, scenario.evaluation.samples);
  const SimulationOptions simulation = MakeSimulationOptions(args.quality, scenario);
  options.measures = true;
  const Uncertainty& u = scenario.uncertainty;

  OutputSet outputs(scenario.InputFiles());
  std::unique_ptr<SampleCsv> csv;
  if (!args.samples_out.empty() && WritesOutput()) {
    csv = std::make_unique<SampleCsv>(args.samples_out, outputs.Add("--samples-out", args.samples_out),
                                      scenario.gripper.friction);
    options.sample_sink = [&csv](const SampleRecord& r) { (*csv)(r); };
  }
  ProgressLine progress("evaluate");
  ExecutionContext context{.threads = ThreadsFlag(args.quality), .progress = progress.Callback()};

  const Scene scene(scenario.part, scenario.gripper, simulation);
  if (WritesOutput()) std::fputs(CollisionOutlineNote(scene, scenario.units).c_str(), stderr);
  const QualityResult result = EvaluateQuality(scene, scenario.grasp, u, options, context);
  if (csv) csv->Close();  // flush before reporting
  QualityResult robust;  // the same stream's pose errors, scaled: common random numbers
  if (args.robustness_factor > 0) {
    QualityOptions wider = options;
    wider.sample_sink = nullptr;
    wider.measures = false;
    context.progress = nullptr;
    robust = EvaluateQuality(scene, scenario.grasp, ScaledUncertainty(u, args.robustness_factor), wider, context);
  }
  outputs.Commit();
  progress.Finish();
  if (!WritesOutput()) return kExitOk;  // the root reports the result every process has

  if (args.quality.json) {
    nlohmann::ordered_json json = EvaluationJson(result, options, simulation, u);
    if (args.robustness_factor > 0)
      json["robustness"] = RobustnessJson(args.robustness_factor, robust);
    AddCollisionOutline(scene, &json);
    Scenario as_run = scenario;  // the record's scenario is the one that ran: the flags folded in
    as_run.evaluation.samples = options.samples;
    as_run.evaluation.seed = options.seed;
    as_run.simulation = simulation;  // --accuracy
    json["record"] = Record(as_run, options.seed, simulation);
    std::cout << json.dump() << "\n";
    return kExitOk;
  }
  PrintReport(scenario, options, simulation, result, args.robustness_factor, robust, args.samples_out);
  return kExitOk;
}

}  // namespace

void AddEvaluateCommand(CLI::App& app, Action* action) {
  auto args = std::make_shared<EvaluateArgs>();
  CLI::App* command =
      app.add_subcommand("evaluate", "estimate the grasp's success probability under pose uncertainty");
  AddScenarioArgs(command, &args->scenario);
  AddQualityArgs(command, &args->quality, "Monte Carlo samples, >= 1 (default: evaluation.samples)");
  command
      ->add_option("--samples-out", args->samples_out,
                   "write every sample to this CSV: index,dx,dy,dtheta_deg,outcome,weight, then the graded "
                   "measures of a success (empty for a failure)")
      ->type_name("FILE.csv");
  command
      ->add_option("--robustness-factor", args->robustness_factor,
                   "also the quality at K times the uncertainty, on the same pose errors scaled, K >= 1 "
                   "(default: off)")
      ->type_name("K")
      ->check(CLI::Range(1.0, 100.0));
  command->callback([args, action] { *action = [args] { return RunEvaluate(*args); }; });
}

}  // namespace pushgrasp
