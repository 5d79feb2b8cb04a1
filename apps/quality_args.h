// The flags `pushgrasp evaluate` and `pushgrasp sweep` share (samples, seed, threads, estimator,
// sampler, accuracy), their checks with messages naming the flag, and the terminal progress line.
#pragma once

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <limits>
#include <string>
#include <string_view>
#include <utility>

#include "pushgrasp/evaluator/context.h"
#include "pushgrasp/evaluator/error.h"
#include "pushgrasp/evaluator/processes.h"
#include "pushgrasp/evaluator/quality.h"
#include "pushgrasp/evaluator/simulator.h"
#include "pushgrasp/scenario/config.h"

namespace pushgrasp {

// Numbers stay strings until checked here, so that every bad value gets a message naming its flag.
struct QualityArgs {
  std::string samples, seed, threads;  // not given: the config's (samples, seed) or every core
  std::string estimator = "mean";
  std::string sampler = "random";
  std::string accuracy;  // not given: the config's simulation.accuracy
  bool json = false;
  // Set once parsed: an empty value given on the command line is an error, not the default.
  bool Given(const std::string& flag) const { return command != nullptr && command->count(flag) > 0; }
  const CLI::App* command = nullptr;
};

inline void AddQualityArgs(CLI::App* command, QualityArgs* args, const std::string& samples_help) {
  args->command = command;
  command->add_option("--samples", args->samples, samples_help)->type_name("N");
  command->add_option("--seed", args->seed, "seed of the pose-error stream (default: evaluation.seed)")
      ->type_name("S");
  command->add_option("--threads", args->threads, "worker threads (default: every core)")->type_name("T");
  command
      ->add_option("--estimator", args->estimator,
                   "mean (success rate, Wilson 95% interval; default) or pdf_weighted (the paper's)")
      ->type_name("NAME");
  command->add_option("--sampler", args->sampler, "random (default) or sobol (quasi-random)")
      ->type_name("NAME");
  command
      ->add_option("--accuracy", args->accuracy,
                   "default or reference (the paper's slow fixed-step simulation); default: the "
                   "config's simulation.accuracy")
      ->type_name("NAME");
  command->add_flag("--json", args->json, "print one JSON object instead of a summary");
}

// An integer flag value from `min` to `max`.
template <typename Int>
Int ParseIntegerFlag(const std::string& flag, const std::string& text, Int min,
                     Int max = std::numeric_limits<Int>::max()) {
  Int value{};
  const char* end = text.data() + text.size();
  const auto [stop, error] = std::from_chars(text.data(), end, value);
  if (text.empty() || error != std::errc() || stop != end || value < min || value > max)
    throw InputError(flag + " " + text + ": must be an integer from " + std::to_string(min) + " to " +
                     std::to_string(max));
  return value;
}

// The library's options from the flags and the scenario's evaluation section.
inline QualityOptions MakeQualityOptions(const QualityArgs& args, const Scenario& scenario,
                                         std::int64_t default_samples) {
  QualityOptions options;
  options.samples = args.Given("--samples") ? ParseIntegerFlag<std::int64_t>("--samples", args.samples, 1, kMaxSamples)
                                            : default_samples;
  options.seed = args.Given("--seed") ? ParseIntegerFlag<std::uint64_t>("--seed", args.seed, 0)
                                      : scenario.evaluation.seed;
  const auto estimator = EstimatorFromString(args.estimator);
  if (!estimator) throw InputError("--estimator " + args.estimator + ": must be mean or pdf_weighted");
  options.estimator = *estimator;
  const auto sampler = SamplerFromString(args.sampler);
  if (!sampler) throw InputError("--sampler " + args.sampler + ": must be random or sobol");
  options.sampler = *sampler;
  return options;
}

// --threads of any command (not given: 0, every core).
inline int ThreadsFlag(const auto& args) {
  return args.Given("--threads") ? ParseIntegerFlag<int>("--threads", args.threads, 1, kMaxThreads) : 0;
}

// The scenario's simulation options with --accuracy applied.
inline SimulationOptions MakeSimulationOptions(const QualityArgs& args, const Scenario& scenario) {
  SimulationOptions options = scenario.simulation;
  if (!args.Given("--accuracy")) return options;
  for (Accuracy a : {Accuracy::kDefault, Accuracy::kReference}) {
    if (ToString(a) == args.accuracy) {
      options.accuracy = a;
      return options;
    }
  }
  throw InputError("--accuracy " + args.accuracy + ": must be default or reference");
}

// Checks the flags that need no scenario, so that a bad flag is reported before the file is read.
inline void CheckQualityArgs(const QualityArgs& args) {
  MakeQualityOptions(args, Scenario{}, 1);
  ThreadsFlag(args);
  MakeSimulationOptions(args, Scenario{});
}

// "evaluate: 1234/10000 samples" on stderr, redrawn in place, only if stderr is a terminal and only on
// the root process (under mpirun every process's stderr goes to the same terminal).
class ProgressLine {
 public:
  explicit ProgressLine(std::string what, std::string unit = "samples")
      : what_(std::move(what)), unit_(std::move(unit)), enabled_(processes::IsRoot() && isatty(STDERR_FILENO)) {}
  ~ProgressLine() { Finish(); }
  // Clears the line, so that what is printed next starts clean.
  void Finish() {
    if (shown_) std::fprintf(stderr, "\r\033[K");
    shown_ = false;
  }
  bool enabled() const { return enabled_; }
  // For ExecutionContext::progress: every stage drawn as this line; empty if not enabled.
  std::function<void(std::string_view, std::int64_t, std::int64_t)> Callback() {
    if (!enabled_) return nullptr;
    return [this](std::string_view, std::int64_t done, std::int64_t total) { (*this)(done, total); };
  }
  void operator()(std::int64_t done, std::int64_t total) {
    const int percent = static_cast<int>(100 * done / total);
    if (percent == last_percent_) return;  // a redraw per percent is plenty
    last_percent_ = percent;
    shown_ = true;
    std::fprintf(stderr, "\r%s: %lld/%lld %s (%d%%)", what_.c_str(), static_cast<long long>(done),
                 static_cast<long long>(total), unit_.c_str(), percent);
    std::fflush(stderr);
  }

 private:
  std::string what_, unit_;
  bool enabled_;
  bool shown_ = false;
  int last_percent_ = -1;
};

}  // namespace pushgrasp
