// Reliability (issue 20): hostile inputs end in a result or a clear input error, never in an abort, a
// hang or lost output. Sizes are large enough that a quadratic algorithm would blow the test timeout,
// small enough that the near-linear ones take well under a second.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>
#include <numbers>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "cli_runner.h"
#include "pushgrasp/candidates/candidate_csv.h"
#include "pushgrasp/candidates/generator.h"
#include "pushgrasp/candidates/symmetry.h"
#include "pushgrasp/evaluator/decomposition.h"
#include "pushgrasp/evaluator/error.h"
#include "pushgrasp/evaluator/geometry.h"
#include "pushgrasp/evaluator/part.h"
#include "pushgrasp/evaluator/quality.h"
#include "pushgrasp/evaluator/simulation_limits.h"
#include "pushgrasp/evaluator/simulator.h"
#include "pushgrasp/evaluator/text.h"
#include "temp_dir_test.h"
#include "test_parts.h"

namespace pushgrasp::testing {
namespace {

namespace fs = std::filesystem;

Polygon Circle(int n, double radius) {
  Polygon p;
  for (int i = 0; i < n; ++i) p.push_back(radius * Direction(2 * kPi * i / n));
  return p;
}

// A gear-like outline with `teeth` teeth of `per_tooth` vertices each: non-convex, simple.
Polygon FineGear(int teeth, int per_tooth) {
  Polygon p;
  const int n = teeth * per_tooth;
  for (int i = 0; i < n; ++i) {
    const double phase = static_cast<double>(i % per_tooth) / per_tooth;
    const double r = 40 + 10 * std::sin(2 * kPi * phase);
    p.push_back(r * Direction(2 * kPi * i / n));
  }
  return p;
}

std::string InputErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

Gripper RoomyGripper() {
  Gripper g;
  g.jaw_length = 120;
  g.jaw_thickness = 10;
  g.max_opening = 200;
  return g;
}

// One push-grasp of `part` by RoomyGripper, closing along y through its centroid from `opening`.
SimulationResult CloseAlongY(const Part& part, double opening) {
  const Scene scene(part, RoomyGripper());
  Simulator simulator(scene);
  Grasp grasp;
  grasp.center = part.centroid;
  grasp.angle = kPi / 2;
  grasp.opening = opening;
  SimulationResult result;
  simulator.Run(grasp, {}, &result);
  return result;
}

// ---------------------------------------------------------------------------------------------
// Polygon checks: near-linear, same verdicts.

TEST(ReliabilityGeometry, SelfIntersectionOfALargeSimpleOutlineIsNone) {
  std::mt19937_64 rng(7);
  EXPECT_FALSE(FindSelfIntersection(RandomStarPolygon(rng, 100000)).has_value());
  EXPECT_FALSE(FindSelfIntersection(FineGear(500, 200)).has_value());
}

TEST(ReliabilityGeometry, SelfIntersectionOfALargeOutlineNamesTheCrossingEdges) {
  std::mt19937_64 rng(8);
  Polygon p = RandomStarPolygon(rng, 100000);
  // Vertex 50000 pulled through the far side: its two edges cross the outline there.
  p[50000] = -1.5 * p[50000];
  const auto hit = FindSelfIntersection(p);
  ASSERT_TRUE(hit.has_value());
  EXPECT_TRUE(hit->first == 49999 || hit->first == 50000 || hit->second == 49999 || hit->second == 50000)
      << hit->first << ", " << hit->second;
  const int n = static_cast<int>(p.size());
  auto touch = [&](int i, int j) {
    // Independent check: proper crossing of the two edges' segments.
    const Vec2 &a = p[i], &b = p[(i + 1) % n], &c = p[j], &d = p[(j + 1) % n];
    auto side = [](const Vec2& o, const Vec2& u, const Vec2& q) { return Cross(u - o, q - o); };
    return side(a, b, c) * side(a, b, d) <= 0 && side(c, d, a) * side(c, d, b) <= 0;
  };
  EXPECT_TRUE(touch(hit->first, hit->second));
}

TEST(ReliabilityGeometry, DuplicateVerticesOfALargeOutlineAreNamed) {
  std::mt19937_64 rng(9);
  Polygon p = RandomStarPolygon(rng, 100000);
  p[70000] = p[123];
  const std::string error = InputErrorOf([&] { MakePart("dup", p); });
  EXPECT_NE(error.find("vertices 123 and 70000 are the same point"), std::string::npos) << error;
  EXPECT_EQ(FindDuplicateVertices(p), (std::pair{123, 70000}));
  p[5] = p[123];  // three at one point: the smallest pair
  EXPECT_EQ(FindDuplicateVertices(p), (std::pair{5, 123}));
}

TEST(ReliabilityGeometry, DiameterOfALargeOutlineIsItsHullsWidestPair) {
  const Polygon circle = Circle(200000, 50);
  EXPECT_NEAR(Diameter(circle), 100, 1e-9);
  std::mt19937_64 rng(10);
  const Polygon star = RandomStarPolygon(rng, 5000);
  const Polygon hull = ConvexHull(star);
  double widest = 0;
  for (const Vec2& a : hull)
    for (const Vec2& b : hull) widest = std::max(widest, (a - b).norm());
  EXPECT_EQ(Diameter(star), widest);
}

// ---------------------------------------------------------------------------------------------
// Decomposition: near-linear above the optimal partition's limit, pieces Box2D takes.

void ExpectTiles(const Polygon& outline, const std::vector<Polygon>& pieces) {
  double area = 0;
  for (const Polygon& piece : pieces) {
    ASSERT_GE(piece.size(), 3u);
    ASSERT_LE(piece.size(), 8u);
    EXPECT_TRUE(IsConvex(piece));
    area += SignedArea(piece);
  }
  EXPECT_NEAR(area, std::abs(OwnSignedArea(outline)), 1e-9 * std::abs(OwnSignedArea(outline)));
}

// The most pieces that share one vertex: a fan gives every piece the same corner.
int MostPiecesAtOneVertex(const std::vector<Polygon>& pieces) {
  std::map<std::pair<double, double>, int> count;
  int most = 0;
  for (const Polygon& piece : pieces)
    for (const Vec2& p : piece) most = std::max(most, ++count[{p.x(), p.y()}]);
  return most;
}

TEST(ReliabilityDecomposition, ThousandVertexOutlinesTileAndConvexOnesShareNoFanCorner) {
  const Polygon gear = FineGear(100, 10);
  ExpectTiles(gear, ConvexDecomposition(gear));
  // A convex outline: strips across it, each vertex in at most two of them (a fan puts all in one).
  const Polygon circle = Circle(1000, 50);
  const std::vector<Polygon> strips = ConvexDecomposition(circle);
  ExpectTiles(circle, strips);
  EXPECT_LE(MostPiecesAtOneVertex(strips), 2);
  EXPECT_LE(strips.size(), 1000u / 6 + 2);
}

TEST(ReliabilityDecomposition, ScalesToTenThousandVertices) {
  const Polygon gear = FineGear(1000, 10);
  ExpectTiles(gear, ConvexDecomposition(gear));
  const Polygon circle = Circle(10000, 50);
  ExpectTiles(circle, ConvexDecomposition(circle));
}

// A fuzz_polygon input in raw mode from fuzz/corpus/polygon/: a mode byte, then (x, y) doubles.
Polygon RawPolygonFromCorpus(const std::string& name) {
  std::ifstream in(std::string(PUSHGRASP_SOURCE_DIR) + "/fuzz/corpus/polygon/" + name, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), {});
  Polygon outline;
  for (size_t i = 1; i + 16 <= bytes.size(); i += 16) {
    double x, y;
    std::memcpy(&x, bytes.data() + i, 8);
    std::memcpy(&y, bytes.data() + i + 8, 8);
    outline.emplace_back(x, y);
  }
  return outline;
}

TEST(ReliabilityDecomposition, NearDuplicateVerticesLeaveNoDegeneratePiece) {
  // Found by fuzz_polygon: 200 vertices, two of them ulps apart; the approximate partition gave a
  // piece of negative area.
  const Polygon outline = RawPolygonFromCorpus("near_duplicate_vertices");
  ASSERT_EQ(outline.size(), 200u);
  const Part part = MakePart("fuzzed", outline);
  for (const Polygon& piece : part.pieces) EXPECT_GT(SignedArea(piece), 0);
  ExpectTiles(part.outline, part.pieces);
}

TEST(ReliabilityDecomposition, PartsTooSmallForTheirCrossProductsAreRefused) {
  // Found by fuzz_polygon: outlines 1e-156 and 1e-19 across, whose cross products underflow to zero
  // or subnormals; they passed the zero-area test and the optimal partition, given an outline it
  // could not partition, popped an empty list (ASan: bad-free; a crash in Release too).
  for (const char* name : {"tiny_coordinates", "tiny_coordinates_2"}) {
    const Polygon outline = RawPolygonFromCorpus(name);
    ASSERT_GE(outline.size(), 4u) << name;
    EXPECT_NE(InputErrorOf([&] { MakePart("fuzzed", outline); }).find("diameter"), std::string::npos) << name;
  }
  // The limit, 1e-15 in any unit: a square just above it is a part of the right area, just below refused.
  const Polygon square{{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  auto scaled = [&](double s) {
    Polygon p;
    for (const Vec2& v : square) p.push_back(s * v);
    return p;
  };
  const Part small = MakePart("small", scaled(1e-15));
  EXPECT_NEAR(small.area, 1e-30, 1e-42);
  ExpectTiles(small.outline, small.pieces);
  EXPECT_NE(InputErrorOf([&] { MakePart("tiny", scaled(1e-16)); }).find("must be at least 1e-15"), std::string::npos);
}

TEST(ReliabilityDecomposition, SubnormalCoordinatesAreRefused) {
  // Found by fuzz_polygon: an outline 1.6e-15 across (above the least diameter) whose vertices near
  // the origin lie 1e-309 to 1e-178 apart; their cross products underflow, the double tests passed
  // it, and the optimal partition, whose exact predicates see another polygon, popped an empty list
  // (ASan: bad-free). Refused, naming the vertex; zeros and ordinary small coordinates are parts.
  const Polygon outline = RawPolygonFromCorpus("subnormal_coordinates");
  ASSERT_EQ(outline.size(), 5u);
  const std::string error = InputErrorOf([&] { MakePart("fuzzed", outline); });
  EXPECT_NE(error.find("vertex 0"), std::string::npos) << error;
  EXPECT_NE(error.find("must be at least 1e-100"), std::string::npos) << error;
  const Polygon small{{0, 0}, {1e-15, 1e-99}, {1e-15, 1e-15}, {1e-99, 1e-15}};
  ExpectTiles(small, MakePart("small", small).pieces);
  EXPECT_NE(InputErrorOf([&] { MakePart("subnormal", Polygon{{0, 0}, {1e-15, 1e-101}, {1e-15, 1e-15}, {0, 1e-15}}); })
                .find("vertex 1"),
            std::string::npos);
}

TEST(ReliabilityDecomposition, SmallOutlinesKeepTheOptimalPartition) {
  // The bundled gear (40 vertices, below the limit): a convex partition by diagonals needs at least
  // ⌈r/2⌉ + 1 pieces for r reflex vertices (each diagonal resolves at most two), and the optimal one
  // at most r + 1 (one diagonal per reflex vertex suffices).
  const Part gear = MakePart("gear", GearPolygon());
  ASSERT_LE(gear.outline.size(), kOptimalPartitionLimit);
  int reflex = 0;
  const size_t n = gear.outline.size();
  for (size_t i = 0; i < n; ++i)
    reflex += Cross(gear.outline[i] - gear.outline[(i + n - 1) % n], gear.outline[(i + 1) % n] - gear.outline[i]) < 0;
  const std::vector<Polygon> pieces = ConvexDecomposition(gear.outline);
  ExpectTiles(gear.outline, pieces);
  EXPECT_GE(pieces.size(), static_cast<size_t>((reflex + 1) / 2 + 1));
  EXPECT_LE(pieces.size(), static_cast<size_t>(reflex + 1));
  EXPECT_EQ(pieces, gear.pieces);
}

// ---------------------------------------------------------------------------------------------
// Box2D's limits: refused with the key and the limit, or simulated; never an abort.

TEST(ReliabilitySimulation, JawsTooThinOrTooLargeAreRefusedNamingTheKey) {
  const Part part = MakePart("r", RectanglePolygon());  // d ≈ 107.7
  Gripper thin = RoomyGripper();
  thin.jaw_thickness = part.diameter / 1000;
  std::string error = InputErrorOf([&] { Scene scene(part, thin); });
  EXPECT_NE(error.find("gripper.jaw_thickness"), std::string::npos) << error;
  EXPECT_NE(error.find("0.005 to 100 part diameters"), std::string::npos) << error;
  Gripper short_jaw = RoomyGripper();
  short_jaw.jaw_length = part.diameter / 1000;
  error = InputErrorOf([&] { Scene scene(part, short_jaw); });
  EXPECT_NE(error.find("gripper.jaw_length"), std::string::npos) << error;
  Gripper huge = RoomyGripper();
  huge.max_opening = 1e5 * part.diameter;
  error = InputErrorOf([&] { Scene scene(part, huge); });
  EXPECT_NE(error.find("gripper.max_opening"), std::string::npos) << error;
}

TEST(ReliabilitySimulation, PartsTooThinForBox2dAreRefusedNamingTheVertices) {
  for (const Polygon& outline : {Polygon{{0, 0}, {60, 0}, {60, 0.01}, {0, 0.01}},  // 60 × 0.01 mm
                                 Polygon{{0, 0}, {100, 0}, {50, 1e-7}}}) {         // a sliver triangle
    const Part part = MakePart("thin", outline);
    const std::string error = InputErrorOf([&] { Scene scene(part, RoomyGripper()); });
    EXPECT_NE(error.find("part.vertices"), std::string::npos) << error;
  }
  // A sliver just as thick as the simulation takes (kMinPartWidthInDiameters) is simulated: an
  // outcome, no abort.
  EXPECT_GT(CloseAlongY(MakePart("sliver", {{0, 0}, {100, 0}, {50, 0.21}}), 50).steps, 0);
}

TEST(ReliabilitySimulation, ManyVertexCirclesAreSimulatedOrRefused) {
  for (int n : {1000, 10000}) {
    const Part part = MakePart("circle", Circle(n, 20));
    try {
      const Scene scene(part, RoomyGripper());
      Simulator simulator(scene);
      Grasp grasp;
      grasp.opening = 60;
      // Two frictional flat jaws on a circle: point contacts on the diameter, force closure.
      EXPECT_EQ(simulator.Run(grasp, {}), Outcome::kForceClosure) << n;
    } catch (const InputError& e) {
      EXPECT_EQ(n, 10000) << e.what();  // 1000 vertices must be simulated
      EXPECT_NE(std::string(e.what()).find("part.vertices"), std::string::npos);
    }
  }
}

TEST(ReliabilitySimulation, HugeAnglesReduceToOneTurn) {
  const Part part = MakePart("r", RectanglePolygon());
  const Scene scene(part, RoomyGripper());
  Simulator simulator(scene);
  Grasp grasp;
  grasp.center = part.centroid;
  grasp.opening = 150;
  for (double angle : {1e300, -1e300, 1e20}) {
    Grasp g = grasp;
    g.angle = angle;
    const Outcome outcome = simulator.Run(g, {});
    // Same pose as the reduced angle: same outcome.
    g.angle = std::remainder(angle, 2 * kPi);
    EXPECT_EQ(outcome, simulator.Run(g, {})) << angle;
    EXPECT_EQ(simulator.Run(grasp, {0, 0, angle}), simulator.Run(grasp, {0, 0, std::remainder(angle, 2 * kPi)})) << angle;
  }
  // Within two turns nothing changes (bit-identical results for every angle a config could mean).
  const Pose2 pose = PartPose(part.centroid, grasp, {0, 0, 3 * kPi});
  EXPECT_EQ(pose.theta, 3 * kPi);
}

TEST(ReliabilitySimulation, ThinPartJawSeparationIsTheRealThickness) {
  // A piece thinner than two Box2D skins cannot be shrunk by one and keeps its outline: the simulator
  // takes that skin off the jaws' reported positions (a 0.1 mm needle read 0.35 mm before; 0.13 mm is
  // still thinner than two skins, 0.15 mm here, and as thick as the simulation takes, 0.002 diameters).
  const Part needle = MakePart("needle", {{0, 0}, {60, 0}, {60, 0.13}, {0, 0.13}});
  EXPECT_NEAR(CloseAlongY(needle, 20).jaw_separation, 0.13, 0.01);  // closing across the 0.13 mm
}

TEST(ReliabilitySimulation, PartThinnerThanTheSimulationResolvesIsRefusedNotPushedOut) {
  // 100 x 0.05 mm: a jaw step is 8 times its thickness, and the jaw passed into it (pushed_out after
  // one step). Refused, naming its width and the least the simulation takes (0.2 here).
  const Part needle = MakePart("needle", {{0, 0}, {100, 0}, {100, 0.05}, {0, 0.05}});
  const std::string message = InputErrorOf([&] { Scene scene(needle, RoomyGripper()); });
  EXPECT_NE(message.find("part.vertices: the part is only 0.05 wide"), std::string::npos) << message;
  EXPECT_NE(message.find("at least 0.2 wide (0.002 diameters)"), std::string::npos) << message;
  // Turned, the same needle is refused the same (the width is the hull's least, not along an axis).
  Polygon turned;
  for (const Vec2& p : needle.outline) turned.push_back(Rotate(p, 0.3));
  EXPECT_NE(InputErrorOf([&] { Scene scene(MakePart("turned", turned), RoomyGripper()); }).find("0.05 wide"),
            std::string::npos);
  // Just over the least width it takes, the needle closed across its thickness is held at that thickness.
  const SimulationResult thin = CloseAlongY(MakePart("thin", {{0, 0}, {100, 0}, {100, 0.21}, {0, 0.21}}), 20);
  EXPECT_EQ(thin.outcome, Outcome::kForceClosure);
  EXPECT_NEAR(thin.jaw_separation, 0.21, 0.01);
}

// ---------------------------------------------------------------------------------------------
// Sizes and counts.

TEST(ReliabilityQuality, SamplesBeyondTheRangeAreRefusedNotOverflowed) {
  QualityOptions options;
  options.samples = std::numeric_limits<std::int64_t>::max();
  EXPECT_NE(options.Validate().problem.find("from 1 to 1000000000000"), std::string::npos) << options.Validate().message();
  options.samples = kMaxSamples;
  EXPECT_FALSE(options.Validate());
}

CandidateOptions GridOptions(double angle_step_deg, int offsets) {
  CandidateOptions options;
  options.angle_step_deg = angle_step_deg;
  options.offsets = offsets;
  return options;
}

TEST(ReliabilityCandidates, DedupOfManyProposalsIsNearLinear) {
  const Part part = MakePart("s", SquarePolygon());
  const CandidateSet set = GenerateCandidates(part, RoomyGripper(), GridOptions(1, 300));
  EXPECT_GE(set.generated, 360 * 300);
  // The square's eight symmetries leave about one grasp in eight.
  EXPECT_GT(set.count(FilterReason::kDuplicate), set.generated / 2);
}

TEST(ReliabilityCandidates, HashedDedupKeepsNoTwoGraspsThatAreOneUpToASymmetry) {
  const Part part = MakePart("s", SquarePolygon());
  const CandidateOptions options = GridOptions(5, 40);
  const CandidateSet set = GenerateCandidates(part, RoomyGripper(), options);
  const std::vector<Symmetry> symmetries = FindSymmetries(part.outline, part.centroid, 1e-9 * part.diameter);
  ASSERT_EQ(symmetries.size(), 8u);
  const double position_tolerance = options.position_tolerance * part.diameter;
  for (size_t a = 0; a < set.candidates.size(); ++a)
    for (size_t b = a + 1; b < set.candidates.size(); ++b)
      for (const Symmetry& symmetry : symmetries) {
        const Grasp mapped = symmetry.ApplyToGrasp(set.candidates[a].ToGrasp(), part.centroid);
        const Grasp other = set.candidates[b].ToGrasp();
        const double turn = std::abs(std::remainder(mapped.angle - other.angle, 2 * kPi)) * 180 / kPi;
        EXPECT_FALSE(turn <= options.angle_tolerance_deg && (mapped.center - other.center).norm() <= position_tolerance &&
                     std::abs(mapped.opening - other.opening) <= position_tolerance)
            << set.candidates[a].id << " and " << set.candidates[b].id;
      }
  // That it drops no more than the rule says, GenerateCandidates.SquareSymmetryDedupByHand counts.
}

TEST(ReliabilityText, Utf8IsRecognised) {
  EXPECT_TRUE(IsUtf8("tape_dispenser"));
  EXPECT_TRUE(IsUtf8("gr\xC3\xB6\xC3\x9F" "e \xE2\x82\xAC \xF0\x9F\x94\xA7"));  // größe € 🔧
  EXPECT_FALSE(IsUtf8("a\xFF"));
  EXPECT_FALSE(IsUtf8("\xC0\xAF"));      // overlong '/'
  EXPECT_FALSE(IsUtf8("\xED\xA0\x80"));  // a surrogate
  EXPECT_FALSE(IsUtf8("\xE2\x82"));      // cut short
  // A candidates file whose path JSON cannot carry is refused before any work.
  const std::string error = InputErrorOf([] { ReadCandidatesCsv(std::string("/tmp/c\xFE.csv")); });
  EXPECT_NE(error.find("not UTF-8"), std::string::npos) << error;
}

TEST(ReliabilityCandidates, CsvWithAByteOrderMarkReads) {
  std::istringstream in("\xEF\xBB\xBFid,center_x,center_y,angle_deg,opening,source\nc1,0,0,0,50,user\n");
  const std::vector<Candidate> candidates = ReadCandidatesCsv(in, "excel.csv");
  ASSERT_EQ(candidates.size(), 1u);
  EXPECT_EQ(candidates[0].id, "c1");
}

// ---------------------------------------------------------------------------------------------
// The command line.

class ReliabilityCli : public TempDirTest {
 protected:
  std::string Config() const { return std::string(PUSHGRASP_SOURCE_DIR) + "/configs/default.yaml"; }
  std::string Read(const std::string& path) const {
    std::stringstream text;
    text << std::ifstream(path).rdbuf();
    return text.str();
  }
  // The hidden temporaries an output set leaves if it did not clean up.
  int Temporaries() const {
    int count = 0;
    for (const auto& entry : fs::directory_iterator(dir_))
      if (entry.path().filename().string().find(".pushgrasp-") != std::string::npos) ++count;
    return count;
  }
};

// The checks that need the candidates (a budget below their number, refine bounds that exclude the
// start) come after the file is read, yet name its line like every other key.
TEST_F(ReliabilityCli, SettingsCheckedAgainstTheCandidatesNameTheirLine) {
  const std::string parts = std::string(PUSHGRASP_SOURCE_DIR) + "/configs/parts/rectangle.yaml";
  const std::string config = Write("c.yaml", "part:\n  file: " + parts +
                                                 "\ngrasp:\n  angle_deg: 90\nplanner:\n  policy: ucb1\n"
                                                 "  budget: 5\nrefine:\n  angle_deg_bounds: [0, 10]\n");
  for (const char* command : {"rank", "plan"}) {
    const CliRun run = Pushgrasp({command, config});
    EXPECT_EQ(run.exit_code, 2) << command;
    EXPECT_NE(run.err.find(config + ":7: planner.budget"), std::string::npos) << command << ": " << run.err;
  }
  // Given by --set: named as such.
  CliRun run = Pushgrasp({"rank", config, "--set", "planner.budget=6"});
  EXPECT_NE(run.err.find("--set planner.budget=6: planner.budget"), std::string::npos) << run.err;
  // The refine bounds exclude the recommendation (an angle far from 0..10), known only once it is ranked.
  run = Pushgrasp({"plan", config, "--set", "planner.policy=thompson", "--set", "planner.budget=50", "--set",
                   "refine.angle_deg_bounds=[301.5, 302]"});
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_NE(run.err.find("--set refine.angle_deg_bounds=[301.5, 302]: refine.angle_deg_bounds"), std::string::npos) << run.err;
}

TEST_F(ReliabilityCli, UnknownCommandIsNamed) {
  const CliRun run = Pushgrasp({"frobnicate", Config()});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("unknown command 'frobnicate'"), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("evaluate"), std::string::npos) << run.err;
}

TEST_F(ReliabilityCli, FifoAsConfigIsRefusedWithoutBlocking) {
  const std::string fifo = Path("config.yaml");
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  const CliRun run = RunCommand("timeout 30 " + PushgraspCommand({"simulate", fifo}));
  EXPECT_EQ(run.exit_code, 2) << run.err;
  EXPECT_NE(run.err.find("cannot open"), std::string::npos) << run.err;
}

TEST_F(ReliabilityCli, UnreadableFilesAndBinaryFilesGetOneShortLine) {
  CliRun run = Pushgrasp({"simulate", "/proc/self/mem"});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("cannot read"), std::string::npos) << run.err;
  std::string binary;
  for (int i = 0; i < 20000; ++i) binary += static_cast<char>((i * 37 + 11) % 256);
  run = Pushgrasp({"simulate", Write("binary.yaml", binary)});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_LT(run.err.size(), 400u) << run.err;
  EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
}

TEST_F(ReliabilityCli, IntegerRangesAreStatedAlikeInTheCliAndTheYaml) {
  CliRun run = Pushgrasp({"evaluate", Config(), "--samples", "9223372036854775807"});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("--samples 9223372036854775807: must be an integer from 1 to 1000000000000"), std::string::npos)
      << run.err;
  run = Pushgrasp({"evaluate", Config(), "--set", "evaluation.samples=9223372036854775807"});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("evaluation.samples: must be an integer from 1 to 1000000000000"), std::string::npos) << run.err;
  run = Pushgrasp({"evaluate", Config(), "--threads", "1000"});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("--threads 1000: must be an integer from 1 to 256"), std::string::npos) << run.err;
  run = Pushgrasp({"sweep", Config(), "--out", Path("sweep"), "--positions", "0:1:10000000"});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("from 1 to 1000"), std::string::npos) << run.err;
}

