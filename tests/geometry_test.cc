// Plane geometry of parts and the validation of outlines by MakePart.
#include "pushgrasp/evaluator/geometry.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <regex>
#include <string>

#include "pushgrasp/evaluator/error.h"
#include "pushgrasp/evaluator/part.h"
#include "test_parts.h"

namespace pushgrasp {
namespace {

using namespace pushgrasp::testing;

TEST(Geometry, AreaAndCentroidOfKnownShapes) {
  EXPECT_NEAR(SignedArea(RectanglePolygon()), 4000, 1e-9);
  EXPECT_NEAR(Centroid(RectanglePolygon()).x(), 50, 1e-9);
  EXPECT_NEAR(Centroid(RectanglePolygon()).y(), 20, 1e-9);

  EXPECT_NEAR(SignedArea(TrianglePolygon()), 0.5 * 90 * 60, 1e-9);
  EXPECT_NEAR(Centroid(TrianglePolygon()).x(), (0 + 90 + 25) / 3.0, 1e-9);
  EXPECT_NEAR(Centroid(TrianglePolygon()).y(), (0 + 0 + 60) / 3.0, 1e-9);

  // L-shape = 80x25 bar + 25x45 post on top of its left end.
  const double a1 = 80 * 25, a2 = 25 * 45;
  EXPECT_NEAR(SignedArea(LShapePolygon()), a1 + a2, 1e-9);
  const Vec2 c = (a1 * Vec2(40, 12.5) + a2 * Vec2(12.5, 25 + 22.5)) / (a1 + a2);
  EXPECT_NEAR(Centroid(LShapePolygon()).x(), c.x(), 1e-9);
  EXPECT_NEAR(Centroid(LShapePolygon()).y(), c.y(), 1e-9);

  // Clockwise order flips the sign of the area but not the centroid.
  Polygon cw = LShapePolygon();
  std::reverse(cw.begin(), cw.end());
  EXPECT_NEAR(SignedArea(cw), -(a1 + a2), 1e-9);
  EXPECT_NEAR(Centroid(cw).x(), c.x(), 1e-9);
  EXPECT_NEAR(Centroid(cw).y(), c.y(), 1e-9);

  // Far from the origin (conditioning): a unit square at 1e6.
  const Polygon far = {{1e6, 1e6}, {1e6 + 1, 1e6}, {1e6 + 1, 1e6 + 1}, {1e6, 1e6 + 1}};
  EXPECT_NEAR(SignedArea(far), 1, 1e-6);
  EXPECT_NEAR(Centroid(far).x(), 1e6 + 0.5, 1e-6);
  EXPECT_NEAR(Centroid(far).y(), 1e6 + 0.5, 1e-6);

  for (const auto& [name, p] : AllTestPolygons()) {
    SCOPED_TRACE(name);
    EXPECT_NEAR(SignedArea(p), OwnSignedArea(p), 1e-9 * std::abs(OwnSignedArea(p)));
    EXPECT_NEAR((Centroid(p) - OwnCentroid(p)).norm(), 0, 1e-9 * OwnDiameter(p));
  }
}

TEST(Geometry, MeanRadiusOfSquareIsClosedForm) {
  for (double a : {1.0, 50.0, 0.003}) {
    const Polygon sq = {{0, 0}, {a, 0}, {a, a}, {0, a}};
    const double expected = a * (std::sqrt(2.0) + std::log(1 + std::sqrt(2.0))) / 6;
    EXPECT_NEAR(MeanRadius(sq, Vec2(a / 2, a / 2)), expected, 1e-12 * a) << "side " << a;
  }
}

TEST(Geometry, MeanRadiusOfManyGonApproachesDisk) {
  const double R = 7.5;
  Polygon p;
  for (int i = 0; i < 512; ++i) p.push_back(Vec2(3, -2) + R * Direction(2 * kPi * i / 512));
  EXPECT_NEAR(MeanRadius(p, Vec2(3, -2)), 2 * R / 3, 1e-4 * R);
}

TEST(Geometry, MeanRadiusMatchesBruteForceIntegral) {
  for (const auto& [name, p] : AllTestPolygons()) {
    SCOPED_TRACE(name);
    const Vec2 c = OwnCentroid(p);
    const double numeric = NumericMeanRadius(p, c);
    EXPECT_NEAR(MeanRadius(p, c), numeric, 2e-4 * numeric);
    // About a point outside the part too (the closed form must not assume c inside).
    const Vec2 outside = c + Vec2(2 * OwnDiameter(p), 0.3 * OwnDiameter(p));
    const double numeric_out = NumericMeanRadius(p, outside);
    EXPECT_NEAR(MeanRadius(p, outside), numeric_out, 2e-4 * numeric_out);
  }
}

TEST(Geometry, ConvexHullOfLShapeDropsTheReflexVertex) {
  const Polygon hull = ConvexHull(LShapePolygon());
  ASSERT_EQ(hull.size(), 5u);
  EXPECT_TRUE(IsConvex(hull));
  EXPECT_GT(SignedArea(hull), 0);
  for (const Vec2& v : hull) EXPECT_FALSE((v - Vec2(25, 25)).norm() < 1e-12);
}

TEST(Geometry, ConvexHullDropsInteriorAndCollinearPoints) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.01, 9.99);
  Polygon pts = {{0, 0}, {10, 0}, {10, 10}, {0, 10}, {5, 0}, {10, 5}, {5, 10}, {0, 5}, {2.5, 0}};
  for (int i = 0; i < 200; ++i) pts.push_back(Vec2(u(rng), u(rng)));
  std::shuffle(pts.begin(), pts.end(), rng);
  const Polygon hull = ConvexHull(pts);
  ASSERT_EQ(hull.size(), 4u);
  EXPECT_NEAR(SignedArea(hull), 100, 1e-9);
  for (const Vec2& corner : Polygon{{0, 0}, {10, 0}, {10, 10}, {0, 10}}) {
    EXPECT_TRUE(std::any_of(hull.begin(), hull.end(), [&](const Vec2& v) { return v == corner; }));
  }
}

