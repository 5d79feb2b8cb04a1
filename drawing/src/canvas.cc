// The cairo surfaces behind every picture, and the shared look (see canvas.h).
#include "canvas.h"

#include <cairo-pdf.h>
#include <cairo-svg.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdarg>
#include <cstdint>
#include <cstdio>
#include <numbers>

#include "pushgrasp/evaluator/error.h"

namespace pushgrasp {

std::optional<ImageFormat> ImageFormatOf(const std::string& path) {
  const std::size_t dot = path.find_last_of('.');
  if (dot == std::string::npos || path.find('/', dot) != std::string::npos) return std::nullopt;
  std::string extension = path.substr(dot + 1);
  for (char& c : extension) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (extension == "png") return ImageFormat::kPng;
  if (extension == "svg") return ImageFormat::kSvg;
  if (extension == "pdf") return ImageFormat::kPdf;
  return std::nullopt;
}

ImageFormat RequireImageFormat(const std::string& what, const std::string& path) {
  const std::optional<ImageFormat> format = ImageFormatOf(path);
  if (!format) throw InputError(what + " " + path + ": must end in .png, .svg or .pdf");
  return *format;
}

namespace {

void CheckStatus(cairo_status_t status, const std::string& path) {
  if (status != CAIRO_STATUS_SUCCESS)
    throw InputError("cannot write " + path + ": " + cairo_status_to_string(status));
}

// A context with the same text rendering on every surface and at any point of a process: cairo
// otherwise takes hinting from the surface and from glyphs cached by earlier drawings (a report
// drawn after a tradeoff's SVG came out different in the last bits of its pixels).
cairo_t* CreateContext(cairo_surface_t* surface) {
  cairo_t* cr = cairo_create(surface);
  cairo_font_options_t* options = cairo_font_options_create();
  cairo_font_options_set_hint_style(options, CAIRO_HINT_STYLE_NONE);
  cairo_font_options_set_hint_metrics(options, CAIRO_HINT_METRICS_OFF);
  cairo_font_options_set_antialias(options, CAIRO_ANTIALIAS_GRAY);
  cairo_set_font_options(cr, options);
  cairo_font_options_destroy(options);
  return cr;
}

// Draws on a vector surface, finishes it (the file is written then) and checks it.
void DrawVector(cairo_surface_t* surface, const std::string& path, const std::function<void(cairo_t*)>& draw) {
  cairo_t* cr = CreateContext(surface);
  draw(cr);
  cairo_destroy(cr);
  cairo_surface_finish(surface);
  const cairo_status_t status = cairo_surface_status(surface);
  cairo_surface_destroy(surface);
  CheckStatus(status, path);
}

cairo_surface_t* DrawImage(double width, double height, const DrawPage& draw) {
  cairo_surface_t* surface = cairo_image_surface_create(
      CAIRO_FORMAT_RGB24, static_cast<int>(std::ceil(width * kPngScale)), static_cast<int>(std::ceil(height * kPngScale)));
  cairo_t* cr = CreateContext(surface);
  cairo_scale(cr, kPngScale, kPngScale);
  draw(cr);
  cairo_destroy(cr);
  return surface;
}

cairo_status_t AppendBytes(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

}  // namespace

void WritePage(const std::string& path, ImageFormat format, double width, double height, const DrawPage& draw) {
  switch (format) {
    case ImageFormat::kSvg:
      DrawVector(cairo_svg_surface_create(path.c_str(), width, height), path, draw);
      return;
    case ImageFormat::kPdf:
      DrawVector(cairo_pdf_surface_create(path.c_str(), width, height), path, draw);
      return;
    case ImageFormat::kPng: {
      cairo_surface_t* surface = DrawImage(width, height, draw);
      const cairo_status_t status = cairo_surface_write_to_png(surface, path.c_str());
      cairo_surface_destroy(surface);
      CheckStatus(status, path);
      return;
    }
  }
}

std::string PagePng(double width, double height, const DrawPage& draw) {
  cairo_surface_t* surface = DrawImage(width, height, draw);
  std::string bytes;
  const cairo_status_t status = cairo_surface_write_to_png_stream(surface, AppendBytes, &bytes);
  cairo_surface_destroy(surface);
  CheckStatus(status, "a PNG image in memory");
  return bytes;
}

void WritePdfPages(const std::string& path, double width, double height, int pages,
                   const std::function<void(cairo_t*, int)>& draw) {
  DrawVector(cairo_pdf_surface_create(path.c_str(), width, height), path, [&](cairo_t* cr) {
    for (int page = 0; page < pages; ++page) {
      cairo_save(cr);
      draw(cr, page);
      cairo_restore(cr);
      cairo_show_page(cr);
    }
  });
}

void SetColour(cairo_t* cr, const Rgb& colour, double alpha) {
  cairo_set_source_rgba(cr, colour.r, colour.g, colour.b, alpha);
}

namespace {
// Viridis at 0, 0.1, …, 1.
// clang-format off
constexpr std::array<unsigned, 11> kViridis = {
    0x440154, 0x482475, 0x414487, 0x355F8D, 0x2A788E, 0x21918C, 0x22A884, 0x44BF70, 0x7AD151, 0xBDDF26, 0xFDE725};
constexpr std::array<unsigned, 10> kTableau = {
    0x4E79A7, 0xF28E2B, 0xE15759, 0x76B7B2, 0x59A14F, 0xEDC948, 0xB07AA1, 0xFF9DA7, 0x9C755F, 0xBAB0AC};
// clang-format on
}  // namespace

Rgb Viridis(double value) {
  const double t = std::clamp(std::isfinite(value) ? value : 0.0, 0.0, 1.0) * (kViridis.size() - 1);
  const std::size_t i = std::min<std::size_t>(static_cast<std::size_t>(t), kViridis.size() - 2);
  const double f = t - static_cast<double>(i);
  const Rgb a = Hex(kViridis[i]), b = Hex(kViridis[i + 1]);
  return {a.r + f * (b.r - a.r), a.g + f * (b.g - a.g), a.b + f * (b.b - a.b)};
}

Rgb LineColour(int index) { return Hex(kTableau[static_cast<std::size_t>(index) % kTableau.size()]); }

namespace {
void SelectFont(cairo_t* cr, double size, bool bold) {
  cairo_select_font_face(cr, kFont, CAIRO_FONT_SLANT_NORMAL, bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
}
}  // namespace

void Text(cairo_t* cr, const std::string& text, double x, double y, double size, Align align, bool bold) {
  SelectFont(cr, size, bold);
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

void VerticalText(cairo_t* cr, const std::string& text, double x, double y, double size) {
  cairo_save(cr);
  cairo_translate(cr, x, y);
  cairo_rotate(cr, -std::numbers::pi / 2);
  Text(cr, text, 0, 0, size, Align::kCenter);
  cairo_restore(cr);
}

double TextWidth(cairo_t* cr, const std::string& text, double size, bool bold) {
  SelectFont(cr, size, bold);
  cairo_text_extents_t extents;
  cairo_text_extents(cr, text.c_str(), &extents);
  return extents.x_advance;
}

void Line(cairo_t* cr, double x0, double y0, double x1, double y1) {
  cairo_move_to(cr, x0, y0);
  cairo_line_to(cr, x1, y1);
  cairo_stroke(cr);
}

void PageHeader(cairo_t* cr, double width, const std::string& title, const std::string& subtitle) {
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_set_source_rgb(cr, 0, 0, 0);
  double title_size = 17;  // shrinks until the title fits the page
  while (title_size > 11 && TextWidth(cr, title, title_size, true) > width - 30) title_size -= 0.5;
  Text(cr, title, width / 2, 30, title_size, Align::kCenter, true);
  // A long subtitle shrinks a little, then breaks in two at the separator that balances the lines best,
  // so that it is never cut off at the page's sides.
  const double room = width - 30;
  for (double size = 11.5; size >= 9.5; size -= 0.5) {
    if (TextWidth(cr, subtitle, size) <= room) {
      Text(cr, subtitle, width / 2, 52, size, Align::kCenter);
      return;
    }
  }
  std::string first, second;  // a comma stays on the first line, other separators go
  double best_width = 1e300;
  for (const std::string separator : {"  ·  ", ", ", " "}) {
    for (std::size_t at = subtitle.find(separator); at != std::string::npos; at = subtitle.find(separator, at + 1)) {
      const std::string a = subtitle.substr(0, at) + (separator == ", " ? "," : ""),
                        b = subtitle.substr(at + separator.size());
      if (const double w = std::max(TextWidth(cr, a, 10.5), TextWidth(cr, b, 10.5)); w < best_width)
        best_width = w, first = a, second = b;
    }
    if (best_width <= room) break;
  }
  if (first.empty()) return Text(cr, subtitle, width / 2, 52, 9.5, Align::kCenter);  // no place to break
  Text(cr, first, width / 2, 48, 10.5, Align::kCenter);
  Text(cr, second, width / 2, 62, 10.5, Align::kCenter);
}

void ColourBar(cairo_t* cr, double x, double top, double bottom, const std::string& label, double lo, double hi) {
  constexpr double kBarWidth = 22;
  cairo_pattern_t* gradient = cairo_pattern_create_linear(0, bottom, 0, top);
  for (std::size_t i = 0; i < kViridis.size(); ++i) {
    const Rgb c = Hex(kViridis[i]);
    cairo_pattern_add_color_stop_rgb(gradient, static_cast<double>(i) / (kViridis.size() - 1), c.r, c.g, c.b);
  }
  cairo_rectangle(cr, x, top, kBarWidth, bottom - top);
  cairo_set_source(cr, gradient);
  cairo_fill(cr);
  cairo_pattern_destroy(gradient);
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 1);
  cairo_rectangle(cr, x, top, kBarWidth, bottom - top);
  cairo_stroke(cr);
  for (int i = 0; i <= 4; ++i) {
    const double value = lo + (hi - lo) * i / 4.0, y = bottom - i / 4.0 * (bottom - top);
    Line(cr, x + kBarWidth, y, x + kBarWidth + 5, y);
    Text(cr, TickLabel(value), x + kBarWidth + 8, y + 4, 10.5, Align::kLeft);
  }
  VerticalText(cr, label, x + kBarWidth + 62, (top + bottom) / 2, 13);
}

std::vector<double> Ticks(double lo, double hi, int count, bool log) {
  std::vector<double> ticks;
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi)) return {lo};
  if (log) {
    const int first = static_cast<int>(std::ceil(std::log10(lo) - 1e-9));
    const int last = static_cast<int>(std::floor(std::log10(hi) + 1e-9));
    // Few decades: 2 and 5 as well, or only 5 when labels such as 10000 and 20000 would touch.
    const std::vector<double> steps = last - first < 2 ? std::vector{1.0, 2.0, 5.0}
                                      : last - first < 3 ? std::vector{1.0, 5.0}
                                                         : std::vector{1.0};
    for (int k = first - 1; k <= last; ++k) {
      for (double m : steps) {
        const double v = m * std::pow(10.0, k);
        if (v >= lo * (1 - 1e-9) && v <= hi * (1 + 1e-9)) ticks.push_back(v);
      }
    }
    return ticks;
  }
  const double raw = (hi - lo) / std::max(1, count);
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  double step = magnitude;
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * magnitude >= raw) {
      step = m * magnitude;
      break;
    }
  for (double v = std::ceil(lo / step - 1e-9) * step; v <= hi + step * 1e-9; v += step)
    ticks.push_back(std::abs(v) < step * 1e-9 ? 0.0 : v);
  return ticks;
}

