// Draws a Heatmap: cells in viridis, tick labels, axis labels, a colour scale bar and a title.
#include "pushgrasp/drawing/heatmap.h"

#include <algorithm>
#include <cmath>

#include "canvas.h"
#include "pushgrasp/evaluator/error.h"

namespace pushgrasp {
namespace {

constexpr double kWidth = 820, kHeight = 660;  // page, in points
// Plot area.
constexpr double kLeft = 100, kTop = 78, kRight = kWidth - 160, kBottom = kHeight - 100;

void Draw(cairo_t* cr, const Heatmap& map) {
  PageHeader(cr, kWidth, map.title, map.subtitle);

  const double cell_w = (kRight - kLeft) / map.columns, cell_h = (kBottom - kTop) / map.rows;
  const double label_size = std::clamp(std::min(cell_w, cell_h) * 0.26, 6.0, 12.0);
  for (int c = 0; c < map.columns; ++c) {
    for (int r = 0; r < map.rows; ++r) {
      const double value = map.values[static_cast<std::size_t>(c * map.rows + r)];
      const double x = kLeft + c * cell_w, y = kBottom - (r + 1) * cell_h;
      const Rgb colour = Viridis(value);
      SetColour(cr, colour);
      cairo_rectangle(cr, x + 0.5, y + 0.5, cell_w - 1, cell_h - 1);  // a hairline gap between cells
      cairo_fill(cr);
      if (map.annotate && std::isfinite(value)) {
        const double grey = 0.30 * colour.r + 0.59 * colour.g + 0.11 * colour.b;
        const double ink = grey > 0.5 ? 0 : 1;
        cairo_set_source_rgb(cr, ink, ink, ink);
        Text(cr, Format("%.2f", value), x + cell_w / 2, y + cell_h / 2 + label_size * 0.35, label_size,
             Align::kCenter);
      }
    }
  }

  // Frame, ticks and labels.
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 1);
  cairo_rectangle(cr, kLeft, kTop, kRight - kLeft, kBottom - kTop);
  cairo_stroke(cr);
  const double tick_size = std::clamp(cell_w * 0.2, 7.0, 10.5);
  for (int c = 0; c < map.columns && c < static_cast<int>(map.x_ticks.size()); ++c) {
    const double x = kLeft + (c + 0.5) * cell_w;
    Line(cr, x, kBottom, x, kBottom + 5);
    Text(cr, map.x_ticks[static_cast<std::size_t>(c)], x, kBottom + 18, tick_size, Align::kCenter);
  }
  Text(cr, map.x_label, (kLeft + kRight) / 2, kBottom + 62, 13, Align::kCenter);
  for (int r = 0; r < map.rows && r < static_cast<int>(map.y_ticks.size()); ++r) {
    const double y = kBottom - (r + 0.5) * cell_h;
    Line(cr, kLeft - 5, y, kLeft, y);
    Text(cr, map.y_ticks[static_cast<std::size_t>(r)], kLeft - 8, y + 4, 10.5, Align::kRight);
  }
  VerticalText(cr, map.y_label, kLeft - 62, (kTop + kBottom) / 2, 13);
  ColourBar(cr, kRight + 28, kTop, kBottom, map.scale_label);
}

}  // namespace

void WriteHeatmap(const Heatmap& map, const std::string& path) {
  const ImageFormat format = RequireImageFormat("heatmap", path);
  if (map.columns < 1 || map.rows < 1 ||
      map.values.size() != static_cast<std::size_t>(map.columns) * static_cast<std::size_t>(map.rows))
    throw InputError("heatmap: the values do not fill a grid of at least 1 x 1");
  WritePage(path, format, kWidth, kHeight, [&](cairo_t* cr) { Draw(cr, map); });
}

}  // namespace pushgrasp
