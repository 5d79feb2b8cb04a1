// Outcome strips, animation frames and grasp maps (scene_pictures.h), all drawn by one panel
// function that places the part and the jaws in the gripper frame.
#include "pushgrasp/drawing/scene_pictures.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <numeric>
#include <optional>

#include "figures.h"
#include "pushgrasp/evaluator/error.h"

namespace pushgrasp {
namespace {

constexpr double kPi = std::numbers::pi, kDegree = kPi / 180;
constexpr double kHeader = 70;      // title and subtitle
constexpr double kLegend = 46;      // the legend under the panels
constexpr double kMinPageWidth = 640;

// What one panel shows: the part's pose and the jaw faces' x, in the gripper frame.
struct Shown {
  Pose2 pose;
  double jaw1_x = 0, jaw2_x = 0;
};

Vec2 Place(const Pose2& pose, const Vec2& p) { return Rotate(p, pose.theta) + Vec2(pose.x, pose.y); }

Shown PreGrasp(const PushGraspPicture& picture, const PoseError& error) {
  return {PartPose(picture.part.centroid, picture.grasp, error), -picture.grasp.opening / 2, picture.grasp.opening / 2};
}
Shown FromRecord(const PhaseRecord& record) { return {record.part_pose, record.jaw1_x, record.jaw2_x}; }

// Row 0: the pre-grasp pose; rows 1 and 2: the ends of the push and the close, if they ran.
std::optional<Shown> ShownInRow(const PushGraspPicture& picture, const PushGraspRun& run, int row) {
  if (row == 0) return PreGrasp(picture, run.error);
  const std::size_t phase = static_cast<std::size_t>(row - 1);
  if (phase >= run.result.phases.size()) return std::nullopt;
  return FromRecord(run.result.phases[phase]);
}

// Half-extents of a gripper-frame view that holds the jaws and the part in every pose shown.
Vec2 HalfExtent(const PushGraspPicture& picture, const std::vector<Shown>& shown) {
  const Gripper& g = picture.gripper;
  double hx = picture.grasp.opening / 2 + g.jaw_thickness, hy = g.jaw_length / 2;
  for (const Shown& s : shown) {
    hx = std::max({hx, std::abs(s.jaw1_x) + g.jaw_thickness, std::abs(s.jaw2_x) + g.jaw_thickness});
    for (const Vec2& v : picture.part.outline) {
      const Vec2 q = Place(s.pose, v);
      hx = std::max(hx, std::abs(q.x()));
      hy = std::max(hy, std::abs(q.y()));
    }
  }
  const double margin = 0.04 * picture.part.diameter;
  return {hx + margin, hy + margin};
}

// A panel's size for a view: `width` wide, as tall as the view's aspect asks within limits.
struct PanelSize {
  double width = 0, height = 0, scale = 1;
};
PanelSize FitPanel(const Vec2& half, double width) {
  const double height = std::clamp(width * half.y() / half.x(), 0.45 * width, 1.3 * width);
  return {width, height, std::min(width / (2 * half.x()), height / (2 * half.y()))};
}

void FillPolygon(cairo_t* cr, const PanelView& view, const std::vector<Vec2>& points) {
  std::vector<Vec2> page;
  for (const Vec2& p : points) page.push_back(view.ToPage(p));
  PolygonPath(cr, page);
}

// Draws one panel: the closing axis, the jaws, the part, and `contacts` with their friction cones.
void DrawScene(cairo_t* cr, const PanelView& view, double width, double height, const Part& part,
               const Gripper& gripper, const Shown& shown, const std::vector<Contact>& contacts) {
  const double left = view.origin_x - width / 2, top = view.origin_y - height / 2;
  cairo_save(cr);
  cairo_rectangle(cr, left, top, width, height);
  cairo_clip(cr);
  cairo_set_source_rgb(cr, 0.75, 0.75, 0.75);  // the closing axis, dashed, under everything
  cairo_set_line_width(cr, 0.8);
  const double dash[] = {4, 3};
  cairo_set_dash(cr, dash, 2, 0);
  Line(cr, left, view.origin_y, left + width, view.origin_y);
  cairo_set_dash(cr, nullptr, 0, 0);

  FillPolygon(cr, view, JawOutline(shown.jaw1_x, 1, gripper));
  SetColour(cr, kJaw1Colour);
  cairo_fill(cr);
  FillPolygon(cr, view, JawOutline(shown.jaw2_x, -1, gripper));
  SetColour(cr, kJaw2Colour);
  cairo_fill(cr);

  // Pieces without antialiasing, so that no seam shows between them; the outline on top smooths the
  // outer edges.
  cairo_set_antialias(cr, CAIRO_ANTIALIAS_NONE);
  for (const Polygon& piece : part.pieces) {
    std::vector<Vec2> placed;
    for (const Vec2& v : piece) placed.push_back(Place(shown.pose, v));
    FillPolygon(cr, view, placed);
    SetColour(cr, kPartColour);
    cairo_fill(cr);
  }
  cairo_set_antialias(cr, CAIRO_ANTIALIAS_DEFAULT);
  const auto placed = [&](const Polygon& polygon) {
    std::vector<Vec2> out;
    for (const Vec2& v : polygon) out.push_back(Place(shown.pose, v));
    return out;
  };
  // The pieces tile the outline; the holes (mass only: no jaw reaches them) are cut out in white.
  for (const Polygon& hole : part.holes) {
    FillPolygon(cr, view, placed(hole));
    cairo_set_source_rgb(cr, 1, 1, 1);
    cairo_fill(cr);
  }
  FillPolygon(cr, view, placed(part.outline));
  for (const Polygon& hole : part.holes) FillPolygon(cr, view, placed(hole));
  SetColour(cr, kPartEdge);
  cairo_set_line_width(cr, 1.2);
  cairo_stroke(cr);

  // Friction cones: half-angle atan μ about the normal, from the contact into the part.
  const double half_angle = std::atan(gripper.friction), length = 22;
  for (const Contact& c : contacts) {
    const Vec2 p = view.ToPage(c.point), n(c.normal.x(), -c.normal.y());
    cairo_move_to(cr, p.x(), p.y());
    for (double a : {half_angle, -half_angle}) {
      const Vec2 q = p + length * Rotate(n, a);
      cairo_line_to(cr, q.x(), q.y());
    }
    cairo_close_path(cr);
    SetColour(cr, Hex(0xF58518), 0.35);
    cairo_fill_preserve(cr);
    SetColour(cr, Hex(0xF58518));
    cairo_set_line_width(cr, 0.8);
    cairo_stroke(cr);
    cairo_arc(cr, p.x(), p.y(), 2.4, 0, 2 * kPi);
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_fill(cr);
  }
  cairo_restore(cr);
  cairo_set_source_rgb(cr, 0.8, 0.8, 0.8);  // the panel's frame
  cairo_set_line_width(cr, 0.8);
  cairo_rectangle(cr, left, top, width, height);
  cairo_stroke(cr);
}

// The legend: what the colours mean, and a scale bar of `scale` points per unit.
void Legend(cairo_t* cr, double x, double y, double scale, const std::string& units, double friction) {
  const auto swatch = [&](const Rgb& colour, const std::string& text) {
    SetColour(cr, colour);
    cairo_rectangle(cr, x, y - 9, 14, 10);
    cairo_fill(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    Text(cr, text, x + 19, y, 10.5);
    x += 19 + TextWidth(cr, text, 10.5) + 18;
  };
  swatch(kPartColour, "part");
  swatch(kJaw1Colour, "jaw 1 (pushes)");
  swatch(kJaw2Colour, "jaw 2 (closes)");
  swatch(Hex(0xF58518), Format("contact, friction cone (μ = %g)", friction));
  const double length = RoundLength(90 / scale);
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_set_line_width(cr, 1.5);
  Line(cr, x, y - 4, x + length * scale, y - 4);
  Line(cr, x, y - 8, x, y);
  Line(cr, x + length * scale, y - 8, x + length * scale, y);
  Text(cr, Format("%g %s", length, units.c_str()), x + length * scale + 6, y, 10.5);
}

std::string ErrorText(const PoseError& e, const std::string& units) {
  return Format("δx %.3g, δy %.3g %s, δθ %.3g°", e.dx, e.dy, units.c_str(), e.dtheta / kDegree);
}

void OutcomeText(cairo_t* cr, Outcome outcome, double x, double y, double size) {
  const bool success = outcome == Outcome::kForceClosure;
  SetColour(cr, success ? kSuccessColour : kFailureColour);
  Text(cr, std::string(ToString(outcome)), x, y, size, Align::kCenter, true);
  Text(cr, success ? "success" : "failure", x, y + size * 1.2, size * 0.85, Align::kCenter);
}

// ---------------------------------------------------------------------------------------------
// Grasp maps.

struct Segment {
  Vec2 a, b;
};
// Along the closing axis through the center: the chord of the part's hull plus a margin, within
// the opening (the hull's extent along the axis if the line passes beside the hull).
Segment GraspLine(const Part& part, const Grasp& grasp) {
  const Vec2 axis = Direction(grasp.angle);
  const double margin = 0.06 * part.diameter, half = grasp.opening / 2;
  // Cyrus–Beck: the line center + t·axis inside every edge's half-plane of the counter-clockwise hull.
  double lo = -1e300, hi = 1e300;
  const Polygon& hull = part.hull;
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Vec2 a = hull[i], edge = hull[(i + 1) % hull.size()] - a;
    const double offset = Cross(edge, grasp.center - a), rate = Cross(edge, axis);  // inside: offset + t·rate >= 0
    if (rate > 0) lo = std::max(lo, -offset / rate);
    else if (rate < 0) hi = std::min(hi, -offset / rate);
    else if (offset < 0) lo = 1, hi = 0;  // parallel and outside
  }
  if (lo > hi) {
    const double c = grasp.center.dot(axis);
    lo = -Support(hull, -axis) - c, hi = Support(hull, axis) - c;
  }
  lo = std::max(-half, lo - margin), hi = std::min(half, hi + margin);
  return {grasp.center + lo * axis, grasp.center + hi * axis};
}

// An arrowhead at `tip` pointing along `direction` (page coordinates), `size` points long.
void ArrowHead(cairo_t* cr, const Vec2& tip, const Vec2& direction, double size) {
  const Vec2 d = direction.normalized(), n(-d.y(), d.x());
  const Vec2 a = tip - size * d + 0.45 * size * n, b = tip - size * d - 0.45 * size * n;
  cairo_move_to(cr, tip.x(), tip.y());
  cairo_line_to(cr, a.x(), a.y());
  cairo_line_to(cr, b.x(), b.y());
  cairo_close_path(cr);
  cairo_fill(cr);
}

}  // namespace

std::vector<Vec2> JawOutline(double face_x, int side, const Gripper& gripper) {
  const double t = gripper.jaw_thickness, h = gripper.jaw_length / 2;
  const double r = std::clamp(gripper.tip_radius, 0.0, std::min(t, h));
  const double back = face_x - side * t;
  const int arc_points = r > 0 ? 8 : 0;  // a square corner is one point
  std::vector<Vec2> points;
  // Around the jaw: back corner at −h, the face's two rounded corners (−h, then +h), back corner at +h.
  points.push_back({back, -h});
  for (int sign : {-1, 1}) {
    const Vec2 centre(face_x - side * r, sign * (h - r));
    for (int k = 0; k <= arc_points; ++k) {
      // From the jaw's end (pointing ±y) to the face (pointing side·x), or back.
      const double f = arc_points > 0 ? static_cast<double>(k) / arc_points : 0;
      const double u = sign < 0 ? f : 1 - f;
      const double a = u * kPi / 2;
      points.push_back(centre + r * Vec2(side * std::sin(a), sign * std::cos(a)));
    }
  }
  points.push_back({back, h});
  if (side < 0) std::reverse(points.begin(), points.end());  // mirrored: keep counter-clockwise
  return points;
}

std::vector<LabelBox> PlaceLabels(const std::vector<Vec2>& anchors, const std::vector<Vec2>& sizes,
                                  const std::vector<LabelBox>& keep_out) {
  constexpr int kRings = 100, kSpots = 16;
  std::vector<LabelBox> placed;
  for (std::size_t k = 0; k < anchors.size(); ++k) {
    const double w = sizes[k].x(), h = sizes[k].y();
    const auto box_at = [&](const Vec2& corner) { return LabelBox{corner.x(), corner.y(), corner.x() + w, corner.y() + h}; };
    const auto fits = [&](const LabelBox& box) {
      const auto hits = [&](const LabelBox& other) { return box.Overlaps(other); };
      return std::none_of(placed.begin(), placed.end(), hits) && std::none_of(keep_out.begin(), keep_out.end(), hits);
    };
    // First choice: up and to the right of the anchor, as labels of line ends are read.
    LabelBox chosen = box_at(anchors[k] + Vec2(4, -4 - h));
    for (int ring = 0; ring < kRings && !fits(chosen); ++ring) {
      const double distance = 4 + ring * h;
      bool found = false;
      for (int spot = 0; spot < kSpots && !found; ++spot) {
        const double a = -kPi / 4 - 2 * kPi * spot / kSpots;  // clockwise from up-right (page y is down)
        const Vec2 centre = anchors[k] + Vec2((distance + w / 2) * std::cos(a), (distance + h / 2) * std::sin(a));
        const LabelBox box = box_at(centre - Vec2(w / 2, h / 2));
        if (fits(box)) chosen = box, found = true;
      }
      if (ring + 1 == kRings && !found) chosen = box_at(anchors[k] + Vec2(4, -4 - h));
    }
    placed.push_back(chosen);
  }
  return placed;
}

std::vector<Vec2> SeparateTwins(const std::vector<std::pair<Vec2, Vec2>>& lines, double gap) {
  const auto near = [&](const Vec2& p, const Vec2& q) { return (p - q).norm() <= gap; };
  const auto coincide = [&](std::size_t i, std::size_t j) {
    const auto& [a, b] = lines[i];
    const auto& [c, d] = lines[j];
    return (near(a, c) && near(b, d)) || (near(a, d) && near(b, c));
  };
  std::vector<Vec2> offsets(lines.size(), Vec2::Zero());
  std::vector<int> group(lines.size(), -1);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (group[i] >= 0) continue;
    std::vector<std::size_t> members = {i};
    group[i] = static_cast<int>(i);
    for (std::size_t j = i + 1; j < lines.size(); ++j)
      if (group[j] < 0 && coincide(i, j)) members.push_back(j), group[j] = static_cast<int>(i);
    if (members.size() < 2) continue;
    const Vec2 along = lines[i].second - lines[i].first;
    const Vec2 across = along.norm() > 0 ? Vec2(-along.y(), along.x()).normalized() : Vec2(0, 1);
    for (std::size_t m = 0; m < members.size(); ++m)
      offsets[members[m]] = (static_cast<double>(m) - 0.5 * static_cast<double>(members.size() - 1)) * gap * across;
  }
  return offsets;
}

