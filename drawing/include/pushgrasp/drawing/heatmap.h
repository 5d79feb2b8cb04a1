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
};

// Writes the heatmap as PNG, SVG or PDF by the path's extension. Each cell is one solid-colour
// filled path (and the only ones: the background is a paint and the scale bar a gradient), which is
// what the tests count. Throws InputError for a bad grid, extension or unwritable file.
void WriteHeatmap(const Heatmap& map, const std::string& path);

}  // namespace pushgrasp
