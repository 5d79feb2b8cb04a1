// `pushgrasp plan`: the main job. Candidates → bandit ranking → NLopt refinement → validation on fresh
// pose errors (planner/plan.h); prints the best grasp and the runner-ups, writes DIR/plan.json and
// DIR/report.html.
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <numbers>
#include <optional>
#include <string>

#include "cli.h"
#include "pushgrasp/records/plan_report.h"
#include "pushgrasp/records/results_json.h"
#include "output_files.h"
#include "pushgrasp/candidates/candidate_csv.h"
#include "pushgrasp/candidates/generator.h"
#include "pushgrasp/drawing/plan_report.h"  // QualityText, ZeroIfNegligible
#include "pushgrasp/evaluator/error.h"
#include "pushgrasp/evaluator/processes.h"
#include "pushgrasp/planner/plan.h"
#include "quality_args.h"

namespace pushgrasp {
namespace {

struct PlanArgs {
  ScenarioArgs scenario;
  std::string candidates;  // CSV path; empty: generate from the config
  std::string out;         // directory for plan.json; empty: none
  std::string budget, time_limit, seed, threads;  // empty: the config's
  bool json = false;
  const CLI::App* command = nullptr;
  bool Given(const std::string& flag) const { return command != nullptr && command->count(flag) > 0; }
};

double ParseSecondsFlag(const std::string& flag, const std::string& text) {
  std::size_t end = 0;
  double value = -1;
  try {
    value = std::stod(text, &end);
  } catch (const std::exception&) {
    end = 0;
  }
  if (text.empty() || end != text.size() || !(value >= 0 && value < 1e300))
    throw InputError(flag + " " + text + ": must be a number of seconds >= 0 (0: no limit)");
  return value;
}

// The scenario's plan settings with its planner and refine sections and the flags applied.
PlanOptions MakePlanOptions(const PlanArgs& args, const Scenario& scenario, int candidates) {
  PlanOptions options = scenario.plan;
  options.rank = scenario.planner;
  options.refine = scenario.refine;
  options.seed = args.Given("--seed") ? ParseIntegerFlag<std::uint64_t>("--seed", args.seed, 0) : scenario.evaluation.seed;
  ThreadsFlag(args);  // checked here, used in RunPlan
  if (args.Given("--budget")) options.rank.budget = ParseIntegerFlag<std::int64_t>("--budget", args.budget, 1, kMaxSamples);
  if (args.Given("--time-limit")) options.time_limit = ParseSecondsFlag("--time-limit", args.time_limit);
  if (const FieldError error = options.Validate(candidates).In("plan")) {
    if (args.Given("--budget") && error.key() == "planner.budget")
      throw InputError("--budget " + args.budget + ": " + error.problem);
    throw InputError(error.key(), scenario.Where(error.key()) + ": " + error.message());
  }
  return options;
}

// The record's scenario: the one that ran, MakePlanOptions' flags (--budget, --time-limit, --seed)
// folded in.
Scenario AsRun(Scenario scenario, const PlanOptions& options) {
  scenario.planner.budget = options.rank.budget;
  scenario.plan.time_limit = options.time_limit;
  scenario.evaluation.seed = options.seed;
  return scenario;
}

// The command line, rebuilt from what was parsed (the options given, in a fixed order).
std::string CommandLine(const PlanArgs& args) {
  std::string line = "pushgrasp plan " + args.scenario.config;
  for (const std::string& set : args.scenario.sets) line += " --set " + set;
  const std::pair<const char*, const std::string*> options[] = {
      {"--candidates", &args.candidates}, {"--out", &args.out},       {"--budget", &args.budget},
      {"--time-limit", &args.time_limit}, {"--seed", &args.seed},     {"--threads", &args.threads}};
  for (const auto& [flag, value] : options)
    if (args.Given(flag)) line += std::string(" ") + flag + " " + *value;
  if (args.json) line += " --json";
  return line;
}

void PrintPlan(const Scenario& scenario, const PlanOptions& options, const PlanResult& r, int candidates,
               const std::string& source) {
  const char* units = scenario.units.c_str();
  const double d = scenario.part.diameter;
  const auto quality = [](const QualityResult& q) {
    return QualityText(q.mean, q.samples) + " [" + QualityText(q.ci_low, q.samples) + ", " +
           QualityText(q.ci_high, q.samples) + "] (" + std::to_string(q.successes) + "/" + std::to_string(q.samples) + ")";
  };
  std::printf("scenario     %s (part %s, %d candidates from %s)\n", scenario.path.c_str(), scenario.part.name.c_str(),
              candidates, source.c_str());
  const Candidate& best = r.best.candidate;
  std::printf("best grasp   %s: center (%.6g, %.6g) %s, angle %.6g deg, opening %.6g %s\n", best.id.c_str(),
              ZeroIfNegligible(best.center.x(), d), ZeroIfNegligible(best.center.y(), d), units,
              ZeroIfNegligible(best.angle_deg, 360), best.opening, units);
  std::printf("quality      %s on fresh pose errors, 95%% interval\n", quality(r.best.validation).c_str());
  if (const std::string lift = r.best.validation.LiftReport(); !lift.empty()) std::printf("lift         %s\n", lift.c_str());
  if (!r.decided_by.empty()) {
    std::printf("choice       tie-break: %zu grasps tied on quality with %s; decided by %s", r.tied.size(),
                r.tied.front().c_str(), r.decided_by.c_str());
    if (r.best.breaking.measured())
      std::printf(" (%s's 95%% lower bound reaches %g up to %.3gx the uncertainty)", best.id.c_str(), options.target,
                  r.best.breaking.scale);
    else if (r.best.robustness.samples > 0)
      std::printf(" (%s holds %s at %gx the uncertainty)", best.id.c_str(),
                  QualityText(r.best.robustness.mean, r.best.robustness.samples).c_str(), options.robustness_factor);
    std::printf("\n");
  } else if (options.tie_break != TieBreak::kNone) {
    std::printf("choice       no tie: the highest validated quality\n");
  }
  std::printf("recommended  %-6s %s (the ranking's pick)\n", r.recommended.candidate.id.c_str(),
              quality(r.recommended.validation).c_str());
  if (r.refinement_ran) {
    std::printf("refined      %-6s %s: %s (%s, %d evaluations, %s)\n", r.refined.candidate.id.c_str(),
                quality(r.refined.validation).c_str(),
                r.refined_won ? "better than the recommendation" : "not better than the recommendation",
                options.refine.algorithm.c_str(), r.refinement.evaluations, r.refinement.stop.c_str());
  } else {
    std::printf("refined      (refinement off)\n");
  }
  std::printf("ranking      policy %s, stopped by %s%s\n", std::string(ToString(options.rank.policy)).c_str(),
              std::string(ToString(r.ranking.stop_reason)).c_str(), r.ranking.certified && StopsOnCertificate(options.rank) ? ", certified" : "");
  const bool breaking = options.tie_break == TieBreak::kBreakingScale && r.tied.size() > 1;
  std::printf("%4s %-7s %9s %12s %12s %9s %8s %8s %8s %7s%s\n", "rank", "id", "angle_deg", "center_x", "center_y",
              "opening", "quality", "ci_low", "ci_high", "pulls", breaking ? "  breaking_scale" : "");
  for (std::size_t i = 0; i < r.top.size(); ++i) {
    const ValidatedGrasp& g = r.top[i];
    const QualityResult& q = g.validation;
    std::printf("%4zu %-7s %9.3f %12.6g %12.6g %9.6g %8s %8s %8s %7lld", i + 1, g.candidate.id.c_str(),
                ZeroIfNegligible(g.candidate.angle_deg, 360), ZeroIfNegligible(g.candidate.center.x(), d),
                ZeroIfNegligible(g.candidate.center.y(), d), g.candidate.opening, QualityText(q.mean, q.samples).c_str(),
                QualityText(q.ci_low, q.samples).c_str(), QualityText(q.ci_high, q.samples).c_str(),
                static_cast<long long>(g.rank.pulls));
    if (breaking && g.breaking.measured()) std::printf("  %s", BreakingText(g.breaking).c_str());
    std::printf("\n");
  }
  if (breaking)  // the tied grasps the table does not list
    for (const ValidatedGrasp* g : {&r.recommended, &r.refined})
      if (g->breaking.measured() && std::none_of(r.top.begin(), r.top.end(), [&](const ValidatedGrasp& t) {
            return t.candidate == g->candidate;
          }))
        std::printf("     %-7s breaking_scale %s\n", g->candidate.id.c_str(), BreakingText(g->breaking).c_str());
  std::printf("samples     ");
  for (const StageRecord& s : r.stages) std::printf(" %s %lld,", s.name.c_str(), static_cast<long long>(s.samples));
  std::printf(" total %lld\n", static_cast<long long>(r.samples));
  std::printf("time        ");
  for (const StageRecord& s : r.stages) std::printf(" %s %.2f s,", s.name.c_str(), s.seconds);
  if (r.ranking.processes > 1) std::printf(" total %.2f s on %d processes x %d threads\n", r.seconds, r.ranking.processes, r.ranking.threads);
  else std::printf(" total %.2f s on %d threads\n", r.seconds, r.ranking.threads);
}

// A line per stage on stderr (only if it is a terminal), redrawn in place.
class StageProgress {
 public:
  bool enabled() const { return processes::IsRoot() && isatty(STDERR_FILENO) != 0; }
  void operator()(std::string_view stage, std::int64_t done, std::int64_t total) {
    if (stage != stage_) {
      line_.reset();  // clears the previous stage's line
      stage_ = stage;
      line_.emplace("plan: " + stage_, stage == "refine" ? "evaluations" : "samples");
    }
    (*line_)(done, total);
  }
  void Finish() { line_.reset(); }