Figure PushGraspFigure(const PushGraspPicture& picture) {
  if (picture.runs.empty()) throw InputError("push-grasp picture: no push-grasps to draw");
  constexpr double kPanelWidth = 230, kGap = 14, kRowLabels = 86, kHeading = 34, kOutcome = 40;
  constexpr int kColumnsPerStrip = 8;
  std::vector<Shown> all;
  for (const PushGraspRun& run : picture.runs)
    for (int row = 0; row < 3; ++row)
      if (const auto shown = ShownInRow(picture, run, row)) all.push_back(*shown);
  const PanelSize panel = FitPanel(HalfExtent(picture, all), kPanelWidth);

  const int n = static_cast<int>(picture.runs.size());
  const int columns = std::min(n, kColumnsPerStrip), strips = (n + kColumnsPerStrip - 1) / kColumnsPerStrip;
  const double strip_height = kHeading + 3 * (panel.height + kGap) + kOutcome;
  const double content = kRowLabels + columns * panel.width + (columns - 1) * kGap;
  Figure figure;
  PictureLayout& layout = figure.layout;
  layout.pixels_per_point = kPngScale;
  layout.width = std::max(kMinPageWidth, content + 40);
  layout.height = kHeader + strips * strip_height + kLegend;
  const double x0 = (layout.width - content) / 2 + kRowLabels;
  for (int r = 0; r < n; ++r) {
    const double left = x0 + (r % kColumnsPerStrip) * (panel.width + kGap);
    const double top = kHeader + (r / kColumnsPerStrip) * strip_height + kHeading;
    for (int row = 0; row < 3; ++row)
      layout.panels.push_back(
          {left + panel.width / 2, top + row * (panel.height + kGap) + panel.height / 2, panel.scale});
  }
  figure.draw = [&picture, layout, panel, x0](cairo_t* cr) {
    PageHeader(cr, layout.width, picture.title, picture.subtitle);
    static const char* const kRows[3] = {"pre-grasp", "after push", "after close"};
    for (std::size_t r = 0; r < picture.runs.size(); ++r) {
      const PushGraspRun& run = picture.runs[r];
      const PanelView& first = layout.panels[3 * r];
      const double top = first.origin_y - panel.height / 2;
      cairo_set_source_rgb(cr, 0, 0, 0);
      Text(cr, run.label, first.origin_x, top - 20, 11, Align::kCenter, true);
      Text(cr, ErrorText(run.error, picture.units), first.origin_x, top - 7, 9.5, Align::kCenter);
      for (int row = 0; row < 3; ++row) {
        const PanelView& view = layout.panels[3 * r + static_cast<std::size_t>(row)];
        if (r % kColumnsPerStrip == 0) {  // the first column of a strip
          cairo_set_source_rgb(cr, 0, 0, 0);
          Text(cr, kRows[row], x0 - 10, view.origin_y + 4, 11, Align::kRight);
        }
        const std::optional<Shown> shown = ShownInRow(picture, run, row);
        if (!shown) {  // the phase did not run
          cairo_set_source_rgb(cr, 0.8, 0.8, 0.8);
          cairo_set_line_width(cr, 0.8);
          cairo_rectangle(cr, view.origin_x - panel.width / 2, view.origin_y - panel.height / 2, panel.width,
                          panel.height);
          cairo_stroke(cr);
          cairo_set_source_rgb(cr, 0.55, 0.55, 0.55);
          Text(cr, "(not reached)", view.origin_x, view.origin_y + 4, 10, Align::kCenter);
          continue;
        }
        static const std::vector<Contact> kNone;
        DrawScene(cr, view, panel.width, panel.height, picture.part, picture.gripper, *shown,
                  row == 2 ? run.result.contacts : kNone);
      }
      const PanelView& last = layout.panels[3 * r + 2];
      OutcomeText(cr, run.result.outcome, last.origin_x, last.origin_y + panel.height / 2 + 17, 11);
    }
    Legend(cr, 24, layout.height - 18, panel.scale, picture.units, picture.gripper.friction);
  };
  return figure;
}

