// Writes report.html: plain HTML and CSS, the pictures drawn by the figures of scene_pictures.cc as
// PNGs in data: URIs, so that the one file reads offline and can be mailed.
#include "pushgrasp/drawing/plan_report.h"

#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <system_error>

#include "figures.h"
#include "html.h"
#include "pushgrasp/evaluator/error.h"

namespace pushgrasp {
namespace {

constexpr double kDegree = std::numbers::pi / 180;

std::string Image(const Figure& figure, const std::string& alt) {
  const std::string png = PagePng(figure.layout.width, figure.layout.height, figure.draw);
  return Format("<img alt=\"%s\" width=\"%.0f\" src=\"data:image/png;base64,", Escape(alt).c_str(),
                figure.layout.width) +
         Base64(png) + "\">";
}

// A length of the part's size, 4 significant digits, a rounding residue as 0.
std::string Length(double v, double diameter) { return Format("%.4g", ZeroIfNegligible(v, diameter)); }

std::string GraspText(const Grasp& g, const std::string& units, double diameter) {
  return Format("center (%s, %s) %s, angle %.4g°, opening %.4g %s", Length(g.center.x(), diameter).c_str(),
                Length(g.center.y(), diameter).c_str(), units.c_str(), ZeroIfNegligible(g.angle / kDegree, 360),
                g.opening, units.c_str());
}

std::string IntervalText(const ReportGrasp& g) {
  return QualityText(g.ci_low, g.samples) + " – " + QualityText(g.ci_high, g.samples);
}

std::string GraspRow(int rank, const ReportGrasp& g, double diameter) {
  return Format("<tr><td>%d</td><td>%s</td><td>%s, %s</td><td>%.4g</td><td>%.4g</td><td>%s</td>"
                "<td>%s</td><td>%lld</td><td>%s</td></tr>\n",
                rank, Escape(g.id).c_str(), Length(g.grasp.center.x(), diameter).c_str(),
                Length(g.grasp.center.y(), diameter).c_str(), ZeroIfNegligible(g.grasp.angle / kDegree, 360),
                g.grasp.opening, QualityText(g.quality, g.samples).c_str(), IntervalText(g).c_str(),
                static_cast<long long>(g.samples), Escape(g.tie).c_str());
}

// "median m [q05, q95]" of a measure in `unit`, or "—" if no sample measured it.
std::string Spread(const MeasureSummary& s, const char* unit, double diameter) {
  if (s.count == 0) return "—";
  return Format("%s%s%s [%s, %s]", Length(s.median, diameter).c_str(), std::string(unit) == "°" ? "" : " ", unit,
                Length(s.q05, diameter).c_str(),
                Length(s.q95, diameter).c_str());
}

// The best grasp in robot terms: what plan.json's best.robot holds, as a table.
std::string RobotTable(const PlanReportInput& in) {
  const Grasp& g = in.best.grasp;
  const ReportRobot& r = in.robot;
  const double d = r.diameter;
  const char* u = in.units.c_str();
  const Vec2 axis(std::cos(g.angle), std::sin(g.angle));
  const Vec2 jaw1 = g.center - 0.5 * g.opening * axis, jaw2 = g.center + 0.5 * g.opening * axis;
  const auto point = [&](const Vec2& p) {
    return Format("(%s, %s) %s", Length(p.x(), d).c_str(), Length(p.y(), d).c_str(), u);
  };
  const auto row = [](const std::string& what, const std::string& value) {
    return "<tr><th>" + Escape(what) + "</th><td>" + Escape(value) + "</td></tr>\n";
  };
  std::string html = "<table class=\"robot\">\n";
  html += row("gripper centre, closing axis", point(g.center) + Format(", %.4g°", ZeroIfNegligible(g.angle / kDegree, 360)));
  html += row("opening (pre-grasp)", Format("%.4g %s", g.opening, u));
  html += row("jaw 1 face start (pushes)", point(jaw1));
  html += row("jaw 2 face start", point(jaw2));
  html += row("push direction", Format("(%s, %s), along the closing axis", Length(axis.x(), 1).c_str(),
                                       Length(axis.y(), 1).c_str()));
  html += row("push stroke", r.push_stroke.count == 0 ? "—"
                                 : Format("mean %s %s, median %s %s, 95th percentile %s %s (move the arm by this)",
                                          Length(r.push_stroke.mean, d).c_str(), u, Length(r.push_stroke.median, d).c_str(), u,
                                          Length(r.push_stroke.q95, d).c_str(), u));
  html += row("final centroid in the gripper frame, x (median [5%, 95%])", Spread(r.final_x, u, d));
  html += row("final centroid in the gripper frame, y", Spread(r.final_y, u, d));
  html += row("final turn from the nominal pose", Spread(r.final_turn_deg, "°", 360));
  html += row("final jaw separation", Spread(r.jaw_separation, u, d));
  html += row("centre of mass from the grip line",
              r.com_offset.count == 0 ? "—"
                                      : Format("mean %s %s (%.3g diameters), 95th percentile %s %s",
                                               Length(r.com_offset.mean, d).c_str(), u, r.com_offset.mean / d,
                                               Length(r.com_offset.q95, d).c_str(), u));
  // The lift's place: filled once the scenario gives mass properties.
  html += row("lift quality", std::isnan(r.lift_quality)
                                  ? "not evaluated (the scenario gives no mass properties: the centre-of-mass offset "
                                    "above is the lift's lever arm)"
                                  : QualityText(r.lift_quality, r.lift_samples) +
                                        Format(" of %lld samples also hold when lifted", static_cast<long long>(r.lift_samples)));
  return html + "</table>\n";
}

// The outcome strip: the best grasp on samples 0 … K−1 of the seed's evaluation stream, as given.
PushGraspPicture OutcomeStrip(const PlanReportInput& in) {
  PushGraspPicture picture;
  picture.title = in.part.name + ": the best grasp on " + std::to_string(in.outcomes.size()) + " sampled poses";
  picture.units = in.units;
  picture.part = in.part;
  picture.gripper = in.gripper;
  picture.grasp = in.best.grasp;
  picture.subtitle = Format("%s · position std %.3g %s, orientation std %.3g°, seed %llu", in.best.id.c_str(),
                            in.uncertainty.position_std, in.units.c_str(), in.uncertainty.orientation_std / kDegree,
                            static_cast<unsigned long long>(in.seed));
  picture.runs = in.outcomes;
  return picture;
}

}  // namespace

std::string QualityText(double quality, std::int64_t samples) {
  if (std::isnan(quality)) return "—";
  int digits = 2;
  if (samples > 1) digits = std::max(digits, static_cast<int>(std::ceil(std::log10(static_cast<double>(samples)) - 1e-9)));
  for (;; ++digits) {
    const std::string text = Format("%.*f", digits, quality);
    const bool misleading = (quality < 1 && text == Format("%.*f", digits, 1.0)) ||
                            (quality > 0 && text == Format("%.*f", digits, 0.0));
    if (!misleading || digits >= 17) return text;
  }
}

std::string PlanReportHtml(const PlanReportInput& in) {
  if (in.outcomes.empty()) throw InputError("plan report: outcomes must hold at least one push-grasp");

  // The best grasp at its nominal pose.
  PushGraspPicture nominal;
  nominal.title = in.part.name + ": best grasp " + in.best.id + " at the nominal pose";
  nominal.subtitle = GraspText(in.best.grasp, in.units, in.part.diameter);
  nominal.units = in.units;
  nominal.part = in.part;
  nominal.gripper = in.gripper;
  nominal.grasp = in.best.grasp;
  nominal.runs = {in.nominal};

  // The best and the runner-ups on the part, coloured by quality.
  GraspMap top;
  top.title = in.part.name + ": the best grasp and its runner-ups";
  top.subtitle = "line along each closing axis, arrow at the push direction, coloured by estimated quality";
  top.units = in.units;
  top.value_label = "estimated quality";
  top.part = in.part;
  top.label_grasps = true;
  top.gripper = in.gripper;
  top.draw_best_gripper = true;
  top.grasps.push_back({in.best.id, in.best.grasp, in.best.quality});
  for (const ReportGrasp& g : in.runner_ups) top.grasps.push_back({g.id, g.grasp, g.quality});
  top.best = 0;
  top.best_value_text = QualityText(in.best.quality, in.best.samples);

  GraspMap all;
  all.title = in.part.name + ": grasp map";
  all.subtitle = Format("%zu ranked candidates, coloured by posterior mean", in.ranked.size());
  all.units = in.units;
  all.part = in.part;
  all.grasps = in.ranked;
  for (std::size_t k = 0; k < all.grasps.size() && all.best < 0; ++k)
    if (all.grasps[k].id == in.best.id) all.best = static_cast<int>(k);

  const PushGraspPicture strip = OutcomeStrip(in);
  int successes = 0;
  for (const PushGraspRun& run : strip.runs) successes += run.result.outcome == Outcome::kForceClosure;

  std::ostringstream html;
  html << PageHead("pushgrasp plan: " + in.part.name,
                   "body{font-family:'DejaVu Sans',sans-serif;max-width:1200px;margin:2em auto;padding:0 1em;"
                   "color:#222}\nimg{max-width:100%;height:auto;display:block;margin:1em 0;border:1px solid #ddd}\n"
                   "table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:.25em .6em;text-align:right}"
                   "\nth{background:#f2f2f2}td:nth-child(2){text-align:left}\n.quality{font-size:1.4em}\n"
                   ".robot th{text-align:left;font-weight:normal}.robot td{text-align:left}\n"
                   "pre{background:#f6f6f6;padding:1em;overflow:auto}\n");
  html << "<h1>Push-grasp plan: " << Escape(in.part.name) << "</h1>\n<p>" << Escape(in.title) << "</p>\n";

  html << "<h2>Best grasp: " << Escape(in.best.id) << "</h2>\n"
       << "<p class=\"quality\">quality <b>" << QualityText(in.best.quality, in.best.samples) << "</b>, 95% interval ["
       << QualityText(in.best.ci_low, in.best.samples) << ", " << QualityText(in.best.ci_high, in.best.samples)
       << "] from " << in.best.samples << " samples</p>\n"
       // The lift (docs/physics.md, "The lift"): a line of its own.
       << (in.lift.empty() ? "" : "<p class=\"lift\">" + Escape(in.lift) + "</p>\n")
       << "<p>" << Escape(GraspText(in.best.grasp, in.units, in.part.diameter)) << "; "
       << (in.refined ? "refined by the optimiser (quality re-estimated on fresh samples)"
                      : "a candidate as generated (not refined)")
       << ".</p>\n"
       << (in.choice.empty() ? "" : "<p>Chosen by " + Escape(in.choice) + ".</p>\n")
       << Image(PushGraspFigure(nominal), "the best grasp at the nominal pose") << "\n";

  html << "<h2>For the robot</h2>\n<p>In the part frame (plan.json's <code>best.robot</code>; docs/plan.md, "
          "\"Executing the plan\"): open the gripper to the opening, place it at the centre with the closing axis "
          "at its angle, move the whole gripper along the push direction by the stroke's 95th percentile, then close. "
          "The spreads are over the "
       << in.robot.push_stroke.count << " successful validation samples.</p>\n"
       << RobotTable(in);

  html << "<h2>Runner-ups</h2>\n<table>\n<tr><th>rank</th><th>id</th><th>center [" << Escape(in.units)
       << "]</th><th>angle [°]</th><th>opening [" << Escape(in.units)
       << "]</th><th>quality</th><th>95% interval</th><th>samples</th><th>tie-break</th></tr>\n"
       << GraspRow(1, in.best, in.part.diameter);
  for (std::size_t k = 0; k < in.runner_ups.size(); ++k)
    html << GraspRow(static_cast<int>(k) + 2, in.runner_ups[k], in.part.diameter);
  html << "</table>\n" << Image(GraspMapFigure(top), "the best grasp and its runner-ups") << "\n";

  html << "<h2>Grasp map</h2>\n<p>Every ranked candidate as a line along its closing axis, coloured by its "
          "posterior mean; the best outlined.</p>\n"
       << Image(GraspMapFigure(all), "grasp map") << "\n";

  html << "<h2>Outcomes on sampled poses</h2>\n<p>The best grasp on " << strip.runs.size()
       << " poses drawn from the uncertainty (seed " << in.seed << ", samples 0–" << strip.runs.size() - 1
       << "): " << successes << " in force closure. Successes first, then failures.</p>\n"
       << Image(PushGraspFigure(strip), "outcome strip") << "\n";

  html << "<h2>Settings</h2>\n<p>Pose uncertainty: position std "
       << Format("%.4g %s, orientation std %.4g°, along-axis std %.4g %s", in.uncertainty.position_std,
                 in.units.c_str(), in.uncertainty.orientation_std / kDegree, in.uncertainty.AlongAxisStd(),
                 in.units.c_str())
       << "; seed " << in.seed << ".</p>\n<pre>" << Escape(in.settings) << "</pre>\n</body>\n</html>\n";
  return html.str();
}

std::filesystem::path WritePlanReport(const std::filesystem::path& dir, const PlanReportInput& in) {
  const std::string html = PlanReportHtml(in);
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  if (error || !std::filesystem::is_directory(dir))
    throw InputError(dir.string() + ": cannot create the directory (" + error.message() + ")");
  const std::filesystem::path path = dir / "report.html";
  std::ofstream file(path);
  file << html;
  file.close();
  if (!file) throw InputError(path.string() + ": cannot write the report");
  return path;
}

}  // namespace pushgrasp
