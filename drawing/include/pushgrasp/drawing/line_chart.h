// A line chart: one or more panels side by side, each with lines and optional bands (e.g. the
// quartiles around a median), linear or logarithmic axes, and one legend for all.
#pragma once

#include <limits>
#include <string>
#include <vector>

namespace pushgrasp {

struct LineSeries {
  std::string name;  // the legend's entry; equal names in different panels share a colour
  std::vector<double> x, y;
  std::vector<double> low, high;  // a band around the line: empty, or one value per point
  // Empty, or one per point: each point gets a marker and its label beside it (e.g. a sensor's name).
  std::vector<std::string> labels;
};

struct ChartPanel {
  std::string title;
  std::string x_label, y_label;  // with their units
  bool log_x = false, log_y = false;  // a log axis needs values > 0
  std::vector<LineSeries> series;
  // A fixed y range (linear axes, y_min < y_max), e.g. a zoom on qualities above 0.95; the lines are
  // clipped to it. NaN: from the data, from 0.
  double y_min = std::numeric_limits<double>::quiet_NaN(), y_max = std::numeric_limits<double>::quiet_NaN();
};

struct LineChart {
  std::string title, subtitle;
  std::vector<ChartPanel> panels;  // left to right, at least one
};

// Writes the chart as PNG, SVG or PDF by the path's extension. Each line is one stroked path and
// each band one filled path. Throws InputError for inconsistent series (sizes, a value <= 0 on a log
// axis, no finite point), a bad extension or an unwritable file.
void WriteLineChart(const LineChart& chart, const std::string& path);

}  // namespace pushgrasp