PushGraspPicture RenderPicture(const std::string& units, const Part& part, const Gripper& gripper, const Grasp& grasp,
                               const Uncertainty& uncertainty, const PushGraspRunsRequest& request,
                               std::vector<PushGraspRun> runs) {
  PushGraspPicture picture;
  picture.units = units;
  picture.part = part;
  picture.gripper = gripper;
  picture.grasp = grasp;
  picture.title = part.name + ": push-grasp";
  const char* u = units.c_str();
  picture.subtitle = Format("grasp center (%g, %g) %s, angle %g°, opening %g %s", grasp.center.x(), grasp.center.y(),
                            u, grasp.angle / kDegree, grasp.opening, u);
  if (request.samples > 0)
    picture.subtitle += Format("  ·  samples 0–%d of seed %llu: position std %g %s, orientation std %g°",
                               request.samples - 1, static_cast<unsigned long long>(request.seed),
                               uncertainty.position_std, u, uncertainty.orientation_std / kDegree);
  picture.runs = std::move(runs);
  return picture;
}

PictureLayout WritePushGraspPicture(const PushGraspPicture& picture, const std::string& path) {
  const ImageFormat format = RequireImageFormat("picture", path);
  const Figure figure = PushGraspFigure(picture);
  WritePage(path, format, figure.layout.width, figure.layout.height, figure.draw);
  return figure.layout;
}

