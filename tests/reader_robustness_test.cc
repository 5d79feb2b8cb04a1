// The DXF and SVG readers on hostile and large files (issue 32): files that hung dxflib or made it
// allocate gigabytes are refused at their line; values that were silently taken (NaN extrusion,
// negative radius, a bad viewBox or width, a nested <svg>) are refused; messages quote the file's own
// coordinates and at most a short excerpt; 200,000-vertex files read exactly. Also the candidate
// grid's limit (docs/candidates.md).
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <numbers>
#include <sstream>
#include <string>

#include "pushgrasp/candidates/generator.h"
#include "pushgrasp/evaluator/error.h"
#include "pushgrasp/evaluator/geometry.h"
#include "pushgrasp/scenario/config.h"
#include "pushgrasp/io/part_file.h"

namespace pushgrasp {
namespace {

using ::testing::HasSubstr;

// A file in the temporary directory, removed with the object.
class TempFile {
 public:
  TempFile(const std::string& name, const std::string& text)
      : path_(std::filesystem::temp_directory_path() / ("pushgrasp_reader_" + std::to_string(getpid()) + "_" + name)) {
    std::ofstream(path_, std::ios::binary) << text;
  }
  ~TempFile() { std::filesystem::remove(path_); }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// The message of the InputError that `read` throws; fails the test if it throws none.
std::string ErrorOf(const std::function<void()>& read) {
  try {
    read();
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError";
  return "";
}

std::string ReadError(const TempFile& file, const PartFileOptions& options = {}) {
  return ErrorOf([&] { ReadPartFile(file.path(), options, "mm"); });
}

// A DXF with $INSUNITS `units`, `entities` in ENTITIES.
std::string Dxf(const std::string& entities, const std::string& units = "4") {
  return "0\nSECTION\n2\nHEADER\n9\n$INSUNITS\n70\n" + units + "\n0\nENDSEC\n0\nSECTION\n2\nENTITIES\n" + entities +
         "0\nENDSEC\n0\nEOF\n";
}

// A closed LWPOLYLINE square of side `side` (text, so that any number can be written), `extra` groups
// before its count.
std::string Square(const std::string& side, const std::string& extra = "", const std::string& count = "4") {
  return "0\nLWPOLYLINE\n8\n0\n" + extra + "90\n" + count + "\n70\n1\n10\n0\n20\n0\n10\n" + side + "\n20\n0\n10\n" + side +
         "\n20\n" + side + "\n10\n0\n20\n" + side + "\n";
}

std::string Svg(const std::string& root_attributes, const std::string& content) {
  return "<svg xmlns=\"http://www.w3.org/2000/svg\" " + root_attributes + ">\n" + content + "\n</svg>\n";
}
const std::string kSquarePath = "<path d=\"M0,0 L10,0 10,10 0,10 Z\"/>";

TEST(ReaderRobustness, DxfLineLongerThanDxflibReadsIsAnErrorAtItsLine) {
  // dxflib's 1024-byte line buffer: a 1024-character line looped forever, also through part.file.
  const TempFile long_line("long.dxf", Dxf("999\n" + std::string(1024, 'x') + "\n" + Square("10")));
  const std::string error = ReadError(long_line);
  EXPECT_THAT(error, HasSubstr(long_line.path() + ":16: a line of 1024 characters, longer than a DXF line may be (1023)"));
  EXPECT_LT(error.size(), long_line.path().size() + 200) << "the quoted line is an excerpt";
  const std::string through_scenario = ErrorOf([&] {
    LoadScenario(std::string(PUSHGRASP_SOURCE_DIR) + "/configs/default.yaml", {"part.file=" + long_line.path()});
  });
  EXPECT_THAT(through_scenario, HasSubstr(":16: a line of 1024 characters"));
  // The longest line dxflib takes is read.
  const TempFile longest("longest.dxf", Dxf("999\n" + std::string(1023, 'x') + "\n" + Square("10")));
  EXPECT_NEAR(std::abs(SignedArea(ReadPartFile(longest.path(), {}, "mm").loops.at(0))), 100, 1e-12);
}

TEST(ReaderRobustness, DxfCountsBeyondTheFileAreRefusedBeforeAnythingIsAllocated) {
  // A 191-byte file whose LWPOLYLINE claims 1e8 vertices had dxflib allocate 3.1 GB; 1e9, bad_alloc.
  for (const std::string count : {"100000000", "1000000000"}) {
    const TempFile file("count.dxf", Dxf(Square("10", "", count)));
    EXPECT_THAT(ReadError(file), HasSubstr(file.path() + ":20: LWPOLYLINE on layer '0': group code 90 says " + count +
                                           " vertices, the entity has 4"));
  }
  // Fewer than it has: dxflib would silently drop the rest.
  const TempFile fewer("fewer.dxf", Dxf(Square("10", "", "3")));
  EXPECT_THAT(ReadError(fewer), HasSubstr("group code 90 says 3 vertices, the entity has 4"));
  // A SPLINE's counts (dxflib reserves them), even where it is not read.
  const TempFile spline("spline.dxf", Dxf(Square("10") + "0\nSPLINE\n8\nother\n73\n1000000000\n"));
  PartFileOptions layer0;
  layer0.layer = "0";
  EXPECT_THAT(ReadError(spline, layer0), HasSubstr("SPLINE on layer 'other': group code 73 counts 1000000000 items, more than"));
  // In a section of another name, which dxflib reads all the same (found by fuzz_dxf: it ended in
  // std::bad_array_new_length).
  const TempFile misnamed("misnamed.dxf", "0\nSECTION\n2\nBLOCKSES\n0\nSPLINE\n8\nc\n72\n0\n73\n0853071796\n0\nENDSEC\n" +
                                               Dxf(Square("10")));
  EXPECT_THAT(ReadError(misnamed), HasSubstr(misnamed.path() + ":12: SPLINE on layer 'c': group code 73 counts 853071796 items"));
  // Integers that are not: $INSUNITS 1e30 was reported as -1.
  const TempFile units("units.dxf", Dxf(Square("10"), "1e30"));
  EXPECT_THAT(ReadError(units), HasSubstr(units.path() + ":8: group code 70 needs an integer from -2147483648 to 2147483647, got '1e30'"));
}

TEST(ReaderRobustness, DxfGeometryThatWouldBeDrawnWrongIsRefused) {
  const TempFile nan_extrusion("nan.dxf", Dxf(Square("10", "210\n0\n220\n0\n230\nnan\n")));
  EXPECT_THAT(ReadError(nan_extrusion), HasSubstr(nan_extrusion.path() + ":24: group code 230 needs a finite number, got 'nan'"));
  const TempFile tilted("tilted.dxf", Dxf(Square("10", "210\n1\n220\n0\n230\n0\n")));
  EXPECT_THAT(ReadError(tilted), HasSubstr(":24: LWPOLYLINE on layer '0': extrusion direction (1, 0, 0) is not along z"));
  const TempFile negative("negative.dxf", Dxf("0\nCIRCLE\n8\n0\n10\n0\n20\n0\n40\n-5\n"));
  EXPECT_THAT(ReadError(negative), HasSubstr(negative.path() + ":24: CIRCLE on layer '0': the radius (group code 40) must be > 0, got -5"));
  const TempFile zero_arc("zero_arc.dxf", Dxf(Square("10") + "0\nARC\n8\n0\n10\n0\n20\n0\n40\n0\n50\n0\n51\n90\n"));
  EXPECT_THAT(ReadError(zero_arc), HasSubstr("ARC on layer '0': the radius (group code 40) must be > 0, got 0"));
  // Mirrored (extrusion (0, 0, -1)) is a valid way to draw in the XY plane.
  const TempFile mirrored("mirrored.dxf", Dxf("0\nCIRCLE\n8\n0\n210\n0\n220\n0\n230\n-1\n10\n5\n20\n0\n40\n2\n"));
  const PartFile circle = ReadPartFile(mirrored.path(), {}, "mm");
  double mean_x = 0;
  for (const Vec2& p : circle.loops.at(0)) mean_x += p.x() / static_cast<double>(circle.loops[0].size());
  EXPECT_NEAR(mean_x, -5, 1e-9);
}

// An ELLIPSE's parameters (group codes 41, 42) may lie turns apart: the arc is the one between them
// within a turn, as an ARC's angles are. A half ellipse closed by its major axis, its end given four
// turns on, reads as that half (area π·a·b / 2); with its start 5·10⁹ turns away (fuzzing found it:
// 10¹⁰ segments were asked for) it is the arc from there, which leaves the outline open: refused.
TEST(ReaderRobustness, DxfEllipseParametersTurnsApartAreTheArcBetweenThem) {
  const std::string axis = "0\nLINE\n8\n0\n10\n-10\n20\n0\n11\n10\n21\n0\n";
  auto ellipse = [](const std::string& start, const std::string& end) {
    return "0\nELLIPSE\n8\n0\n10\n0\n20\n0\n11\n10\n21\n0\n40\n0.5\n41\n" + start + "\n42\n" + end + "\n";
  };
  const TempFile half("half.dxf", Dxf(ellipse("0", "28.274333882308138") + axis));  // 9π
  const PartFile part = ReadPartFile(half.path(), {}, "mm");
  ASSERT_EQ(part.loops.size(), 1u);
  EXPECT_NEAR(std::abs(SignedArea(part.loops[0])), std::numbers::pi * 10 * 5 / 2, 0.5);
  const TempFile far("far.dxf", Dxf(ellipse("31853071796", "3.14") + axis));
  EXPECT_THAT(ReadError(far), HasSubstr("open outline: the chain of 1 segment(s) starting with ELLIPSE on layer '0'"));
}

TEST(ReaderRobustness, CoordinatesBeyondWhatSquaredDistancesHoldAreRefusedSayingSo) {
  // A closed square at 1e154 or 1e-162 was "no closed loop: nothing drawn" (squared lengths overflowed).
  const TempFile huge("huge.dxf", Dxf(Square("1e154")));
  EXPECT_THAT(ReadError(huge), HasSubstr("reaches (1e+154, 0) (in the file's unit: mm); coordinates must be finite and at most 1e+15 mm"));
  const TempFile tiny("tiny.dxf", Dxf(Square("1e-162")));
  EXPECT_THAT(ReadError(tiny), HasSubstr(tiny.path() + ": the drawing is only 1e-162 mm across, below 1e-15 mm"));
  // Converted: the limit is on the scenario's lengths, the quote in the file's own values.
  const TempFile inches("inches.dxf", Dxf(Square("1e14"), "1"));
  EXPECT_THAT(ReadError(inches), HasSubstr("reaches (1e+14, 0) (in the file's unit: in)"));
  EXPECT_NO_THROW(ReadPartFile(inches.path(), {}, "m"));  // 2.54e12 mm is 2.54e9 m
}

TEST(ReaderRobustness, DxfErrorsQuoteTheFilesOwnCoordinatesAndUnit) {
  // In inches: the gap is quoted as the file has it (1, 1), not converted (25.4, 25.4) without a unit.
  const TempFile open("open.dxf", Dxf("0\nLINE\n8\n0\n10\n0\n20\n0\n11\n1\n21\n0\n0\nLINE\n8\n0\n10\n1\n20\n0\n11\n1\n21\n1\n", "1"));
  const std::string error = ReadError(open);
  EXPECT_THAT(error, HasSubstr("starting with LINE on layer '0' at (0, 0) ends at (1, 1) with nothing there; the nearest end is "
                               "(0, 0), a gap of 1.41421 (ends join within 1.41421e-05; in the file's unit: in)"));
  const TempFile crossing("crossing.dxf", Dxf("0\nLWPOLYLINE\n8\n0\n90\n4\n70\n1\n10\n0\n20\n0\n10\n4\n20\n4\n10\n4\n20\n0\n10\n0\n20\n4\n", "1"));
  EXPECT_THAT(ReadError(crossing), HasSubstr("the outline crosses itself: the segment (0, 0) to (4, 4) meets (4, 0) to (0, 4) "
                                             "(in the file's unit: in)"));
}

TEST(ReaderRobustness, SvgRootSizeMustBeValidOrAbsentWithAWarning) {
  const std::string box = " viewBox=\"0 0 10 10\"";
  const TempFile nan_box("nan_box.svg", Svg("width=\"10mm\" height=\"10mm\" viewBox=\"0 0 nan 10\"", kSquarePath));
  EXPECT_THAT(ReadError(nan_box), HasSubstr(nan_box.path() + ":1: the root <svg>'s viewBox=\"0 0 nan 10\": must be four finite numbers"));
  const TempFile flat_box("flat_box.svg", Svg("width=\"10mm\" height=\"10mm\" viewBox=\"0 0 10 0\"", kSquarePath));
  EXPECT_THAT(ReadError(flat_box), HasSubstr("with width and height > 0"));
  const TempFile negative("negative.svg", Svg("width=\"-10mm\" height=\"10mm\"" + box, kSquarePath));
  EXPECT_THAT(ReadError(negative), HasSubstr(":1: the root <svg>'s width=\"-10mm\": must be a positive length like 100mm"));
  const TempFile unknown("unknown.svg", Svg("width=\"10furlong\" height=\"10mm\"" + box, kSquarePath));
  EXPECT_THAT(ReadError(unknown), HasSubstr("width=\"10furlong\": unknown unit 'furlong'; use mm, cm, in, pt, pc or px"));
  // No size: a user unit is a CSS px, as docs/cad.md says, now with a warning saying how to state the unit.
  const TempFile no_size("no_size.svg", Svg("", kSquarePath));
  const PartFile px = ReadPartFile(no_size.path(), {}, "mm");
  const double px_mm = 25.4 / 96;
  EXPECT_NEAR(std::abs(SignedArea(px.loops.at(0))), 100 * px_mm * px_mm, 1e-12);
  ASSERT_EQ(px.notes.size(), 1u);
  EXPECT_THAT(px.notes[0], HasSubstr("warning: the root <svg> states no size"));
  EXPECT_THAT(px.notes[0], HasSubstr("part.file_units"));
  PartFileOptions in_mm;
  in_mm.file_units = "mm";
  const PartFile mm = ReadPartFile(no_size.path(), in_mm, "mm");
  EXPECT_NEAR(std::abs(SignedArea(mm.loops.at(0))), 100, 1e-12);
  EXPECT_TRUE(mm.notes.empty());
  // A relative size ("100%") gives no unit either: the same warning.
  const TempFile percent("percent.svg", Svg("width=\"100%\" height=\"100%\"" + box, kSquarePath));
  EXPECT_THAT(ReadPartFile(percent.path(), {}, "mm").notes.at(0), HasSubstr("states no size"));
  // Stated: no warning.
  const TempFile stated("stated.svg", Svg("width=\"+10mm\" height=\" 10 mm \"" + box, kSquarePath));
  const PartFile exact = ReadPartFile(stated.path(), {}, "mm");
  EXPECT_TRUE(exact.notes.empty());
  EXPECT_NEAR(std::abs(SignedArea(exact.loops.at(0))), 100, 1e-12);
}

TEST(ReaderRobustness, NestedSvgIsRefusedAtItsLine) {
  // docs/cad.md: nested svg is not read. It was, without its own viewport.
  const TempFile nested("nested.svg", Svg("width=\"10mm\" height=\"10mm\" viewBox=\"0 0 10 10\"", "<g>\n<svg x=\"5\">" + kSquarePath + "</svg></g>"));
  EXPECT_THAT(ReadError(nested), HasSubstr(nested.path() + ":3: a nested <svg> element: pushgrasp does not read nested svg"));
}

TEST(ReaderRobustness, QuotedInputIsAShortPrintableExcerpt) {
  // A 100 kB path attribute was pasted whole into the message.
  std::string d = "M0,0";
  for (int i = 0; i < 20000; ++i) d += " L1,1";
  const TempFile bad("bad_d.svg", Svg("width=\"10mm\" height=\"10mm\" viewBox=\"0 0 10 10\"", "<path d=\"" + d + " Q\"/>"));
  const std::string error = ReadError(bad);
  EXPECT_THAT(error, HasSubstr("invalid SVG"));
  EXPECT_LT(error.size(), bad.path().size() + 150) << error;
  const TempFile binary("binary.dxf", Dxf(std::string("1\x01\x02\xff") + "\n"));
  const std::string code_error = ReadError(binary);
  EXPECT_THAT(code_error, HasSubstr("expected a DXF group code (an integer), got '1\\x01\\x02\\xff'"));
}

TEST(ReaderRobustness, SvgAttributeBeyondLibxmlsLimitSaysSo) {
  // libxml2 reports only "Couldn't find end of Start Tag"; the message adds the limit.
  std::string points = "0,0 1,0 1,1";
  points.resize(10000010, ' ');
  const TempFile file("long_points.svg", Svg("width=\"1mm\" height=\"1mm\" viewBox=\"0 0 1 1\"", "<polygon points=\"" + points + "\"/>"));
  EXPECT_THAT(ReadError(file), HasSubstr("may be at most 10000000 characters long: split it"));
}

// A comb of `teeth` teeth 2 wide and 2·teeth tall on a base 10 tall, a vertex per unit up and down
// each tooth (bench/reader_bench.py draws the same): 4·teeth² + 4·teeth + 2 vertices.
Polygon Comb(int teeth) {
  const int m = 2 * teeth;
  Polygon points = {{0, -10}};
  for (int k = 0; k < teeth; ++k) {
    for (int j = 0; j <= m; ++j) points.emplace_back(4 * k, j);
    for (int j = m; j >= 0; --j) points.emplace_back(4 * k + 2, j);
  }
  points.emplace_back(4 * teeth - 2, -10);
  return points;
}

TEST(ReaderRobustness, TwoHundredThousandVerticesReadExactlyFromEachKindOfFile) {
  // Joining LINEs was quadratic, and so was reading an SVG path: each kind of file must give the
  // same outline (read at the reader level; the convex decomposition is not part of this).
  const int teeth = 224;
  const Polygon comb = Comb(teeth);
  ASSERT_GT(comb.size(), 200000u);
  const double area = (4 * teeth - 2) * 10.0 + teeth * 2.0 * (2 * teeth);
  std::ostringstream lines, polyline, points;
  for (size_t i = 0; i < comb.size(); ++i) {
    const Vec2 a = comb[i], b = comb[(i + 1) % comb.size()];
    // Every other line reversed, and written from the middle on (order is not the outline's).
    const Vec2 from = i % 2 ? b : a, to = i % 2 ? a : b;
    lines << "0\nLINE\n8\n0\n10\n" << from.x() << "\n20\n" << from.y() << "\n11\n" << to.x() << "\n21\n" << to.y() << "\n";
    polyline << "10\n" << a.x() << "\n20\n" << a.y() << "\n";
    points << (i ? " " : "") << a.x() << "," << a.y();
  }
  const std::string size = "width=\"1000mm\" height=\"1000mm\" viewBox=\"0 0 1000 1000\"";
  const TempFile files[] = {
      {"comb_lines.dxf", Dxf(lines.str())},
      {"comb_polyline.dxf", Dxf("0\nLWPOLYLINE\n8\n0\n90\n" + std::to_string(comb.size()) + "\n70\n1\n" + polyline.str())},
      {"comb_path.svg", Svg(size, "<path d=\"M" + points.str() + " Z\"/>")},
      {"comb_polygon.svg", Svg(size, "<polygon points=\"" + points.str() + "\"/>")}};
  for (const TempFile& file : files) {
    const PartFile read = ReadPartFile(file.path(), {}, "mm");
    ASSERT_EQ(read.loops.size(), 1u) << file.path();
    EXPECT_EQ(read.loops[0].size(), comb.size()) << file.path();
    EXPECT_NEAR(std::abs(SignedArea(read.loops[0])), area, 1e-9 * area) << file.path();
  }
}

TEST(CandidateGridLimit, AtMostAMillionGridProposals) {
  // 36,000 angles x 10,000 offsets gave no answer in 120 s (about 6 µs a proposal: over half an hour).
  CandidateOptions options;
  options.angle_step_deg = 0.01;
  options.offsets = 10000;
  const FieldError error = options.Validate();
  EXPECT_EQ(error.field, "offsets");
  EXPECT_THAT(error.problem, HasSubstr("with angle_step_deg 0.01 (36000 grid angles) must be at most 27"));
  EXPECT_THAT(error.problem, HasSubstr("360000000 grasps"));
  options.offsets = 27;  // 972,000
  EXPECT_FALSE(options.Validate());
  options.angle_step_deg = 1;
  options.offsets = 10000;  // 3,600,000
  EXPECT_TRUE(options.Validate());
  options.offsets = 2777;
  EXPECT_FALSE(options.Validate());
}

}  // namespace
}  // namespace pushgrasp
