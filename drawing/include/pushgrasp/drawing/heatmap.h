// A heatmap of values in [0, 1] over a grid (the sweep's picture, like the paper's Fig. 2).
#pragma once

#include <string>
#include <vector>

namespace pushgrasp {

struct Heatmap {
  std::string title, subtitle;  // the title names the part, the subtitle the grasp and the settings
  std::string x_label, y_label, scale_label;  // with their units
  std::vector<std::string> x_ticks;  // one per column, left to right; '\n' starts a second line
  std::vector<std::string> y_ticks;  // one per row, bottom to top
  int columns = 0, rows = 0;
  std::vector<double> values;  // values[column * rows + row], in [0, 1]
  bool annotate = true;        // print each cell's value in it
  double lo = 0, hi = 1;       // the colour scale's range, lo < hi in [0, 1]; values outside take its ends
  int digits = 2;              // decimals of the cell labels, 0..6 (3 tells 0.985 from 0.99)
  // Iso-value lines (e.g. at a target quality): drawn along the cell edges between a cell >= the value
  // and its neighbour below it, each labelled in the legend under the scale.
  std::vector<double> contours;
  // Optional, per cell like `values`: colour by category (distinct colours, no scale bar) and print
  // `labels` instead of the values (e.g. which grasp wins where).
  std::vector<int> categories;
  std::vector<std::string> labels;
};

// One cell edge of an iso-value line: between cell (column, row) and its right neighbour (`right`)
// or the cell above it; the cells on its two sides lie on either side of the level (>= and <).
struct ContourEdge {
  int column = 0, row = 0;
  bool right = false;
  bool operator==(const ContourEdge&) const = default;
};
// The edges the contour at `level` is drawn along, column by column, bottom to top (the grid's
// border is never one).
std::vector<ContourEdge> ContourEdges(const Heatmap& map, double level);

// Writes the heatmap as PNG, SVG or PDF by the path's extension. Each cell is one solid-colour
// filled path (and the only ones: the background is a paint and the scale bar a gradient), which is
// what the tests count; contours are stroked paths. Throws InputError for a bad grid, extension or unwritable file.
void WriteHeatmap(const Heatmap& map, const std::string& path);

}  // namespace pushgrasp