std::vector<std::string> WritePushGraspAnimation(const PushGraspPicture& picture, const std::string& path,
                                                 int max_frames,
                                                 const std::function<std::string(const std::string&)>& stage) {
  const auto target = [&](const std::string& name) { return stage ? stage(name) : name; };
  const ImageFormat format = RequireImageFormat("animation", path);
  if (picture.runs.empty()) throw InputError("animation: no push-grasp to draw");
  const PushGraspRun& run = picture.runs[0];
  const std::vector<PhaseRecord>& steps = run.result.step_records;

  struct Frame {
    Shown shown;
    std::string caption;
    bool last = false;
  };
  std::vector<Frame> frames = {{PreGrasp(picture, run.error), "pre-grasp pose", false}};
  // Evenly spaced steps, and the end of every phase.
  std::vector<std::size_t> chosen;
  const std::size_t budget = static_cast<std::size_t>(std::max(2, max_frames - 2));
  const std::size_t m = std::min(budget, steps.size());
  for (std::size_t k = 0; k < m; ++k) chosen.push_back(m == 1 ? steps.size() - 1 : k * (steps.size() - 1) / (m - 1));
  for (std::size_t i = 0; i + 1 < steps.size(); ++i)
    if (steps[i].name != steps[i + 1].name) chosen.push_back(i);
  std::sort(chosen.begin(), chosen.end());
  chosen.erase(std::unique(chosen.begin(), chosen.end()), chosen.end());
  for (std::size_t i : chosen)
    if (i < steps.size())
      frames.push_back({FromRecord(steps[i]), Format("%s, step %d of %d", steps[i].name.c_str(), steps[i].steps,
                                                     run.result.steps), false});
  const Shown end = run.result.phases.empty() ? frames[0].shown : FromRecord(run.result.phases.back());
  frames.push_back({end, run.result.phases.empty() ? "decided at the pre-grasp pose" : "after " + run.result.phases.back().name, true});

  std::vector<Shown> all;
  for (const Frame& f : frames) all.push_back(f.shown);
  const PanelSize panel = FitPanel(HalfExtent(picture, all), 520);
  const double width = std::max(kMinPageWidth, panel.width + 60);
  const double height = kHeader + panel.height + 56 + kLegend;
  const PanelView view{width / 2, kHeader + panel.height / 2, panel.scale};
  const auto draw = [&](cairo_t* cr, int index) {
    const Frame& frame = frames[static_cast<std::size_t>(index)];
    PageHeader(cr, width, picture.title, picture.subtitle);
    static const std::vector<Contact> kNone;
    DrawScene(cr, view, panel.width, panel.height, picture.part, picture.gripper, frame.shown,
              frame.last ? run.result.contacts : kNone);
    const double below = kHeader + panel.height + 20;
    cairo_set_source_rgb(cr, 0, 0, 0);
    Text(cr, Format("%s  ·  frame %d of %zu  ·  %s", frame.caption.c_str(), index + 1, frames.size(),
                    ErrorText(run.error, picture.units).c_str()),
         width / 2, below, 11, Align::kCenter);
    if (frame.last) OutcomeText(cr, run.result.outcome, width / 2, below + 18, 12);
    Legend(cr, 24, height - 18, panel.scale, picture.units, picture.gripper.friction);
  };
  const int count = static_cast<int>(frames.size());

  std::vector<std::string> written;
  if (format == ImageFormat::kPdf) {
    WritePdfPages(target(path), width, height, count, draw);
    return {path};
  }
  if (format == ImageFormat::kPng) {
    const std::string stem = path.substr(0, path.size() - 4);
    for (int i = 0; i < count; ++i) {
      written.push_back(Format("%s_%03d.png", stem.c_str(), i));
      WritePage(target(written.back()), ImageFormat::kPng, width, height, [&](cairo_t* cr) { draw(cr, i); });
    }
    return written;
  }
  // SVG: every frame a PNG image, each shown in its time slot by a discrete, looping animation.
  std::vector<double> durations(frames.size(), 0.12);
  durations.front() = 0.8;
  durations.back() = 2.0;
  const double total = std::accumulate(durations.begin(), durations.end(), 0.0);
  std::ofstream svg(target(path));
  svg << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << Format("<svg xmlns=\"http://www.w3.org/2000/svg\" xmlns:xlink=\"http://www.w3.org/1999/xlink\" "
                "width=\"%gpt\" height=\"%gpt\" viewBox=\"0 0 %g %g\">\n",
                width, height, width, height)
      << "<title>" << "push-grasp animation, " << count << " frames</title>\n";
  double start = 0;
  for (int i = 0; i < count; ++i) {
    const double end_time = start + durations[static_cast<std::size_t>(i)];
    const double a = start / total, b = end_time / total;
    std::string values, times;
    if (i == 0) {
      values = "inline;none", times = Format("0;%.6f", b);
    } else if (i == count - 1) {
      values = "none;inline", times = Format("0;%.6f", a);
    } else {
      values = "none;inline;none", times = Format("0;%.6f;%.6f", a, b);
    }
    const std::string png = PagePng(width, height, [&](cairo_t* cr) { draw(cr, i); });
    svg << Format("<image x=\"0\" y=\"0\" width=\"%g\" height=\"%g\" display=\"%s\" xlink:href=\"data:image/png;base64,",
                  width, height, i == 0 ? "inline" : "none")
        << Base64(png) << "\">\n"
        << Format("<animate attributeName=\"display\" values=\"%s\" keyTimes=\"%s\" dur=\"%.3fs\" "
                  "calcMode=\"discrete\" repeatCount=\"indefinite\"/></image>\n",
                  values.c_str(), times.c_str(), total);
    start = end_time;
  }
  svg << "</svg>\n";
  svg.close();
  if (!svg) throw InputError("animation " + path + ": cannot write the file");
  return {path};
}

