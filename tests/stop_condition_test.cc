// Tests of the stop conditions (stop_condition.h): composition order and reasons, each kind of
// condition, and the time limit's split among stages that Plan relies on.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <optional>

#include "pushgrasp/planner/bandit.h"
#include "pushgrasp/planner/stop_condition.h"

namespace pushgrasp {
namespace {

TEST(StopCondition, NoConditionNeverHolds) {
  EXPECT_EQ(StopCondition().Check(), std::nullopt);
  EXPECT_EQ((StopCondition() || StopCondition()).Check(), std::nullopt);
}

TEST(StopCondition, TheFirstComposedThatHoldsGivesTheReason) {
  bool certified = false, single = false;
  std::int64_t done = 0;
  int single_checks = 0;
  const StopCondition stop = StopCondition::Certificate([&] { return certified; }) ||
                             StopCondition::Samples(&done, 100) ||
                             StopCondition(StopReason::kSingleArm, [&] { return ++single_checks, single; });
  EXPECT_EQ(stop.Check(), std::nullopt);
  done = 99;
  EXPECT_EQ(stop.Check(), std::nullopt);
  done = 100;  // the pointer is read at every check
  EXPECT_EQ(stop.Check(), StopReason::kBudget);
  certified = true;  // listed first: it wins over the budget
  EXPECT_EQ(stop.Check(), StopReason::kCertified);
  // The conditions after the one that holds are not checked (a time limit's collective is skipped).
  const int before = single_checks;
  single = true;
  EXPECT_EQ(stop.Check(), StopReason::kCertified);
  EXPECT_EQ(single_checks, before);
  certified = false, done = 0;
  EXPECT_EQ(stop.Check(), StopReason::kSingleArm);
}

TEST(StopCondition, InterruptReadsTheContextsFlag) {
  std::atomic<bool> cancel{false};
  const ExecutionContext context{.cancel = &cancel};
  const StopCondition stop = StopCondition::Interrupt(context);
  EXPECT_EQ(stop.Check(), std::nullopt);
  cancel = true;
  EXPECT_EQ(stop.Check(), StopReason::kInterrupted);
  EXPECT_EQ(StopCondition::Interrupt(ExecutionContext{}).Check(), std::nullopt);  // no flag: never
  EXPECT_EQ(ToString(StopReason::kInterrupted), "interrupted");
}

TEST(StopCondition, TimeLimitHoldsOncePassedAndNeverWithoutOne) {
  const auto long_ago = StopClock::now() - std::chrono::hours(1);
  EXPECT_EQ(StopCondition::Time({1.0, long_ago}).Check(), StopReason::kTimeLimit);
  EXPECT_EQ(StopCondition::Time({3600.0 * 24}).Check(), std::nullopt);
  EXPECT_EQ(StopCondition::Time({0.0, long_ago}).Check(), std::nullopt);  // 0: no limit
}

TEST(TimeLimit, AStageRunsUnderTheEarlierOfItsOwnLimitAndItsShare) {
  const TimeLimit none{0};
  EXPECT_TRUE(none.none());
  EXPECT_EQ(none.ForStage(0), 0);      // neither has a limit
  EXPECT_EQ(none.ForStage(7.5), 7.5);  // the stage's own
  const TimeLimit ten{10};
  EXPECT_EQ(ten.ForStage(0, 0.6), 0.6 * 10);  // no own limit: the share
  EXPECT_EQ(ten.ForStage(2, 0.6), 2);         // its own, earlier
  EXPECT_EQ(ten.ForStage(9, 0.6), 0.6 * 10);  // the share, earlier
  EXPECT_EQ(ten.ForStage(0), 10);             // the whole limit by default
}

TEST(TimeLimit, LeftIsWhatRemainsAndZeroWithoutALimit) {
  EXPECT_EQ(TimeLimit{0}.Left(), 0);
  const double left = TimeLimit{100}.Left();
  EXPECT_GT(left, 99);
  EXPECT_LE(left, 100);
  EXPECT_LT((TimeLimit{1.0, StopClock::now() - std::chrono::seconds(3)}.Left()), -1.9);  // overrun: negative
}

}  // namespace
}  // namespace pushgrasp
