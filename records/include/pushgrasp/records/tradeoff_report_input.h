// What tradeoff's report and frontier draw (drawing/tradeoff_report.h) of a finished study: one
// function for the CLI's tradeoff.html and the workbench's sensing study, so that both show the same.
#pragma once

#include <vector>

#include "pushgrasp/drawing/tradeoff_report.h"
#include "pushgrasp/records/results_json.h"
#include "pushgrasp/scenario/config.h"

namespace pushgrasp {

// The study's levels, fixed grasp, inverse queries (`targets`, also the heatmap's contours) and its
// settings line (candidates, ranking, validation, seed), as numbers for the drawing.
TradeoffReportInput TradeoffReportOf(const Scenario& scenario, const TradeoffOptions& options,
                                     const TradeoffSetup& setup, const TradeoffResult& result,
                                     const std::vector<double>& targets);

}  // namespace pushgrasp
