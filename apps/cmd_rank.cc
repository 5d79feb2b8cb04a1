// `pushgrasp rank`: ranks the candidate grasps by adaptive sampling (a multi-armed bandit over the
// candidates, planner/bandit.h) and prints the top of the ranking or one JSON object (docs/rank.md).
#include <nlohmann/json.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>

#include "cli.h"
#include "pushgrasp/records/results_json.h"
#include "output_files.h"
#include "pushgrasp/candidates/candidate_csv.h"
#include "pushgrasp/candidates/generator.h"
#include "pushgrasp/drawing/image_format.h"
#include "pushgrasp/drawing/scene_pictures.h"
#include "pushgrasp/evaluator/error.h"
#include "pushgrasp/planner/bandit.h"
#include "pushgrasp/planner/plan.h"
#include "pushgrasp/planner/simulator_arms.h"
#include "quality_args.h"

namespace pushgrasp {
namespace {

// Numbers stay strings until checked here, so that every bad value gets a message naming its flag.
struct RankArgs {
  ScenarioArgs scenario;
  std::string candidates;  // CSV path; empty: generate from the config's candidates section
  std::string policy, budget, epsilon, delta, time_limit, batch, seed, threads;  // empty: the config's
  std::string prune_interval, prune_fraction, neighbour_weight, twin_weight, recommend;
  std::string trace;  // CSV path, empty for none
  std::string picture;  // grasp map path (.png, .svg, .pdf), empty for none
  int top = 10;
  bool json = false;
  const CLI::App* command = nullptr;
  bool Given(const std::string& flag) const { return command != nullptr && command->count(flag) > 0; }
};

double ParseRealFlag(const std::string& flag, const std::string& text) {
  double value = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || error != std::errc() || end != text.data() + text.size() || !std::isfinite(value))
    throw InputError(flag + " " + text + ": must be a finite number");
  return value;
}

// The config's planner section with the flags applied. `arms` > 0 also checks the budget against the
// number of candidates. A bad value is reported at its flag if one gave it, else at planner.<field>.
PlannerOptions MakePlannerOptions(const RankArgs& args, const Scenario& scenario, int arms) {
  PlannerOptions options = scenario.planner;
  options.seed = scenario.evaluation.seed;
  if (args.Given("--policy")) {
    const auto policy = PolicyFromString(args.policy);
    if (!policy) throw InputError("--policy " + args.policy + ": must be one of " + PolicyNames());
    options.policy = *policy;
  }
  if (args.Given("--budget")) options.budget = ParseIntegerFlag<std::int64_t>("--budget", args.budget, 1, kMaxSamples);
  if (args.Given("--epsilon")) options.epsilon = ParseRealFlag("--epsilon", args.epsilon);
  if (args.Given("--delta")) options.delta = ParseRealFlag("--delta", args.delta);
  if (args.Given("--epsilon") || args.Given("--delta")) options.certify = true;  // asking for one
  if (args.Given("--time-limit")) options.time_limit = ParseRealFlag("--time-limit", args.time_limit);
  if (args.Given("--batch")) options.batch = ParseIntegerFlag<int>("--batch", args.batch, 1);
  if (args.Given("--prune-interval"))
    options.prune_interval = ParseIntegerFlag<std::int64_t>("--prune-interval", args.prune_interval, 1);
  if (args.Given("--prune-fraction")) options.prune_fraction = ParseRealFlag("--prune-fraction", args.prune_fraction);
  if (args.Given("--neighbour-weight"))
    options.neighbour_weight = ParseRealFlag("--neighbour-weight", args.neighbour_weight);
  if (args.Given("--twin-weight")) options.twin_weight = ParseRealFlag("--twin-weight", args.twin_weight);
  if (args.Given("--recommend")) {
    if (args.recommend != "lower_bound" && args.recommend != "mean")
      throw InputError("--recommend " + args.recommend + ": must be lower_bound or mean");
    options.recommend_lower_bound = args.recommend == "lower_bound";
  }
  if (args.Given("--seed")) options.seed = ParseIntegerFlag<std::uint64_t>("--seed", args.seed, 0);
  ThreadsFlag(args);  // checked here, used in RunRank

  if (const FieldError error = options.Validate(arms)) {
    const std::map<std::string, std::pair<std::string, const std::string*>> flags = {
        {"budget", {"--budget", &args.budget}},        {"epsilon", {"--epsilon", &args.epsilon}},
        {"delta", {"--delta", &args.delta}},           {"time_limit", {"--time-limit", &args.time_limit}},
        {"batch", {"--batch", &args.batch}},           {"prune_interval", {"--prune-interval", &args.prune_interval}},
        {"prune_fraction", {"--prune-fraction", &args.prune_fraction}},
        {"neighbour_weight", {"--neighbour-weight", &args.neighbour_weight}},
        {"twin_weight", {"--twin-weight", &args.twin_weight}}};
    if (const auto it = flags.find(error.field); it != flags.end() && args.Given(it->second.first))
      throw InputError(it->second.first + " " + *it->second.second + ": " + error.problem);
    const FieldError located = error.In("planner");
    throw InputError(located.key(), scenario.Where(located.key()) + ": " + located.message());
  }
  return options;
}

// Checks the flags that need no scenario, so that a bad flag is reported before the file is read.
void CheckRankArgs(const RankArgs& args) {
  Scenario defaults;
  defaults.path = "(defaults)";
  MakePlannerOptions(args, defaults, 0);
  if (args.top < 1) throw InputError("--top " + std::to_string(args.top) + ": must be an integer >= 1");
  if (args.Given("--picture")) RequireImageFormat("--picture", args.picture);
}

// The grasp map: every ranked candidate coloured by its posterior mean, the recommended one highlighted.
void WriteRankPicture(const std::string& path, const Scenario& scenario, const RankSummary& summary,
                      const PlannerOptions& options, const std::vector<Candidate>& candidates, int recommended) {
  GraspMap map;
  map.title = scenario.part.name + ": grasp map";
  char subtitle[256];
  std::snprintf(subtitle, sizeof subtitle, "%zu candidates ranked by %s on %lld samples, seed %llu  ·  best %s",
                candidates.size(), std::string(ToString(options.policy)).c_str(),
                static_cast<long long>(summary.samples), static_cast<unsigned long long>(options.seed),
                candidates[recommended].id.c_str());
  map.subtitle = subtitle;
  map.units = scenario.units;
  map.part = scenario.part;
  for (const ArmSummary& a : summary.ranking) {
    if (a.arm == recommended) map.best = static_cast<int>(map.grasps.size());
    map.grasps.push_back({candidates[a.arm].id, candidates[a.arm].ToGrasp(), a.mean});
  }
  WriteGraspMap(map, path);
}

// The arm the tie rule chose (ChooseFromRanking), the bandit's recommendation if nothing tied.
int ChosenArm(const RankChoice& choice) { return choice.grasps[choice.chosen].rank.arm; }

void PrintTable(const Scenario& scenario, const RankSummary& summary, const PlannerOptions& options,
                const std::vector<Candidate>& candidates, const std::string& source, int top,
                const RankChoice& choice) {
  std::printf("scenario     %s (part %s, %zu candidates from %s)\n", scenario.path.c_str(),
              scenario.part.name.c_str(), candidates.size(), source.c_str());
  std::printf("planner      policy %s, budget %lld, batch %d, seed %llu", std::string(ToString(options.policy)).c_str(),
              static_cast<long long>(options.budget), options.batch, static_cast<unsigned long long>(options.seed));
  if (StopsOnCertificate(options))
    std::printf(", certificate epsilon %g delta %g", options.epsilon, options.delta);
  if (options.time_limit > 0) std::printf(", time limit %g s", options.time_limit);
  const std::string processes =
      summary.processes > 1 ? std::to_string(summary.processes) + " processes x " : std::string();
  std::printf("\nstopped      by %s after %lld samples (%lld batches), %.3f s on %s%d threads%s\n",
              std::string(ToString(summary.stop_reason)).c_str(), static_cast<long long>(summary.samples),
              static_cast<long long>(summary.batches), summary.seconds, processes.c_str(), summary.threads,
              summary.certified && StopsOnCertificate(options) ? "; certified" : "");
  const Candidate& best = candidates[ChosenArm(choice)];
  std::printf("recommended  %s (angle %g deg, center (%g, %g) %s, opening %g %s)\n", best.id.c_str(), best.angle_deg,
              best.center.x(), best.center.y(), scenario.units.c_str(), best.opening, scenario.units.c_str());
  if (!choice.decided_by.empty())
    std::printf("choice       tie-break: %zu candidates tied with the bandit's %s; decided by %s\n", choice.grasps.size(),
                candidates[summary.recommended].id.c_str(), choice.decided_by.c_str());
  const QualityResult& q = choice.grasps[choice.chosen].validation;
  const MeasureSummary& epsilon = q.measure(Measure::kEpsilon);
  const MeasureSummary& offset = q.measure(Measure::kComOffsetDiameters);
  if (epsilon.count > 0)
    std::printf("measures     epsilon mean %.3f q05 %.3f, com offset mean %.3f d (first %lld samples)\n",
                epsilon.mean, epsilon.q05, offset.mean, static_cast<long long>(q.samples));
  std::printf("%4s %-8s %8s %9s %8s %8s %8s %10s\n", "rank", "id", "pulls", "successes", "mean", "ci_low", "ci_high",
              "angle_deg");
  for (int i = 0; i < static_cast<int>(summary.ranking.size()) && i < top; ++i) {
    const ArmSummary& a = summary.ranking[i];
    std::printf("%4d %-8s %8lld %9lld %8.4f %8.4f %8.4f %10.3f%s\n", i + 1, candidates[a.arm].id.c_str(),
                static_cast<long long>(a.pulls), static_cast<long long>(a.successes), a.mean, a.ci_low, a.ci_high,
                candidates[a.arm].angle_deg, a.pruned_at >= 0 ? "  (pruned)" : "");
  }
  if (static_cast<int>(summary.ranking.size()) > top)
    std::printf("(%zu more; --top N or --json for all)\n", summary.ranking.size() - top);
}

// The --trace rows: `batch,samples,recommended,recommended_mean`, one per batch.
class TraceCsv {
 public:
  // Writes to `temporary` (OutputSet::Add), named `path` in messages.
  TraceCsv(const std::string& path, const std::string& temporary) : path_(path), file_(std::fopen(temporary.c_str(), "w")) {
    if (file_ == nullptr) throw InputError("--trace " + path + ": cannot open the file for writing: " + std::strerror(errno));
    std::fputs("batch,samples,recommended,recommended_mean\n", file_);
  }
  ~TraceCsv() {
    if (file_ != nullptr) std::fclose(file_);
  }
  // Closes the file; throws if any row was lost (e.g. a full disk).
  void Close() {
    const bool failed = std::ferror(file_) != 0;
    const bool closed = std::fclose(file_) == 0;
    file_ = nullptr;
    if (failed || !closed) throw WriteError("--trace " + path_ + ": cannot write the file: " + std::strerror(errno));
  }
  void Write(const BatchRecord& r, const std::string& id) {
    std::fprintf(file_, "%lld,%lld,%s,%.17g\n", static_cast<long long>(r.batch), static_cast<long long>(r.samples),
                 id.c_str(), r.recommended_mean);
  }

