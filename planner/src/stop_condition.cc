// The stop conditions and the time limits' split (stop_condition.h).
#include "pushgrasp/planner/stop_condition.h"

#include <algorithm>

#include "pushgrasp/evaluator/processes.h"

namespace pushgrasp {
namespace {

double SecondsSince(StopClock::time_point start) {
  return std::chrono::duration<double>(StopClock::now() - start).count();
}

}  // namespace

std::string_view ToString(StopReason reason) {
  switch (reason) {
    case StopReason::kNotRun: return "not_run";
    case StopReason::kBudget: return "budget";
    case StopReason::kTimeLimit: return "time_limit";
    case StopReason::kCertified: return "certified";
    case StopReason::kSingleArm: return "single_arm";
    case StopReason::kInterrupted: return "interrupted";
  }
  return "unknown";
}

double TimeLimit::ForStage(double own, double share) const {
  if (none()) return own;
  const double part = share * seconds;
  return own > 0 ? std::min(own, part) : part;
}

double TimeLimit::Left() const {
  // The root's clock decides for every process (processes.h).
  return processes::BroadcastFromRoot(none() ? 0.0 : seconds - SecondsSince(start));
}

StopCondition::StopCondition(StopReason reason, std::function<bool()> holds) {
  conditions_.emplace_back(reason, std::move(holds));
}

StopCondition StopCondition::Time(const TimeLimit& limit) {
  if (limit.none()) return {};
  return {StopReason::kTimeLimit, [limit] {
            // Processes that stopped at different checks would deadlock: the root's clock decides.
            return processes::BroadcastFromRoot<char>(SecondsSince(limit.start) >= limit.seconds) != 0;
          }};
}

StopCondition StopCondition::Samples(const std::int64_t* done, std::int64_t budget) {
  return {StopReason::kBudget, [done, budget] { return *done >= budget; }};
}

StopCondition StopCondition::Certificate(std::function<bool()> certified) {
  return {StopReason::kCertified, std::move(certified)};
}

StopCondition StopCondition::Interrupt(const ExecutionContext& context) {
  return {StopReason::kInterrupted, [cancel = context.cancel] {
            return cancel != nullptr && cancel->load(std::memory_order_relaxed);
          }};
}

StopCondition StopCondition::operator||(const StopCondition& other) const {
  StopCondition either = *this;
  either.conditions_.insert(either.conditions_.end(), other.conditions_.begin(), other.conditions_.end());
  return either;
}

std::optional<StopReason> StopCondition::Check() const {
  for (const auto& [reason, holds] : conditions_)
    if (holds()) return reason;
  return std::nullopt;
}

}  // namespace pushgrasp
