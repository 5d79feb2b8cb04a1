// When a long call stops, as OMPL's planner termination conditions: a condition is checked between the
// call's steps (Rank's batches, Refine's evaluations) and says why it holds; conditions compose with
// `||`, the first one listed that holds giving the reason. A time limit is a value a call splits among
// its stages (Plan: a share to the ranking, what is left to the refinement), each stage running under
// the earlier of its own limit and its share.
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <string_view>
#include <utility>
#include <vector>

#include "pushgrasp/evaluator/context.h"

namespace pushgrasp {

enum class StopReason {
  kNotRun,       // "not_run": Rank has not been called
  kBudget,       // "budget": `budget` pulls spent
  kTimeLimit,    // "time_limit": `time_limit` seconds passed
  kCertified,    // "certified": the (ε, δ) certificate holds
  kSingleArm,    // "single_arm": pruning left one arm, nothing more to decide
  kInterrupted,  // "interrupted": the context's cancel flag; the call throws Cancelled
};
std::string_view ToString(StopReason reason);

using StopClock = std::chrono::steady_clock;

// A wall-clock limit of `seconds` from `start`; 0 seconds: none.
struct TimeLimit {
  double seconds = 0;
  StopClock::time_point start = StopClock::now();

  bool none() const { return !(seconds > 0); }
  // The limit [s] of a stage whose own is `own` (0: none) and that may take `share` of this one: the
  // earlier of the two; `own` if this is none.
  double ForStage(double own, double share = 1) const;
  // The seconds left by the root's clock, 0 if none. A collective (processes.h): every process calls it.
  double Left() const;
};

class StopCondition {
 public:
  StopCondition() = default;  // never holds
  // Holds, for `reason`, when `holds()` returns true.
  StopCondition(StopReason reason, std::function<bool()> holds);

  // The limit has passed, by the root's clock, so that every process stops at the same check; with a
  // limit, every check is a collective. Never holds without one.
  static StopCondition Time(const TimeLimit& limit);
  // `*done` has reached `budget`.
  static StopCondition Samples(const std::int64_t* done, std::int64_t budget);
  // `certified()` holds (bandit.h's (ε, δ) certificate).
  static StopCondition Certificate(std::function<bool()> certified);
  // The context's cancel flag reads true on this process (a call under MPI gathers the readings).
  static StopCondition Interrupt(const ExecutionContext& context);

  // Either; `*this`'s conditions are checked first.
  StopCondition operator||(const StopCondition& other) const;
  // The first condition, in the order composed, that holds; empty if none does. The conditions after
  // it are not checked (a time limit's collective is then skipped on every process alike, as long as
  // the conditions before it agree on every process).
  std::optional<StopReason> Check() const;

 private:
  std::vector<std::pair<StopReason, std::function<bool()>>> conditions_;
};

}  // namespace pushgrasp
