// Convex decomposition: pieces Box2D accepts that tile the polygon exactly.
#include "pushgrasp/evaluator/decomposition.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <string>

#include "pushgrasp/evaluator/part.h"
#include "test_parts.h"

namespace pushgrasp {
namespace {

using namespace pushgrasp::testing;

// True if q is inside the convex counter-clockwise piece by more than `margin`.
bool StrictlyInsideConvex(const Polygon& piece, const Vec2& q, double margin) {
  for (size_t i = 0; i < piece.size(); ++i) {
    const Vec2 a = piece[i], b = piece[(i + 1) % piece.size()];
    if (Cross(b - a, q - a) / (b - a).norm() <= margin) return false;
  }
  return true;
}

// Checks that `pieces` are valid Box2D pieces that tile `polygon`: area preserved to 1e-9, each
// convex, counter-clockwise, 3..max_vertices vertices, and sampled points away from every boundary
// lie in exactly one piece if inside the polygon and in none if outside.
void ExpectTiling(const Polygon& polygon, const std::vector<Polygon>& pieces, int max_vertices,
                  std::mt19937_64& rng) {
  const double area = OwnSignedArea(polygon);
  ASSERT_GT(area, 0);
  ASSERT_FALSE(pieces.empty());
  double sum = 0;
  for (size_t k = 0; k < pieces.size(); ++k) {
    const Polygon& piece = pieces[k];
    EXPECT_TRUE(IsConvex(piece)) << "piece " << k;
    EXPECT_GT(OwnSignedArea(piece), 0) << "piece " << k << " is not counter-clockwise";
    EXPECT_GE(piece.size(), 3u) << "piece " << k;
    EXPECT_LE(static_cast<int>(piece.size()), max_vertices) << "piece " << k;
    // Own convexity check too: every turn is a left turn.
    for (size_t i = 0; i < piece.size(); ++i) {
      const Vec2 a = piece[i], b = piece[(i + 1) % piece.size()], c = piece[(i + 2) % piece.size()];
      EXPECT_GE(Cross(b - a, c - b), 0) << "piece " << k << " reflex at vertex " << (i + 1);
    }
    sum += OwnSignedArea(piece);
  }
  EXPECT_NEAR(sum, area, 1e-9 * area);

  double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
  for (const Vec2& v : polygon) {
    xmin = std::min(xmin, v.x()); xmax = std::max(xmax, v.x());
    ymin = std::min(ymin, v.y()); ymax = std::max(ymax, v.y());
  }
  const double margin = 1e-7 * OwnDiameter(polygon);
  std::uniform_real_distribution<double> ux(xmin, xmax), uy(ymin, ymax);
  int bad = 0, checked = 0;
  for (int s = 0; s < 2000; ++s) {
    const Vec2 q(ux(rng), uy(rng));
    if (BoundaryDistance(polygon, q) < 10 * margin) continue;
    bool near_piece_edge = false;
    int containing = 0;
    for (const Polygon& piece : pieces) {
      if (BoundaryDistance(piece, q) < 10 * margin) near_piece_edge = true;
      if (StrictlyInsideConvex(piece, q, margin)) ++containing;
    }
    if (near_piece_edge) continue;
    ++checked;
    const int expected = OwnInside(polygon, q) ? 1 : 0;
    if (containing != expected && ++bad <= 5) {
      ADD_FAILURE() << "point (" << q.x() << ", " << q.y() << ") is in " << containing
                    << " pieces, expected " << expected;
    }
  }
  EXPECT_EQ(bad, 0);
  EXPECT_GT(checked, 1000);
}

TEST(ConvexDecomposition, TestPartsAreTiledByValidPieces) {
  std::mt19937_64 rng(1);
  for (const auto& [name, p] : AllTestPolygons()) {
    SCOPED_TRACE(name);
    ExpectTiling(p, ConvexDecomposition(p), 8, rng);
    ExpectTiling(p, ConvexDecomposition(p, 4), 4, rng);
    ExpectTiling(p, MakePart(name, p).pieces, 8, rng);
  }
}

TEST(ConvexDecomposition, ConvexPolygonIsOnePiece) {
  for (const Polygon& p : {SquarePolygon(), TrianglePolygon(), PentagonPolygon()}) {
    const auto pieces = ConvexDecomposition(p);
    ASSERT_EQ(pieces.size(), 1u);
    EXPECT_NEAR(OwnSignedArea(pieces[0]), OwnSignedArea(p), 1e-12 * OwnSignedArea(p));
  }
}

TEST(ConvexDecomposition, ManyVertexConvexPolygonIsSplitToEight) {
  Polygon p;
  for (int i = 0; i < 40; ++i) p.push_back(Vec2(2, 1) + 30 * Direction(2 * kPi * i / 40));
  std::mt19937_64 rng(2);
  const auto pieces = ConvexDecomposition(p);
  EXPECT_GE(pieces.size(), 6u);  // 40 vertices, at most 8 per piece (each split adds 2)
  ExpectTiling(p, pieces, 8, rng);
}

// Above kOptimalPartitionLimit vertices: the approximate partition and the strip split. The strips of
// a convex outline share no fan corner: every vertex lies in at most two pieces.
TEST(ConvexDecomposition, LargeConvexOutlineIsCutIntoStripsWithoutASharedCorner) {
  Polygon p;
  for (int i = 0; i < 200; ++i) p.push_back(40 * Direction(2 * kPi * i / 200));
  std::mt19937_64 rng(3);
  const auto pieces = ConvexDecomposition(p);
  ExpectTiling(p, pieces, 8, rng);
  for (const Vec2& v : p) {
    int holding = 0;
    for (const Polygon& piece : pieces) holding += std::count(piece.begin(), piece.end(), v) > 0;
    EXPECT_LE(holding, 2) << "vertex (" << v.x() << ", " << v.y() << ")";
  }
}

TEST(ConvexDecomposition, ThousandVertexWavyOutlineIsTiled) {
  Polygon p;  // the scaling benchmark's part: 125 waves on a 60-wide disc, reflex between the crests
  for (int i = 0; i < 1000; ++i) {
    const double phi = 2 * kPi * i / 1000 + 0.25 * kPi;
    p.push_back(Direction(phi) * 30 * (1 + 0.15 * std::cos(125 * phi)));
  }
  ASSERT_GT(p.size(), kOptimalPartitionLimit);
  std::mt19937_64 rng(4);
  const auto pieces = ConvexDecomposition(p);
  ExpectTiling(p, pieces, 8, rng);
  // Fewer than one piece per two vertices: a partition, not a triangulation.
  EXPECT_LT(pieces.size(), p.size() / 2);
}

// From kGreenePartitionFrom vertices: Greene's approximate partition (Hertel–Mehlhorn's took 4.3 s on
// a 50,000-vertex wavy circle), tiled as exactly, and still a partition rather than a triangulation.
TEST(ConvexDecomposition, FiftyThousandVertexWavyOutlineIsTiledByGreenesPartition) {
  Polygon p;  // 50 waves on a disc of radius 40, rounded to 1e-6 as a drawing's coordinates are
  const int n = 50000;
  for (int i = 0; i < n; ++i) {
    const double phi = 2 * kPi * i / n;
    const Vec2 q = Direction(phi) * (40 + 2 * std::sin(50 * phi));
    p.emplace_back(std::round(q.x() * 1e6) / 1e6, std::round(q.y() * 1e6) / 1e6);
  }
  ASSERT_GE(p.size(), kGreenePartitionFrom);
  std::mt19937_64 rng(5);
  const auto pieces = ConvexDecomposition(p);
  ExpectTiling(p, pieces, 8, rng);
  EXPECT_LT(pieces.size(), p.size() * 6 / 10);
}

// Found by fuzzing: four vertices on the line y = 0, where the optimal partition drew the diagonal
// (-128, 0)-(1, 0) through the vertex (-127, 0) and returned a reflex piece.
TEST(ConvexDecomposition, DiagonalThroughACollinearVertexIsNotTaken) {
  const Polygon p{{0, 90}, {-128, 0}, {96, -128}, {-127, 0}, {96, -103}, {110, -67}, {87, 0}, {1, 0}};
  std::mt19937_64 rng(7);
  ExpectTiling(p, ConvexDecomposition(p), 8, rng);
}

TEST(ConvexDecomposition, RandomStarShapedPolygons) {
  std::mt19937_64 rng(20240601);
  std::uniform_int_distribution<int> count(5, 40);
  int tested = 0;
  for (int i = 0; i < 60; ++i) {
    const int n = count(rng);
    const double scale = (i % 3 == 0) ? 0.5 : (i % 3 == 1 ? 100 : 4000);  // unit independence
    const Polygon p = RandomStarPolygon(rng, n, scale);
    SCOPED_TRACE("star " + std::to_string(i) + " with " + std::to_string(n) + " vertices");
    ExpectTiling(p, ConvexDecomposition(p), 8, rng);
    ++tested;
  }
  EXPECT_EQ(tested, 60);
}

}  // namespace
}  // namespace pushgrasp