TEST_F(ReliabilityCli, HugeAnglesAndTinyJawsEndInAnOutcomeOrAnInputError) {
  CliRun run = Pushgrasp({"simulate", Config(), "--set", "grasp.angle_deg=1e300", "--json"});
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("\"outcome\""), std::string::npos);
  run = Pushgrasp({"simulate", Config(), "--pose-error", "0,0,1e300", "--json"});
  EXPECT_EQ(run.exit_code, 0) << run.err;
  run = Pushgrasp({"simulate", Config(), "--set", "gripper.jaw_thickness=0.001"});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("gripper.jaw_thickness"), std::string::npos) << run.err;
}

TEST_F(ReliabilityCli, NonUtf8NamesAreRefusedBeforeTheWork) {
  const CliRun run = Pushgrasp({"sweep", Config(), "--out", Path("out"), "--set", "part.name=\"a\xfe\""});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("part.name: must be UTF-8"), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(Path("out/sweep.json")));
}

TEST_F(ReliabilityCli, OutputEqualToAnInputIsRefused) {
  const std::string config = Write("scenario.yaml",
                                   "part:\n  vertices: [[0, 0], [50, 0], [50, 30], [0, 30]]\n"
                                   "grasp: {angle_deg: 0, opening: 100}\nuncertainty: {position_std: 2}\n");
  const std::string before = Read(config);
  const CliRun run = Pushgrasp({"evaluate", config, "--samples", "10", "--samples-out", config});
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("is an input of this run"), std::string::npos) << run.err;
  EXPECT_EQ(Read(config), before);
}