TEST(Geometry, ConvexHullMatchesMonotoneChain) {
  std::mt19937_64 rng(11);
  std::vector<Polygon> inputs;
  for (const auto& np : AllTestPolygons()) inputs.push_back(np.vertices);
  for (int i = 0; i < 20; ++i) inputs.push_back(RandomStarPolygon(rng, 5 + i * 3));
  for (const Polygon& p : inputs) {
    const Polygon hull = ConvexHull(p), own = OwnHull(p);
    ASSERT_EQ(hull.size(), own.size());
    EXPECT_TRUE(IsConvex(hull));
    EXPECT_NEAR(SignedArea(hull), OwnSignedArea(own), 1e-9 * OwnSignedArea(own));
    for (const Vec2& v : own) {
      EXPECT_TRUE(std::any_of(hull.begin(), hull.end(), [&](const Vec2& h) { return h == v; }));
    }
  }
}

TEST(Geometry, IsConvex) {
  EXPECT_TRUE(IsConvex(SquarePolygon()));
  EXPECT_TRUE(IsConvex(PentagonPolygon()));
  EXPECT_TRUE(IsConvex(TrianglePolygon()));
  EXPECT_FALSE(IsConvex(LShapePolygon()));
  EXPECT_FALSE(IsConvex(TapeDispenserPolygon()));
  EXPECT_FALSE(IsConvex(GearPolygon()));
  Polygon cw = SquarePolygon();
  std::reverse(cw.begin(), cw.end());
  EXPECT_FALSE(IsConvex(cw)) << "clockwise is not counter-clockwise convex";
}

TEST(Geometry, SupportWidthDiameterRadiusMatchOwn) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> angle(-kPi, kPi);
  for (const auto& [name, p] : AllTestPolygons()) {
    SCOPED_TRACE(name);
    const double d = OwnDiameter(p);
    EXPECT_NEAR(Diameter(p), d, 1e-12 * d);
    const Vec2 c = OwnCentroid(p);
    for (int i = 0; i < 50; ++i) {
      const double psi = angle(rng);
      const Vec2 u = Direction(psi);
      EXPECT_NEAR(Support(p, u), OwnSupport(p, u), 1e-12 * d);
      EXPECT_NEAR(Width(p, u), OwnWidth(p, psi), 1e-12 * d);
      EXPECT_NEAR(RadiusFunction(p, c, psi), OwnRadius(p, c, psi), 1e-9 * d);
    }
  }
  // Known values: the rectangle's widths and radii.
  EXPECT_NEAR(Width(RectanglePolygon(), Vec2(1, 0)), 100, 1e-12);
  EXPECT_NEAR(Width(RectanglePolygon(), Vec2(0, 1)), 40, 1e-12);
  EXPECT_NEAR(RadiusFunction(RectanglePolygon(), Vec2(50, 20), kPi), 50, 1e-12);
  EXPECT_NEAR(RadiusFunction(RectanglePolygon(), Vec2(50, 20), -kPi / 2), 20, 1e-12);
  EXPECT_NEAR(Diameter(RectanglePolygon()), std::hypot(100, 40), 1e-12);
}

TEST(Geometry, Transformed) {
  const Polygon p = TrianglePolygon();
  const Polygon t = Transformed(p, 0.7, Vec2(3, -4));
  ASSERT_EQ(t.size(), p.size());
  for (size_t i = 0; i < p.size(); ++i) {
    const Vec2 expected(std::cos(0.7) * p[i].x() - std::sin(0.7) * p[i].y() + 3,
                        std::sin(0.7) * p[i].x() + std::cos(0.7) * p[i].y() - 4);
    EXPECT_NEAR((t[i] - expected).norm(), 0, 1e-12);
  }
}

