// Finds the rotations and reflections about the centroid that map a polygon onto itself.
#include "pushgrasp/candidates/symmetry.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace pushgrasp {
namespace {

constexpr double kPi = std::numbers::pi;

// Reflection of p across the line through the origin at direction `axis`.
Vec2 Reflect(const Vec2& p, double axis) {
  const double c = std::cos(2 * axis), s = std::sin(2 * axis);
  return {c * p.x() + s * p.y(), s * p.x() - c * p.y()};
}

double Wrap(double angle, double period) {
  double a = std::fmod(angle, period);
  if (a < 0) a += period;
  return a >= period ? a - period : a;
}

// Drops vertices that lie within `tolerance` of the chord of their neighbours: a redundant vertex on
// one side of a symmetric part must not break the vertex-to-vertex match.
Polygon DropStraightVertices(Polygon p, double tolerance) {
  for (bool changed = true; changed && p.size() > 3;) {
    changed = false;
    for (std::size_t i = 0; i < p.size() && p.size() > 3; ++i) {
      const Vec2& a = p[(i + p.size() - 1) % p.size()];
      const Vec2& b = p[(i + 1) % p.size()];
      const double chord = (b - a).norm();
      if (chord > 0 && std::abs(Cross(b - a, p[i] - a)) / chord <= tolerance) {
        p.erase(p.begin() + static_cast<std::ptrdiff_t>(i));
        changed = true;
      }
    }
  }
  return p;
}

}  // namespace

Vec2 Symmetry::ApplyToPoint(const Vec2& p, const Vec2& centroid) const {
  return centroid + (reflection ? Reflect(p - centroid, angle) : Rotate(p - centroid, angle));
}

double Symmetry::ApplyToDirection(double direction) const {
  return reflection ? 2 * angle - direction : direction + angle;
}

Grasp Symmetry::ApplyToGrasp(const Grasp& grasp, const Vec2& centroid) const {
  return {ApplyToPoint(grasp.center, centroid), ApplyToDirection(grasp.angle), grasp.opening};
}

std::vector<Symmetry> FindSymmetries(const Polygon& outline, const Vec2& centroid, double tolerance) {
  const Polygon p = DropStraightVertices(outline, tolerance);
  const std::size_t n = p.size();
  std::vector<Vec2> r(n);
  for (std::size_t i = 0; i < n; ++i) r[i] = p[i] - centroid;
  // The vertex farthest from the centroid anchors the match (it is never at the centroid).
  const std::size_t a = static_cast<std::size_t>(
      std::max_element(r.begin(), r.end(), [](const Vec2& x, const Vec2& y) { return x.norm() < y.norm(); }) -
      r.begin());
  const double phi_a = std::atan2(r[a].y(), r[a].x());

  std::vector<Symmetry> rotations{{false, 0.0}}, reflections;
  for (std::size_t j = 0; j < n; ++j) {
    if (std::abs(r[j].norm() - r[a].norm()) > tolerance) continue;
    const double phi_j = std::atan2(r[j].y(), r[j].x());
    // A rotation keeps the vertex order: a+i → j+i. A reflection reverses it: a+i → j−i.
    const Symmetry rotation{false, Wrap(phi_j - phi_a, 2 * kPi)};
    const Symmetry reflection{true, Wrap((phi_a + phi_j) / 2, kPi)};
    bool rotation_ok = j != a, reflection_ok = true;  // the identity is already in
    for (std::size_t i = 0; i < n && (rotation_ok || reflection_ok); ++i) {
      const Vec2& from = r[(a + i) % n];
      rotation_ok = rotation_ok && (Rotate(from, rotation.angle) - r[(j + i) % n]).norm() <= tolerance;
      reflection_ok =
          reflection_ok && (Reflect(from, reflection.angle) - r[(j + n - i) % n]).norm() <= tolerance;
    }
    if (rotation_ok) rotations.push_back(rotation);
    if (reflection_ok) reflections.push_back(reflection);
  }
  const auto by_angle = [](const Symmetry& x, const Symmetry& y) { return x.angle < y.angle; };
  std::sort(rotations.begin() + 1, rotations.end(), by_angle);
  std::sort(reflections.begin(), reflections.end(), by_angle);
  rotations.insert(rotations.end(), reflections.begin(), reflections.end());
  return rotations;
}

}  // namespace pushgrasp
