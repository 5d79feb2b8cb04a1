// The quasi-static twist at one or two jaw contacts (quasi_static.h; docs/physics.md, "Two contacts").
//
// In wrench coordinates w = (f_x, f_y, τ) a contact force f at offset r is W(f) = (f, r × f), and the
// velocity a twist ξ = (v, ω) gives the contact point along a direction e is W(e)·ξ. A combination
// of modes fixes some unknown forces and as many equations on ξ = M⁻¹·Σ x_k·W_k:
//   stick:  forces x_n·n + x_t·t;  the point moves with the jaw along n and t;
//   slide σ: force x·(n + σμ·t);   the point moves with the jaw along n;
//   off:    no force;              the point may move away from the jaw.
// Each square system is solved, then kept if its forces and velocities satisfy the mode's
// inequalities. Two sticking contacts over-determine ξ (four equations, three unknowns): they hold
// where the jaws' motions agree on one rigid twist and the cones can supply M·ξ (a small linear
// program over the cones' edges).
#include "quasi_static.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace pushgrasp {
namespace {

using Wrench = Eigen::Vector3d;

// Forces of unit impulse are O(1) and velocities per unit travel are O(1) in this problem's scaling,
// so one absolute tolerance serves both; twists closer than kSameTwist are one motion.
constexpr double kTolerance = 1e-9;
constexpr double kSameTwist = 1e-7;

Wrench W(const Vec2& r, const Vec2& f) { return {f.x(), f.y(), Cross(r, f)}; }
Vec2 Tangent(const Vec2& n) { return {-n.y(), n.x()}; }

// ConesSupply, and the forces then (a basic solution: three of the four edges, by Cramer's rule).
bool Supply(const JawContact* c, double mu, const Wrench& target, QuasiStaticTwist* out) {
  Wrench edge[4];
  for (int i = 0; i < 2; ++i)
    for (int s = 0; s < 2; ++s)
      edge[2 * i + s] = W(c[i].r, c[i].normal + (s == 0 ? mu : -mu) * Tangent(c[i].normal));
  for (int skip = 0; skip < 4; ++skip) {
    Eigen::Matrix3d m;
    int cols[3];
    for (int j = 0, k = 0; j < 4; ++j)
      if (j != skip) cols[k] = j, m.col(k++) = edge[j];
    const double scale = m.cwiseAbs().maxCoeff();
    const double det = m.determinant();
    if (!(std::abs(det) > 1e-12 * scale * scale * scale)) continue;
    double weight[4] = {0, 0, 0, 0};
    bool non_negative = true;
    for (int k = 0; k < 3; ++k) {
      Eigen::Matrix3d replaced = m;
      replaced.col(k) = target;
      weight[cols[k]] = replaced.determinant() / det;
      non_negative = non_negative && weight[cols[k]] >= 0;
    }
    if (!non_negative) continue;
    if (out)
      for (int i = 0; i < 2; ++i) {
        out->normal_force[i] = weight[2 * i] + weight[2 * i + 1];
        out->tangent_force[i] = mu * (weight[2 * i] - weight[2 * i + 1]);
      }
    return true;
  }
  return false;
}

// The combination `modes` solved: true (and *out filled) if its system has one solution and every
// mode's inequalities hold.
bool SolveModes(const JawContact* c, int count, double rho, double mu, const ContactMode* modes,
                QuasiStaticTwist* out) {
  const Wrench inverse_mass(1, 1, 1 / (rho * rho));
  Wrench columns[4], rows[4];
  double rhs[4];
  int unknowns = 0, equations = 0;
  for (int i = 0; i < count; ++i) {
    const Vec2 n = c[i].normal, t = Tangent(n);
    switch (modes[i]) {
      case ContactMode::kOff: break;
      case ContactMode::kStick:
        columns[unknowns++] = W(c[i].r, n);
        columns[unknowns++] = W(c[i].r, t);
        rows[equations] = W(c[i].r, n), rhs[equations++] = n.dot(c[i].jaw_velocity);
        rows[equations] = W(c[i].r, t), rhs[equations++] = t.dot(c[i].jaw_velocity);
        break;
      case ContactMode::kSlidePositive:
      case ContactMode::kSlideNegative: {
        const double sigma = modes[i] == ContactMode::kSlidePositive ? 1 : -1;
        columns[unknowns++] = W(c[i].r, n + sigma * mu * t);
        rows[equations] = W(c[i].r, n), rhs[equations++] = n.dot(c[i].jaw_velocity);
        break;
      }
    }
  }
  QuasiStaticTwist s;
  Wrench xi = Wrench::Zero();
  if (equations == 4) {
    // Both stick: the jaws' motions must agree on one rigid twist, which the cones then supply.
    Eigen::Matrix<double, 4, 3> j;
    Eigen::Vector4d b;
    for (int e = 0; e < 4; ++e) j.row(e) = rows[e].transpose(), b[e] = rhs[e];
    xi = j.colPivHouseholderQr().solve(b);
    if (!((j * xi - b).cwiseAbs().maxCoeff() <= kTolerance)) return false;
    if (!Supply(c, mu, xi.cwiseQuotient(inverse_mass), &s)) return false;
  } else if (equations > 0) {
    // Square: each mode adds as many unknowns as equations (at most three here).
    using Small = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 3, 3>;
    using SmallVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 3, 1>;
    Small k(equations, unknowns);
    SmallVector b(equations);
    for (int e = 0; e < equations; ++e) {
      for (int u = 0; u < unknowns; ++u) k(e, u) = rows[e].dot(inverse_mass.cwiseProduct(columns[u]));
      b[e] = rhs[e];
    }
    const double scale = k.cwiseAbs().maxCoeff();
    if (!(std::abs(k.determinant()) > 1e-12 * std::pow(scale, equations))) return false;
    const SmallVector x = k.partialPivLu().solve(b);
    for (int u = 0; u < unknowns; ++u) xi += x[u] * inverse_mass.cwiseProduct(columns[u]);
    for (int i = 0, u = 0; i < count; ++i) {
      if (modes[i] == ContactMode::kOff) continue;
      s.normal_force[i] = x[u];
      if (modes[i] == ContactMode::kStick) {
        s.tangent_force[i] = x[u + 1];
        u += 2;
      } else {
        s.tangent_force[i] = (modes[i] == ContactMode::kSlidePositive ? mu : -mu) * x[u];
        u += 1;
      }
    }
  }
  // The modes' inequalities: compressive forces inside their cones, slips against their friction,
  // and a free point not pressed into its jaw.
  for (int i = 0; i < count; ++i) {
    const Vec2 n = c[i].normal, t = Tangent(n);
    const double along_n = W(c[i].r, n).dot(xi) - n.dot(c[i].jaw_velocity);
    const double along_t = W(c[i].r, t).dot(xi) - t.dot(c[i].jaw_velocity);
    switch (modes[i]) {
      case ContactMode::kOff:
        if (along_n < -kTolerance) return false;
        break;
      case ContactMode::kStick:
        if (s.normal_force[i] < -kTolerance || std::abs(s.tangent_force[i]) > mu * s.normal_force[i] + kTolerance)
          return false;
        break;
      case ContactMode::kSlidePositive:
      case ContactMode::kSlideNegative:
        if (s.normal_force[i] < -kTolerance) return false;
        if ((modes[i] == ContactMode::kSlidePositive ? along_t : -along_t) > kTolerance) return false;
        break;
    }
  }
  s.status = QuasiStaticTwist::Status::kMoves;
  s.v = Vec2(xi[0], xi[1]);
  s.omega = xi[2];
  for (int i = 0; i < count; ++i) s.mode[i] = modes[i];
  *out = s;
  return true;
}

}  // namespace

