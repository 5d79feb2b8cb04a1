// The quasi-static twist at one to four jaw contacts (quasi_static.h; docs/physics.md, "Two contacts").
//
// In wrench coordinates w = (f_x, f_y, τ) a contact force f at offset r is W(f) = (f, r × f), and the
// velocity a twist ξ = (v, ω) gives the contact point along a direction e is W(e)·ξ. A combination
// of modes fixes some unknown forces and as many equations on ξ = M⁻¹·Σ x_k·W_k:
//   stick:  forces x_n·n + x_t·t;  the point moves with the jaw along n and t;
//   slide σ: force x·(n + σμ·t);   the point moves with the jaw along n;
//   off:    no force;              the point may move away from the jaw.
// Each square system is solved, then kept if its forces and velocities satisfy the mode's
// inequalities. More than three equations (two sticking contacts, or four pressing) over-determine
// ξ: they hold where the jaws' motions agree on one rigid twist and the cones can supply M·ξ (a
// small linear program over the cones' edges).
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

// Whether non-negative weights of `count` (≥ 3) force directions sum to `target`, and the weights
// then: a basic solution, three of them by Cramer's rule (the triples tried leaving out the last
// ones first).
bool Supply(const Wrench* edge, int count, const Wrench& target, double* weight) {
  for (int a = count - 3; a >= 0; --a)
    for (int b = count - 2; b > a; --b)
      for (int c = count - 1; c > b; --c) {
        const int cols[3] = {a, b, c};
        Eigen::Matrix3d m;
        for (int k = 0; k < 3; ++k) m.col(k) = edge[cols[k]];
        const double scale = m.cwiseAbs().maxCoeff();
        const double det = m.determinant();
        if (!(std::abs(det) > 1e-12 * scale * scale * scale)) continue;
        bool non_negative = true;
        for (int j = 0; j < count; ++j) weight[j] = 0;
        for (int k = 0; k < 3; ++k) {
          Eigen::Matrix3d replaced = m;
          replaced.col(k) = target;
          weight[cols[k]] = replaced.determinant() / det;
          non_negative = non_negative && weight[cols[k]] >= 0;
        }
        if (non_negative) return true;
      }
  return false;
}

// Each contact's cone edges (a sticking one's two, a sliding one's one direction), in order.
int ConeEdges(const JawContact* c, int count, double mu, const ContactMode* modes, Wrench* edge) {
  int e = 0;
  for (int i = 0; i < count; ++i) {
    const Vec2 n = c[i].normal, t = Tangent(n);
    switch (modes[i]) {
      case ContactMode::kOff: break;
      case ContactMode::kStick:
        edge[e++] = W(c[i].r, n + mu * t);
        edge[e++] = W(c[i].r, n + (-mu) * t);
        break;
      case ContactMode::kSlidePositive: edge[e++] = W(c[i].r, n + mu * t); break;
      case ContactMode::kSlideNegative: edge[e++] = W(c[i].r, n + (-mu) * t); break;
    }
  }
  return e;
}

// The rigid twist that `rows`·ξ = `rhs` asks for, if they agree on one (least squares; Rows
// equations, more than ξ's three unknowns).
template <int Rows>
bool RigidTwist(const Wrench* rows, const double* rhs, Wrench* xi) {
  Eigen::Matrix<double, Rows, 3> j;
  Eigen::Matrix<double, Rows, 1> b;
  for (int e = 0; e < Rows; ++e) j.row(e) = rows[e].transpose(), b[e] = rhs[e];
  *xi = j.colPivHouseholderQr().solve(b);
  return (j * *xi - b).cwiseAbs().maxCoeff() <= kTolerance;
}

// The forces x of a square system of N equations (rows·ξ = rhs, ξ = M⁻¹·Σ x_u·columns_u), if it has
// one solution (fixed sizes: this runs at every step of a squeeze).
template <int N>
bool SolveSquare(const Wrench* rows, const Wrench* columns, const Wrench& inverse_mass, const double* rhs, double* x) {
  Eigen::Matrix<double, N, N> k;
  Eigen::Matrix<double, N, 1> b;
  for (int e = 0; e < N; ++e) {
    for (int u = 0; u < N; ++u) k(e, u) = rows[e].dot(inverse_mass.cwiseProduct(columns[u]));
    b[e] = rhs[e];
  }
  const double scale = k.cwiseAbs().maxCoeff();
  double scale_n = 1;
  for (int e = 0; e < N; ++e) scale_n *= scale;
  if (!(std::abs(k.determinant()) > 1e-12 * scale_n)) return false;
  const Eigen::Matrix<double, N, 1> solution = k.partialPivLu().solve(b);
  for (int u = 0; u < N; ++u) x[u] = solution[u];
  return true;
}

