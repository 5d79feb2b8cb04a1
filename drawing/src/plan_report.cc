// Writes report.html: plain HTML and CSS, the pictures drawn by the figures of scene_pictures.cc as
// PNGs in data: URIs, so that the one file reads offline and can be mailed.
#include "pushgrasp/drawing/plan_report.h"

#include <fstream>
#include <numbers>
#include <sstream>
#include <system_error>

#include "figures.h"
#include "pushgrasp/evaluator/error.h"

namespace pushgrasp {
namespace {

constexpr double kDegree = std::numbers::pi / 180;

std::string Escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string Image(const Figure& figure, const std::string& alt) {
  const std::string png = PagePng(figure.layout.width, figure.layout.height, figure.draw);
  return Format("<img alt=\"%s\" width=\"%.0f\" src=\"data:image/png;base64,", Escape(alt).c_str(),
                figure.layout.width) +
         Base64(png) + "\">";
}

std::string GraspText(const Grasp& g, const std::string& units) {
  return Format("center (%.4g, %.4g) %s, angle %.4g°, opening %.4g %s", g.center.x(), g.center.y(), units.c_str(),
                g.angle / kDegree, g.opening, units.c_str());
}

std::string GraspRow(int rank, const ReportGrasp& g) {
  return Format("<tr><td>%d</td><td>%s</td><td>%.4g, %.4g</td><td>%.4g</td><td>%.4g</td><td>%.3f</td>"
                "<td>%.3f – %.3f</td><td>%lld</td><td>%s</td></tr>\n",
                rank, Escape(g.id).c_str(), g.grasp.center.x(), g.grasp.center.y(), g.grasp.angle / kDegree,
                g.grasp.opening, g.quality, g.ci_low, g.ci_high, static_cast<long long>(g.samples),
                Escape(g.tie).c_str());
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

std::filesystem::path WritePlanReport(const std::filesystem::path& dir, const PlanReportInput& in) {
  if (in.outcomes.empty()) throw InputError("plan report: outcomes must hold at least one push-grasp");
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  if (error || !std::filesystem::is_directory(dir))
    throw InputError(dir.string() + ": cannot create the directory (" + error.message() + ")");

  // The best grasp at its nominal pose.
  PushGraspPicture nominal;
  nominal.title = in.part.name + ": best grasp " + in.best.id + " at the nominal pose";
  nominal.subtitle = GraspText(in.best.grasp, in.units);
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
  html << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
       << "<title>pushgrasp plan: " << Escape(in.part.name) << "</title>\n"
       << "<style>\nbody{font-family:'DejaVu Sans',sans-serif;max-width:1200px;margin:2em auto;padding:0 1em;"
          "color:#222}\nimg{max-width:100%;height:auto;display:block;margin:1em 0;border:1px solid #ddd}\n"
          "table{border-collapse:collapse}td,th{border:1px solid #ccc;padding:.25em .6em;text-align:right}"
          "\nth{background:#f2f2f2}td:nth-child(2){text-align:left}\n.quality{font-size:1.4em}\n"
          "pre{background:#f6f6f6;padding:1em;overflow:auto}\n</style>\n</head>\n<body>\n";
  html << "<h1>Push-grasp plan: " << Escape(in.part.name) << "</h1>\n<p>" << Escape(in.title) << "</p>\n";

  html << "<h2>Best grasp: " << Escape(in.best.id) << "</h2>\n"
       << "<p class=\"quality\">quality <b>" << Format("%.3f", in.best.quality) << "</b>, 95% interval "
       << Format("[%.3f, %.3f]", in.best.ci_low, in.best.ci_high) << " from " << in.best.samples << " samples</p>\n"
       // The lift (docs/physics.md, "The lift"): a line of its own.
       << (in.lift.empty() ? "" : "<p class=\"lift\">" + Escape(in.lift) + "</p>\n")
       << "<p>" << Escape(GraspText(in.best.grasp, in.units)) << "; "
       << (in.refined ? "refined by the optimiser (quality re-estimated on fresh samples)"
                      : "a candidate as generated (not refined)")
       << ".</p>\n"
       << (in.choice.empty() ? "" : "<p>Chosen by " + Escape(in.choice) + ".</p>\n")
       << Image(PushGraspFigure(nominal), "the best grasp at the nominal pose") << "\n";

  html << "<h2>Runner-ups</h2>\n<table>\n<tr><th>rank</th><th>id</th><th>center [" << Escape(in.units)
       << "]</th><th>angle [°]</th><th>opening [" << Escape(in.units)
       << "]</th><th>quality</th><th>95% interval</th><th>samples</th><th>tie-break</th></tr>\n"
       << GraspRow(1, in.best);
  for (std::size_t k = 0; k < in.runner_ups.size(); ++k)
    html << GraspRow(static_cast<int>(k) + 2, in.runner_ups[k]);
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

  const std::filesystem::path path = dir / "report.html";
  std::ofstream file(path);
  file << html.str();
  file.close();
  if (!file) throw InputError(path.string() + ": cannot write the report");
  return path;
}

}  // namespace pushgrasp