 private:
  std::string stage_;
  std::optional<ProgressLine> line_;
};

int RunPlan(const PlanArgs& args) {
  {  // the flags that need no scenario first, so that a bad flag is reported before the file is read
    Scenario defaults;
    defaults.path = "(defaults)";
    MakePlanOptions(args, defaults, 0);
  }
  const Scenario scenario = args.scenario.Load();
  std::vector<Candidate> candidates;
  std::string source;
  if (args.candidates.empty()) {
    const CandidateSet set = GenerateCandidates(scenario.part, scenario.gripper, scenario.candidates);
    if (set.candidates.empty()) {
      std::string why;
      for (FilterReason reason : kAllFilterReasons)
        if (set.count(reason) > 0) why += " " + std::string(ToString(reason)) + " " + std::to_string(set.count(reason));
      throw InputError(scenario.path + ": no feasible candidate grasp: all " + std::to_string(set.generated) +
                       " proposed were filtered (" + why.substr(why.empty() ? 0 : 1) +
                       "); check gripper.max_opening against the part's width and the candidates section");
    }
    candidates = set.candidates;
    source = "the config's candidates settings";
  } else {
    candidates = ReadCandidatesCsv(args.candidates, scenario.gripper.max_opening);
    if (candidates.empty()) throw InputError(args.candidates + ": no candidates in the file");
    source = args.candidates;
  }
  PlanOptions options = MakePlanOptions(args, scenario, static_cast<int>(candidates.size()));
  std::filesystem::path out, report_dir;
  OutputSet outputs(scenario.InputFiles({args.candidates}));  // plan.json and report.html replaced together
  std::ostream* plan_json = nullptr;
  if (!args.out.empty() && WritesOutput()) {  // before the work, so that a bad --out fails at once
    out = args.out;
    PrepareOutputDirectory("--out", args.out);
    plan_json = &outputs.Open("--out", (out / "plan.json").string());
    report_dir = outputs.AddDirectory("--out", out, {"report.html"});
  }

  StageProgress progress;
  ExecutionContext context{.threads = ThreadsFlag(args)};
  if (progress.enabled())
    context.progress = [&progress](std::string_view stage, std::int64_t done, std::int64_t total) {
      progress(stage, done, total);
    };
  const Scene scene(scenario.part, scenario.gripper, scenario.simulation);
  if (WritesOutput()) std::fputs(CollisionOutlineNote(scene, scenario.units).c_str(), stderr);
  PlanResult result;
  try {
    result = Plan(scene, scenario.uncertainty, candidates, options, context);
  } catch (const InputError& e) {
    // e.g. refine bounds that exclude the start
    throw InputError(e.field(), scenario.Where(e.field()) + ": " + e.what());
  }
  progress.Finish();
  if (!WritesOutput()) return kExitOk;

  const ReadRecord* replaying = CurrentRun().replaying;  // its command line is the recorded one, not replay's
  const bool recorded = replaying != nullptr && replaying->result.contains("command_line") &&
                        replaying->result["command_line"].is_string();
  const std::string command_line = recorded ? replaying->result["command_line"].get<std::string>() : CommandLine(args);
  nlohmann::ordered_json json =
      PlanJson(scenario, options, result, static_cast<int>(candidates.size()), source, command_line, PUSHGRASP_VERSION);
  AddCollisionOutline(scene, &json);
  json["record"] = Record(AsRun(scenario, options), options.seed, scenario.simulation, {{"--candidates", args.candidates}});
  if (!out.empty()) {
    *plan_json << json.dump(2) << "\n";
    const std::filesystem::path report = report_dir / "report.html";
    std::ofstream file(report);
    file << PlanReport(scenario, options, result, candidates, command_line);
    file.close();
    if (!file) throw InputError(report.string() + ": cannot write the report");
    outputs.Commit();
  }
  if (args.json) {
    std::cout << json.dump() << "\n";
  } else {
    PrintPlan(scenario, options, result, static_cast<int>(candidates.size()), source);
    if (!out.empty())
      std::printf("wrote        %s, %s\n", (out / "plan.json").c_str(), (out / "report.html").c_str());
  }
  return kExitOk;
}

}  // namespace

void AddPlanCommand(CLI::App& app, Action* action) {
  auto args = std::make_shared<PlanArgs>();
  CLI::App* command = app.add_subcommand(
      "plan", "find the best grasp: candidates, bandit ranking, NLopt refinement, validation on fresh samples");
  args->command = command;
  AddScenarioArgs(command, &args->scenario, GraspSection::kOptional);  // it finds the grasp
  command->add_option("--out", args->out, "write DIR/plan.json and DIR/report.html (the directory is created)")->type_name("DIR");
  command->add_flag("--json", args->json, "print the plan as one JSON object instead of a summary");
  command->add_option("--budget", args->budget, "samples for the ranking, >= 1 (default: planner.budget, 20000)")
      ->type_name("N");
  command
      ->add_option("--time-limit", args->time_limit,
                   "wall-clock limit of the search in seconds (60% ranking, the rest refinement; validation "
                   "runs after it), >= 0, 0: none (default: plan.time_limit)")
      ->type_name("S");
  command->add_option("--seed", args->seed, "seed of every pose-error stream and the policy (default: evaluation.seed)")
      ->type_name("S");
  command->add_option("--threads", args->threads, "worker threads, >= 1 (default: every core)")->type_name("T");
  command->add_option("--candidates", args->candidates,
                      "plan over the candidates of this CSV file (docs/candidates.md) instead of generating them")
      ->type_name("FILE.csv");
  command->callback([args, action] { *action = [args] { return RunPlan(*args); }; });
}

}  // namespace pushgrasp
