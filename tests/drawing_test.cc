// The drawing module: what the pictures contain. SVG fills are read back as polygons in page
// coordinates and PNG pixels through cairo, and compared with where the part, the jaws and the
// grasps must be; the plan report is loaded in headless Chromium.
#include <cairo.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "pushgrasp/drawing/heatmap.h"
#include "pushgrasp/drawing/image_format.h"
#include "pushgrasp/drawing/line_chart.h"
#include "pushgrasp/drawing/plan_report.h"
#include "pushgrasp/drawing/scene_pictures.h"
#include "pushgrasp/evaluator/error.h"
#include "cli_runner.h"
#include "temp_dir_test.h"
#include "test_parts.h"

namespace pushgrasp {
namespace {

namespace fs = std::filesystem;
using namespace pushgrasp::testing;
using pushgrasp::testing::Quote;
using ::testing::HasSubstr;

// The scene colours of drawing/src/canvas.h.
constexpr unsigned kPart = 0x4C78A8, kJaw1 = 0xE45756, kJaw2 = 0x6B6B6B;

std::string ReadFile(const fs::path& path) {
  std::ifstream file(path, std::ios::binary);
  std::stringstream text;
  text << file.rdbuf();
  return text.str();
}

// A filled SVG path: its colour and the points of its M and L commands, in page coordinates.
struct Fill {
  unsigned rgb = 0;
  double opacity = 1;
  std::vector<Vec2> points;
  double MinX() const { double v = 1e300; for (const Vec2& p : points) v = std::min(v, p.x()); return v; }
  double MaxX() const { double v = -1e300; for (const Vec2& p : points) v = std::max(v, p.x()); return v; }
  double MinY() const { double v = 1e300; for (const Vec2& p : points) v = std::min(v, p.y()); return v; }
  double MaxY() const { double v = -1e300; for (const Vec2& p : points) v = std::max(v, p.y()); return v; }
};

// Every <path> with a `fill:rgb(r%,g%,b%)` style, in document (drawing) order; the points of its
// first closed subpath.
std::vector<Fill> SvgFills(const std::string& svg) {
  std::vector<Fill> fills;
  for (std::size_t at = 0; (at = svg.find("<path", at)) != std::string::npos; ++at) {
    const std::string element = svg.substr(at, svg.find('>', at) - at);
    const std::size_t colour = element.find("fill:rgb(");
    if (colour == std::string::npos) continue;
    Fill fill;
    double r = 0, g = 0, b = 0;
    std::sscanf(element.c_str() + colour, "fill:rgb(%lf%%,%lf%%,%lf%%)", &r, &g, &b);
    const auto byte = [](double percent) { return static_cast<unsigned>(std::lround(percent * 2.55)); };
    fill.rgb = byte(r) << 16 | byte(g) << 8 | byte(b);
    if (const std::size_t o = element.find("fill-opacity:"); o != std::string::npos)
      std::sscanf(element.c_str() + o, "fill-opacity:%lf", &fill.opacity);
    const std::size_t d = element.find(" d=\"");
    std::stringstream path(element.substr(d + 4, element.find('"', d + 4) - d - 4));
    for (std::string token; path >> token && token != "Z";) {
      if (token == "M" || token == "L") {
        double x = 0, y = 0;
        path >> x >> y;
        fill.points.push_back({x, y});
      }
    }
    fills.push_back(fill);
  }
  return fills;
}

std::vector<Fill> FillsOf(const std::vector<Fill>& fills, unsigned rgb) {
  std::vector<Fill> out;
  for (const Fill& f : fills)
    if (f.rgb == rgb && f.opacity == 1) out.push_back(f);
  return out;
}

// A PNG read back through cairo: the colour of the pixel under a page point.
class Png {
 public:
  explicit Png(const std::string& path) : surface_(cairo_image_surface_create_from_png(path.c_str())) {}
  ~Png() { cairo_surface_destroy(surface_); }
  bool ok() const { return cairo_surface_status(surface_) == CAIRO_STATUS_SUCCESS; }
  int width() const { return cairo_image_surface_get_width(surface_); }
  unsigned At(const Vec2& page, double pixels_per_point) const {
    const int x = static_cast<int>(page.x() * pixels_per_point), y = static_cast<int>(page.y() * pixels_per_point);
    const unsigned char* row = cairo_image_surface_get_data(surface_) + y * cairo_image_surface_get_stride(surface_);
    std::uint32_t pixel;
    std::memcpy(&pixel, row + 4 * x, 4);
    return pixel & 0xFFFFFF;
  }

