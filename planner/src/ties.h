// The plan's tie rule, apart from the public API (plan.h, bandit.h) so that the tests can check it on
// counts and grasps of their own.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "pushgrasp/planner/bandit.h"
#include "pushgrasp/planner/plan.h"

namespace pushgrasp {

// The secondary score's keys, in the order `rule` compares them: "breaking_scale", "robustness",
// "epsilon", "com_offset".
std::vector<std::string_view> TieBreakKeys(TieBreak rule);
// Indices of the grasps whose validation interval overlaps that of the best (the highest validated
// quality, the first listed on equal quality), the best first.
std::vector<int> TiedWithBest(const std::vector<ValidatedGrasp>& grasps);
struct TieBreakChoice {
  int chosen = 0;          // index into the grasps
  std::string decided_by;  // the key that singled it out; "quality" if every key was equal
};
// The tied grasp with the best secondary score: the keys of `rule` compared in order (higher
// breaking scale, robustness and ε, lower offset; not measured counts as worst), each narrowing the
// field to the grasps that share its best value; the first listed of those left. `tied` as
// TiedWithBest gives it, rule not kNone.
TieBreakChoice BreakTie(const std::vector<ValidatedGrasp>& grasps, const std::vector<int>& tied, TieBreak rule);

// The breaking scales (plan.h) of grasps 0 … grasps−1, searched one after another: evaluate(k, s)
// gives grasp k's quality at s × the uncertainty, and s passes if the 95% lower bound of the success
// it counts (QualityResult::chosen_interval: the lift's where the lift decides) reaches `target`. A
// grasp whose failing scale is no more than the largest breaking scale found so far can no longer win
// (nor tie); its search stops there. So the grasps with the largest breaking scale, and
// it, do not depend on the order; the others' brackets do.
std::vector<BreakingScale> BreakingScales(int grasps, const std::function<QualityResult(int, double)>& evaluate,
                                          double target);
// The most failures of `samples` whose Wilson 95% lower bound still reaches `target` (−1 if none):
// an evaluation of that many samples fails the target once more of them fail, and so does one stopped
// there (QualityOptions::failure_limit), whose bound, over fewer samples, is lower still.
std::int64_t MostFailuresPassing(std::int64_t samples, double target);

// The ranking's recommendation under the same rule (the `rank` command, docs/rank.md). Tied with the
// recommended arm are the arms among the ranking's first `most` whose 95% posterior interval overlaps
// its interval (arms never pulled excluded); the recommended arm first.
std::vector<int> TiedArms(const RankSummary& ranking, int most);

}  // namespace pushgrasp