TEST_F(ReliabilityCli, LostStdoutIsAnError) {
  CliRun run = RunCommand(PushgraspCommand({"simulate", Config(), "--json"}) + " >/dev/full");
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find("cannot write the result to standard output"), std::string::npos) << run.err;
  run = RunCommand(PushgraspCommand({"simulate", Config(), "--json"}) + " >&-");
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find("cannot write the result to standard output"), std::string::npos) << run.err;
}

TEST_F(ReliabilityCli, OutputsAreReplacedWholeAndLeaveNoTemporaries) {
  const std::string csv = Path("samples.csv");
  CliRun run = Pushgrasp({"evaluate", Config(), "--samples", "70", "--samples-out", csv});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::string text = Read(csv);
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 71);
  run = Pushgrasp({"sweep", Config(), "--out", dir_.string(), "--positions", "1", "--orientations-deg", "5",
                   "--samples", "10"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  for (const char* name : {"sweep.csv", "sweep.json", "sweep.svg", "sweep.png"}) EXPECT_TRUE(fs::exists(Path(name))) << name;
  EXPECT_EQ(Temporaries(), 0);
}

TEST_F(ReliabilityCli, InterruptLeavesTheOldOutputsAndNoTemporaries) {
  const std::string out = Path("plan");
  fs::create_directories(out);
  std::ofstream(out + "/plan.json") << "old plan\n";
  std::ofstream(out + "/report.html") << "old report\n";
  // A long plan, interrupted after a second.
  const CliRun run = RunCommand("(" + PushgraspCommand({"plan", Config(), "--out", out, "--budget", "100000000"}) +
                                " & pid=$!; sleep 1; kill -INT $pid; wait $pid)");
  EXPECT_EQ(run.exit_code, 130) << run.err;
  EXPECT_NE(run.err.find("interrupted"), std::string::npos) << run.err;
  EXPECT_EQ(Read(out + "/plan.json"), "old plan\n");
  EXPECT_EQ(Read(out + "/report.html"), "old report\n");
  int leftovers = 0;
  for (const auto& entry : fs::directory_iterator(out))
    if (entry.path().filename().string().find(".pushgrasp-") != std::string::npos) ++leftovers;
  EXPECT_EQ(leftovers, 0);
}

}  // namespace
}  // namespace pushgrasp::testing