bool ConesSupply(const JawContact* contacts, double mu, const Eigen::Vector3d& target) {
  return Supply(contacts, mu, target, nullptr);
}

QuasiStaticTwist SolveQuasiStatic(const JawContact* contacts, int count, double rho, double mu) {
  constexpr ContactMode kModes[4] = {ContactMode::kStick, ContactMode::kSlidePositive, ContactMode::kSlideNegative,
                                     ContactMode::kOff};
  QuasiStaticTwist found;
  bool any = false;
  const int combinations = count == 1 ? 4 : 16;
  for (int k = 0; k < combinations; ++k) {
    ContactMode modes[2] = {kModes[k % 4], kModes[k / 4]};
    // Frictionless: a contact either presses (one force, along n: "sliding" +) or is off.
    bool skip = false;
    for (int i = 0; i < count; ++i)
      skip = skip || (!(mu > 0) && (modes[i] == ContactMode::kStick || modes[i] == ContactMode::kSlideNegative));
    if (skip) continue;
    QuasiStaticTwist s;
    if (!SolveModes(contacts, count, rho, mu, modes, &s)) continue;
    if (!any) {
      found = s;
      any = true;
    } else if ((s.v - found.v).norm() + rho * std::abs(s.omega - found.omega) > kSameTwist) {
      found.status = QuasiStaticTwist::Status::kAmbiguous;
      return found;
    }
  }
  return found;  // kJammed unless one was found
}

}  // namespace pushgrasp