// The combination `modes` solved: true (and *out filled) if its system has one solution and every
// mode's inequalities hold.
bool SolveModes(const JawContact* c, int count, double rho, double mu, const ContactMode* modes,
                QuasiStaticTwist* out) {
  const Wrench inverse_mass(1, 1, 1 / (rho * rho));
  constexpr int kMax = 2 * kMaxQuasiStaticContacts;
  Wrench columns[kMax], rows[kMax];
  double rhs[kMax];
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
  if (equations > 3) {
    // More equations than unknowns of ξ (two sticking, or more than three pressing): the jaws'
    // motions must agree on one rigid twist, which the contacts' cones then supply.
    bool rigid = false;
    switch (equations) {
      case 4: rigid = RigidTwist<4>(rows, rhs, &xi); break;
      case 5: rigid = RigidTwist<5>(rows, rhs, &xi); break;
      case 6: rigid = RigidTwist<6>(rows, rhs, &xi); break;
      case 7: rigid = RigidTwist<7>(rows, rhs, &xi); break;
      default: rigid = RigidTwist<8>(rows, rhs, &xi); break;
    }
    if (!rigid) return false;
    Wrench edge[kMax];
    double weight[kMax];
    const int edges = ConeEdges(c, count, mu, modes, edge);
    if (!Supply(edge, edges, xi.cwiseQuotient(inverse_mass), weight)) return false;
    for (int i = 0, e = 0; i < count; ++i) {
      switch (modes[i]) {
        case ContactMode::kOff: break;
        case ContactMode::kStick:
          s.normal_force[i] = weight[e] + weight[e + 1];
          s.tangent_force[i] = mu * (weight[e] - weight[e + 1]);
          e += 2;
          break;
        case ContactMode::kSlidePositive:
        case ContactMode::kSlideNegative:
          s.normal_force[i] = weight[e];
          s.tangent_force[i] = (modes[i] == ContactMode::kSlidePositive ? mu : -mu) * weight[e];
          e += 1;
          break;
      }
    }
  } else if (equations > 0) {
    // Square: each mode adds as many unknowns as equations (at most three here).
    double x[3];
    const bool solved = equations == 1   ? SolveSquare<1>(rows, columns, inverse_mass, rhs, x)
                        : equations == 2 ? SolveSquare<2>(rows, columns, inverse_mass, rhs, x)
                                         : SolveSquare<3>(rows, columns, inverse_mass, rhs, x);
    if (!solved) return false;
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

bool SolveQuasiStaticModes(const JawContact* contacts, int count, double rho, double mu, const ContactMode* modes,
                           QuasiStaticTwist* out) {
  return SolveModes(contacts, count, rho, mu, modes, out);
}

bool ConesSupply(const JawContact* contacts, double mu, const Eigen::Vector3d& target) {
  const ContactMode stick[2] = {ContactMode::kStick, ContactMode::kStick};
  Wrench edge[4];
  double weight[4];
  return Supply(edge, ConeEdges(contacts, 2, mu, stick, edge), target, weight);
}

QuasiStaticTwist SolveQuasiStatic(const JawContact* contacts, int count, double rho, double mu) {
  constexpr ContactMode kModes[4] = {ContactMode::kStick, ContactMode::kSlidePositive, ContactMode::kSlideNegative,
                                     ContactMode::kOff};
  QuasiStaticTwist found;
  bool any = false;
  int combinations = 1;
  for (int i = 0; i < count; ++i) combinations *= 4;
  for (int k = 0; k < combinations; ++k) {
    ContactMode modes[kMaxQuasiStaticContacts];
    for (int i = 0, rest = k; i < count; ++i, rest /= 4) modes[i] = kModes[rest % 4];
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