TEST(Geometry, ClipToSlab) {
  const Polygon sq = {{0, 0}, {2, 0}, {2, 2}, {0, 2}};
  EXPECT_NEAR(SignedArea(ClipToSlab(sq, Vec2(1, 0), 0.5, 1.5)), 2, 1e-12);
  EXPECT_NEAR(SignedArea(ClipToSlab(sq, Vec2(0, 1), -5, 0.5)), 1, 1e-12);
  // Along the diagonal: the slab |p·u − √2| <= √2/2 cuts off two corner triangles of area 1/2 each.
  const Vec2 u = Vec2(1, 1).normalized();
  EXPECT_NEAR(SignedArea(ClipToSlab(sq, u, std::sqrt(2.0) / 2, 3 * std::sqrt(2.0) / 2)), 3, 1e-12);
  EXPECT_TRUE(ClipToSlab(sq, Vec2(1, 0), 3, 4).size() < 3);
}

TEST(Geometry, ShrinkConvex) {
  const Polygon sq = {{0, 0}, {2, 0}, {2, 2}, {0, 2}};
  const Polygon s = ShrinkConvex(sq, 0.1);
  EXPECT_NEAR(SignedArea(s), 1.8 * 1.8, 1e-12);
  EXPECT_TRUE(IsConvex(s));
  // An equilateral triangle of inradius r shrunk by d is similar with ratio (r − d)/r.
  const Polygon tri = {{0, 0}, {1, 0}, {0.5, std::sqrt(3.0) / 2}};
  const double r = std::sqrt(3.0) / 6;
  EXPECT_NEAR(SignedArea(ShrinkConvex(tri, 0.05)),
              SignedArea(tri) * std::pow((r - 0.05) / r, 2), 1e-12);
  EXPECT_TRUE(ShrinkConvex(tri, 0.3).empty());
  EXPECT_TRUE(ShrinkConvex(sq, 1.5).empty());
}

TEST(Geometry, ConvexOverlap) {
  const Polygon a = {{0, 0}, {2, 0}, {2, 2}, {0, 2}};
  EXPECT_TRUE(ConvexOverlap(a, Transformed(a, 0, Vec2(1.5, 0)), 0.1));   // 0.5 deep
  EXPECT_FALSE(ConvexOverlap(a, Transformed(a, 0, Vec2(1.95, 0)), 0.1));  // 0.05 deep
  EXPECT_FALSE(ConvexOverlap(a, Transformed(a, 0, Vec2(2.5, 0.5)), 0));   // apart
  EXPECT_TRUE(ConvexOverlap(a, Transformed(a, kPi / 4, Vec2(1, 1)), 0.1));
}

TEST(Geometry, FindSelfIntersectionOfBowTie) {
  const Polygon bow = {{0, 0}, {1, 1}, {1, 0}, {0, 1}};
  const auto hit = FindSelfIntersection(bow);
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(std::min(hit->first, hit->second), 0);
  EXPECT_EQ(std::max(hit->first, hit->second), 2);
}

// Edges 1 (v1–v2) and 4 (v4–v5) cross at (5, 5); nothing else touches. The two loops differ in
// area, so the signed area is not zero (a zero-area check cannot pre-empt the crossing check).
Polygon CrossedHexagon() { return {{5, -5}, {0, 0}, {10, 10}, {5, 25}, {0, 10}, {10, 0}}; }

TEST(Geometry, FindSelfIntersectionNamesTheCrossingEdges) {
  const auto hit = FindSelfIntersection(CrossedHexagon());
  ASSERT_TRUE(hit.has_value());
  EXPECT_EQ(std::min(hit->first, hit->second), 1);
  EXPECT_EQ(std::max(hit->first, hit->second), 4);
  // A vertex touching a non-adjacent edge counts: v5 = (10, 5) lies on edge 1.
  const Polygon touching = {{0, 0}, {10, 0}, {10, 10}, {0, 10}, {0, 8}, {10, 5}, {0, 2}};
  const auto touch = FindSelfIntersection(touching);
  ASSERT_TRUE(touch.has_value());
  EXPECT_TRUE(touch->first == 1 || touch->second == 1)
      << "got edges " << touch->first << ", " << touch->second;
  for (const auto& [name, p] : AllTestPolygons()) {
    EXPECT_FALSE(FindSelfIntersection(p).has_value()) << name;
  }
}

// MakePart must throw InputError; returns its message.
std::string MakePartError(const Polygon& p) {
  try {
    MakePart("bad", p);
  } catch (const InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "threw a non-InputError: " << e.what();
    return e.what();
  }
  ADD_FAILURE() << "MakePart accepted an invalid outline";
  return {};
}

