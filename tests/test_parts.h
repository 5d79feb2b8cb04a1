// Shared fixtures of the evaluator tests: test parts, and the theory the simulator is held to
// (radius and width functions, their local extrema), computed here from the raw vertices,
// independently of the library under test.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <limits>
#include <numbers>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "pushgrasp/evaluator/geometry.h"
#include "pushgrasp/evaluator/part.h"
#include "pushgrasp/evaluator/scenario.h"
#include "pushgrasp/evaluator/simulator.h"

namespace pushgrasp::testing {

inline constexpr double kPi = std::numbers::pi;
inline double Deg(double rad) { return rad * 180.0 / kPi; }
inline double Rad(double deg) { return deg * kPi / 180.0; }

// Box2D throughout: what the event engine is compared with.
inline SimulationOptions Box2dOptions() {
  SimulationOptions options;
  options.engine = Engine::kBox2d;
  return options;
}

// The simulation options of the physics tests (push_theory, fidelity, simulator): the default
// engine (events) unless PUSHGRASP_TEST_ENGINE names another, so that one suite holds both engines
// to the same theory (docs/physics.md, "Engines"). An unknown name fails loudly rather than test one
// engine twice.
inline SimulationOptions TestSimulationOptions() {
  SimulationOptions options;
  if (const char* name = std::getenv("PUSHGRASP_TEST_ENGINE"); name != nullptr && *name != '\0') {
    const std::optional<Engine> engine = EngineFromString(name);
    if (!engine) throw std::invalid_argument(std::string("PUSHGRASP_TEST_ENGINE: not an engine: ") + name);
    options.engine = *engine;
  }
  return options;
}

// Signed difference a − b of two angles, wrapped into (−π, π].
inline double AngleDiff(double a, double b) { return std::remainder(a - b, 2 * kPi); }

// ---------------------------------------------------------------------------------------------
// Test parts (counter-clockwise outlines in the part frame; deliberately not centred on the origin).

struct NamedPolygon {
  std::string name;
  Polygon vertices;
};

inline Polygon RectanglePolygon() { return {{0, 0}, {100, 0}, {100, 40}, {0, 40}}; }
inline Polygon SquarePolygon() { return {{10, 20}, {60, 20}, {60, 70}, {10, 70}}; }
inline Polygon TrianglePolygon() { return {{0, 0}, {90, 0}, {25, 60}}; }
inline Polygon LShapePolygon() {
  return {{0, 0}, {80, 0}, {80, 25}, {25, 25}, {25, 70}, {0, 70}};
}
// The bundled default part of issue 2: a tape dispenser's side profile (non-convex).
inline Polygon TapeDispenserPolygon() {
  return {{0, 0},   {150, 0},  {150, 12}, {135, 15}, {128, 40}, {140, 48}, {120, 52},
          {95, 35}, {80, 60},  {60, 72},  {35, 70},  {15, 58},  {3, 38},   {0, 20}};
}
// A gear with 9 teeth (36 vertices, non-convex); tooth tips of three different heights so that it
// has no rotational symmetry.
inline Polygon GearPolygon() {
  Polygon p;
  const Vec2 center(5, -3);
  for (int k = 0; k < 9; ++k) {
    const double a0 = Rad(40.0 * k);
    const double tip = 50.0 + 3.0 * (k % 3);
    const double root = 35.0;
    p.push_back(center + root * Direction(a0 - Rad(12)));
    p.push_back(center + tip * Direction(a0 - Rad(8)));
    p.push_back(center + tip * Direction(a0 + Rad(8)));
    p.push_back(center + root * Direction(a0 + Rad(12)));
  }
  return p;
}
inline Polygon PentagonPolygon() { return {{0, 0}, {70, -10}, {95, 40}, {40, 75}, {-15, 35}}; }

inline std::vector<NamedPolygon> AllTestPolygons() {
  return {{"rectangle", RectanglePolygon()},   {"square", SquarePolygon()},
          {"triangle", TrianglePolygon()},     {"l_shape", LShapePolygon()},
          {"tape_dispenser", TapeDispenserPolygon()}, {"gear", GearPolygon()},
          {"pentagon", PentagonPolygon()}};
}

// A random star-shaped (hence simple) counter-clockwise polygon around the origin.
inline Polygon RandomStarPolygon(std::mt19937_64& rng, int n, double scale = 100) {
  std::uniform_real_distribution<double> unit(0, 1);
  std::vector<double> angles;
  // Evenly spaced slots with jitter keep neighbouring angles apart (no near-duplicate vertices).
  const double slot = 2 * kPi / n;
  for (int i = 0; i < n; ++i) angles.push_back(slot * (i + 0.1 + 0.8 * unit(rng)));
  Polygon p;
  for (double a : angles) p.push_back(scale * (0.25 + 0.75 * unit(rng)) * Direction(a));
  return p;
}

// ---------------------------------------------------------------------------------------------
// Independent geometry (from the vertices only).

inline double OwnSignedArea(const Polygon& p) {
  double s = 0;
  for (size_t i = 0; i < p.size(); ++i) s += Cross(p[i], p[(i + 1) % p.size()]);
  return s / 2;
}

inline Vec2 OwnCentroid(const Polygon& p) {
  // Relative to the first vertex, to keep the sums well conditioned.
  double a = 0;
  Vec2 c(0, 0);
  const Vec2 o = p[0];
  for (size_t i = 0; i < p.size(); ++i) {
    const Vec2 u = p[i] - o, v = p[(i + 1) % p.size()] - o;
    const double w = Cross(u, v);
    a += w;
    c += w * (u + v);
  }
  return o + c / (3 * a);
}

inline double OwnSupport(const Polygon& p, const Vec2& u) {
  double m = -std::numeric_limits<double>::infinity();
  for (const Vec2& v : p) m = std::max(m, v.dot(u));
  return m;
}

// Goldberg's radius function: distance from c to the supporting line with outward normal angle psi.
inline double OwnRadius(const Polygon& p, const Vec2& c, double psi) {
  const Vec2 u = Direction(psi);
  return OwnSupport(p, u) - c.dot(u);
}

// Width (diameter function) along the direction of angle psi.
inline double OwnWidth(const Polygon& p, double psi) {
  const Vec2 u = Direction(psi);
  return OwnSupport(p, u) + OwnSupport(p, -u);
}

inline double OwnDiameter(const Polygon& p) {
  double d = 0;
  for (const Vec2& a : p)
    for (const Vec2& b : p) d = std::max(d, (a - b).norm());
  return d;
}

// Andrew's monotone chain: counter-clockwise hull without collinear points.
inline Polygon OwnHull(Polygon pts) {
  std::sort(pts.begin(), pts.end(), [](const Vec2& a, const Vec2& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
  if (pts.size() < 3) return pts;
  Polygon h(2 * pts.size());
  size_t k = 0;
  for (size_t i = 0; i < pts.size(); ++i) {
    while (k >= 2 && Cross(h[k - 1] - h[k - 2], pts[i] - h[k - 2]) <= 0) --k;
    h[k++] = pts[i];
  }
  for (size_t i = pts.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && Cross(h[k - 1] - h[k - 2], pts[i] - h[k - 2]) <= 0) --k;
    h[k++] = pts[i];
  }
  h.resize(k - 1);
  return h;
}

// Even-odd point-in-polygon test.
inline bool OwnInside(const Polygon& p, const Vec2& q) {
  bool in = false;
  for (size_t i = 0, j = p.size() - 1; i < p.size(); j = i++) {
    if ((p[i].y() > q.y()) != (p[j].y() > q.y())) {
      const double x = p[j].x() + (q.y() - p[j].y()) * (p[i].x() - p[j].x()) / (p[i].y() - p[j].y());
      if (q.x() < x) in = !in;
    }
  }
  return in;
}

inline double SegmentDistance(const Vec2& q, const Vec2& a, const Vec2& b) {
  const Vec2 ab = b - a;
  const double t = std::clamp((q - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (q - (a + t * ab)).norm();
}

inline double BoundaryDistance(const Polygon& p, const Vec2& q) {
  double d = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < p.size(); ++i) d = std::min(d, SegmentDistance(q, p[i], p[(i + 1) % p.size()]));
  return d;
}

// The part's outline placed at `pose` in the gripper frame: p_gripper = R(theta)·p_part + (x, y).
inline Polygon InGripperFrame(const Polygon& p, const Pose2& pose) {
  Polygon out;
  for (const Vec2& v : p) out.push_back(Rotate(v, pose.theta) + Vec2(pose.x, pose.y));
  return out;
}

// ∫|r − c| dA / A by brute force: a signed fan of triangles, each cut into n² similar triangles
// evaluated at their centroids (second-order accurate).
inline double NumericMeanRadius(const Polygon& p, const Vec2& c, int n = 200) {
  double integral = 0, area = 0;
  for (size_t k = 1; k + 1 < p.size(); ++k) {
    const Vec2 a = p[0], u = (p[k] - a) / n, v = (p[k + 1] - a) / n;
    const double small = Cross(u, v) / 2;  // signed area of one small triangle
    double sum = 0;
    for (int i = 0; i < n; ++i)
      for (int j = 0; i + j < n; ++j) {
        const Vec2 o = a + i * u + j * v;
        sum += (o + (u + v) / 3 - c).norm();  // upward triangle (o, o+u, o+v)
        if (i + j < n - 1) sum += (o + 2 * (u + v) / 3 - c).norm();  // (o+u, o+u+v, o+v)
      }
    integral += small * sum;
    area += small * n * n;
  }
  return integral / area;
}

// ---------------------------------------------------------------------------------------------
// Local extrema of a function on the circle, by fine sampling and descent.

using CircleFunction = std::function<double(double)>;

// Descends f from psi0 in its downhill direction to the first local minimum (walking in steps of
// `step`, then refining the bracket by golden section). Returns psi0 itself if it is a local minimum.
// If `min_slope` is given, it receives the smallest |df/dpsi| met on the way (for the radius
// function: the smallest lateral offset of the pushed contact from the centroid, the torque arm).
inline double DescendToLocalMin(const CircleFunction& f, double psi0, double step = 1e-4,
                                double* min_slope = nullptr) {
  const double h = 1e-7;
  const double f0 = f(psi0), fp = f(psi0 + h), fm = f(psi0 - h);
  if (min_slope) *min_slope = std::numeric_limits<double>::infinity();
  if (fp >= f0 && fm >= f0) return psi0;
  const double dir = fp < fm ? 1.0 : -1.0;
  double psi = psi0, fpsi = f0;
  const int max_steps = static_cast<int>(4 * kPi / step);
  for (int i = 0; i < max_steps; ++i) {
    const double next = psi + dir * step;
    const double fnext = f(next);
    if (fnext >= fpsi) break;
    // One-sided slope at the point reached, in the direction of travel (a secant over the whole
    // step would be spuriously small on the step that crosses the minimum's kink).
    if (min_slope) *min_slope = std::min(*min_slope, (fpsi - f(psi + dir * 1e-8)) / 1e-8);
    psi = next;
    fpsi = fnext;
  }
  // The minimum lies in [psi − step, psi + step]; f is unimodal there.
  double lo = psi - step, hi = psi + step;
  const double g = (std::sqrt(5.0) - 1) / 2;
  for (int i = 0; i < 60; ++i) {
    const double m1 = hi - g * (hi - lo), m2 = lo + g * (hi - lo);
    if (f(m1) < f(m2)) hi = m2; else lo = m1;
  }
  return (lo + hi) / 2;
}

// Angles of the local maxima of f, found on a grid of `samples` points over [0, 2π).
inline std::vector<double> LocalMaxima(const CircleFunction& f, int samples = 14400) {
  std::vector<double> values(samples);
  const double d = 2 * kPi / samples;
  for (int i = 0; i < samples; ++i) values[i] = f(i * d);
  std::vector<double> maxima;
  for (int i = 0; i < samples; ++i) {
    const double prev = values[(i + samples - 1) % samples], next = values[(i + 1) % samples];
    if (values[i] > prev && values[i] >= next) maxima.push_back(i * d);
  }
  return maxima;
}

inline std::vector<double> LocalMinima(const CircleFunction& f, int samples = 14400) {
  return LocalMaxima([&f](double psi) { return -f(psi); }, samples);
}

// Smallest angular distance from psi to any of `angles` (infinity if there are none).
inline double DistanceToNearest(double psi, const std::vector<double>& angles) {
  double d = std::numeric_limits<double>::infinity();
  for (double a : angles) d = std::min(d, std::abs(AngleDiff(psi, a)));
  return d;
}

// ---------------------------------------------------------------------------------------------
// Push theory in the gripper frame. Jaw 1 pushes along +x, so it touches the part's supporting line
// whose outward normal is −x: in the part frame that normal has angle psi = π − theta.

inline double PushPsi(double theta) { return kPi - theta; }
inline double ThetaFromPushPsi(double psi) { return kPi - psi; }
// The closing axis +x in the part frame has angle psi = −theta.
inline double SqueezePsi(double theta) { return -theta; }
inline double ThetaFromSqueezePsi(double psi) { return -psi; }

// Orientation after a push from theta0 (Goldberg 1993): the local minimum of the radius function
// reached by descending from the start.
// `min_arm` receives the smallest torque arm on the way (see DescendToLocalMin).
inline double TheoryPushTheta(const Polygon& p, const Vec2& centroid, double theta0,
                              double* min_arm = nullptr) {
  const CircleFunction r = [&](double psi) { return OwnRadius(p, centroid, psi); };
  return ThetaFromPushPsi(DescendToLocalMin(r, PushPsi(theta0), 1e-4, min_arm));
}

// Orientation after a frictionless squeeze from theta0: the local minimum of the width along the
// closing axis reached by descending from the start.
// `min_arm` receives the smallest lateral offset between the two jaw contacts on the way.
inline double TheorySqueezeTheta(const Polygon& p, double theta0, double* min_arm = nullptr) {
  const CircleFunction w = [&](double psi) { return OwnWidth(p, psi); };
  return ThetaFromSqueezePsi(DescendToLocalMin(w, SqueezePsi(theta0), 1e-4, min_arm));
}

// ---------------------------------------------------------------------------------------------
// Simulation helpers.

// A gripper that cannot lose the part: jaws 4 diameters long, opening up to 25 diameters.
inline Gripper LongJawGripper(double diameter, double friction) {
  Gripper g;
  g.jaw_length = 4 * diameter;
  g.jaw_thickness = 0.1 * diameter;
  g.max_opening = 25 * diameter;
  g.friction = friction;
  return g;
}

// The bundled scenarios' gripper: jaws 60 long and 10 thick, opening up to 200, tips of the default radius.
inline Gripper StandardGripper(double friction = 0.5) {
  Gripper g;
  g.jaw_length = 60;
  g.jaw_thickness = 10;
  g.max_opening = 200;
  g.friction = friction;
  return g;
}

// Grasp through the centroid along the part's x axis, jaws 6 diameters apart.
inline Grasp CentredGrasp(const Part& part, double angle = 0, double opening_diameters = 6) {
  Grasp g;
  g.center = part.centroid;
  g.angle = angle;
  g.opening = opening_diameters * part.diameter;
  return g;
}

inline SimulationResult RunOnce(const Scene& scene, const Grasp& grasp, const PoseError& error) {
  Simulator sim(scene);
  SimulationResult result;
  sim.Run(grasp, error, &result);
  return result;
}

}  // namespace pushgrasp::testing
