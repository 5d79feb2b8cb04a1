// The drawing module's one cairo code path and its shared look: a page drawn by one function onto a
// PNG, SVG or PDF surface (or into PNG bytes), and the pieces every picture uses — fonts, titles,
// the viridis colour map and its scale bar, axes with ticks.
#pragma once

#include <cairo.h>

#include <functional>
#include <string>
#include <vector>

#include "pushgrasp/drawing/image_format.h"
#include "pushgrasp/evaluator/geometry.h"

namespace pushgrasp {

inline constexpr double kPngScale = 1.5;  // PNG pixels per point
inline constexpr const char* kFont = "DejaVu Sans";

// Draws one page on a fresh cairo context whose units are points.
using DrawPage = std::function<void(cairo_t*)>;

// Writes a width × height [pt] page in `format`. Throws InputError naming the path if it cannot.
void WritePage(const std::string& path, ImageFormat format, double width, double height, const DrawPage& draw);
// The page as PNG bytes (for data: URIs).
std::string PagePng(double width, double height, const DrawPage& draw);
// A PDF with one page per call of `draw(cr, page)`, page = 0 … pages − 1.
void WritePdfPages(const std::string& path, double width, double height, int pages,
                   const std::function<void(cairo_t*, int)>& draw);

struct Rgb {
  double r = 0, g = 0, b = 0;  // in [0, 1]
};
inline Rgb Hex(unsigned rgb) { return {((rgb >> 16) & 255) / 255.0, ((rgb >> 8) & 255) / 255.0, (rgb & 255) / 255.0}; }
void SetColour(cairo_t* cr, const Rgb& colour, double alpha = 1);
// Viridis: perceptually even and readable in grey, so values compare by eye. `value` in [0, 1].
Rgb Viridis(double value);
// Distinct colours for lines (Tableau 10), by index.
Rgb LineColour(int index);

// The scene colours: every picture of a part and a gripper uses them.
inline const Rgb kPartColour = Hex(0x4C78A8);   // filled part pieces
inline const Rgb kPartEdge = Hex(0x1F3B5C);     // the part's outline
inline const Rgb kJaw1Colour = Hex(0xE45756);   // the pushing jaw
inline const Rgb kJaw2Colour = Hex(0x6B6B6B);   // the closing jaw
inline const Rgb kSuccessColour = Hex(0x2E9E44);
inline const Rgb kFailureColour = Hex(0xC62828);

enum class Align { kLeft, kCenter, kRight };
// Text with its baseline's anchor at (x, y); lines split at '\n' go downward.
void Text(cairo_t* cr, const std::string& text, double x, double y, double size, Align align = Align::kLeft,
          bool bold = false);
// Text turned a quarter counter-clockwise, centred on (x, y).
void VerticalText(cairo_t* cr, const std::string& text, double x, double y, double size);
double TextWidth(cairo_t* cr, const std::string& text, double size, bool bold = false);
void Line(cairo_t* cr, double x0, double y0, double x1, double y1);

// White background, then the bold title and the subtitle centred at the top of a page `width` wide.
void PageHeader(cairo_t* cr, double width, const std::string& title, const std::string& subtitle);

// A vertical viridis scale bar from `bottom` (value lo) to `top` (hi), ticked, with its label.
void ColourBar(cairo_t* cr, double x, double top, double bottom, const std::string& label, double lo = 0,
               double hi = 1);

// About `count` round tick values covering [lo, hi] (1, 2, 5 × 10^k steps); on a log axis the powers
// of ten (with 2 and 5 between them when there are few).
std::vector<double> Ticks(double lo, double hi, int count, bool log = false);
std::string TickLabel(double value);  // "%g", but "-0" prints as "0"

// A linear or logarithmic map from data values to page coordinates.
struct Scale {
  double lo = 0, hi = 1;            // data range
  double page_lo = 0, page_hi = 1;  // where lo and hi land
  bool log = false;
  double operator()(double value) const;
};

// A frame around the plot area with ticks and tick labels on the left and bottom edges, and the
// axis labels (which should carry the unit).
void Axes(cairo_t* cr, const Scale& x, const Scale& y, const std::vector<double>& x_ticks,
          const std::vector<double>& y_ticks, const std::string& x_label, const std::string& y_label);

// Fills and strokes of polygons given in page coordinates.
void PolygonPath(cairo_t* cr, const std::vector<Vec2>& points);

// A length of 1, 2 or 5 × 10^k, at most `at_most` (> 0): for scale bars.
double RoundLength(double at_most);

// Standard base64 (RFC 4648) of `bytes`, for data: URIs.
std::string Base64(const std::string& bytes);

// printf into a std::string.
std::string Format(const char* format, ...) __attribute__((format(printf, 1, 2)));

}  // namespace pushgrasp