TEST(MakePart, RejectsBadOutlines) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  struct Bad {
    const char* what;
    Polygon p;
  };
  const std::vector<Bad> bad = {
      {"empty", {}},
      {"two vertices", {{0, 0}, {1, 0}}},
      {"repeated consecutive vertex", {{0, 0}, {1, 0}, {1, 0}, {0, 1}}},
      {"first vertex repeated at the end", {{0, 0}, {1, 0}, {0, 1}, {0, 0}}},
      {"repeated non-consecutive vertex", {{0, 0}, {4, 0}, {2, 2}, {4, 4}, {0, 4}, {2, 2}}},
      {"collinear only", {{0, 0}, {1, 1}, {2, 2}}},
      {"collinear only, four", {{0, 0}, {1, 0}, {3, 0}, {2, 0}}},
      {"zero area bow-tie", {{0, 0}, {1, 1}, {1, 0}, {0, 1}}},
      {"NaN", {{0, 0}, {1, nan}, {0, 1}}},
      {"infinity", {{0, 0}, {inf, 0}, {0, 1}}},
      {"negative infinity", {{0, 0}, {1, 0}, {0, -inf}}},
      {"self-crossing", CrossedHexagon()},
  };
  for (const Bad& b : bad) {
    SCOPED_TRACE(b.what);
    const std::string message = MakePartError(b.p);
    EXPECT_FALSE(message.empty());
  }
}

// "edge i–j": the message names an edge by its two vertex indices (0-based, in the order given).
bool NamesEdge(const std::string& message, int i, int j) {
  const std::regex re("(^|\\D)" + std::to_string(i) + "\\D{1,20}" + std::to_string(j) + "(\\D|$)");
  return std::regex_search(message, re);
}

TEST(MakePart, SelfCrossingMessageNamesBothEdges) {
  const std::string message = MakePartError(CrossedHexagon());
  EXPECT_TRUE(NamesEdge(message, 1, 2)) << message;
  EXPECT_TRUE(NamesEdge(message, 4, 5)) << message;
  // Indices refer to the order the user gave, also when the outline is reversed before use:
  // reversed, the crossing edges are 0 (v0–v1) and 3 (v3–v4).
  Polygon reversed = CrossedHexagon();
  std::reverse(reversed.begin(), reversed.end());
  const std::string message_r = MakePartError(reversed);
  EXPECT_TRUE(NamesEdge(message_r, 0, 1)) << message_r;
  EXPECT_TRUE(NamesEdge(message_r, 3, 4)) << message_r;
}

TEST(MakePart, AcceptsClockwiseAndNormalisesToCounterClockwise) {
  Polygon cw = LShapePolygon();
  std::reverse(cw.begin(), cw.end());
  const Part part = MakePart("l_cw", cw);
  EXPECT_EQ(part.name, "l_cw");
  ASSERT_EQ(part.outline.size(), cw.size());
  EXPECT_GT(SignedArea(part.outline), 0);
  for (const Vec2& v : cw) {
    EXPECT_TRUE(std::any_of(part.outline.begin(), part.outline.end(),
                            [&](const Vec2& o) { return o == v; }));
  }
  EXPECT_NEAR(part.area, 80 * 25 + 25 * 45, 1e-9);
  const Part ccw = MakePart("l", LShapePolygon());
  EXPECT_NEAR((part.centroid - ccw.centroid).norm(), 0, 1e-12);
}

TEST(MakePart, FillsEveryField) {
  for (const auto& [name, p] : AllTestPolygons()) {
    SCOPED_TRACE(name);
    const Part part = MakePart(name, p);
    const double area = OwnSignedArea(p), d = OwnDiameter(p);
    EXPECT_NEAR(part.area, area, 1e-9 * area);
    EXPECT_NEAR((part.centroid - OwnCentroid(p)).norm(), 0, 1e-9 * d);
    EXPECT_NEAR(part.diameter, d, 1e-12 * d);
    EXPECT_NEAR(part.mean_radius, NumericMeanRadius(p, OwnCentroid(p)), 2e-4 * part.mean_radius);
    EXPECT_EQ(part.hull.size(), OwnHull(p).size());
    EXPECT_TRUE(IsConvex(part.hull));
    EXPECT_NEAR(SignedArea(part.hull), OwnSignedArea(OwnHull(p)), 1e-9 * area);
    ASSERT_FALSE(part.pieces.empty());
    double sum = 0;
    for (const Polygon& piece : part.pieces) {
      EXPECT_TRUE(IsConvex(piece));
      EXPECT_GE(piece.size(), 3u);
      EXPECT_LE(piece.size(), 8u);
      sum += SignedArea(piece);
    }
    EXPECT_NEAR(sum, area, 1e-9 * area);
  }
}

}  // namespace
}  // namespace pushgrasp