 private:
  std::string path_;
  std::FILE* file_;
};

// The candidates of --candidates, else generated from the config's candidates section; `source` says
// which. Throws InputError if there are none.
std::vector<Candidate> LoadCandidates(const RankArgs& args, const Scenario& scenario, std::string* source) {
  std::vector<Candidate> candidates;
  if (args.candidates.empty()) {
    candidates = GenerateCandidates(scenario.part, scenario.gripper, scenario.candidates).candidates;
    *source = "the config's candidates settings";
  } else {
    candidates = ReadCandidatesCsv(args.candidates, scenario.gripper.max_opening);
    *source = args.candidates;
  }
  if (candidates.empty()) throw InputError("no candidates to rank (" + *source + ")");
  return candidates;
}

int RunRank(const RankArgs& args) {
  CheckRankArgs(args);
  const Scenario scenario = args.scenario.Load();
  std::string source;
  const std::vector<Candidate> candidates = LoadCandidates(args, scenario, &source);
  PlannerOptions options = MakePlannerOptions(args, scenario, static_cast<int>(candidates.size()));

  OutputSet outputs(scenario.InputFiles({args.candidates}));
  std::unique_ptr<TraceCsv> trace;
  if (!args.trace.empty() && WritesOutput()) {
    trace = std::make_unique<TraceCsv>(args.trace, outputs.Add("--trace", args.trace));
    options.trace = [&](const BatchRecord& r) { trace->Write(r, candidates[r.recommended].id); };
  }
  ProgressLine progress("rank");
  const ExecutionContext context{.threads = ThreadsFlag(args), .progress = progress.Callback()};

  std::vector<Grasp> grasps;
  for (const Candidate& c : candidates) grasps.push_back(c.ToGrasp());
  const Scene scene(scenario.part, scenario.gripper, scenario.simulation);
  if (WritesOutput()) std::fputs(CollisionOutlineNote(scene, scenario.units).c_str(), stderr);
  // Pose errors from evaluation stream of the seed: `evaluate` with the same seed sees the same ones.
  const SimulatorArms arms(scene, grasps, scenario.uncertainty, Sampler::kRandom, options.seed);
  // Checked before the ranking, written after it.
  const std::string picture = args.picture.empty() || !WritesOutput() ? "" : outputs.Add("--picture", args.picture);
  const RankSummary summary = Rank(arms, options, context);
  if (trace) trace->Close();  // flush before reporting
  // The tie rule of plan (docs/rank.md), on every process: a collective.
  PlanOptions tie = scenario.plan;
  tie.seed = options.seed;
  const RankChoice choice = ChooseFromRanking(scene, scenario.uncertainty, candidates, summary, tie, context);
  progress.Finish();
  if (!WritesOutput()) return kExitOk;  // the root reports the result every process has

  if (!picture.empty()) WriteRankPicture(picture, scenario, summary, options, candidates, ChosenArm(choice));
  outputs.Commit();

  if (args.json) {
    nlohmann::ordered_json json = RankJson(summary, options, candidates, choice, tie, scenario.simulation);
    AddCollisionOutline(scene, &json);
    Scenario as_run = scenario;  // the record's scenario is the one that ran: the flags folded in
    as_run.planner = options;
    as_run.evaluation.seed = options.seed;
    json["record"] = Record(as_run, options.seed, scenario.simulation, {{"--candidates", args.candidates}});
    std::cout << json.dump() << "\n";
  } else {
    PrintTable(scenario, summary, options, candidates, source, args.top, choice);
    if (!args.trace.empty()) std::printf("wrote        %s\n", args.trace.c_str());
    if (!args.picture.empty()) std::printf("wrote        %s\n", args.picture.c_str());
  }
  return kExitOk;
}

}  // namespace

