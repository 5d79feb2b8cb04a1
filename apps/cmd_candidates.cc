// `pushgrasp candidates`: the candidate pre-grasp poses of the scenario's part and gripper, printed as
// a table or one JSON object, optionally written as a CSV file (docs/candidates.md).
#include <nlohmann/json.hpp>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>

#include "cli.h"
#include "output_files.h"
#include "pushgrasp/records/results_json.h"
#include "pushgrasp/candidates/candidate_csv.h"
#include "pushgrasp/candidates/generator.h"
#include "pushgrasp/evaluator/error.h"

namespace pushgrasp {
namespace {

// Numbers stay strings until checked here, so that every bad value gets a message naming its flag.
struct CandidatesArgs {
  ScenarioArgs scenario;
  std::string angle_step_deg, offsets, clearance;  // empty: the config's candidates section
  std::string out;                                 // CSV path, empty for none
  bool json = false;
};

double ParseNumberFlag(const std::string& flag, const std::string& text) {
  const std::string_view digits = !text.empty() && text[0] == '+' ? std::string_view(text).substr(1) : text;
  double value = 0;
  const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  if (digits.empty() || error != std::errc() || end != digits.data() + digits.size() || !std::isfinite(value))
    throw InputError(flag + " " + text + ": must be a finite number");
  return value;
}

int ParseIntFlag(const std::string& flag, const std::string& text) {
  int value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || error != std::errc() || end != text.data() + text.size())
    throw InputError(flag + " " + text + ": must be an integer");
  return value;
}

// The config's options with the flags applied; a bad flag value names the flag.
CandidateOptions MakeOptions(const CandidatesArgs& args, const Scenario& scenario) {
  CandidateOptions options = scenario.candidates;
  const struct {
    const char* flag;
    const char* field;
    const std::string& text;
  } flags[] = {{"--angle-step-deg", "angle_step_deg", args.angle_step_deg},
               {"--offsets", "offsets", args.offsets},
               {"--clearance", "clearance", args.clearance}};
  if (!args.angle_step_deg.empty()) options.angle_step_deg = ParseNumberFlag("--angle-step-deg", args.angle_step_deg);
  if (!args.offsets.empty()) options.offsets = ParseIntFlag("--offsets", args.offsets);
  if (!args.clearance.empty()) options.clearance = ParseNumberFlag("--clearance", args.clearance);
  if (const FieldError error = options.Validate()) {
    for (const auto& f : flags)
      if (!f.text.empty() && error.field == f.field)
        throw InputError(std::string(f.flag) + " " + f.text + ": " + error.problem);
    throw InputError(error.In("candidates"));  // not reached: the config's values were checked when it loaded
  }
  return options;
}

void PrintTable(const Scenario& scenario, const CandidateOptions& options, const CandidateSet& set) {
  const char* u = scenario.units.c_str();
  std::printf("scenario    %s (part %s, %zu vertices, symmetry group of order %d)\n", scenario.path.c_str(),
              scenario.part.name.c_str(), scenario.part.outline.size(), set.symmetries);
  std::printf("settings    angle step %g deg, %d offsets, clearance %g %s, max opening %g %s\n",
              options.angle_step_deg, options.offsets, set.clearance, u, scenario.gripper.max_opening, u);
  std::printf("%-6s %10s %10s %10s %10s  %s\n", "id", "center_x", "center_y", "angle_deg", "opening", "source");
  for (const Candidate& c : set.candidates)
    std::printf("%-6s %10.3f %10.3f %10.3f %10.3f  %s\n", c.id.c_str(), c.center.x(), c.center.y(), c.angle_deg,
                c.opening, std::string(ToString(c.source)).c_str());
  std::printf("generated   %d\nkept        %d\nfiltered   ", set.generated, set.kept());
  for (FilterReason reason : kAllFilterReasons)
    std::printf(" %s %d", std::string(ToString(reason)).c_str(), set.count(reason));
  std::printf("\n");
}

int RunCandidates(const CandidatesArgs& args) {
  const Scenario scenario = args.scenario.Load();
  const CandidateOptions options = MakeOptions(args, scenario);
  OutputSet outputs(scenario.InputFiles());
  std::ostream* csv = args.out.empty() || !WritesOutput() ? nullptr : &outputs.Open("--out", args.out);  // before the work
  const CandidateSet set = GenerateCandidates(scenario.part, scenario.gripper, options);
  if (!WritesOutput()) return kExitOk;  // under mpirun every process computed the same set
  if (csv != nullptr) {
    WriteCandidatesCsv(*csv, set.candidates);
    outputs.Commit();
  }
  if (args.json) {
    nlohmann::ordered_json json = CandidatesJson(scenario, options, set);
    Scenario as_run = scenario;  // the record's scenario is the one that ran: the flags folded in
    as_run.candidates = options;
    json["record"] = Record(as_run, scenario.evaluation.seed, scenario.simulation);
    std::cout << json.dump() << "\n";
  } else {
    PrintTable(scenario, options, set);
    if (!args.out.empty()) std::printf("wrote       %s\n", args.out.c_str());
  }
  return kExitOk;
}

}  // namespace

void AddCandidatesCommand(CLI::App& app, Action* action) {
  auto args = std::make_shared<CandidatesArgs>();
  CLI::App* command = app.add_subcommand("candidates", "list the candidate pre-grasp poses of the part");
  AddScenarioArgs(command, &args->scenario, GraspSection::kOptional);  // it finds the grasp
  command->add_option("--angle-step-deg", args->angle_step_deg,
                      "grid step of closing-axis angles [deg], in [0.01, 360] (default: candidates.angle_step_deg, 15)")
      ->type_name("A");
  command->add_option("--offsets", args->offsets,
                      "lateral jaw positions per angle, in [1, 10000] (default: candidates.offsets, 7)")
      ->type_name("K");
  command->add_option("--clearance", args->clearance,
                      "added to the part's width for the opening, >= 0, in the config's unit (default: "
                      "candidates.clearance, else 0.2 x the part's diameter)")
      ->type_name("C");
  command->add_option("--out", args->out, "also write the list to this CSV file (docs/candidates.md)")
      ->type_name("FILE.csv");
  command->add_flag("--json", args->json, "print one JSON object instead of a table");
  command->callback([args, action] { *action = [args] { return RunCandidates(*args); }; });
}

}  // namespace pushgrasp
