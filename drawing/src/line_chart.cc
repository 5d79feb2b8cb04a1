// Draws a LineChart with the shared look: title, axes with ticks and labelled units, a legend.
#include "pushgrasp/drawing/line_chart.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>

#include "canvas.h"
#include "pushgrasp/evaluator/error.h"

namespace pushgrasp {
namespace {

constexpr double kPanelWidth = 420, kPanelHeight = 320, kLeft = 80, kGap = 90, kTop = 96, kBottom = 70;
constexpr double kLegendWidth = 150;

// The data range of one axis over every point and band of a panel, padded on linear axes.
std::pair<double, double> Range(const ChartPanel& panel, bool for_x) {
  if (!for_x && std::isfinite(panel.y_min) && std::isfinite(panel.y_max)) return {panel.y_min, panel.y_max};
  const bool log = for_x ? panel.log_x : panel.log_y;
  double lo = 1e300, hi = -1e300;
  for (const LineSeries& s : panel.series) {
    for (const std::vector<double>* values : for_x ? std::vector{&s.x} : std::vector{&s.y, &s.low, &s.high})
      for (double v : *values)
        if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  }
  if (log) {
    if (hi <= lo) lo /= 2, hi *= 2;
    return {lo, hi};
  }
  if (!for_x) lo = std::min(lo, 0.0);  // values such as regret read against zero
  if (hi <= lo) hi = lo + 1;
  const double pad = for_x ? 0 : 0.05 * (hi - lo);
  return {lo, hi + pad};
}

void Check(const LineChart& chart) {
  if (chart.panels.empty()) throw InputError("line chart: no panels to draw");
  for (const ChartPanel& panel : chart.panels) {
    bool any = false;
    for (const LineSeries& s : panel.series) {
      const auto fail = [&](const std::string& why) {
        throw InputError("line chart '" + panel.title + "', series '" + s.name + "': " + why);
      };
      if (s.y.size() != s.x.size()) fail("x and y differ in length");
      if ((!s.low.empty() && s.low.size() != s.x.size()) || (!s.high.empty() && s.high.size() != s.x.size()))
        fail("a band needs one low and one high value per point");
      if (!s.labels.empty() && s.labels.size() != s.x.size()) fail("labels need one per point");
      for (std::size_t i = 0; i < s.x.size(); ++i) {
        if ((panel.log_x && !(s.x[i] > 0)) || (panel.log_y && !(s.y[i] > 0)))
          fail("a logarithmic axis needs values > 0");
        any = any || (std::isfinite(s.x[i]) && std::isfinite(s.y[i]));
      }
    }
    if (!any) throw InputError("line chart '" + panel.title + "': no finite point to draw");
    if ((std::isfinite(panel.y_min) || std::isfinite(panel.y_max)) &&
        (panel.log_y || !(panel.y_min < panel.y_max)))
      throw InputError("line chart '" + panel.title + "': a fixed y range needs a linear axis and y_min < y_max");
  }
}

}  // namespace

void WriteLineChart(const LineChart& chart, const std::string& path) {
  const ImageFormat format = RequireImageFormat("line chart", path);
  Check(chart);
  std::map<std::string, int> colours;  // by series name, in order of first appearance
  std::vector<std::string> names;
  for (const ChartPanel& panel : chart.panels)
    for (const LineSeries& s : panel.series)
      if (colours.emplace(s.name, static_cast<int>(colours.size())).second) names.push_back(s.name);
  const double count = static_cast<double>(chart.panels.size());
  const double width = kLeft + count * kPanelWidth + (count - 1) * kGap + 30 + kLegendWidth;
  const double height = kTop + kPanelHeight + kBottom;

  WritePage(path, format, width, height, [&](cairo_t* cr) {
    PageHeader(cr, width, chart.title, chart.subtitle);
    for (std::size_t p = 0; p < chart.panels.size(); ++p) {
      const ChartPanel& panel = chart.panels[p];
      const double left = kLeft + static_cast<double>(p) * (kPanelWidth + kGap);
      const auto [xlo, xhi] = Range(panel, true);
      const auto [ylo, yhi] = Range(panel, false);
      const Scale x{xlo, xhi, left, left + kPanelWidth, panel.log_x};
      const Scale y{ylo, yhi, kTop + kPanelHeight, kTop, panel.log_y};
      cairo_set_source_rgb(cr, 0, 0, 0);
      Text(cr, panel.title, left + kPanelWidth / 2, kTop - 12, 12.5, Align::kCenter, true);
      cairo_save(cr);
      cairo_rectangle(cr, left, kTop, kPanelWidth, kPanelHeight);
      cairo_clip(cr);
      for (const LineSeries& s : panel.series) {
        const Rgb colour = LineColour(colours[s.name]);
        if (!s.low.empty() && !s.high.empty()) {  // the band: along the highs, back along the lows
          bool started = false;
          for (std::size_t i = 0; i < s.x.size(); ++i) {
            if (!std::isfinite(s.x[i]) || !std::isfinite(s.high[i])) continue;
            (started ? cairo_line_to : cairo_move_to)(cr, x(s.x[i]), y(s.high[i]));
            started = true;
          }
          for (std::size_t i = s.x.size(); i-- > 0;)
            if (std::isfinite(s.x[i]) && std::isfinite(s.low[i])) cairo_line_to(cr, x(s.x[i]), y(s.low[i]));
          cairo_close_path(cr);
          SetColour(cr, colour, 0.18);
          cairo_fill(cr);
        }
        bool started = false;
        for (std::size_t i = 0; i < s.x.size(); ++i) {
          if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
          (started ? cairo_line_to : cairo_move_to)(cr, x(s.x[i]), y(s.y[i]));
          started = true;
        }
        SetColour(cr, colour);
        cairo_set_line_width(cr, 2);
        cairo_stroke(cr);
        for (std::size_t i = 0; i < s.labels.size(); ++i) {  // the named points
          if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
          SetColour(cr, colour);
          cairo_arc(cr, x(s.x[i]), y(s.y[i]), 4.5, 0, 2 * std::numbers::pi);
          cairo_fill(cr);
          cairo_set_source_rgb(cr, 0, 0, 0);
          const bool right_half = x(s.x[i]) > left + kPanelWidth / 2;  // keep the label inside the panel
          Text(cr, s.labels[i], x(s.x[i]) + (right_half ? -7 : 7), y(s.y[i]) - 7, 10.5,
               right_half ? Align::kRight : Align::kLeft);
        }
      }
      cairo_restore(cr);
      Axes(cr, x, y, Ticks(x.lo, x.hi, 6, panel.log_x), Ticks(y.lo, y.hi, 6, panel.log_y), panel.x_label,
           panel.y_label);
    }
    // The legend, right of the panels.
    const double lx = width - kLegendWidth;
    for (std::size_t i = 0; i < names.size(); ++i) {
      const double ly = kTop + 10 + 20 * static_cast<double>(i);
      SetColour(cr, LineColour(static_cast<int>(i)));
      cairo_set_line_width(cr, 2.5);
      Line(cr, lx, ly - 4, lx + 22, ly - 4);
      cairo_set_source_rgb(cr, 0, 0, 0);
      Text(cr, names[i], lx + 28, ly, 11);
    }
  });
}

}  // namespace pushgrasp