Figure GraspMapFigure(const GraspMap& map) {
  constexpr double kLeft = 90, kTop = 78, kBottomSpace = 84, kRightSpace = 150, kMaxW = 560, kMaxH = 500;
  std::vector<Segment> lines;
  double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
  const auto take = [&](const Vec2& p) {
    xmin = std::min(xmin, p.x()), xmax = std::max(xmax, p.x());
    ymin = std::min(ymin, p.y()), ymax = std::max(ymax, p.y());
  };
  for (const Vec2& v : map.part.outline) take(v);
  for (const MappedGrasp& g : map.grasps) {
    lines.push_back(GraspLine(map.part, g.grasp));
    take(lines.back().a);
    take(lines.back().b);
  }
  // The best grasp's jaws at the pre-grasp pose, in the part frame.
  std::vector<std::vector<Vec2>> jaws;
  if (map.draw_best_gripper && map.best >= 0) {
    const Grasp& g = map.grasps[static_cast<std::size_t>(map.best)].grasp;
    for (int side : {1, -1}) {
      jaws.emplace_back();
      for (const Vec2& q : JawOutline(-side * g.opening / 2, side, map.gripper)) {
        jaws.back().push_back(g.center + Rotate(q, g.angle));
        take(jaws.back().back());
      }
    }
  }
  const double margin = 0.05 * map.part.diameter;
  xmin -= margin, xmax += margin, ymin -= margin, ymax += margin;
  const double scale = std::min(kMaxW / (xmax - xmin), kMaxH / (ymax - ymin));
  const double w = (xmax - xmin) * scale, h = (ymax - ymin) * scale;
  Figure figure;
  PictureLayout& layout = figure.layout;
  layout.pixels_per_point = kPngScale;
  layout.width = std::max(kMinPageWidth, kLeft + w + kRightSpace);
  layout.height = kTop + h + kBottomSpace;
  const Scale x{xmin, xmax, kLeft, kLeft + w}, y{ymin, ymax, kTop + h, kTop};
  const PanelView view{x(0), y(0), scale};
  layout.panels = {view};
  std::vector<std::pair<Vec2, Vec2>> page_lines;
  for (const Segment& l : lines) page_lines.push_back({view.ToPage(l.a), view.ToPage(l.b)});
  constexpr double kTwinGap = 5;  // [pt], about two line widths
  const std::vector<Vec2> apart = SeparateTwins(page_lines, kTwinGap);

  figure.draw = [&map, layout, page_lines, apart, jaws, x, y, view](cairo_t* cr) {
    PageHeader(cr, layout.width, map.title, map.subtitle);
    for (const Polygon& piece : map.part.pieces) {
      FillPolygon(cr, view, piece);
      SetColour(cr, Hex(0xD5DEEA));
      cairo_fill(cr);
    }
    for (const Polygon& hole : map.part.holes) {
      FillPolygon(cr, view, hole);
      cairo_set_source_rgb(cr, 1, 1, 1);
      cairo_fill(cr);
    }
    const auto outline = [&] {
      FillPolygon(cr, view, map.part.outline);
      for (const Polygon& hole : map.part.holes) FillPolygon(cr, view, hole);
      SetColour(cr, kPartEdge);
      cairo_set_line_width(cr, 1.2);
      cairo_stroke(cr);
    };
    outline();

    // Lowest value first, so that the good grasps lie on top; the best one last of all.
    std::vector<std::size_t> order(map.grasps.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      const bool best_a = static_cast<int>(a) == map.best, best_b = static_cast<int>(b) == map.best;
      if (best_a != best_b) return best_b;
      return map.grasps[a].value < map.grasps[b].value;
    });
    for (std::size_t j = 0; j < jaws.size(); ++j) {  // the best grasp's gripper, under the lines
      FillPolygon(cr, view, jaws[j]);
      SetColour(cr, j == 0 ? kJaw1Colour : kJaw2Colour, 0.8);
      cairo_fill(cr);
    }
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
    std::vector<Vec2> label_anchors, label_sizes;
    std::vector<std::size_t> labelled;
    for (std::size_t k : order) {
      const Vec2 a = page_lines[k].first + apart[k], b = page_lines[k].second + apart[k];
      const bool best = static_cast<int>(k) == map.best;
      if (best) {
        cairo_set_source_rgb(cr, 0, 0, 0);
        cairo_set_line_width(cr, 6.5);
        Line(cr, a.x(), a.y(), b.x(), b.y());
      }
      SetColour(cr, Viridis(map.grasps[k].value), best ? 1 : 0.85);
      cairo_set_line_width(cr, best ? 3.5 : 1.8);
      Line(cr, a.x(), a.y(), b.x(), b.y());
      const Vec2 c = view.ToPage(map.grasps[k].grasp.center);
      if (best) {
        cairo_arc(cr, c.x(), c.y(), 4.5, 0, 2 * kPi);
        cairo_set_source_rgb(cr, 0, 0, 0);
        cairo_fill(cr);
      }
      if (map.label_grasps) {  // the push direction: jaw 1 advances from a towards b
        SetColour(cr, Viridis(map.grasps[k].value));
        if ((b - a).norm() > 1) ArrowHead(cr, b, b - a, best ? 11 : 8);
        label_anchors.push_back(b);
        label_sizes.push_back({TextWidth(cr, map.grasps[k].id, 9, best), 11});
        labelled.push_back(k);
      }
    }
    if (map.label_grasps) {  // the best first, so that it keeps its place, then by value
      std::vector<std::size_t> by_importance(labelled.size());
      std::iota(by_importance.begin(), by_importance.end(), 0);
      std::reverse(by_importance.begin(), by_importance.end());  // `order` drew the best last
      std::vector<Vec2> anchors, sizes;
      for (std::size_t i : by_importance) anchors.push_back(label_anchors[i]), sizes.push_back(label_sizes[i]);
      const std::vector<LabelBox> boxes = PlaceLabels(anchors, sizes);
      cairo_set_source_rgb(cr, 0, 0, 0);
      for (std::size_t n = 0; n < boxes.size(); ++n) {
        const std::size_t k = labelled[by_importance[n]];
        Text(cr, map.grasps[k].id, boxes[n].x0, boxes[n].y1 - 2, 9, Align::kLeft, static_cast<int>(k) == map.best);
      }
    }
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
    const double dash[] = {3, 3};
    cairo_set_dash(cr, dash, 2, 0);  // the outline again, dashed, over the lines
    outline();
    cairo_set_dash(cr, nullptr, 0, 0);
    if (map.best >= 0) {
      const MappedGrasp& best = map.grasps[static_cast<std::size_t>(map.best)];
      cairo_set_source_rgb(cr, 0, 0, 0);
      const std::string value = map.best_value_text.empty() ? Format("%.3f", best.value) : map.best_value_text;
      const std::string what = Format("outlined, with a dot at its center: the best grasp, %s (%s %s)", best.id.c_str(),
                                      map.value_label.c_str(), value.c_str());
      const std::string jaw_text = "its jaws at the pre-grasp pose, jaw 1 pushing along the arrow";
      // On one line if it fits the page, else broken after the best grasp (it was cut at the edge).
      if (jaws.empty()) {
        Text(cr, what, x.page_lo, layout.height - 12, 10.5);
      } else if (TextWidth(cr, what + "; " + jaw_text, 10.5) <= layout.width - x.page_lo - 12) {
        Text(cr, what + "; " + jaw_text, x.page_lo, layout.height - 12, 10.5);
      } else {
        Text(cr, what + ";", x.page_lo, layout.height - 26, 10.5);
        Text(cr, jaw_text, x.page_lo, layout.height - 12, 10.5);
      }
    }
    const std::string u = " [" + map.units + "]";
    Axes(cr, x, y, Ticks(x.lo, x.hi, 6), Ticks(y.lo, y.hi, 6), "x in the part frame" + u, "y in the part frame" + u);
    ColourBar(cr, x.page_hi + 28, y.page_hi, y.page_lo, map.value_label);
  };
  return figure;
}