 private:
  cairo_surface_t* surface_;
};

class DrawingFiles : public testing::TempDirTest {
 protected:
  // The L-shape (two convex pieces) pushed along its x axis through (40, 12.5).
  PushGraspPicture LPicture(const PoseError& error = {}, bool record_steps = false) const {
    PushGraspPicture picture;
    picture.title = "l_shape";
    picture.part = MakePart("l_shape", LShapePolygon());
    picture.grasp = {Vec2(40, 12.5), 0, 130};
    const Scene scene(picture.part, picture.gripper);
    Simulator simulator(scene);
    PushGraspRun run{"nominal", error, {}};
    simulator.Run(picture.grasp, error, &run.result, nullptr, record_steps);
    picture.runs.push_back(run);
    return picture;
  }
};

Vec2 InGripperFrame(const Pose2& pose, const Vec2& p) { return Rotate(p, pose.theta) + Vec2(pose.x, pose.y); }

TEST(ImageFormat, ChosenByTheExtension) {
  EXPECT_EQ(ImageFormatOf("a.png"), ImageFormat::kPng);
  EXPECT_EQ(ImageFormatOf("dir/A.SVG"), ImageFormat::kSvg);
  EXPECT_EQ(ImageFormatOf("x.y.pdf"), ImageFormat::kPdf);
  EXPECT_EQ(ImageFormatOf("a.jpg"), std::nullopt);
  EXPECT_EQ(ImageFormatOf("a.png/b"), std::nullopt);
  EXPECT_EQ(ImageFormatOf("png"), std::nullopt);
  try {
    RequireImageFormat("--out", "picture.gif");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "--out picture.gif: must end in .png, .svg or .pdf");
  }
}

TEST_F(DrawingFiles, SvgHasOnePathPerPieceAndTheJawsWhereTheGraspSays) {
  const PushGraspPicture picture = LPicture();
  const SimulationResult& result = picture.runs[0].result;
  ASSERT_EQ(result.phases.size(), 2u) << ToString(result.outcome);
  ASSERT_EQ(picture.part.pieces.size(), 2u);
  const PictureLayout layout = WritePushGraspPicture(picture, Path("l.svg"));
  ASSERT_EQ(layout.panels.size(), 3u);
  const std::vector<Fill> fills = SvgFills(ReadFile(Path("l.svg")));

  const std::vector<Fill> pieces = FillsOf(fills, kPart), jaw1 = FillsOf(fills, kJaw1), jaw2 = FillsOf(fills, kJaw2);
  ASSERT_EQ(pieces.size(), 2u * 3u + 1u);  // two pieces in each of the three rows, and the legend's swatch
  ASSERT_EQ(jaw1.size(), 3u + 1u);    // one per row, and the legend's swatch
  ASSERT_EQ(jaw2.size(), 3u + 1u);

  const double half_opening = picture.grasp.opening / 2, half_length = picture.gripper.jaw_length / 2;
  const double t = picture.gripper.jaw_thickness;
  const std::vector<std::pair<double, double>> jaw_x = {
      {-half_opening, half_opening}, {result.phases[0].jaw1_x, result.phases[0].jaw2_x},
      {result.phases[1].jaw1_x, result.phases[1].jaw2_x}};
  for (int row = 0; row < 3; ++row) {
    const PanelView& view = layout.panels[static_cast<std::size_t>(row)];
    SCOPED_TRACE("row " + std::to_string(row));
    // Jaw faces at the grasp's opening (pre-grasp) or where the simulator left them.
    EXPECT_NEAR(jaw1[row].MaxX(), view.ToPage({jaw_x[row].first, 0}).x(), 0.01);
    EXPECT_NEAR(jaw1[row].MinX(), view.ToPage({jaw_x[row].first - t, 0}).x(), 0.01);
    EXPECT_NEAR(jaw2[row].MinX(), view.ToPage({jaw_x[row].second, 0}).x(), 0.01);
    EXPECT_NEAR(jaw2[row].MaxX(), view.ToPage({jaw_x[row].second + t, 0}).x(), 0.01);
    EXPECT_NEAR(jaw1[row].MinY(), view.ToPage({0, half_length}).y(), 0.01);
    EXPECT_NEAR(jaw1[row].MaxY(), view.ToPage({0, -half_length}).y(), 0.01);
    // The faces' corners rounded by the tip radius, as simulated: no drawn point at a sharp corner.
    const double r = picture.gripper.tip_radius * view.scale;
    ASSERT_GT(r, 0.5);
    for (const Fill* jaw : {&jaw1[row], &jaw2[row]}) {
      EXPECT_GT(jaw->points.size(), 4u);
      const double face_x = jaw == &jaw1[row] ? jaw->MaxX() : jaw->MinX();
      for (const Vec2& p : jaw->points)
        for (double corner_y : {jaw->MinY(), jaw->MaxY()})
          EXPECT_GT((p - Vec2(face_x, corner_y)).norm(), 0.3 * r) << p.transpose();
    }
    // Every piece's vertices where the pose puts them.
    const Pose2 pose = row == 0 ? PartPose(picture.part.centroid, picture.grasp, {})
                                : result.phases[static_cast<std::size_t>(row - 1)].part_pose;
    for (std::size_t k = 0; k < 2; ++k) {
      const Polygon& piece = picture.part.pieces[k];
      const Fill& drawn = pieces[static_cast<std::size_t>(row) * 2 + k];
      ASSERT_EQ(drawn.points.size(), piece.size());
      for (std::size_t i = 0; i < piece.size(); ++i)
        EXPECT_NEAR((drawn.points[i] - view.ToPage(InGripperFrame(pose, piece[i]))).norm(), 0, 0.01);
    }
  }
}

TEST_F(DrawingFiles, PngHasThePartsColourAtItsCentroidAndBackgroundOutside) {
  PushGraspPicture picture = LPicture();
  picture.part = MakePart("rectangle", RectanglePolygon());  // convex: its centroid lies inside it
  picture.grasp = {Vec2(50, 20), 0.3, 160};
  const PoseError error{0, 6, Rad(25)};
  picture.runs[0].error = error;
  const Scene scene(picture.part, picture.gripper);
  Simulator(scene).Run(picture.grasp, error, &picture.runs[0].result);
  const PictureLayout layout = WritePushGraspPicture(picture, Path("r.png"));
  const Png png(Path("r.png"));
  ASSERT_TRUE(png.ok());
  EXPECT_EQ(png.width(), static_cast<int>(std::ceil(layout.width * layout.pixels_per_point)));

  const PanelView& pre = layout.panels[0];
  const Pose2 pose = PartPose(picture.part.centroid, picture.grasp, error);
  EXPECT_EQ(png.At(pre.ToPage(InGripperFrame(pose, picture.part.centroid)), layout.pixels_per_point), kPart);
  // Just outside each corner, along its diagonal from the centroid: background.
  for (const Vec2& corner : picture.part.outline) {
    const Vec2 outside = corner + 4 * (corner - picture.part.centroid).normalized();
    EXPECT_EQ(png.At(pre.ToPage(InGripperFrame(pose, outside)), layout.pixels_per_point), 0xFFFFFFu);
  }
  // The jaws' middles in their colours.
  const double h = picture.grasp.opening / 2, t = picture.gripper.jaw_thickness;
  EXPECT_EQ(png.At(pre.ToPage({-h - t / 2, 0}), layout.pixels_per_point), kJaw1);
  EXPECT_EQ(png.At(pre.ToPage({h + t / 2, 0}), layout.pixels_per_point), kJaw2);
}

TEST_F(DrawingFiles, HolesAreCutOutOfThePart) {
  PushGraspPicture picture = LPicture();
  const Polygon hole{{20, 10}, {45, 10}, {45, 30}, {20, 30}};
  picture.part = MakePart("holed", RectanglePolygon(), {hole});
  picture.grasp = {Vec2(50, 20), 0, 160};
  const Scene scene(picture.part, picture.gripper);
  Simulator(scene).Run(picture.grasp, {}, &picture.runs[0].result);
  const PictureLayout layout = WritePushGraspPicture(picture, Path("h.png"));
  const Png png(Path("h.png"));
  ASSERT_TRUE(png.ok());
  const PanelView& pre = layout.panels[0];
  const Pose2 pose = PartPose(picture.part.centroid, picture.grasp, {});
  const auto at = [&](const Vec2& p) { return png.At(pre.ToPage(InGripperFrame(pose, p)), layout.pixels_per_point); };
  EXPECT_EQ(at({32.5, 20}), 0xFFFFFFu);  // the hole's middle
  EXPECT_EQ(at({75, 20}), kPart);        // solid part beside it
}

TEST_F(DrawingFiles, NotReachedPhasesLeaveTheirPanelsEmpty) {
  PushGraspPicture picture = LPicture();
  picture.grasp.opening = 60;  // narrower than the part: the jaws come down on it
  picture.runs[0].result = SimulationResult{};
  Simulator(Scene(picture.part, picture.gripper)).Run(picture.grasp, {}, &picture.runs[0].result);
  ASSERT_EQ(picture.runs[0].result.outcome, Outcome::kJawLandsOnPart);
  WritePushGraspPicture(picture, Path("landed.svg"));
  // The pre-grasp row's two pieces and the legend's swatch.
  EXPECT_EQ(FillsOf(SvgFills(ReadFile(Path("landed.svg"))), kPart).size(), 2u + 1u);
}

TEST_F(DrawingFiles, StepRecordsAreOptionalAndChangeNothing) {
  const PushGraspPicture plain = LPicture({0, 4, Rad(10)}), recorded = LPicture({0, 4, Rad(10)}, true);
  const SimulationResult &a = plain.runs[0].result, &b = recorded.runs[0].result;
  EXPECT_TRUE(a.step_records.empty());
  ASSERT_EQ(b.step_records.size(), static_cast<std::size_t>(b.steps));
  EXPECT_EQ(a.outcome, b.outcome);
  EXPECT_EQ(a.steps, b.steps);
  ASSERT_EQ(a.phases.size(), b.phases.size());
  for (std::size_t i = 0; i < a.phases.size(); ++i) {
    EXPECT_EQ(a.phases[i].part_pose.x, b.phases[i].part_pose.x);
    EXPECT_EQ(a.phases[i].part_pose.theta, b.phases[i].part_pose.theta);
  }
  // Steps numbered 1, 2, …; the last one is the state the last phase ended in.
  for (std::size_t i = 0; i < b.step_records.size(); ++i) EXPECT_EQ(b.step_records[i].steps, static_cast<int>(i) + 1);
  EXPECT_EQ(b.step_records.front().name, "push");
  EXPECT_EQ(b.step_records.back().name, b.phases.back().name);
  EXPECT_EQ(b.step_records.back().part_pose.x, b.phases.back().part_pose.x);
  EXPECT_EQ(b.step_records.back().jaw2_x, b.phases.back().jaw2_x);
}

TEST_F(DrawingFiles, AnimationFramesInEveryFormat) {
  const PushGraspPicture picture = LPicture({0, 2, 0}, true);  // about 20 steps: a quick test
  const int steps = picture.runs[0].result.steps;
  ASSERT_GT(steps, 2);
  // Given room: the pre-grasp pose, every step, the outcome.
  const int room = steps + 2;
  const std::size_t frames = static_cast<std::size_t>(room);

  ASSERT_EQ(WritePushGraspAnimation(picture, Path("a.svg"), room), std::vector<std::string>{Path("a.svg")});
  const std::string svg = ReadFile(Path("a.svg"));
  std::size_t images = 0, animations = 0;
  for (std::size_t at = 0; (at = svg.find("<image ", at)) != std::string::npos; ++at) ++images;
  for (std::size_t at = 0; (at = svg.find("<animate attributeName=\"display\"", at)) != std::string::npos; ++at)
    ++animations;
  EXPECT_EQ(images, frames);
  EXPECT_EQ(animations, frames);
  EXPECT_THAT(svg, HasSubstr("xlink:href=\"data:image/png;base64,iVBORw0KGgo"));  // PNG's signature
  EXPECT_THAT(svg, HasSubstr("repeatCount=\"indefinite\""));

  const std::vector<std::string> pngs = WritePushGraspAnimation(picture, Path("f.png"), room);
  ASSERT_EQ(pngs.size(), frames);
  EXPECT_EQ(pngs.front(), Path("f_000.png"));
  for (const std::string& png : pngs) EXPECT_EQ(ReadFile(png).substr(0, 8), "\x89PNG\r\n\x1a\n") << png;
  EXPECT_NE(ReadFile(pngs[1]), ReadFile(pngs[frames - 2]));  // the part moved

  WritePushGraspAnimation(picture, Path("a.pdf"), room);
  const std::string pdf = ReadFile(Path("a.pdf"));
  EXPECT_EQ(pdf.substr(0, 5), "%PDF-");
  std::size_t pages = 0;
  for (std::size_t at = 0; (at = pdf.find("/Type /Page %", at)) != std::string::npos; ++at) ++pages;
  EXPECT_EQ(pages, frames);

  // A longer push-grasp is cut to the frame budget: 4 evenly spaced steps and the push's last step,
  // between the pre-grasp pose and the outcome.
  const std::size_t cut = WritePushGraspAnimation(picture, Path("short.png"), 6).size();
  EXPECT_GE(cut, 6u);
  EXPECT_LE(cut, 7u);
}

TEST_F(DrawingFiles, GraspMapDrawsTheBestOnTopInItsColour) {
  GraspMap map;
  map.part = MakePart("rectangle", RectanglePolygon());
  map.grasps = {{"low", {Vec2(30, 20), Rad(90), 80}, 0.1},
                {"best", {Vec2(50, 20), 0, 140}, 1.0},
                {"mid", {Vec2(70, 20), Rad(90), 80}, 0.5}};
  map.best = 1;
  const PictureLayout layout = WriteGraspMap(map, Path("map.png"));
  ASSERT_EQ(layout.panels.size(), 1u);
  const PanelView& view = layout.panels[0];
  const Png png(Path("map.png"));
  ASSERT_TRUE(png.ok());
  const double ppp = layout.pixels_per_point;
  EXPECT_EQ(png.At(view.ToPage({50, 20}), ppp), 0x000000u);         // the best's center dot
  EXPECT_EQ(png.At(view.ToPage({85, 20}), ppp), 0xFDE725u);         // its line, viridis(1), over the others
  EXPECT_EQ(png.At(view.ToPage({50, 30}), ppp), 0xD5DEEAu);         // the part, no line there
  EXPECT_EQ(png.At(view.ToPage({50, 49}), ppp), 0xFFFFFFu);         // outside the part and the lines
  // The crossing lines lie along x = 30 and x = 70, dark (viridis 0.1) and mid (0.5) blue-green.
  EXPECT_NE(png.At(view.ToPage({30, 30}), ppp), 0xD5DEEAu);
  EXPECT_NE(png.At(view.ToPage({70, 30}), ppp), png.At(view.ToPage({30, 30}), ppp));

  WriteGraspMap(map, Path("map.svg"));
  EXPECT_EQ(FillsOf(SvgFills(ReadFile(Path("map.svg"))), 0xD5DEEA).size(), map.part.pieces.size());

  // The report's map: the chosen grasp's jaws in the part frame, jaw 1 behind the pushing end.
  map.gripper.jaw_length = 30, map.gripper.jaw_thickness = 8, map.gripper.tip_radius = 2;
  map.draw_best_gripper = true;
  map.label_grasps = true;
  const PictureLayout with_jaws = WriteGraspMap(map, Path("jaws.svg"));
  const PanelView& v = with_jaws.panels[0];
  std::vector<Fill> jaw1, jaw2;
  for (const Fill& f : SvgFills(ReadFile(Path("jaws.svg")))) {
    if (f.opacity < 1 && f.rgb == kJaw1) jaw1.push_back(f);
    if (f.opacity < 1 && f.rgb == kJaw2) jaw2.push_back(f);
  }
  ASSERT_EQ(jaw1.size(), 1u);
  ASSERT_EQ(jaw2.size(), 1u);
  // The best grasp: center (50, 20), angle 0, opening 140: jaw 1's face at x = -20, its back at -28;
  // jaw 2's face at 120; both 30 long across y = 20.
  EXPECT_NEAR(jaw1[0].MaxX(), v.ToPage({-20, 0}).x(), 0.01);
  EXPECT_NEAR(jaw1[0].MinX(), v.ToPage({-28, 0}).x(), 0.01);
  EXPECT_NEAR(jaw2[0].MinX(), v.ToPage({120, 0}).x(), 0.01);
  EXPECT_NEAR(jaw1[0].MinY(), v.ToPage({0, 35}).y(), 0.01);
  EXPECT_NEAR(jaw1[0].MaxY(), v.ToPage({0, 5}).y(), 0.01);
  EXPECT_GT(jaw1[0].points.size(), 4u);  // the rounded tips
}

// The page x of the M/L points of the only stroked path drawn in `rgb`.
std::vector<double> StrokeXs(const std::string& svg, const std::string& colour) {
  std::vector<double> xs;
  for (std::size_t at = 0; (at = svg.find("<path", at)) != std::string::npos; ++at) {
    const std::string element = svg.substr(at, svg.find('>', at) - at);
    if (element.find("stroke:" + colour) == std::string::npos || element.find("fill:none") == std::string::npos)
      continue;
    std::stringstream path(element.substr(element.find(" d=\"") + 4));
    for (std::string token; path >> token && token != "Z";) {
      if (token == "M" || token == "L") {
        double x = 0, y = 0;
        path >> x >> y;
        xs.push_back(x);
      }
    }
  }
  return xs;
}

TEST_F(DrawingFiles, LineChartHasALogAxisAndOneBandPerSeries) {
  LineChart chart;
  chart.title = "regret";
  for (const char* name : {"a", "b"}) {
    ChartPanel panel;
    panel.title = name;
    panel.log_x = true;
    panel.series = {{"uniform", {10, 100, 1000}, {0.3, 0.2, 0.1}, {0.2, 0.1, 0}, {0.4, 0.3, 0.2}},
                    {"thompson", {10, 100, 1000}, {0.2, 0.1, 0}, {}, {}}};
    chart.panels.push_back(panel);
  }
  WriteLineChart(chart, Path("c.svg"));
  const std::string svg = ReadFile(Path("c.svg"));
  std::size_t bands = 0;
  for (const Fill& f : SvgFills(svg)) bands += f.opacity < 0.5;
  EXPECT_EQ(bands, 2u);  // uniform's band in each panel; thompson has none
  // Tableau's first colour, rgb(30.588235%,47.45098%,65.490196%): uniform's lines. Decades equally spaced.
  const std::vector<double> xs = StrokeXs(svg, "rgb(30.588235%,47.45098%,65.490196%)");
  ASSERT_EQ(xs.size(), 3u + 3u + 2u);  // a line in each panel, and the legend's
  EXPECT_NEAR(xs[1] - xs[0], xs[2] - xs[1], 1e-3);
  EXPECT_GT(xs[1] - xs[0], 100);

  chart.panels[0].series[1].x[0] = 0;
  EXPECT_THROW(WriteLineChart(chart, Path("bad.svg")), InputError);
}

// ---------------------------------------------------------------------------------------------
// The plan report.

std::string Id(int k) {
  char text[16];
  std::snprintf(text, sizeof text, "c%03d", k);
  return text;
}

PlanReportInput HandMadeReport() {
  PlanReportInput in;
  in.title = "configs/rectangle.yaml (hand-made)";
  in.part = MakePart("rectangle", RectanglePolygon());
  in.uncertainty = {3, Rad(5), 0};
  in.seed = 7;
  in.best = {"c001", {Vec2(50, 20), Rad(90), 80}, 0.93, 0.88, 0.96, 400, {}};
  in.refined = true;
  in.runner_ups = {{"c004", {Vec2(50, 25), Rad(90), 80}, 0.90, 0.84, 0.94, 300, {}},
                   {"c009", {Vec2(50, 20), 0, 140}, 0.41, 0.33, 0.50, 120, {}}};
  for (int k = 0; k < 12; ++k)
    in.ranked.push_back({Id(k), {Vec2(20 + 5 * k, 20), Rad(90 + 4 * k), 80}, k / 11.0});
  in.ranked[1].id = "c001";
  // What the plan command hands over (the report simulates nothing): the nominal run and 5 samples.
  const Scene scene(in.part, in.gripper);
  in.nominal = SimulatePushGraspRuns(scene, in.best.grasp, in.uncertainty, {}).front();
  PushGraspRunsRequest strip;
  strip.samples = 5;
  strip.seed = in.seed;
  in.outcomes = SimulatePushGraspRuns(scene, in.best.grasp, in.uncertainty, strip);
  in.settings = "planner:\n  policy: thompson  # <not html>\n  budget: 2000\n";
  return in;
}

TEST_F(DrawingFiles, PlanReportIsOneSelfContainedPage) {
  const fs::path path = WritePlanReport(dir_ / "out", HandMadeReport());
  EXPECT_EQ(path, dir_ / "out" / "report.html");
  const std::string html = ReadFile(path);
  std::size_t images = 0;
  for (std::size_t at = 0; (at = html.find("<img ", at)) != std::string::npos; ++at) {
    ++images;
    EXPECT_EQ(html.substr(html.find("src=", at), 38), "src=\"data:image/png;base64,iVBORw0KGgo");  // a PNG
  }
  EXPECT_EQ(images, 4u);  // the best grasp, its runner-ups, the grasp map, the outcome strip
  EXPECT_EQ(html.find("http"), std::string::npos);  // nothing fetched from outside
  EXPECT_THAT(html, HasSubstr("0.930"));
  EXPECT_THAT(html, HasSubstr("[0.880, 0.960]"));
  EXPECT_THAT(html, HasSubstr("refined"));
  EXPECT_THAT(html, HasSubstr("<td>c004</td>"));
  EXPECT_THAT(html, HasSubstr("<td>c009</td>"));
  EXPECT_THAT(html, HasSubstr("policy: thompson  # &lt;not html&gt;"));
  EXPECT_THAT(html, HasSubstr("samples 0–4"));
}

// Runs headless Chromium on `page` and returns the DOM it ends with.
std::string ChromiumDom(const fs::path& page, const fs::path& profile) {
  const std::string command = "timeout 90 chromium --headless --no-sandbox --disable-gpu --user-data-dir=" +
                              Quote(profile.string()) + " --dump-dom " + Quote("file://" + page.string()) +
                              " 2>/dev/null";
  std::string dom;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return dom;
  char buffer[4096];
  for (std::size_t n; (n = fread(buffer, 1, sizeof buffer, pipe)) > 0;) dom.append(buffer, n);
  pclose(pipe);
  return dom;
}

TEST_F(DrawingFiles, PlanReportLoadsInChromiumWithEveryImage) {
  if (std::system("command -v chromium >/dev/null 2>&1") != 0) GTEST_SKIP() << "chromium is not installed";
  const fs::path path = WritePlanReport(dir_ / "out", HandMadeReport());
  // The report plus a script that, once the page has loaded, writes how many images decoded.
  std::string html = ReadFile(path);
  const std::string check =
      "<script>window.addEventListener('load', () => { const all = [...document.images];"
      " const good = all.filter(i => i.complete && i.naturalWidth > 0).length;"
      " const p = document.createElement('p'); p.id = 'check';"
      " p.textContent = 'images ' + good + ' of ' + all.length; document.body.appendChild(p); });</script>";
  html.insert(html.rfind("</body>"), check);
  std::ofstream(dir_ / "checked.html") << html;
  const std::string dom = ChromiumDom(dir_ / "checked.html", dir_ / "profile");
  EXPECT_THAT(dom, HasSubstr("<p id=\"check\">images 4 of 4</p>")) << dom.substr(0, 300);
}

}  // namespace
}  // namespace pushgrasp

