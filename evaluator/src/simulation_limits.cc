// Box2D's limits on the shapes the simulator builds, in the simulation's scale. Box2D (Debian builds
// it with assertions on) aborts on a degenerate polygon or box: these checks run first.
#include "pushgrasp/evaluator/simulation_limits.h"

#include <box2d/box2d.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "pushgrasp/evaluator/error.h"

namespace pushgrasp {
namespace {

constexpr double kSimDiameter = 8.0;  // as in simulator.cc
// A piece's hull must be at least this large [sim units, units²]: above where float rounding could
// make Box2D's hull collinear or its area (taken about its first vertex) fall below b2_epsilon (1.2e-7).
constexpr double kMinPieceEdge = 1e-3;
constexpr double kMinPieceArea = 1e-6;

b2Vec2 ToB2(const Vec2& v) { return {static_cast<float>(v.x()), static_cast<float>(v.y())}; }

// `polygon`'s vertices without near-duplicates (within a slop of the last kept one, as the floats
// Box2D gets); empty if fewer than 3 are left.
Polygon DistinctVertices(const Polygon& polygon) {
  auto as_float = [](const Vec2& v) { return Vec2(static_cast<float>(v.x()), static_cast<float>(v.y())); };
  Polygon kept;
  for (const Vec2& p : polygon)
    if (kept.empty() || (as_float(kept.back()) - p).norm() > b2_linearSlop) kept.push_back(p);
  if (kept.size() > 3 && (as_float(kept.front()) - as_float(kept.back())).norm() <= b2_linearSlop) kept.pop_back();
  if (kept.size() < 3) return {};
  return kept;
}

std::vector<b2Vec2> ToB2(const Polygon& polygon) {
  std::vector<b2Vec2> out;
  for (const Vec2& p : polygon) out.push_back(ToB2(p));
  return out;
}

// True if Box2D's Set accepts the vertices: at least 3 left after welding at half a slop, and a hull
// with no short edge and a clear area. Empty stands for the simulator's slop triangle: always valid.
bool Box2dAccepts(const std::vector<b2Vec2>& vertices) {
  if (vertices.empty()) return true;
  if (vertices.size() > static_cast<size_t>(b2_maxPolygonVertices)) return false;
  Polygon welded;
  const double weld = 0.5 * b2_linearSlop;
  for (const b2Vec2& v : vertices) {
    const Vec2 p(v.x, v.y);
    if (std::none_of(welded.begin(), welded.end(), [&](const Vec2& q) { return (p - q).norm() < weld; })) welded.push_back(p);
  }
  if (welded.size() < 3) return false;
  const Polygon hull = ConvexHull(welded);
  if (hull.size() < 3 || SignedArea(hull) < kMinPieceArea) return false;
  for (size_t i = 0; i < hull.size(); ++i)
    if ((hull[(i + 1) % hull.size()] - hull[i]).norm() < kMinPieceEdge) return false;
  return true;
}

// The vertices the simulator hands b2PolygonShape::Set for `local`; empty: its slop triangle.
std::vector<b2Vec2> SimulatorVertices(const Polygon& local) {
  bool grown = false;
  return ToB2(SimulatorShape(local, &grown));
}

std::string Number(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

}  // namespace

Polygon SimulatorShape(const Polygon& local, bool* grown) {
  Polygon core = DistinctVertices(ShrinkConvex(local, b2_polygonRadius));
  *grown = core.empty() || !Box2dAccepts(ToB2(core));
  return *grown ? DistinctVertices(local) : core;
}

void ValidateForSimulation(const Part& part, const Gripper& gripper) {
  const double d = part.diameter;
  auto check = [&](const char* key, double value, double min_diameters, double max_diameters) {
    if (value >= min_diameters * d && value <= max_diameters * d) return;
    throw InputError(key, std::string(key) + ": " + Number(value) + " is outside what the simulation can resolve for a part of diameter " +
                     Number(d) + ": it must be from " + Number(min_diameters * d) + " to " +
                     Number(max_diameters * d) + " (" + Number(min_diameters) + " to " + Number(max_diameters) +
                     " part diameters)");
  };
  check("gripper.jaw_length", gripper.jaw_length, kMinJawSizeInDiameters, kMaxGripperSizeInDiameters);
  check("gripper.jaw_thickness", gripper.jaw_thickness, kMinJawSizeInDiameters, kMaxJawThicknessInDiameters);
  check("gripper.max_opening", gripper.max_opening, 0, kMaxGripperSizeInDiameters);

  // The least width of a convex outline is across one of its edges.
  double thinnest = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < part.hull.size(); ++i) {
    const Vec2 edge = part.hull[(i + 1) % part.hull.size()] - part.hull[i];
    if (edge.norm() > 0) thinnest = std::min(thinnest, Width(part.hull, Vec2(-edge.y(), edge.x()).normalized()));
  }
  if (thinnest < kMinPartWidthInDiameters * d) {
    throw InputError("part.vertices", "part.vertices: the part is only " + Number(thinnest) + " wide at its thinnest (" +
                                          Number(thinnest / d) + " of its diameter " + Number(d) +
                                          "); the simulation resolves parts at least " +
                                          Number(kMinPartWidthInDiameters * d) + " wide (" +
                                          Number(kMinPartWidthInDiameters) + " diameters), as its jaw steps and "
                                          "contact slop are fractions of the diameter: thicken the part");
  }

  const double scale = kSimDiameter / d;
  for (size_t k = 0; k < part.pieces.size(); ++k) {
    Polygon local;
    for (const Vec2& p : part.pieces[k]) local.push_back((p - part.centroid) * scale);
    if (Box2dAccepts(SimulatorVertices(local))) continue;
    const Vec2 at = Centroid(part.pieces[k]);
    std::ostringstream msg;
    msg << "part.vertices: the outline has a feature too small or thin for the simulation near (" << at.x() << ", "
        << at.y() << "): Box2D merges points closer than " << 0.5 * b2_linearSlop / scale
        << " (1/" << kSimDiameter / (0.5 * b2_linearSlop) << " of the part's diameter) and needs every convex piece wider "
        << "than that; thicken the part or drop vertices closer than that";
    throw InputError("part.vertices", msg.str());
  }
}

}  // namespace pushgrasp
