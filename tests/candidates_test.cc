// The candidate generator: angle rules, lateral offsets, filters, symmetry dedup, stable ids, the CSV
// format, the `candidates:` config section and `pushgrasp candidates`. Counts are worked out by hand
// in the comments; geometry is recomputed with test_parts.h's independent helpers.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "pushgrasp/scenario/config.h"
#include "pushgrasp/candidates/candidate_csv.h"
#include "pushgrasp/candidates/generator.h"
#include "pushgrasp/candidates/symmetry.h"
#include "pushgrasp/evaluator/error.h"
#include "pushgrasp/evaluator/pregrasp.h"
#include "candidates/src/angle_rules.h"  // internal: each rule on its own
#include "cli_runner.h"
#include "test_parts.h"

namespace pushgrasp {
namespace {

using namespace pushgrasp::testing;
using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::StartsWith;
namespace fs = std::filesystem;
using pushgrasp::testing::CliRun;
using pushgrasp::testing::Pushgrasp;
using pushgrasp::testing::Quote;

Gripper RoomyGripper(double max_opening = 200) {
  Gripper g;
  g.jaw_length = 60;
  g.jaw_thickness = 10;
  g.max_opening = max_opening;
  g.friction = 0.5;
  return g;
}

// s and the along-axis coordinate of a candidate's center, relative to the centroid.
double Lateral(const Part& part, const Candidate& c) {
  const Vec2 u = Direction(Rad(c.angle_deg));
  return (c.center - part.centroid).dot(Vec2(-u.y(), u.x()));
}

int TotalFiltered(const CandidateSet& set) {
  int total = 0;
  for (FilterReason r : kAllFilterReasons) total += set.count(r);
  return total;
}

std::map<double, std::vector<Candidate>> ByAngle(const std::vector<Candidate>& candidates) {
  std::map<double, std::vector<Candidate>> groups;
  for (const Candidate& c : candidates) groups[c.angle_deg].push_back(c);
  return groups;
}

// ---------------------------------------------------------------------------------------------
// Options.

TEST(CandidateOptions, DefaultsAreValid) { EXPECT_FALSE(CandidateOptions{}.Validate()); }

TEST(CandidateOptions, ValidateNamesTheField) {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  for (double step : {0.0, -15.0, nan, inf, 361.0, 0.001}) {
    CandidateOptions o;
    o.angle_step_deg = step;
    EXPECT_EQ(o.Validate().field, "angle_step_deg") << step;
  }
  CandidateOptions o;
  o.offsets = 0;
  EXPECT_EQ(o.Validate().field, "offsets");
  o = {};
  o.clearance = -1;
  EXPECT_EQ(o.Validate().field, "clearance");
  o.clearance = nan;
  EXPECT_EQ(o.Validate().field, "clearance");
  o = {};
  o.lateral_margin = -1;
  EXPECT_EQ(o.Validate().field, "lateral_margin");
  Part part = MakePart("r", RectanglePolygon());
  CandidateOptions bad;
  bad.angle_step_deg = 0;
  EXPECT_THROW(GenerateCandidates(part, RoomyGripper(), bad), InputError);
}

TEST(CandidateOptions, DefaultClearanceIsAFractionOfTheDiameter) {
  const Part part = MakePart("r", RectanglePolygon());
  CandidateOptions o;
  EXPECT_DOUBLE_EQ(o.ClearanceFor(part), 0.2 * part.diameter);
  o.clearance = 3;
  EXPECT_EQ(o.ClearanceFor(part), 3);
}

// ---------------------------------------------------------------------------------------------
// The angle rules.

TEST(CandidateAngles, GridCoversTheCircleOnce) {
  EXPECT_EQ(GridAnglesDeg(15).size(), 24u);
  EXPECT_EQ(GridAnglesDeg(15).back(), 345);
  EXPECT_EQ(GridAnglesDeg(7).size(), 52u);  // 0, 7, ..., 357
  EXPECT_THAT(GridAnglesDeg(360), ElementsAre(0.0));
  EXPECT_THAT(GridAnglesDeg(120), ElementsAre(0.0, 120.0, 240.0));
}

TEST(CandidateAngles, RectangleHullEdgesAndWidthMinimaAreTheAxes) {
  const Part part = MakePart("r", RectanglePolygon());
  EXPECT_THAT(HullEdgeAnglesDeg(part), ElementsAre(0.0, 90.0, 180.0, 270.0));
  EXPECT_THAT(DiameterMinAnglesDeg(part), ElementsAre(0.0, 90.0, 180.0, 270.0));
}

// Jaw 1 pushes along +axis: its face is flush with the edge whose outward normal is −axis.
TEST(CandidateAngles, HullEdgeAnglesPutAnEdgeFlushWithThePushingJaw) {
  for (const NamedPolygon& named : AllTestPolygons()) {
    SCOPED_TRACE(named.name);
    const Part part = MakePart(named.name, named.vertices);
    const Polygon hull = OwnHull(named.vertices);
    std::vector<double> expected;
    for (size_t i = 0; i < hull.size(); ++i) {
      const Vec2 e = hull[(i + 1) % hull.size()] - hull[i];
      expected.push_back(std::fmod(Deg(std::atan2(-e.x(), e.y())) + 180 + 360, 360));
    }
    std::sort(expected.begin(), expected.end());
    const std::vector<double> angles = HullEdgeAnglesDeg(part);
    ASSERT_EQ(angles.size(), expected.size());
    for (size_t i = 0; i < angles.size(); ++i) {
      EXPECT_NEAR(angles[i], expected[i], 1e-7);
      // Two hull vertices attain the support along −axis: an edge lies on jaw 1's face.
      const Vec2 minus_u = -Direction(Rad(angles[i]));
      const double support = OwnSupport(hull, minus_u);
      const auto on_face = std::count_if(hull.begin(), hull.end(),
                                         [&](const Vec2& p) { return p.dot(minus_u) > support - 1e-6; });
      EXPECT_EQ(on_face, 2) << angles[i];
    }
  }
}

TEST(CandidateAngles, DiameterMinimaAreTheWidthFunctionsLocalMinima) {
  for (const NamedPolygon& named : AllTestPolygons()) {
    SCOPED_TRACE(named.name);
    const Part part = MakePart(named.name, named.vertices);
    std::vector<double> expected;
    for (double psi : LocalMinima([&](double a) { return OwnWidth(named.vertices, a); }))
      expected.push_back(Deg(psi));
    std::vector<double> angles;
    for (double a : DiameterMinAnglesDeg(part)) angles.push_back(Rad(a));
    ASSERT_EQ(angles.size(), expected.size());
    for (double a : expected) EXPECT_LT(DistanceToNearest(Rad(a), angles), Rad(0.05)) << a;
  }
}

// ---------------------------------------------------------------------------------------------
// Symmetry.

TEST(Symmetry, GroupsOfKnownParts) {
  const auto order = [](const Polygon& p) {
    const Part part = MakePart("p", p);
    return FindSymmetries(part.outline, part.centroid, 1e-3 * part.diameter).size();
  };
  EXPECT_EQ(order(RectanglePolygon()), 4u);  // two mirrors, the half turn, the identity
  EXPECT_EQ(order(SquarePolygon()), 8u);     // the dihedral group of the square
  EXPECT_EQ(order(TrianglePolygon()), 1u);
  EXPECT_EQ(order(LShapePolygon()), 1u);
  EXPECT_EQ(order(TapeDispenserPolygon()), 1u);
  EXPECT_EQ(order({{0, 0}, {60, 0}, {30, 20}}), 2u);                            // isosceles: one mirror
  EXPECT_EQ(order({{0, 0}, {60, 0}, {30, 30 * std::sqrt(3.0)}}), 6u);           // equilateral
  EXPECT_EQ(order({{0, 0}, {30, 0}, {60, 0}, {60, 60}, {0, 60}}), 8u);          // a redundant vertex
  EXPECT_EQ(order({{0, 0}, {60, 0}, {60, 60}, {0, 60.00001}}), 8u);             // within tolerance
  EXPECT_EQ(order({{0, 0}, {60, 0}, {60, 60}, {0, 61}}), 1u);                   // beyond it
  EXPECT_EQ(order(GearPolygon()), 3u);  // tip heights repeat every third tooth: turns by 120°
}

TEST(Symmetry, EachMapsTheOutlineOntoItself) {
  for (const Polygon& p : {SquarePolygon(), RectanglePolygon(), GearPolygon()}) {
    const Part part = MakePart("p", p);
    for (const Symmetry& s : FindSymmetries(part.outline, part.centroid, 1e-3 * part.diameter)) {
      EXPECT_NEAR((s.ApplyToPoint(part.centroid, part.centroid) - part.centroid).norm(), 0, 1e-12);
      for (const Vec2& v : p) {
        const Vec2 w = s.ApplyToPoint(v, part.centroid);
        double nearest = 1e300;
        for (const Vec2& q : p) nearest = std::min(nearest, (q - w).norm());
        EXPECT_LT(nearest, 1e-6) << s.reflection << " " << Deg(s.angle);
      }
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Generation: counts by hand, coverage, fit.

// Rectangle 100 × 40, step 15°, 7 offsets. Rules: 24 grid + 4 hull_edge + 4 diameter_min angles,
// × 7 = 224 grasps. Without symmetry dedup the hull_edge angles (0/90/180/270) are kept and the
// diameter_min and the four matching grid angles are duplicates: 168 kept, 56 duplicates.
// With the rectangle's group {id, half turn, two mirrors}: the angles 0 and 90 are each fixed by a
// mirror that maps s to −s, leaving 4 of 7 offsets; 15..75 (5 angles) have orbits of 4 distinct
// angles: 5 × 7. Kept 4 + 4 + 35 = 43.
TEST(GenerateCandidates, RectangleCountsByHand) {
  const Part part = MakePart("r", RectanglePolygon());
  CandidateOptions options;
  options.dedup_symmetry = false;
  const CandidateSet plain = GenerateCandidates(part, RoomyGripper(), options);
  EXPECT_EQ(plain.generated, 224);
  EXPECT_EQ(plain.kept(), 168);
  EXPECT_EQ(plain.count(FilterReason::kDuplicate), 56);
  EXPECT_EQ(plain.symmetries, 1);
  std::set<double> hull_edge;
  for (const Candidate& c : plain.candidates)
    if (c.source == CandidateSource::kHullEdge) hull_edge.insert(c.angle_deg);
    else EXPECT_EQ(c.source, CandidateSource::kGrid);
  EXPECT_THAT(hull_edge, ElementsAre(0.0, 90.0, 180.0, 270.0));

  const CandidateSet set = GenerateCandidates(part, RoomyGripper());
  EXPECT_EQ(set.symmetries, 4);
  EXPECT_EQ(set.generated, 224);
  EXPECT_EQ(set.kept(), 43);
  EXPECT_EQ(set.count(FilterReason::kDuplicate), 224 - 43);
  std::map<double, int> per_angle;
  for (const auto& [angle, group] : ByAngle(set.candidates)) per_angle[angle] = static_cast<int>(group.size());
  EXPECT_EQ(per_angle, (std::map<double, int>{{0, 4}, {15, 7}, {30, 7}, {45, 7}, {60, 7}, {75, 7}, {90, 4}}));
}

// Square, group of order 8. A fundamental domain of closing axes is [0°, 45°]: 0 and 45 are fixed by
// a mirror (4 of 7 offsets each), 15 and 30 by nothing (7 each): 4 + 7 + 7 + 4 = 22.
TEST(GenerateCandidates, SquareSymmetryDedupByHand) {
  const Part part = MakePart("s", SquarePolygon());
  const CandidateSet set = GenerateCandidates(part, RoomyGripper());
  EXPECT_EQ(set.symmetries, 8);
  EXPECT_EQ(set.generated, 224);
  EXPECT_EQ(set.kept(), 22);
  std::map<double, int> per_angle;
  for (const auto& [angle, group] : ByAngle(set.candidates)) per_angle[angle] = static_cast<int>(group.size());
  EXPECT_EQ(per_angle, (std::map<double, int>{{0, 4}, {15, 7}, {30, 7}, {45, 4}}));
  // The kept offsets at 0° are one of each mirror pair: s ≤ 0 (the −v side comes first).
  const auto by_angle = ByAngle(set.candidates);  // named: a loop over a temporary's member reads freed memory
  ASSERT_EQ(by_angle.count(0), 1u);
  for (const Candidate& c : by_angle.at(0)) EXPECT_LE(Lateral(part, c), 1e-9);
  // A 180° turn of the gripper swaps the pushing jaw: without a part symmetry it is a new grasp.
  const Part triangle = MakePart("t", TrianglePolygon());
  CandidateOptions one;
  one.angle_step_deg = 180;
  one.offsets = 1;
  const CandidateSet t = GenerateCandidates(triangle, RoomyGripper(), one);
  std::set<double> angles;
  for (const Candidate& c : t.candidates) angles.insert(c.angle_deg);
  EXPECT_TRUE(angles.count(0) && angles.count(180));
}

// Offsets run from the part's extreme along −v to its extreme along +v, endpoints included, evenly;
// the center sits mid-way along the closing axis.
TEST(GenerateCandidates, OffsetsSpanTheExtent) {
  for (const NamedPolygon& named : AllTestPolygons()) {
    SCOPED_TRACE(named.name);
    const Part part = MakePart(named.name, named.vertices);
    CandidateOptions options;
    options.dedup_symmetry = false;
    const CandidateSet set = GenerateCandidates(part, RoomyGripper(), options);
    for (const auto& [angle, group] : ByAngle(set.candidates)) {
      if (group.size() != 7u) continue;  // an angle given by two rules and partly deduplicated
      const Vec2 u = Direction(Rad(angle)), v(-u.y(), u.x());
      const double lo = -OwnSupport(named.vertices, -v) - part.centroid.dot(v);
      const double hi = OwnSupport(named.vertices, v) - part.centroid.dot(v);
      for (int k = 0; k < 7; ++k) {
        EXPECT_NEAR(Lateral(part, group[k]), lo + (hi - lo) * k / 6, 1e-9 * part.diameter) << angle;
        const double mid = 0.5 * (OwnSupport(named.vertices, u) - OwnSupport(named.vertices, -u));
        EXPECT_NEAR(group[k].center.dot(u), mid, 1e-9 * part.diameter) << angle;
      }
    }
  }
  // One offset: through the centroid.
  const Part part = MakePart("l", LShapePolygon());
  CandidateOptions one;
  one.offsets = 1;
  for (const Candidate& c : GenerateCandidates(part, RoomyGripper(), one).candidates)
    EXPECT_NEAR(Lateral(part, c), 0, 1e-9);
}

TEST(GenerateCandidates, EveryKeptCandidateFits) {
  for (const NamedPolygon& named : AllTestPolygons()) {
    SCOPED_TRACE(named.name);
    const Part part = MakePart(named.name, named.vertices);
    // Roomy, and so tight that the part fits at some angles only.
    double min_width = 1e300, max_width = 0;
    for (int i = 0; i < 3600; ++i) {
      min_width = std::min(min_width, OwnWidth(named.vertices, Rad(0.1 * i)));
      max_width = std::max(max_width, OwnWidth(named.vertices, Rad(0.1 * i)));
    }
    for (double max_opening : {200.0, 0.5 * (min_width + max_width)}) {
      const Gripper gripper = RoomyGripper(max_opening);
      const CandidateSet set = GenerateCandidates(part, gripper);
      EXPECT_EQ(set.generated, set.kept() + TotalFiltered(set));
      EXPECT_GT(set.kept(), 0);
      for (const Candidate& c : set.candidates) {
        const double width = OwnWidth(named.vertices, Rad(c.angle_deg));
        EXPECT_LE(c.opening, gripper.max_opening) << c.id;
        EXPECT_GE(c.opening, width) << c.id;
        EXPECT_NEAR(c.opening, std::min(gripper.max_opening, width + set.clearance), 1e-9) << c.id;
        EXPECT_GE(c.angle_deg, 0);
        EXPECT_LT(c.angle_deg, 360);
        EXPECT_FALSE(PreGraspOutcome(part, gripper, c.ToGrasp()).has_value()) << c.id;
        EXPECT_NE(c.source, CandidateSource::kUser);
      }
    }
  }
}

TEST(GenerateCandidates, IdsAreStableAndInOrder) {
  const Part part = MakePart("tape", TapeDispenserPolygon());
  const CandidateSet a = GenerateCandidates(part, RoomyGripper());
  const CandidateSet b = GenerateCandidates(MakePart("tape", TapeDispenserPolygon()), RoomyGripper());
  EXPECT_EQ(a.candidates, b.candidates);
  ASSERT_GT(a.kept(), 100);
  for (int i = 0; i < a.kept(); ++i) {
    char id[16];
    std::snprintf(id, sizeof id, "c%03d", i);
    EXPECT_EQ(a.candidates[i].id, id);
    if (i > 0) {
      const Candidate &p = a.candidates[i - 1], &c = a.candidates[i];
      EXPECT_TRUE(p.angle_deg < c.angle_deg || (p.angle_deg == c.angle_deg && Lateral(part, p) < Lateral(part, c)));
    }
  }
  // More than 1000 candidates take more digits.
  CandidateOptions many;
  many.offsets = 50;
  const CandidateSet big = GenerateCandidates(part, RoomyGripper(), many);
  ASSERT_GT(big.kept(), 1000);
  EXPECT_EQ(big.candidates.front().id, "c0000");
}

// Too wide: the rectangle 100 × 40 with max_opening 80; W(θ) = 100|cos θ| + 40|sin θ| exceeds 80 at
// 0/15/30/45/60 and 120/135/150/165 (and +180°) on the grid, and at 0/180 for the other two rules.
TEST(GenerateCandidates, TooWideFilterDropsTheAnglesThePartDoesNotFit) {
  const Part part = MakePart("r", RectanglePolygon());
  const Gripper gripper = RoomyGripper(80);
  CandidateOptions options;
  options.dedup_symmetry = false;
  const CandidateSet set = GenerateCandidates(part, gripper, options);
  int wide_angles = 0;
  std::vector<double> all = GridAnglesDeg(15);
  for (const auto& rule : {HullEdgeAnglesDeg(part), DiameterMinAnglesDeg(part)}) all.insert(all.end(), rule.begin(), rule.end());
  for (double a : all) wide_angles += OwnWidth(RectanglePolygon(), Rad(a)) > 80;
  EXPECT_EQ(wide_angles, 22);
  EXPECT_EQ(set.count(FilterReason::kTooWide), 7 * wide_angles);
  for (const Candidate& c : set.candidates) EXPECT_LE(OwnWidth(RectanglePolygon(), Rad(c.angle_deg)), 80);
  // The opening is capped at max_opening where width + clearance exceeds it.
  CandidateOptions capped;
  capped.clearance = 20;
  const CandidateSet c = GenerateCandidates(part, RoomyGripper(110), capped);
  ASSERT_FALSE(ByAngle(c.candidates)[0].empty());
  EXPECT_EQ(ByAngle(c.candidates)[0].front().opening, 110);
  EXPECT_NEAR(ByAngle(c.candidates)[90].front().opening, 60, 1e-9);
}

// Missed: offsets pushed a whole jaw length past the extent leave no part between the jaws.
TEST(GenerateCandidates, MissedFilterDropsOffsetsBeyondTheExtent) {
  const Part part = MakePart("r", RectanglePolygon());
  CandidateOptions options;
  options.offsets = 3;  // s = lo − margin, 0, hi + margin
  options.lateral_margin = 60;
  options.dedup_symmetry = false;
  const CandidateSet set = GenerateCandidates(part, RoomyGripper(), options);
  const int angles = set.generated / 3;
  EXPECT_EQ(set.count(FilterReason::kMissed), 2 * angles);
  for (const Candidate& c : set.candidates) EXPECT_NEAR(Lateral(part, c), 0, 1e-9);
  // Half a jaw past the edge still touches the part; a little more misses it.
  Grasp g{part.centroid + Vec2(0, 20 + 29), 0, 120};
  EXPECT_EQ(ScreenGrasp(part, RoomyGripper(), g), std::nullopt);
  g.center.y() = part.centroid.y() + 20 + 31;
  EXPECT_EQ(ScreenGrasp(part, RoomyGripper(), g), FilterReason::kMissed);
}

TEST(GenerateCandidates, ScreenGraspNamesEachReason) {
  const Part part = MakePart("r", RectanglePolygon());
  EXPECT_EQ(ScreenGrasp(part, RoomyGripper(90), {part.centroid, 0, 90}), FilterReason::kTooWide);
  EXPECT_EQ(ScreenGrasp(part, RoomyGripper(), {part.centroid, 0, 90}), FilterReason::kJawLandsOnPart);
  EXPECT_EQ(ScreenGrasp(part, RoomyGripper(), {part.centroid + Vec2(20, 0), 0, 110}), FilterReason::kJawLandsOnPart);
  EXPECT_EQ(ScreenGrasp(part, RoomyGripper(), {part.centroid, 0, 110}), std::nullopt);
  EXPECT_EQ(ScreenGrasp(part, RoomyGripper(), {part.centroid + Vec2(0, 100), 0, 110}), FilterReason::kMissed);
}

TEST(GenerateCandidates, DefaultScenarioGivesAFewHundred) {
  const Scenario scenario = LoadScenario(std::string(PUSHGRASP_SOURCE_DIR) + "/configs/default.yaml");
  const CandidateSet set = GenerateCandidates(scenario.part, scenario.gripper, scenario.candidates);
  EXPECT_GE(set.kept(), 150);
  EXPECT_LE(set.kept(), 500);
  std::set<CandidateSource> sources;
  for (const Candidate& c : set.candidates) sources.insert(c.source);
  EXPECT_EQ(sources.size(), 3u);  // every rule contributes on the tape dispenser
}

// ---------------------------------------------------------------------------------------------
// CSV.

TEST(CandidateCsv, RoundTripIsExact) {
  std::vector<Candidate> list = GenerateCandidates(MakePart("tape", TapeDispenserPolygon()), RoomyGripper()).candidates;
  list.push_back({"hand-made_1.x", {1.0 / 3, -1e-300}, 359.99999999999994, 0.1 + 0.2, CandidateSource::kUser});
  std::stringstream text;
  WriteCandidatesCsv(text, list);
  EXPECT_THAT(text.str(), StartsWith("id,center_x,center_y,angle_deg,opening,source\nc000,"));
  EXPECT_EQ(ReadCandidatesCsv(text, "mem.csv"), list);
}

TEST(CandidateCsv, AcceptsBlankLinesSpacesAndCrlf) {
  std::stringstream text("id,center_x,center_y,angle_deg,opening,source\r\n\r\n a , 1 , +2, 30, 50 , user\r\nb,0,0,0,1e2,grid\n\n");
  const std::vector<Candidate> list = ReadCandidatesCsv(text, "f.csv");
  ASSERT_EQ(list.size(), 2u);
  EXPECT_EQ(list[0], (Candidate{"a", {1, 2}, 30, 50, CandidateSource::kUser}));
  EXPECT_EQ(list[1].opening, 100);
  EXPECT_EQ(list[1].source, CandidateSource::kGrid);
}

TEST(CandidateCsv, BadFilesAreRejectedWithFileLineAndColumn) {
  const std::string header = "id,center_x,center_y,angle_deg,opening,source\n";
  const std::string good = "c000,1,2,30,50,grid\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"", "f.csv:1: expected the header"},
      {"id,x,y,angle,opening,source\n", "f.csv:1: expected the header 'id,center_x,center_y,angle_deg,opening,source', got 'id,x"},
      {header + good + "c001,1,2,x,50,grid\n", "f.csv:3: column 'angle_deg': must be a finite number, got 'x'"},
      {header + "c000,nan,2,30,50,grid\n", "f.csv:2: column 'center_x': must be a finite number, got 'nan'"},
      {header + "c000,1,inf,30,50,grid\n", "f.csv:2: column 'center_y': must be a finite number, got 'inf'"},
      {header + "c000,1,2,30,0,grid\n", "f.csv:2: column 'opening': must be a finite number > 0, got '0'"},
      {header + "c000,1,2,30,-5,grid\n", "f.csv:2: column 'opening': must be a finite number > 0, got '-5'"},
      {header + "c000,1,2,,50,grid\n", "f.csv:2: column 'angle_deg': must be a finite number, got ''"},
      {header + "c000,1,2,30,50,magic\n", "f.csv:2: column 'source': must be grid, hull_edge, diameter_min or user, got 'magic'"},
      {header + ",1,2,30,50,grid\n", "f.csv:2: column 'id': must be non-empty"},
      {header + "c 0,1,2,30,50,grid\n", "f.csv:2: column 'id': must be non-empty letters"},
      {header + good + "\n" + good, "f.csv:4: column 'id': repeats the id of line 2, got 'c000'"},
      {header + "c000,1,2,30,50\n", "f.csv:2: expected 6 comma-separated columns"},
      {header + "c000,1,2,30,50,grid,extra\n", "f.csv:2: expected 6 comma-separated columns"},
  };
  for (const auto& [text, message] : cases) {
    SCOPED_TRACE(text);
    std::stringstream in(text);
    try {
      ReadCandidatesCsv(in, "f.csv");
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      EXPECT_THAT(e.what(), StartsWith(message));
    }
  }
  EXPECT_THROW(ReadCandidatesCsv(std::string("/nonexistent/c.csv")), InputError);
  // Validated like a grasp: an opening the gripper cannot reach is refused, naming the line and bound.
  std::stringstream wide(header + good + "c001,1,2,30,200.5,grid\n");
  try {
    ReadCandidatesCsv(wide, "f.csv", 200);
    ADD_FAILURE() << "accepted an opening above max_opening";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), StartsWith("f.csv:3: column 'opening': must be <= gripper.max_opening (200), got '200.5'"));
  }
  std::stringstream fits(header + good + "c001,1,2,30,200,grid\n");
  EXPECT_EQ(ReadCandidatesCsv(fits, "f.csv", 200).size(), 2u);
  EXPECT_THROW(WriteCandidatesCsv(std::string("/nonexistent/c.csv"), {}), InputError);
}

// ---------------------------------------------------------------------------------------------
// Config section and CLI.

class CandidatesFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("pushgrasp_candidates_test_" + std::to_string(getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return (dir_ / name).string();
  }
  fs::path dir_;
};

TEST_F(CandidatesFiles, ConfigSectionIsRead) {
  const std::string path = Write("s.yaml",
                                 "part:\n  vertices: [[0,0],[100,0],[100,40],[0,40]]\ngrasp: {}\n"
                                 "candidates:\n  angle_step_deg: 30\n  offsets: 5\n  clearance: 12\n  lateral_margin: 3\n");
  const Scenario s = LoadScenario(path);
  EXPECT_EQ(s.candidates.angle_step_deg, 30);
  EXPECT_EQ(s.candidates.offsets, 5);
  EXPECT_EQ(s.candidates.clearance, 12);
  EXPECT_EQ(s.candidates.lateral_margin, 3);
  EXPECT_EQ(LoadScenario(path, {"candidates.offsets=2"}).candidates.offsets, 2);
  const auto message = [&](const std::vector<std::string>& sets) {
    try {
      LoadScenario(path, sets);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_EQ(message({"candidates.offsets=0"}), "--set candidates.offsets=0: candidates.offsets: must be an integer from 1 to 10000, got 0");
  EXPECT_THAT(message({"candidates.angle_step_deg=400"}),
              StartsWith("--set candidates.angle_step_deg=400: candidates.angle_step_deg: must be a finite number in [0.01, 360]"));
  EXPECT_THAT(message({"candidates.clearance=-1"}), StartsWith("--set candidates.clearance=-1: candidates.clearance: must be"));
  EXPECT_THAT(message({"candidates.ofsets=3"}), HasSubstr("did you mean 'offsets'?"));
  const std::string bad = Write("b.yaml", "part:\n  vertices: [[0,0],[100,0],[100,40],[0,40]]\ngrasp: {}\n"
                                          "candidates:\n  angle_step_deg: 0\n");
  EXPECT_EQ(message({}), "accepted");
  try {
    LoadScenario(bad);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), StartsWith(bad + ":5: candidates.angle_step_deg: must be a finite number in [0.01, 360], got 0"));
  }
}

const std::string kDefault = std::string(PUSHGRASP_SOURCE_DIR) + "/configs/default.yaml";

TEST(CandidatesCli, BadSettingsExitTwoNamingTheFlag) {
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"--angle-step-deg", "0"}, "--angle-step-deg 0: must be a finite number in [0.01, 360]"},
      {{"--angle-step-deg", "-15"}, "--angle-step-deg -15: must be"},
      {{"--angle-step-deg", "nan"}, "--angle-step-deg nan: must be a finite number"},
      {{"--angle-step-deg", "inf"}, "--angle-step-deg inf: must be a finite number"},
      {{"--angle-step-deg", "abc"}, "--angle-step-deg abc: must be a finite number"},
      {{"--offsets", "0"}, "--offsets 0: must be an integer from 1 to 10000"},
      {{"--offsets", "-3"}, "--offsets -3: must be an integer"},
      {{"--offsets", "2.5"}, "--offsets 2.5: must be an integer"},
      {{"--clearance", "-1"}, "--clearance -1: must be a finite number >= 0"},
      {{"--clearance", "nan"}, "--clearance nan: must be a finite number"},
      {{"--set", "candidates.offsets=0"}, "--set candidates.offsets=0: candidates.offsets: must be an integer from 1 to 10000"},
  };
  for (const auto& [flags, message] : cases) {
    std::vector<std::string> args = {"candidates", kDefault};
    args.insert(args.end(), flags.begin(), flags.end());
    SCOPED_TRACE(flags[0] + " " + flags[1]);
    const CliRun run = Pushgrasp(args);
    EXPECT_EQ(run.exit_code, 2) << run.err;
    EXPECT_THAT(run.err, StartsWith("pushgrasp: error: " + message));
    EXPECT_EQ(run.out, "");
  }
}