PictureLayout WriteGraspMap(const GraspMap& map, const std::string& path) {
  const ImageFormat format = RequireImageFormat("grasp map", path);
  const Figure figure = GraspMapFigure(map);
  WritePage(path, format, figure.layout.width, figure.layout.height, figure.draw);
  return figure.layout;
}

void WritePartPicture(const Part& part, const std::string& units, const std::string& title,
                      const std::string& subtitle, const std::string& path) {
  const ImageFormat format = RequireImageFormat("part picture", path);
  constexpr double kLeft = 90, kTop = 78, kBottomSpace = 60, kRightSpace = 40, kMaxW = 560, kMaxH = 500;
  Vec2 lo = part.outline[0], hi = part.outline[0];
  for (const Vec2& v : part.outline) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  const Vec2 margin = Vec2::Constant(0.05 * part.diameter);
  lo -= margin, hi += margin;
  const double scale = std::min(kMaxW / (hi.x() - lo.x()), kMaxH / (hi.y() - lo.y()));
  const double w = (hi.x() - lo.x()) * scale, h = (hi.y() - lo.y()) * scale;
  const double width = std::max(kMinPageWidth, kLeft + w + kRightSpace), height = kTop + h + kBottomSpace;
  const Scale x{lo.x(), hi.x(), kLeft, kLeft + w}, y{lo.y(), hi.y(), kTop + h, kTop};
  const PanelView view{x(0), y(0), scale};
  WritePage(path, format, width, height, [&](cairo_t* cr) {
    PageHeader(cr, width, title, subtitle);
    cairo_set_fill_rule(cr, CAIRO_FILL_RULE_EVEN_ODD);  // the holes cut out of the outline
    FillPolygon(cr, view, part.outline);
    for (const Polygon& hole : part.holes) FillPolygon(cr, view, hole);
    SetColour(cr, kPartColour, 0.35);
    cairo_fill_preserve(cr);
    SetColour(cr, kPartEdge);
    cairo_set_line_width(cr, 1.2);
    cairo_stroke(cr);
    const auto dots = [&](const Polygon& polygon) {
      for (const Vec2& v : polygon) {
        const Vec2 p = view.ToPage(v);
        cairo_arc(cr, p.x(), p.y(), 1.6, 0, 2 * kPi);
        cairo_fill(cr);
      }
    };
    dots(part.outline);
    for (const Polygon& hole : part.holes) dots(hole);
    const Vec2 c = view.ToPage(part.centroid);  // a cross at the centroid
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_set_line_width(cr, 1.5);
    Line(cr, c.x() - 6, c.y(), c.x() + 6, c.y());
    Line(cr, c.x(), c.y() - 6, c.x(), c.y() + 6);
    Text(cr, "+ centroid; dots: the vertices", x.page_lo, height - 12, 10.5);
    const std::string u = " [" + units + "]";
    Axes(cr, x, y, Ticks(x.lo, x.hi, 6), Ticks(y.lo, y.hi, 6), "x in the part frame" + u, "y in the part frame" + u);
  });
}

}  // namespace pushgrasp