namespace pushgrasp {
namespace {

double SignedArea(const std::vector<Vec2>& p) {
  double a = 0;
  for (std::size_t i = 0; i < p.size(); ++i) a += Cross(p[i], p[(i + 1) % p.size()]);
  return a / 2;
}

TEST(JawOutline, FaceCornersRoundedByTheTipRadius) {
  Gripper g;
  g.jaw_thickness = 10;
  g.jaw_length = 60;
  g.tip_radius = 0;
  for (int side : {1, -1}) {
    const std::vector<Vec2> square = JawOutline(5, side, g);
    EXPECT_EQ(square.size(), 4u);
    EXPECT_NEAR(SignedArea(square), 10 * 60, 1e-9) << side;  // counter-clockwise, the full box
  }
  g.tip_radius = 4;
  for (int side : {1, -1}) {
    const std::vector<Vec2> jaw = JawOutline(5, side, g);
    // The box less the two corners a quarter circle of radius 4 leaves out.
    EXPECT_NEAR(SignedArea(jaw), 600 - 2 * (16 - std::numbers::pi * 4), 1.5) << side;
    EXPECT_GT(SignedArea(jaw), 0) << side;
    for (const Vec2& p : jaw) {
      EXPECT_LE(side * (p.x() - 5), 1e-9) << "nothing beyond the face";
      EXPECT_GE(side * (p.x() - 5), -10 - 1e-9) << "nothing behind the back";
      EXPECT_LE(std::abs(p.y()), 30 + 1e-9);
      // No point near the face's sharp corners: they are cut by the arc.
      EXPECT_GT((p - Vec2(5, std::copysign(30, p.y()))).norm(), 4 * (1 - std::sqrt(0.5)) - 1e-9) << side;
    }
  }
  g.tip_radius = 100;  // at most the thickness (and half the length)
  EXPECT_NEAR(SignedArea(JawOutline(0, 1, g)), 600 - 2 * (100 - std::numbers::pi * 25), 3);
}

TEST(LabelLayout, LabelsNeverOverlapEvenAtOneAnchor) {
  // Ten labels at one point (ten lines ending together) and five in a row closer than their width.
  std::vector<Vec2> anchors(10, Vec2(200, 200)), sizes;
  for (int k = 0; k < 5; ++k) anchors.push_back({300 + 6.0 * k, 100});
  for (std::size_t k = 0; k < anchors.size(); ++k) sizes.push_back({20 + 3.0 * k, 11});
  const std::vector<LabelBox> keep_out = {{190, 150, 260, 195}};  // e.g. the title
  const std::vector<LabelBox> boxes = PlaceLabels(anchors, sizes, keep_out);
  ASSERT_EQ(boxes.size(), anchors.size());
  for (std::size_t a = 0; a < boxes.size(); ++a) {
    EXPECT_NEAR(boxes[a].x1 - boxes[a].x0, sizes[a].x(), 1e-9);
    EXPECT_NEAR(boxes[a].y1 - boxes[a].y0, sizes[a].y(), 1e-9);
    EXPECT_FALSE(boxes[a].Overlaps(keep_out[0])) << a;
    for (std::size_t b = a + 1; b < boxes.size(); ++b) EXPECT_FALSE(boxes[a].Overlaps(boxes[b])) << a << " " << b;
    // Near its anchor: within a few label heights.
    const Vec2 centre((boxes[a].x0 + boxes[a].x1) / 2, (boxes[a].y0 + boxes[a].y1) / 2);
    EXPECT_LT((centre - anchors[a]).norm(), 120) << a;
  }
  // A label alone takes its first choice: up and to the right of its anchor.
  const LabelBox alone = PlaceLabels({{50, 50}}, {{30, 10}})[0];
  EXPECT_NEAR(alone.x0, 54, 1e-9);
  EXPECT_NEAR(alone.y1, 46, 1e-9);
}

TEST(HeatmapContours, EdgesSeparateTheCellsAboveTheLevelFromThoseBelow) {
  // 3 columns x 2 rows, values[column * rows + row]; level 0.9: the cells >= 0.9 are (0,0), (0,1), (1,0).
  Heatmap map;
  map.columns = 3, map.rows = 2;
  map.values = {0.95, 0.99, 0.90, 0.5, 0.2, 0.85};
  const std::vector<ContourEdge> edges = ContourEdges(map, 0.9);
  EXPECT_EQ(edges, (std::vector<ContourEdge>{{0, 1, true}, {1, 0, true}, {1, 0, false}}));
  // Every edge has one side >= the level and the other below; every such neighbour pair has its edge.
  const auto v = [&](int c, int r) { return map.values[static_cast<std::size_t>(c * map.rows + r)]; };
  for (double level : {0.1, 0.5, 0.86, 0.9, 0.96, 1.0}) {
    const std::vector<ContourEdge> e = ContourEdges(map, level);
    std::size_t expected = 0;
    for (int c = 0; c < 3; ++c)
      for (int r = 0; r < 2; ++r) {
        if (c + 1 < 3) expected += (v(c, r) >= level) != (v(c + 1, r) >= level);
        if (r + 1 < 2) expected += (v(c, r) >= level) != (v(c, r + 1) >= level);
      }
    EXPECT_EQ(e.size(), expected) << level;
    for (const ContourEdge& x : e) {
      const double other = x.right ? v(x.column + 1, x.row) : v(x.column, x.row + 1);
      EXPECT_NE(v(x.column, x.row) >= level, other >= level) << level;
    }
  }
  EXPECT_TRUE(ContourEdges(map, 0.0).empty());  // everything above: no line, not even the border
}

TEST_F(DrawingFiles, HeatmapCategoriesOneColourEach) {
  // Which grasp wins where: cells of one grasp share a colour, different grasps differ.
  Heatmap map;
  map.columns = 3, map.rows = 2;
  map.values = {0.9, 0.8, 0.7, 0.6, 0.5, 0.4};
  map.categories = {0, 0, 1, 2, 1, 0};
  map.labels = {"a", "a", "b", "c", "b", "a"};
  WriteHeatmap(map, Path("winners.svg"));
  const std::vector<Fill> fills = SvgFills(ReadFile(Path("winners.svg")));
  ASSERT_EQ(fills.size(), 6u);  // one filled path per cell (no scale bar for categories)
  for (std::size_t a = 0; a < 6; ++a)
    for (std::size_t b = 0; b < 6; ++b)
      EXPECT_EQ(fills[a].rgb == fills[b].rgb, map.categories[a] == map.categories[b]) << a << " " << b;
  map.categories.pop_back();
  EXPECT_THROW(WriteHeatmap(map, Path("bad.svg")), InputError);
}

TEST(LabelLayout, TwinsAreDrawnApart) {
  const Vec2 a(100, 100), b(300, 100);
  // A grasp, its twin (the same line the other way round), a near-identical grasp, and one elsewhere.
  const std::vector<std::pair<Vec2, Vec2>> lines = {{a, b}, {b, a}, {a + Vec2(1, 1), b + Vec2(-1, 0.5)}, {{100, 200}, {300, 260}}};
  const std::vector<Vec2> apart = SeparateTwins(lines, 5);
  ASSERT_EQ(apart.size(), 4u);
  EXPECT_EQ(apart[3], Vec2::Zero());
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(apart[i].x(), 0, 1e-9) << "across the lines, not along them";
    for (int j = i + 1; j < 3; ++j) EXPECT_GE(std::abs(apart[i].y() - apart[j].y()), 5 - 1e-9) << i << j;
  }
  EXPECT_NEAR(apart[0].y() + apart[1].y() + apart[2].y(), 0, 1e-9);  // centred where they were
  // Lines further apart than the gap stay where they are.
  for (const Vec2& o : SeparateTwins({{a, b}, {a + Vec2(0, 8), b + Vec2(0, 8)}}, 5)) EXPECT_EQ(o, Vec2::Zero());
}

}  // namespace
}  // namespace pushgrasp
