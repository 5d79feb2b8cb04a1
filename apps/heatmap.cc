// Draws a Heatmap with cairo: cells in a viridis-like colour map, tick labels, axis labels, a colour
// scale bar labelled 0–1 and a title. The same drawing serves the SVG and the PNG surface.
#include "heatmap.h"

#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "pushgrasp/evaluator/error.h"

namespace pushgrasp {
namespace {

constexpr double kWidth = 820, kHeight = 660;  // page, in points
constexpr double kPngScale = 1.5;              // PNG pixels per point
// Plot area.
constexpr double kLeft = 100, kTop = 78, kRight = kWidth - 160, kBottom = kHeight - 100;
constexpr const char* kFont = "DejaVu Sans";

struct Rgb {
  double r, g, b;
};
// Viridis at 0, 0.1, …, 1: perceptually even, readable in grey, so values compare by eye.
// clang-format off
constexpr std::array<Rgb, 11> kViridis = {{
    {68, 1, 84},    {72, 36, 117},  {65, 68, 135},  {53, 95, 141},  {42, 120, 142}, {33, 145, 140},
    {34, 168, 132}, {68, 191, 112}, {122, 209, 81}, {189, 223, 38}, {253, 231, 37}}};
// clang-format on

Rgb Colour(double value) {
  const double t = std::clamp(std::isfinite(value) ? value : 0.0, 0.0, 1.0) * (kViridis.size() - 1);
  const std::size_t i = std::min<std::size_t>(static_cast<std::size_t>(t), kViridis.size() - 2);
  const double f = t - static_cast<double>(i);
  const Rgb& a = kViridis[i];
  const Rgb& b = kViridis[i + 1];
  return {(a.r + f * (b.r - a.r)) / 255, (a.g + f * (b.g - a.g)) / 255, (a.b + f * (b.b - a.b)) / 255};
}

enum class Align { kLeft, kCenter, kRight };

// Text with its baseline's anchor at (x, y); several lines split at '\n' go downward.
void Text(cairo_t* cr, const std::string& text, double x, double y, double size, Align align,
          bool bold = false) {
  cairo_select_font_face(cr, kFont, CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
  std::size_t begin = 0;
  for (int line = 0; begin <= text.size(); ++line) {
    std::size_t end = text.find('\n', begin);
    if (end == std::string::npos) end = text.size();
    const std::string piece = text.substr(begin, end - begin);
    cairo_text_extents_t extents;
    cairo_text_extents(cr, piece.c_str(), &extents);
    const double dx = align == Align::kLeft     ? 0
                      : align == Align::kCenter ? extents.x_advance / 2
                                                : extents.x_advance;
    cairo_move_to(cr, x - dx, y + line * size * 1.25);
    cairo_show_text(cr, piece.c_str());
    begin = end + 1;
  }
}

// Text turned a quarter counter-clockwise, centred on (x, y).
void VerticalText(cairo_t* cr, const std::string& text, double x, double y, double size) {
  cairo_save(cr);
  cairo_translate(cr, x, y);
  cairo_rotate(cr, -std::numbers::pi / 2);
  Text(cr, text, 0, 0, size, Align::kCenter);
  cairo_restore(cr);
}

void Line(cairo_t* cr, double x0, double y0, double x1, double y1) {
  cairo_move_to(cr, x0, y0);
  cairo_line_to(cr, x1, y1);
  cairo_stroke(cr);
}

void Draw(cairo_t* cr, const Heatmap& map) {
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_set_source_rgb(cr, 0, 0, 0);
  Text(cr, map.title, kWidth / 2, 30, 17, Align::kCenter, true);
  Text(cr, map.subtitle, kWidth / 2, 52, 11.5, Align::kCenter);

  const double cell_w = (kRight - kLeft) / map.columns, cell_h = (kBottom - kTop) / map.rows;
  const double label_size = std::clamp(std::min(cell_w, cell_h) * 0.26, 6.0, 12.0);
  for (int c = 0; c < map.columns; ++c) {
    for (int r = 0; r < map.rows; ++r) {
      const double value = map.values[static_cast<std::size_t>(c * map.rows + r)];
      const double x = kLeft + c * cell_w, y = kBottom - (r + 1) * cell_h;
      const Rgb colour = Colour(value);
      cairo_set_source_rgb(cr, colour.r, colour.g, colour.b);
      cairo_rectangle(cr, x + 0.5, y + 0.5, cell_w - 1, cell_h - 1);  // a hairline gap between cells
      cairo_fill(cr);
      if (map.annotate && std::isfinite(value)) {
        const double grey = 0.30 * colour.r + 0.59 * colour.g + 0.11 * colour.b;
        const double ink = grey > 0.5 ? 0 : 1;
        cairo_set_source_rgb(cr, ink, ink, ink);
        char text[16];
        std::snprintf(text, sizeof text, "%.2f", value);
        Text(cr, text, x + cell_w / 2, y + cell_h / 2 + label_size * 0.35, label_size, Align::kCenter);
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

  // Colour scale bar, 0 at the bottom and 1 at the top.
  const double bar_x = kRight + 28, bar_w = 22;
  cairo_pattern_t* gradient = cairo_pattern_create_linear(0, kBottom, 0, kTop);
  for (std::size_t i = 0; i < kViridis.size(); ++i) {
    const Rgb& c = kViridis[i];
    cairo_pattern_add_color_stop_rgb(gradient, static_cast<double>(i) / (kViridis.size() - 1), c.r / 255,
                                     c.g / 255, c.b / 255);
  }
  cairo_rectangle(cr, bar_x, kTop, bar_w, kBottom - kTop);
  cairo_set_source(cr, gradient);
  cairo_fill(cr);
  cairo_pattern_destroy(gradient);
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_rectangle(cr, bar_x, kTop, bar_w, kBottom - kTop);
  cairo_stroke(cr);
  for (int i = 0; i <= 4; ++i) {
    const double value = i / 4.0, y = kBottom - value * (kBottom - kTop);
    Line(cr, bar_x + bar_w, y, bar_x + bar_w + 5, y);
    char text[16];
    std::snprintf(text, sizeof text, "%g", value);
    Text(cr, text, bar_x + bar_w + 8, y + 4, 10.5, Align::kLeft);
  }
  VerticalText(cr, map.scale_label, bar_x + bar_w + 62, (kTop + kBottom) / 2, 13);
}

void Check(const Heatmap& map) {
  if (map.columns < 1 || map.rows < 1 ||
      map.values.size() != static_cast<std::size_t>(map.columns) * static_cast<std::size_t>(map.rows))
    throw InputError("heatmap: the values do not fill a grid of at least 1 x 1");
}

void CheckStatus(cairo_status_t status, const std::string& path) {
  if (status != CAIRO_STATUS_SUCCESS)
    throw InputError("cannot write " + path + ": " + cairo_status_to_string(status));
}

}  // namespace

void WriteHeatmapSvg(const Heatmap& map, const std::string& path) {
  Check(map);
  cairo_surface_t* surface = cairo_svg_surface_create(path.c_str(), kWidth, kHeight);
  cairo_t* cr = cairo_create(surface);
  Draw(cr, map);
  cairo_destroy(cr);
  cairo_surface_finish(surface);  // the SVG is written here
  const cairo_status_t status = cairo_surface_status(surface);
  cairo_surface_destroy(surface);
  CheckStatus(status, path);
}

void WriteHeatmapPng(const Heatmap& map, const std::string& path) {
  Check(map);
  cairo_surface_t* surface = cairo_image_surface_create(
      CAIRO_FORMAT_RGB24, static_cast<int>(kWidth * kPngScale), static_cast<int>(kHeight * kPngScale));
  cairo_t* cr = cairo_create(surface);
  cairo_scale(cr, kPngScale, kPngScale);
  Draw(cr, map);
  cairo_destroy(cr);
  const cairo_status_t status = cairo_surface_write_to_png(surface, path.c_str());
  cairo_surface_destroy(surface);
  CheckStatus(status, path);
}

}  // namespace pushgrasp
