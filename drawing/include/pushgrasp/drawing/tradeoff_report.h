// The trade-off study's pictures and report (`pushgrasp tradeoff`, docs/tradeoff.md): the frontier
// chart, the heatmaps of a grid, and one self-contained HTML page (the pictures as PNGs in data: URIs)
// with the recommendation, the inverse queries and the table of levels. Plain numbers in, so that
// drawing needs nothing of the planner.
#pragma once

#include <cstddef>
#include <limits>
#include <map>
#include <ostream>
#include <string>
#include <vector>

#include "pushgrasp/drawing/heatmap.h"
#include "pushgrasp/drawing/line_chart.h"

namespace pushgrasp {

struct TradeoffReportLevel {
  std::string name;  // the sensor's name or the grid cell's
  double position_std = 0, orientation_std_deg = 0, along_axis_std = 0;
  std::string best_id;
  std::string found_at;  // where the best grasp was chosen: a level's name, "--grasp" or "target <q>"
  double quality = 0, ci_low = 0, ci_high = 1;  // the best's, 95% interval
  double fixed_quality = 0, fixed_ci_low = 0, fixed_ci_high = 1;
  double time_per_pick_s = std::numeric_limits<double>::quiet_NaN();  // sensors only
};

struct TradeoffReportInput {
  std::string title;      // the scenario file
  std::string part_name;
  std::string units = "mm";
  double diameter = 1;    // the part's, for the grid's second tick line
  std::string settings;   // one line: candidates, ranking, validation, seed
  std::string fixed_id, fixed_from;  // the fixed grasp and why it is fixed
  // A grid (positions × orientations_deg, position-major as `levels`) or, if both are empty, sensors.
  std::vector<double> positions, orientations_deg;
  std::vector<TradeoffReportLevel> levels;
  std::vector<std::size_t> table_order;  // the table's rows (sensors: by time per pick)
  std::vector<std::string> targets;      // one sentence per inverse query
  std::vector<double> contours;          // the heatmap's iso-quality lines (the targets)
  int digits = 3;                        // decimals of the heatmap's cell labels
  bool Grid() const { return !positions.empty(); }
};

// The frontier: the best quality and the fixed grasp's against the position std (sensors: every
// sensor a named marker) or, for a grid, along its first row and its first column; each beside a zoom
// on qualities 0.95 to 1, where the differences between good levels show.
LineChart TradeoffFrontier(const TradeoffReportInput& input);
// A grid's two heatmaps: the best quality (with the contours) and which grasp is best where.
Heatmap TradeoffQualityMap(const TradeoffReportInput& input);
Heatmap TradeoffWinnerMap(const TradeoffReportInput& input);
// The recommendation in one sentence: for sensors, the one with the shortest expected time per
// successful pick, why, and at what time; for a grid, the most accurate level's answer and the best
// grasp's range.
std::string TradeoffRecommendation(const TradeoffReportInput& input);
// Writes tradeoff.html to `html`: `pngs` maps "frontier", "heatmap", "winners" to the PNG files to embed.
void WriteTradeoffReport(std::ostream& html, const TradeoffReportInput& input,
                         const std::map<std::string, std::string>& pngs);

}  // namespace pushgrasp