TEST(CandidatesCli, JsonHasTheKeysAndTheCounts) {
  const CliRun run = Pushgrasp({"candidates", kDefault, "--json"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(run.err, "");
  const nlohmann::json j = nlohmann::json::parse(run.out);
  for (const char* key : {"candidates", "filtered", "generated", "kept", "settings", "symmetries"})
    EXPECT_TRUE(j.contains(key)) << key;
  for (const char* reason : {"too_wide", "jaw_lands_on_part", "missed", "duplicate"})
    EXPECT_TRUE(j["filtered"][reason].is_number_integer()) << reason;
  int filtered = 0;
  for (const auto& [reason, n] : j["filtered"].items()) filtered += n.get<int>();
  EXPECT_EQ(j["generated"].get<int>(), j["kept"].get<int>() + filtered);
  ASSERT_EQ(j["candidates"].size(), j["kept"].get<size_t>());
  EXPECT_GE(j["kept"].get<int>(), 150);  // a few hundred for the tape dispenser
  EXPECT_LE(j["kept"].get<int>(), 500);
  for (const auto& c : j["candidates"]) {
    EXPECT_TRUE(c["id"].is_string());
    ASSERT_EQ(c["center"].size(), 2u);
    EXPECT_TRUE(c["center"][0].is_number() && c["center"][1].is_number());
    EXPECT_TRUE(c["angle_deg"].is_number());
    EXPECT_TRUE(c["opening"].is_number());
    EXPECT_TRUE(c["source"] == "grid" || c["source"] == "hull_edge" || c["source"] == "diameter_min") << c;
  }
  EXPECT_EQ(j["candidates"][0]["id"], "c000");
  // The same command again: the same ids and values.
  EXPECT_EQ(Pushgrasp({"candidates", kDefault, "--json"}).out, run.out);
}

TEST_F(CandidatesFiles, CliFlagsOverrideAndOutWritesTheCsv) {
  const std::string csv = (dir_ / "c.csv").string();
  const CliRun run = Pushgrasp({"candidates", kDefault, "--json", "--angle-step-deg", "30", "--offsets", "3",
                                "--clearance", "5", "--out", csv});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json j = nlohmann::json::parse(run.out);
  EXPECT_EQ(j["settings"]["angle_step_deg"], 30.0);
  EXPECT_EQ(j["settings"]["offsets"], 3);
  EXPECT_EQ(j["settings"]["clearance"], 5.0);
  const std::vector<Candidate> list = ReadCandidatesCsv(csv);
  ASSERT_EQ(list.size(), j["candidates"].size());
  for (size_t i = 0; i < list.size(); ++i) {
    EXPECT_EQ(list[i].id, j["candidates"][i]["id"]);
    EXPECT_EQ(list[i].angle_deg, j["candidates"][i]["angle_deg"].get<double>());
    EXPECT_EQ(list[i].opening, j["candidates"][i]["opening"].get<double>());
  }
  const CliRun table = Pushgrasp({"candidates", kDefault, "--offsets", "3"});
  ASSERT_EQ(table.exit_code, 0) << table.err;
  EXPECT_THAT(table.out, HasSubstr("c000"));
  EXPECT_THAT(table.out, HasSubstr("generated"));
  EXPECT_THAT(table.out, HasSubstr("duplicate"));
  EXPECT_EQ(Pushgrasp({"candidates", kDefault, "--out", "/nonexistent/dir/c.csv"}).exit_code, 2);
}

}  // namespace
}  // namespace pushgrasp
