// `pushgrasp plan`'s report.html from what ran: the CLI (plan --out) and the workbench (its report
// download) call the same function, so that both give the same page.
#pragma once

#include <string>
#include <vector>

#include "pushgrasp/candidates/candidate.h"
#include "pushgrasp/planner/plan.h"
#include "pushgrasp/scenario/config.h"

namespace pushgrasp {

// "2.52 (fails at 2.64)": a tied grasp's breaking scale and the failing scale that brackets it.
std::string BreakingText(const BreakingScale& breaking);

// The report's settings: `command_line`, then the scenario as it ran (EffectiveJson with the plan's
// options: every --set applied, what plan.json's record holds) and the effective options in a line.
// Made from what ran only, never from a file read again, so that a replayed plan shows the original's.
std::string PlanSettingsText(const Scenario& scenario, const PlanOptions& options, const std::string& command_line);

// report.html's bytes for `result`, the plan of `candidates` in `scenario` with `options` and run by
// `command_line`. Simulates the best grasp at its nominal pose and on samples 0…7 of options.seed
// (the outcome strip); the rest is `result` as it is.
std::string PlanReport(const Scenario& scenario, const PlanOptions& options, const PlanResult& result,
                       const std::vector<Candidate>& candidates, const std::string& command_line);

}  // namespace pushgrasp