void AddRankCommand(CLI::App& app, Action* action) {
  auto args = std::make_shared<RankArgs>();
  CLI::App* command =
      app.add_subcommand("rank", "rank the candidate grasps by adaptive sampling (a multi-armed bandit)");
  args->command = command;
  AddScenarioArgs(command, &args->scenario, GraspSection::kOptional);  // it finds the grasp
  command->add_option("--candidates", args->candidates,
                      "rank the candidates of this CSV file (docs/candidates.md) instead of generating them")
      ->type_name("FILE.csv");
  command->add_option("--policy", args->policy, "one of " + PolicyNames() + " (default: planner.policy, thompson)")
      ->type_name("NAME");
  command->add_option("--budget", args->budget,
                      "most samples in all, >= 1; >= the number of candidates except for thompson (default: "
                      "planner.budget, 20000)")
      ->type_name("N");
  command->add_option("--epsilon", args->epsilon,
                      "certificate: stop once the recommendation is within E of the best, >= 0 (default 0.02); "
                      "giving --epsilon or --delta turns the certificate on for any policy")
      ->type_name("E");
  command->add_option("--delta", args->delta, "certificate: wrong with probability at most D, in (0, 1) (default 0.05)")
      ->type_name("D");
  command->add_option("--time-limit", args->time_limit, "stop after S seconds of wall time, >= 0 (0: none)")
      ->type_name("S");
  command->add_option("--batch", args->batch, "samples per parallel batch, >= 1 (default: planner.batch, 16)")
      ->type_name("B");
  command->add_option("--prune-interval", args->prune_interval, "pruning: prune every N samples (default 1000)")
      ->type_name("N");
  command->add_option("--prune-fraction", args->prune_fraction,
                      "pruning: drop this fraction of the surviving candidates, in (0, 1) (default 0.3)")
      ->type_name("M");
  command->add_option("--neighbour-weight", args->neighbour_weight,
                      "neighbour_thompson: the most samples' worth of evidence a candidate borrows from its "
                      "neighbours, >= 0 (default: planner.neighbour_weight, 200)")
      ->type_name("W");
  command->add_option("--twin-weight", args->twin_weight,
                      "neighbour_thompson: how much a candidate near another's twin (the jaws swapped) counts as "
                      "its neighbour, in [0, 1] (default: planner.twin_weight, 1)")
      ->type_name("T");
  command->add_option("--recommend", args->recommend,
                      "lower_bound (the highest ci_low; default: planner.recommend) or mean (the highest "
                      "posterior mean)")
      ->type_name("RULE");
  command->add_option("--seed", args->seed, "seed of the pose errors and the policy (default: evaluation.seed)")
      ->type_name("S");
  command->add_option("--threads", args->threads, "worker threads, >= 1 (default: every core)")->type_name("T");
  command->add_option("--top", args->top, "rows of the table to print (default 10)")->type_name("K");
  command->add_option("--trace", args->trace, "write batch,samples,recommended,recommended_mean per batch")
      ->type_name("FILE.csv");
  command->add_option("--picture", args->picture,
                      "draw the grasp map: every candidate along its closing axis, coloured by posterior mean, "
                      "the recommended one highlighted (.png, .svg or .pdf)")
      ->type_name("FILE");
  command->add_flag("--json", args->json, "print one JSON object instead of a table");
  command->callback([args, action] { *action = [args] { return RunRank(*args); }; });
}

}  // namespace pushgrasp
