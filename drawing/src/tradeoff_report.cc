// The trade-off study's pictures and tradeoff.html (tradeoff_report.h). Moved here from the CLI so
// that the command only runs the study and writes the files.
#include "pushgrasp/drawing/tradeoff_report.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "canvas.h"
#include "html.h"

namespace pushgrasp {
namespace {

constexpr double kZoomLow = 0.95;  // the zoom panels: where the differences between good levels lie

std::string Interval(double q, double low, double high) { return Format("%.4f [%.4f, %.4f]", q, low, high); }

// The re-planned best and the fixed grasp over the levels `ks`, at x(level); sensors' points named.
std::vector<LineSeries> FrontierSeries(const TradeoffReportInput& in, const std::vector<std::size_t>& ks,
                                       double TradeoffReportLevel::*x) {
  LineSeries best{"best grasp", {}, {}, {}, {}, {}};
  LineSeries fixed{"fixed grasp " + in.fixed_id, {}, {}, {}, {}, {}};
  for (std::size_t k : ks) {
    const TradeoffReportLevel& l = in.levels[k];
    best.x.push_back(l.*x), fixed.x.push_back(l.*x);
    best.y.push_back(l.quality), best.low.push_back(l.ci_low), best.high.push_back(l.ci_high);
    fixed.y.push_back(l.fixed_quality), fixed.low.push_back(l.fixed_ci_low), fixed.high.push_back(l.fixed_ci_high);
    if (!in.Grid()) {
      best.labels.push_back(Format("%s (along %.3g)", l.name.c_str(), l.along_axis_std));
      fixed.labels.push_back("");
    }
  }
  return {best, fixed};
}

ChartPanel Zoomed(ChartPanel panel) {
  panel.title += Format(", quality above %.2f", kZoomLow);
  panel.y_min = kZoomLow;
  panel.y_max = 1.0025;  // room for the line at 1
  return panel;
}

}  // namespace

LineChart TradeoffFrontier(const TradeoffReportInput& in) {
  LineChart chart;
  chart.title = in.part_name + ": quality per sensing accuracy, best grasp vs fixed grasp";
  chart.subtitle = in.settings + "; bands: 95% intervals";
  const std::string position_axis = "position std [" + in.units + "]";
  if (in.Grid()) {
    const std::size_t m = in.orientations_deg.size();
    std::vector<std::size_t> row, column;
    for (std::size_t i = 0; i < in.positions.size(); ++i) row.push_back(i * m);
    for (std::size_t j = 0; j < m; ++j) column.push_back(j);
    ChartPanel a{Format("orientation std %g deg", in.orientations_deg[0]), position_axis, "quality", false, false, {}};
    a.series = FrontierSeries(in, row, &TradeoffReportLevel::position_std);
    ChartPanel b{Format("position std %.4g %s", in.positions[0], in.units.c_str()), "orientation std [deg]", "quality",
                 false, false, {}};
    b.series = FrontierSeries(in, column, &TradeoffReportLevel::orientation_std_deg);
    chart.panels = {a, Zoomed(a), b, Zoomed(b)};
  } else {
    std::vector<std::size_t> ks(in.levels.size());
    for (std::size_t k = 0; k < ks.size(); ++k) ks[k] = k;
    std::stable_sort(ks.begin(), ks.end(),
                     [&](std::size_t a, std::size_t b) { return in.levels[a].position_std < in.levels[b].position_std; });
    ChartPanel a{"sensors, by position std", position_axis, "quality", false, false, {}};
    a.series = FrontierSeries(in, ks, &TradeoffReportLevel::position_std);
    chart.panels = {a, Zoomed(a)};
  }
  return chart;
}

Heatmap TradeoffQualityMap(const TradeoffReportInput& in) {
  Heatmap map;
  map.title = in.part_name + ": quality of the best grasp the study knows";
  map.subtitle = in.settings;
  map.x_label = Format("position std across the closing axis [%s]  (second line: in part diameters, d = %.4g %s)",
                       in.units.c_str(), in.diameter, in.units.c_str());
  map.y_label = "orientation std [deg]";
  map.scale_label = "validated quality (success rate)";
  map.columns = static_cast<int>(in.positions.size());
  map.rows = static_cast<int>(in.orientations_deg.size());
  for (double p : in.positions) map.x_ticks.push_back(Format("%.3g\n%.3gd", p, p / in.diameter));
  for (double o : in.orientations_deg) map.y_ticks.push_back(Format("%.3g", o));
  for (const TradeoffReportLevel& l : in.levels) map.values.push_back(l.quality);
  map.annotate = map.columns <= 20 && map.rows <= 30;
  map.digits = in.digits;
  map.contours = in.contours;
  return map;
}

Heatmap TradeoffWinnerMap(const TradeoffReportInput& in) {
  Heatmap winners = TradeoffQualityMap(in);
  winners.title = in.part_name + ": which grasp is best where";
  winners.scale_label = "";
  winners.contours.clear();
  std::map<std::string, int> index;  // grasp id → category, by first appearance
  for (const TradeoffReportLevel& l : in.levels) {
    index.emplace(l.best_id, static_cast<int>(index.size()));
    winners.categories.push_back(index.at(l.best_id));
    winners.labels.push_back(l.best_id);
  }
  return winners;
}

std::string TradeoffRecommendation(const TradeoffReportInput& in) {
  if (in.levels.empty()) return "";
  if (!in.Grid()) {
    const TradeoffReportLevel& pick = in.levels[in.table_order.front()];
    if (!std::isfinite(pick.time_per_pick_s))  // the shortest is infinite: no level ever succeeds
      return "No sensor gives a successful pick: every level's quality is 0 with the best grasp the study found "
             "(see the table); recommending one would be arbitrary.";
    std::string sentence = Format("Choose %s: its expected time per successful pick, %.3g s, is the shortest, at quality "
                                  "%s with grasp %s",
                                  pick.name.c_str(), pick.time_per_pick_s,
                                  Interval(pick.quality, pick.ci_low, pick.ci_high).c_str(), pick.best_id.c_str());
    if (in.table_order.size() > 1) {
      const TradeoffReportLevel& next = in.levels[in.table_order[1]];
      sentence += Format(" (next: %s, %.3g s at quality %.4f)", next.name.c_str(), next.time_per_pick_s, next.quality);
    }
    return sentence + ".";
  }
  // A grid: where the fixed grasp loses most to re-planning, and the most accurate level's answer.
  std::size_t most = 0;
  for (std::size_t k = 1; k < in.levels.size(); ++k)
    if (in.levels[k].quality - in.levels[k].fixed_quality > in.levels[most].quality - in.levels[most].fixed_quality)
      most = k;
  const TradeoffReportLevel& l = in.levels[most];
  if (!(l.quality > l.fixed_quality))
    return Format("The fixed grasp %s is as good as re-planning at every level: keep it.", in.fixed_id.c_str());
  return Format("Re-plan the grasp for the sensing accuracy: the fixed grasp %s loses up to %.3f to the best grasp "
                "(at %s: %s, %.4f, against %.4f).",
                in.fixed_id.c_str(), l.quality - l.fixed_quality, l.name.c_str(), l.best_id.c_str(), l.quality,
                l.fixed_quality);
}

void WriteTradeoffReport(std::ostream& html, const TradeoffReportInput& in,
                         const std::map<std::string, std::string>& pngs) {
  const auto image = [&](const std::string& name) {
    std::ifstream file(pngs.at(name), std::ios::binary);
    std::stringstream bytes;
    bytes << file.rdbuf();
    return "<p><img alt=\"" + name + "\" style=\"max-width:100%\" src=\"data:image/png;base64," + Base64(bytes.str()) +
           "\"></p>\n";
  };
  const bool sensors = !in.Grid();
  html << PageHead("tradeoff " + in.title, "body{font-family:sans-serif;max-width:1100px}\n")
       << "<h1>Sensing accuracy trade-off: "
       << Escape(in.part_name) << "</h1>\n<p><b>" << Escape(TradeoffRecommendation(in)) << "</b></p>\n<p>"
       << Escape(in.title) << "; " << Escape(in.settings) << ". Fixed grasp " << Escape(in.fixed_id) << " ("
       << Escape(in.fixed_from) << "). Every level reports the best grasp the study knows there: each level's own winner, "
       << "the fixed grasp and the inverse queries' grasps are validated at every level on the same samples.</p>\n";
  for (const std::string& t : in.targets) html << "<p>" << Escape(t) << "</p>\n";
  html << "<h2>Frontier</h2>\n" << image("frontier");
  if (!sensors)
    html << "<h2>Best quality</h2>\n" << image("heatmap") << "<h2>Which grasp is best where</h2>\n" << image("winners");
  html << "<h2>Levels</h2>\n<table border=\"1\" cellpadding=\"3\" style=\"border-collapse:collapse\">\n<tr><th>level"
          "</th><th>position std</th><th>orientation std [deg]</th><th>along-axis std</th><th>best</th><th>found at</th>"
          "<th>quality [95%]</th><th>fixed "
       << Escape(in.fixed_id) << "</th>" << (sensors ? "<th>time per pick [s]</th>" : "") << "</tr>\n";
  for (std::size_t k : in.table_order) {
    const TradeoffReportLevel& l = in.levels[k];
    html << "<tr><td>" << Escape(l.name) << "</td><td>" << Format("%.4g", l.position_std) << "</td><td>"
         << Format("%.4g", l.orientation_std_deg) << "</td><td>" << Format("%.4g", l.along_axis_std) << "</td><td>"
         << Escape(l.best_id) << "</td><td>" << Escape(l.found_at) << "</td><td>"
         << Interval(l.quality, l.ci_low, l.ci_high) << "</td><td>"
         << Interval(l.fixed_quality, l.fixed_ci_low, l.fixed_ci_high) << "</td>"
         << (sensors ? "<td>" + Format("%.4g", l.time_per_pick_s) + "</td>" : "") << "</tr>\n";
  }
  html << "</table>\n</body></html>\n";
}

}  // namespace pushgrasp
