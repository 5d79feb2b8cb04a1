// Draws a Heatmap: cells in viridis (or by category), tick labels, axis labels, iso-value contours,
// a colour scale bar and a title.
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
const Rgb kContourColour = Hex(0xE8173A);  // red: stands out on every viridis shade

double Value(const Heatmap& map, int c, int r) { return map.values[static_cast<std::size_t>(c * map.rows + r)]; }

// The contour at `level` as one stroked path along its cell edges.
void Contour(cairo_t* cr, const Heatmap& map, double level, double cell_w, double cell_h) {
  for (const ContourEdge& e : ContourEdges(map, level)) {
    const double x = kLeft + e.column * cell_w, y = kBottom - (e.row + 1) * cell_h;
    cairo_move_to(cr, e.right ? x + cell_w : x, y);
    cairo_line_to(cr, x + cell_w, e.right ? y + cell_h : y);
  }
  cairo_stroke(cr);
}

void Draw(cairo_t* cr, const Heatmap& map) {
  PageHeader(cr, kWidth, map.title, map.subtitle);

  const bool by_category = !map.categories.empty();
  const double cell_w = (kRight - kLeft) / map.columns, cell_h = (kBottom - kTop) / map.rows;
  const double label_size = std::clamp(std::min(cell_w, cell_h) * (map.digits > 2 ? 0.22 : 0.26), 6.0, 12.0);
  for (int c = 0; c < map.columns; ++c) {
    for (int r = 0; r < map.rows; ++r) {
      const std::size_t k = static_cast<std::size_t>(c * map.rows + r);
      const double value = map.values[k];
      const double x = kLeft + c * cell_w, y = kBottom - (r + 1) * cell_h;
      const Rgb colour = by_category ? LineColour(map.categories[k])
                                     : Viridis(std::clamp((value - map.lo) / (map.hi - map.lo), 0.0, 1.0));
      SetColour(cr, colour);
      cairo_rectangle(cr, x + 0.5, y + 0.5, cell_w - 1, cell_h - 1);  // a hairline gap between cells
      cairo_fill(cr);
      const std::string label = !map.labels.empty() ? map.labels[k]
                                : std::isfinite(value) ? Format("%.*f", map.digits, value)
                                                       : "";
      if (map.annotate && !label.empty()) {
        const double grey = 0.30 * colour.r + 0.59 * colour.g + 0.11 * colour.b;
        const double ink = grey > 0.5 ? 0 : 1;
        cairo_set_source_rgb(cr, ink, ink, ink);
        Text(cr, label, x + cell_w / 2, y + cell_h / 2 + label_size * 0.35, label_size, Align::kCenter);
      }
    }
  }

  // Contours, dashed differently so that several can be told apart.
  SetColour(cr, kContourColour);
  cairo_set_line_width(cr, 3);
  for (std::size_t i = 0; i < map.contours.size(); ++i) {
    const double dash[] = {9.0, 4.0 * static_cast<double>(i)};
    cairo_set_dash(cr, dash, i == 0 ? 0 : 2, 0);
    Contour(cr, map, map.contours[i], cell_w, cell_h);
  }
  cairo_set_dash(cr, nullptr, 0, 0);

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
  if (!by_category) ColourBar(cr, kRight + 28, kTop, kBottom, map.scale_label, map.lo, map.hi);
  for (std::size_t i = 0; i < map.contours.size(); ++i) {  // the contours' legend, under the scale
    const double y = kBottom + 30 + 16 * static_cast<double>(i);
    SetColour(cr, kContourColour);
    cairo_set_line_width(cr, 3);
    const double dash[] = {9.0, 4.0 * static_cast<double>(i)};
    cairo_set_dash(cr, dash, i == 0 ? 0 : 2, 0);
    Line(cr, kRight + 20, y, kRight + 50, y);
    cairo_set_dash(cr, nullptr, 0, 0);
    cairo_set_source_rgb(cr, 0, 0, 0);
    Text(cr, Format("q = %g", map.contours[i]), kRight + 56, y + 4, 10.5);
  }
}

}  // namespace

std::vector<ContourEdge> ContourEdges(const Heatmap& map, double level) {
  const auto above = [&](int c, int r) { return Value(map, c, r) >= level; };
  std::vector<ContourEdge> edges;
  for (int c = 0; c < map.columns; ++c) {
    for (int r = 0; r < map.rows; ++r) {
      if (c + 1 < map.columns && above(c, r) != above(c + 1, r)) edges.push_back({c, r, true});
      if (r + 1 < map.rows && above(c, r) != above(c, r + 1)) edges.push_back({c, r, false});
    }
  }
  return edges;
}

void WriteHeatmap(const Heatmap& map, const std::string& path) {
  const ImageFormat format = RequireImageFormat("heatmap", path);
  const std::size_t cells = static_cast<std::size_t>(map.columns) * static_cast<std::size_t>(map.rows);
  if (map.columns < 1 || map.rows < 1 || map.values.size() != cells)
    throw InputError("heatmap: the values do not fill a grid of at least 1 x 1");
  if ((!map.categories.empty() && map.categories.size() != cells) || (!map.labels.empty() && map.labels.size() != cells))
    throw InputError("heatmap: categories and labels need one entry per cell");
  if (!(map.lo >= 0 && map.lo < map.hi && map.hi <= 1))
    throw InputError("heatmap: the colour range must be lo < hi within [0, 1]");
  if (map.digits < 0 || map.digits > 6) throw InputError("heatmap: digits must be 0..6");
  WritePage(path, format, kWidth, kHeight, [&](cairo_t* cr) { Draw(cr, map); });
}

}  // namespace pushgrasp