std::string TickLabel(double value) {
  std::string text = Format("%g", value);
  return text == "-0" ? "0" : text;
}

double Scale::operator()(double value) const {
  const double f = log ? (std::log(value) - std::log(lo)) / (std::log(hi) - std::log(lo)) : (value - lo) / (hi - lo);
  return page_lo + f * (page_hi - page_lo);
}

void Axes(cairo_t* cr, const Scale& x, const Scale& y, const std::vector<double>& x_ticks,
          const std::vector<double>& y_ticks, const std::string& x_label, const std::string& y_label) {
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 1);
  const double left = x.page_lo, right = x.page_hi, bottom = y.page_lo, top = y.page_hi;
  cairo_rectangle(cr, left, top, right - left, bottom - top);
  cairo_stroke(cr);
  for (double v : x_ticks) {
    const double px = x(v);
    Line(cr, px, bottom, px, bottom + 5);
    Text(cr, TickLabel(v), px, bottom + 18, 10.5, Align::kCenter);
  }
  for (double v : y_ticks) {
    const double py = y(v);
    Line(cr, left - 5, py, left, py);
    Text(cr, TickLabel(v), left - 8, py + 4, 10.5, Align::kRight);
  }
  Text(cr, x_label, (left + right) / 2, bottom + 42, 13, Align::kCenter);
  VerticalText(cr, y_label, left - 50, (top + bottom) / 2, 13);
}

void PolygonPath(cairo_t* cr, const std::vector<Vec2>& points) {
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (i == 0)
      cairo_move_to(cr, points[i].x(), points[i].y());
    else
      cairo_line_to(cr, points[i].x(), points[i].y());
  }
  cairo_close_path(cr);
}

double RoundLength(double at_most) {
  const double power = std::pow(10.0, std::floor(std::log10(at_most)));
  for (double m : {5.0, 2.0})
    if (m * power <= at_most) return m * power;
  return power;
}

std::string Base64(const std::string& bytes) {
  static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const std::size_t n = std::min<std::size_t>(3, bytes.size() - i);
    std::uint32_t chunk = 0;
    for (std::size_t k = 0; k < 3; ++k)
      chunk = chunk << 8 | (k < n ? static_cast<unsigned char>(bytes[i + k]) : 0u);
    for (std::size_t k = 0; k < 4; ++k) out += k <= n ? kAlphabet[(chunk >> (18 - 6 * k)) & 63] : '=';
  }
  return out;
}

std::string Format(const char* format, ...) {
  char buffer[1024];
  va_list args;
  va_start(args, format);
  std::vsnprintf(buffer, sizeof buffer, format, args);
  va_end(args);
  return buffer;
}

}  // namespace pushgrasp
