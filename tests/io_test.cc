// Parts from CAD files (io/part_file.h): the fixtures under tests/fixtures/cad/ are written by hand for
// these tests. The DXF and SVG tape dispenser must give the YAML one's polygon and quality bit for bit;
// curves must be flattened within the chord tolerance; holes must give closed-form mass properties;
// bad files must exit 2 naming the file and where.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numbers>

#include "cli_runner.h"
#include "pushgrasp/scenario/config.h"
#include "pushgrasp/evaluator/error.h"
#include "pushgrasp/evaluator/quality.h"
#include "pushgrasp/io/part_file.h"
#include <unistd.h>

#include <filesystem>

namespace pushgrasp {
namespace {

using testing::Pushgrasp;
constexpr double kPi = std::numbers::pi;

std::string Fixture(const std::string& name) { return std::string(PUSHGRASP_SOURCE_DIR) + "/tests/fixtures/cad/" + name; }
std::string DefaultConfig() { return std::string(PUSHGRASP_SOURCE_DIR) + "/configs/default.yaml"; }

// The message of the InputError that `read` throws, or "" if it throws none.
template <typename F>
std::string ErrorOf(F read) {
  try {
    read();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(PartFile, TapeDispenserFromDxfAndSvgGivesTheYamlPolygonAndQuality) {
  const Scenario yaml = LoadScenario(DefaultConfig(), {"evaluation.samples=24"});
  const Scenario dxf = LoadScenario(DefaultConfig(), {"evaluation.samples=24", "part.file=" + Fixture("tape_dispenser.dxf"), "part.layer=outline"});
  const Scenario svg = LoadScenario(DefaultConfig(), {"evaluation.samples=24", "part.file=" + Fixture("tape_dispenser.svg"), "part.element_id=dispenser"});
  ASSERT_EQ(yaml.part.outline.size(), 14u);
  for (const Scenario* s : {&dxf, &svg}) {
    EXPECT_EQ(s->part.outline, yaml.part.outline);  // exact: no unit conversion, the same vertex order
    EXPECT_TRUE(s->part.holes.empty());
    EXPECT_EQ(s->part.centroid, yaml.part.centroid);
    EXPECT_EQ(s->part.mean_radius, yaml.part.mean_radius);
  }
  // Both files repeat the first vertex at the end: dropped, with a note.
  ASSERT_EQ(dxf.notes.size(), 1u);
  EXPECT_NE(dxf.notes[0].find("repeats the first; dropped it"), std::string::npos) << dxf.notes[0];
  ASSERT_EQ(svg.notes.size(), 1u);
  EXPECT_NE(svg.notes[0].find("repeats the first; dropped it"), std::string::npos) << svg.notes[0];

  const auto quality = [](const Scenario& s) {
    QualityOptions options;
    options.samples = s.evaluation.samples;
    options.seed = s.evaluation.seed;
    return EvaluateQuality(Scene(s.part, s.gripper, s.simulation), s.grasp, s.uncertainty, options, {.threads = 2});
  };
  const QualityResult from_yaml = quality(yaml);
  for (const Scenario* s : {&dxf, &svg}) {
    const QualityResult r = quality(*s);
    EXPECT_EQ(r.mean, from_yaml.mean);
    EXPECT_EQ(r.outcome_counts, from_yaml.outcome_counts);
  }
}

TEST(PartFile, FilletedPlateInInchesIsFlattenedWithinTheChordTolerance) {
  // 2.4 × 1.6 in with 0.3 in fillets (LINE and ARC entities, in mixed order and direction) and a hole of
  // radius 0.25 in at (0.8, 0.6) in: read in mm.
  PartFileOptions options;
  options.chord_tolerance = 0.05;  // mm
  const PartFile read = ReadPartFile(Fixture("filleted_plate_in.dxf"), options, "mm");
  EXPECT_EQ(read.file_units, "in");
  EXPECT_EQ(read.units_from, "$INSUNITS = 1");
  ASSERT_EQ(read.loops.size(), 2u);
  EXPECT_EQ(read.curves, 5);
  const double in = 25.4, w = 2.4 * in, h = 1.6 * in, r = 0.3 * in, hole_r = 0.25 * in;
  const Vec2 hole_c(0.8 * in, 0.6 * in);
  // The true outline's distance from p: the rounded rectangle's boundary.
  const auto outline_distance = [&](const Vec2& p) {
    const Vec2 q(std::clamp(p.x(), r, w - r), std::clamp(p.y(), r, h - r));
    const bool corner = std::abs(q.x() - p.x()) > 0 && std::abs(q.y() - p.y()) > 0;
    if (corner) return std::abs((p - q).norm() - r);
    return std::min({std::abs(p.x()), std::abs(p.x() - w), std::abs(p.y()), std::abs(p.y() - h)});
  };
  const auto check = [&](const Polygon& loop, const auto& distance) {
    for (size_t i = 0; i < loop.size(); ++i) {
      const Vec2 &a = loop[i], &b = loop[(i + 1) % loop.size()];
      EXPECT_LT(distance(a), 1e-9) << "a vertex off the true curve";
      // The chord's farthest point from a circular arc is its midpoint.
      EXPECT_LE(distance(0.5 * (a + b)), options.chord_tolerance * (1 + 1e-9));
    }
  };
  check(read.loops[0], outline_distance);
  check(read.loops[1], [&](const Vec2& p) { return std::abs((p - hole_c).norm() - hole_r); });
  // Not more vertices than the tolerance needs: a quarter fillet of radius r needs ⌈(π/2)/(2·acos(1 − t/r))⌉.
  const int per_fillet = static_cast<int>(std::ceil(kPi / 2 / (2 * std::acos(1 - 0.05 / r))));
  EXPECT_EQ(read.loops[0].size(), static_cast<size_t>(4 * per_fillet + 4));
}

TEST(PartFile, BulgesArcsBeziersAndTransformsGiveTheSameSlotFromDxfAndSvg) {
  // 80 × 30 mm with half-round ends and a 40 × 10 mm hole: the DXF's bulges, the SVG's arcs (in cm user
  // units, translated), and its hole drawn with a cubic and a quadratic that are straight.
  PartFileOptions dxf_options;
  dxf_options.layer = "cut";  // another layer holds a SPLINE
  const PartFile dxf = ReadPartFile(Fixture("slot_bracket.dxf"), dxf_options, "mm");
  const PartFile svg = ReadPartFile(Fixture("slot_bracket.svg"), {}, "mm");
  for (const PartFile* read : {&dxf, &svg}) {
    ASSERT_EQ(read->loops.size(), 2u);
    const Part part = MakePart("slot", read->loops[0], {read->loops[1]});
    const double exact = 80 * 30 + kPi * 15 * 15 - 40 * 10;
    // Chords cut at most tolerance × perimeter of the ends off the area.
    EXPECT_LT(part.area, exact);
    EXPECT_GT(part.area, exact - read->chord_tolerance * 2 * kPi * 15);
    EXPECT_NEAR(std::abs(SignedArea(read->loops[1])), 400, 1e-9);
    EXPECT_EQ(read->loops[0].size(), dxf.loops[0].size());
  }
  EXPECT_EQ(svg.file_units, "mm");
  // The SVG is the DXF moved by translate(1.5, 1) cm and flipped to y up.
  const Part a = MakePart("a", dxf.loops[0], {dxf.loops[1]}), b = MakePart("b", svg.loops[0], {svg.loops[1]});
  EXPECT_NEAR(b.centroid.x() - a.centroid.x(), 15, 1e-9);
  EXPECT_NEAR(b.centroid.y(), -(a.centroid.y() + 10), 1e-9);
  EXPECT_NEAR(b.mean_radius, a.mean_radius, 1e-9);
}

TEST(PartFile, UnitsComeFromTheFileUnlessOverridden) {
  PartFileOptions options;
  options.file_units = "mm";  // the plate drawn in inches, read as mm: 25.4 times smaller
  const PartFile as_mm = ReadPartFile(Fixture("filleted_plate_in.dxf"), options, "mm");
  const PartFile as_in = ReadPartFile(Fixture("filleted_plate_in.dxf"), {}, "m");
  EXPECT_EQ(as_mm.units_from, "part.file_units");
  EXPECT_NEAR(Diameter(as_mm.loops[0]) * 25.4 / 1000, Diameter(as_in.loops[0]), 1e-6);
  options.file_units = "furlong";
  EXPECT_NE(ErrorOf([&] { ReadPartFile(Fixture("filleted_plate_in.dxf"), options, "mm"); }).find("file_units must be one of"),
            std::string::npos);
}

TEST(PartFile, ThousandVertexOutlineReadsExactly) {
  // A 1000-gon of radius 50 mm as one closed LWPOLYLINE (written here): every vertex kept, area exact.
  const std::string path = std::filesystem::temp_directory_path() / ("pushgrasp_io_1000_" + std::to_string(getpid()) + ".dxf");
  {
    std::ofstream out(path);
    out << "0\nSECTION\n2\nHEADER\n9\n$INSUNITS\n70\n4\n0\nENDSEC\n0\nSECTION\n2\nENTITIES\n0\nLWPOLYLINE\n8\n0\n90\n1000\n70\n1\n";
    out.precision(17);
    for (int i = 0; i < 1000; ++i) {
      const double t = 2 * kPi * i / 1000, radius = i % 2 ? 50 : 45;  // a star: not convex
      out << "10\n" << radius * std::cos(t) << "\n20\n" << radius * std::sin(t) << "\n";
    }
    out << "0\nENDSEC\n0\nEOF\n";
  }
  const PartFile read = ReadPartFile(path, {}, "mm");
  std::filesystem::remove(path);
  ASSERT_EQ(read.loops.size(), 1u);
  EXPECT_EQ(read.loops[0].size(), 1000u);
  const double exact = 500 * 45 * 50 * std::sin(2 * kPi / 1000);  // 1000 triangles (45, 50, 2π/1000)
  EXPECT_NEAR(std::abs(SignedArea(read.loops[0])), exact, 1e-9 * exact);
}

TEST(PartHoles, CentroidAndMeanRadiusMatchClosedForms) {
  // A 10 × 6 rectangle with a 2 × 2 hole centred at (7, 3): the moments subtract.
  const Polygon outer = {{0, 0}, {10, 0}, {10, 6}, {0, 6}};
  const Polygon hole = {{6, 2}, {6, 4}, {8, 4}, {8, 2}};  // clockwise: reversed
  const Part part = MakePart("plate", outer, {hole});
  EXPECT_DOUBLE_EQ(part.area, 56);
  EXPECT_NEAR(part.centroid.x(), (60 * 5 - 4 * 7) / 56.0, 1e-12);
  EXPECT_NEAR(part.centroid.y(), 3, 1e-12);
  EXPECT_GT(SignedArea(part.holes[0]), 0);
  // A square of side a with a centred square hole of side b: ∫|r| dA over a square of side s about its
  // center is s³(√2 + ln(1 + √2))/6.
  const double a = 4, b = 2, k = (std::sqrt(2.0) + std::log(1 + std::sqrt(2.0))) / 6;
  const Part frame = MakePart("frame", {{-2, -2}, {2, -2}, {2, 2}, {-2, 2}}, {{{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}});
  EXPECT_NEAR(frame.mean_radius, k * (a * a * a - b * b * b) / (a * a - b * b), 1e-12);
  // An annulus (fine polygons): ρ̄ = (2/3)(R³ − r³)/(R² − r²).
  Polygon big, small;
  for (int i = 0; i < 4000; ++i) {
    const double t = 2 * kPi * i / 4000;
    big.push_back(Vec2(std::cos(t), std::sin(t)) * 10);
    small.push_back(Vec2(std::cos(t), std::sin(t)) * 6);
  }
  const Part ring = MakePart("ring", big, {small});
  EXPECT_NEAR(ring.mean_radius, 2.0 / 3 * (1000 - 216) / (100 - 36), 1e-5);
  EXPECT_NEAR(ring.centroid.norm(), 0, 1e-12);
  // Without holes, the outline's own functions exactly.
  const Part solid = MakePart("solid", outer);
  EXPECT_EQ(solid.centroid, Centroid(outer));
  EXPECT_EQ(solid.mean_radius, MeanRadius(outer, Centroid(outer)));
}

TEST(PartHoles, BadHolesAreRefused) {
  const Polygon outer = {{0, 0}, {10, 0}, {10, 6}, {0, 6}};
  EXPECT_NE(ErrorOf([&] { MakePart("p", outer, {{{8, 2}, {12, 2}, {12, 4}, {8, 4}}}); }).find("hole 0: must lie strictly inside"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { MakePart("p", outer, {{{1, 1}, {4, 1}, {4, 4}, {1, 4}}, {{3, 2}, {5, 2}, {5, 3}, {3, 3}}}); })
                .find("hole 1: overlaps hole 0"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { MakePart("p", outer, {{{1, 1}, {2, 1}}}); }).find("hole 0: a polygon needs at least 3"),
            std::string::npos);
}

TEST(PartYaml, RepeatedClosingVertexAndHolesInYaml) {
  const Scenario s = LoadScenario(DefaultConfig(), {"part.vertices=[[0,0],[100,0],[100,60],[0,60],[0,0]]",
                                                    "part.holes=[[[60,20],[80,20],[80,40],[60,40]]]"});
  EXPECT_EQ(s.part.outline.size(), 4u);
  ASSERT_EQ(s.part.holes.size(), 1u);
  EXPECT_NEAR(s.part.centroid.x(), (6000 * 50 - 400 * 70) / 5600.0, 1e-9);
  ASSERT_FALSE(s.notes.empty());
  EXPECT_NE(s.notes[0].find("part.vertices: the last vertex repeats the first; dropped it"), std::string::npos) << s.notes[0];
  EXPECT_NE(ErrorOf([] { LoadScenario(DefaultConfig(), {"part.layer=cut"}); }).find("part.layer: goes with a DXF or SVG part.file only"),
            std::string::npos);
}

TEST(PartYaml, UnitMixUpsAreErrorsUnlessAccepted) {
  // The scenario switched to metres with the gripper left in mm: the 150 mm part is 0.15 m across
  // against a 200 m opening. Refused, blaming the gripper (tests/scenario_input_test.cc has the rest).
  const std::string metres = ErrorOf([] { LoadScenario(DefaultConfig(), {"part.file=" + Fixture("tape_dispenser.dxf"), "units=m"}); });
  EXPECT_NE(metres.find("gripper.max_opening: the part is 0.15"), std::string::npos) << metres;
  // Accepted, a 20 m opening (130 diameters) is within the simulation's range: a note.
  const Scenario tiny = LoadScenario(DefaultConfig(), {"part.file=" + Fixture("tape_dispenser.dxf"), "units=m",
                                                       "gripper.max_opening=20", "grasp.opening=0.18",
                                                       "accept_unusual_sizes=true"});
  ASSERT_FALSE(tiny.notes.empty());
  EXPECT_NE(tiny.notes.back().find("note: accept_unusual_sizes: the part is 0.15"), std::string::npos) << tiny.notes.back();
  // Read in inches: wider than the 200 mm opening in every direction.
  const std::string huge = ErrorOf([] {
    LoadScenario(DefaultConfig(), {"part.file=" + Fixture("tape_dispenser.dxf"), "part.file_units=in"});
  });
  EXPECT_NE(huge.find("wider than gripper.max_opening"), std::string::npos) << huge;
  EXPECT_NE(huge.find("in mm read as in"), std::string::npos) << huge;
  const Scenario fine = LoadScenario(DefaultConfig(), {});
  EXPECT_TRUE(fine.notes.empty());
}

struct BadFile {
  std::string file, option, expected;  // option: "--layer X" style extra arguments, or ""
};

class BadPartFile : public ::testing::TestWithParam<BadFile> {};

TEST_P(BadPartFile, ExitsTwoNamingTheFileAndWhere) {
  const BadFile& bad = GetParam();
  std::vector<std::string> args = {"part", Fixture(bad.file)};
  if (!bad.option.empty()) {
    args.push_back(bad.option.substr(0, bad.option.find(' ')));
    args.push_back(bad.option.substr(bad.option.find(' ') + 1));
  }
  const auto run = Pushgrasp(args);
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_NE(run.err.find(Fixture(bad.file)), std::string::npos) << run.err;
  EXPECT_NE(run.err.find(bad.expected), std::string::npos) << run.err;
  EXPECT_TRUE(run.out.empty()) << run.out;
}

INSTANTIATE_TEST_SUITE_P(
    PartFile, BadPartFile,
    ::testing::Values(
        BadFile{"open_outline.dxf", "", "open outline: the chain of 4 segment(s) starting with LINE on layer '0' at (0, 0) "
                                        "ends at (0, 2) with nothing there; the nearest end is (0, 0), a gap of 2"},
        BadFile{"self_intersecting.dxf", "", "the outline crosses itself: the segment (0, 0) to (40, 40) meets (40, 0) to (0, 40)"},
        BadFile{"no_loop.dxf", "", "no closed loop"},
        BadFile{"no_loop.dxf", "--layer empty", "no entities on layer 'empty'; layers with entities: '0'"},
        BadFile{"slot_bracket.dxf", "", "SPLINE on layer 'construction' is not supported"},
        BadFile{"binary.dxf", "", "a binary DXF; save it from CAD as ASCII"},
        BadFile{"truncated.dxf", "", "the DXF ends without '0 EOF': truncated"},
        BadFile{"malformed.svg", "", "malformed.svg:5: malformed XML"},
        BadFile{"truncated.svg", "", ": malformed XML"},
        BadFile{"tape_dispenser.svg", "", "hole 0: must lie strictly inside the outline"},
        BadFile{"tape_dispenser.svg", "--element-id nope", "no element with id 'nope'; ids in the file: 'dispenser', 'parts', 'washer'"}));

TEST(PartFile, EveryTruncationOfTheFixturesFailsCleanly) {
  // No crash or hang on a file cut anywhere: each prefix is read or refused with an InputError.
  for (const std::string name : {"slot_bracket.dxf", "slot_bracket.svg"}) {
    std::ifstream in(Fixture(name));
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string path = std::filesystem::temp_directory_path() / ("pushgrasp_io_cut_" + std::to_string(getpid()) + "_" + name);
    for (size_t cut = 0; cut < text.size(); cut += 7) {
      std::ofstream(path) << text.substr(0, cut);
      PartFileOptions options;
      options.layer = name.ends_with(".dxf") ? "cut" : "";
      try {
        ReadPartFile(path, options, "mm");
      } catch (const InputError&) {
      }
    }
    std::filesystem::remove(path);
  }
}

TEST(PartCommand, PrintsWhatWasReadAndWritesYamlThatLoadsTheSamePart) {
  const std::string yaml = std::filesystem::temp_directory_path() / ("pushgrasp_part_" + std::to_string(getpid()) + ".yaml");
  const std::string png = std::filesystem::temp_directory_path() / ("pushgrasp_part_" + std::to_string(getpid()) + ".png");
  const auto run = Pushgrasp({"part", Fixture("slot_bracket.dxf"), "--layer", "cut", "--out", yaml, "--picture", png});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("loops:         2: the outline, 28 vertices; hole 0, 4 vertices"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("units:         mm (the file in mm: $INSUNITS = 4)"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("centroid:      (40, 15) mm"), std::string::npos) << run.out;
  EXPECT_TRUE(std::filesystem::file_size(png) > 1000);
  PartFileOptions options;
  options.layer = "cut";
  const PartFile read = ReadPartFile(Fixture("slot_bracket.dxf"), options, "mm");
  const Scenario s = LoadScenario(DefaultConfig(), {"part.file=" + yaml});
  EXPECT_EQ(s.part.outline, read.loops[0]);  // shortest round-trip numbers: exact
  ASSERT_EQ(s.part.holes.size(), 1u);
  std::filesystem::remove(yaml);
  std::filesystem::remove(png);
}

}  // namespace
}  // namespace pushgrasp
