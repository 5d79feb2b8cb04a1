// The two-contact quasi-static solver (evaluator/src/quasi_static.h) against the closed forms of
// docs/physics.md and against an independent method: projected Gauss–Seidel on the same
// complementarity problem, the sequential impulses Box2D's solver iterates.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "evaluator/src/event_push.h"
#include "evaluator/src/quasi_static.h"

namespace pushgrasp {
namespace {

constexpr double kRho = 40, kMu = 0.5;

JawContact OnJaw1(const Vec2& r) { return {r, Vec2(1, 0), Vec2(1, 0)}; }  // jaw 1 pushing along +x

TEST(QuasiStatic, OneContactOnTheFaceIsThePivotsClosedForm) {
  // A vertex at w = a·(cos φ, sin φ) through the skin κ: r = w − (κ, 0) (Pivot's convention).
  const Pivot pv{80, 0.14, kRho, 0.2};
  int sticking = 0, sliding = 0;
  for (double phi = -3.1; phi < 3.1; phi += 0.05) {
    const Vec2 r = pv.a * Vec2(std::cos(phi), std::sin(phi)) - Vec2(pv.kappa, 0);
    if (!(r.x() < 0)) continue;  // the face pushes only what lies in front of it
    const JawContact c = OnJaw1(r);
    const QuasiStaticTwist tw = SolveQuasiStatic(&c, 1, kRho, pv.mu);
    ASSERT_EQ(tw.status, QuasiStaticTwist::Status::kMoves) << phi;
    const bool sticks = pv.FrictionNeeded(phi) <= pv.mu;
    if (sticks) {
      ++sticking;
      EXPECT_EQ(tw.mode[0], ContactMode::kStick) << phi;
      EXPECT_NEAR(tw.omega, pv.Rate(phi, true, 0), 1e-12) << phi;
      // The contact point moves with the jaw.
      EXPECT_NEAR((tw.v + tw.omega * Vec2(-r.y(), r.x()) - Vec2(1, 0)).norm(), 0, 1e-12) << phi;
    } else {
      ++sliding;
      ASSERT_NE(tw.mode[0], ContactMode::kStick) << phi;
      const double sigma = tw.mode[0] == ContactMode::kSlidePositive ? 1 : -1;
      EXPECT_NEAR(tw.omega, pv.Rate(phi, false, sigma), 1e-12) << phi;
      EXPECT_NEAR(std::abs(tw.tangent_force[0]), pv.mu * tw.normal_force[0], 1e-12) << phi;
    }
    EXPECT_GT(tw.normal_force[0], 0) << phi;
  }
  EXPECT_GT(sticking, 10);
  EXPECT_GT(sliding, 10);
}

TEST(QuasiStatic, AFlushEdgeIsCarriedWhereTheCentresFootIsInsideAndPivotsOnItsEndElsewhere) {
  // Mason's stable push: the edge x = −20 from y = −10 to 10 under the centre of mass.
  const JawContact inside[2] = {OnJaw1(Vec2(-20, -10)), OnJaw1(Vec2(-20, 10))};
  const QuasiStaticTwist carried = SolveQuasiStatic(inside, 2, kRho, kMu);
  ASSERT_EQ(carried.status, QuasiStaticTwist::Status::kMoves);
  EXPECT_NEAR((carried.v - Vec2(1, 0)).norm(), 0, 1e-12);
  EXPECT_NEAR(carried.omega, 0, 1e-12);
  EXPECT_EQ(carried.mode[0], ContactMode::kStick);
  EXPECT_EQ(carried.mode[1], ContactMode::kStick);
  // The foot outside, beyond y = 5: the part turns about the nearer end, the far one lifts off, at
  // the single contact's rate.
  const JawContact outside[2] = {OnJaw1(Vec2(-20, 5)), OnJaw1(Vec2(-20, 25))};
  const QuasiStaticTwist turned = SolveQuasiStatic(outside, 2, kRho, kMu);
  ASSERT_EQ(turned.status, QuasiStaticTwist::Status::kMoves);
  EXPECT_EQ(turned.mode[1], ContactMode::kOff);
  const QuasiStaticTwist alone = SolveQuasiStatic(&outside[0], 1, kRho, kMu);
  EXPECT_NEAR(turned.omega, alone.omega, 1e-12);
  EXPECT_LT(turned.omega, 0);  // a push below the centre turns the part clockwise, the far end away
}

TEST(QuasiStatic, ASqueezeTurnsThePartAtTheRateItsWidthAllowsOrJamsInsideTheCones) {
  // Jaw 1 still at A's side, jaw 2 closing at unit speed on B's: both kept in contact, the width
  // across the jaws shrinks at 1 only by turning, ω = 1 / (B_y − A_y), whatever friction does.
  for (const double dy : {-60.0, -35.0, 35.0, 60.0}) {
    const JawContact c[2] = {{Vec2(-30, -0.5 * dy), Vec2(1, 0), Vec2(0, 0)},
                             {Vec2(30, 0.5 * dy), Vec2(-1, 0), Vec2(-1, 0)}};
    const QuasiStaticTwist tw = SolveQuasiStatic(c, 2, kRho, kMu);
    ASSERT_EQ(tw.status, QuasiStaticTwist::Status::kMoves) << dy;
    EXPECT_NEAR(tw.omega, 1 / dy, 1e-12) << dy;
    EXPECT_GT(tw.normal_force[0], 0) << dy;
    EXPECT_GT(tw.normal_force[1], 0) << dy;
  }
  // |B_y − A_y| < μ·|B_x − A_x| = 30: the segment between them lies inside both cones; the jaws
  // cannot close without forces beyond every cone (the force-closure grasp holds).
  for (const double dy : {0.0, 10.0, -25.0}) {
    const JawContact c[2] = {{Vec2(-30, -0.5 * dy), Vec2(1, 0), Vec2(0, 0)},
                             {Vec2(30, 0.5 * dy), Vec2(-1, 0), Vec2(-1, 0)}};
    EXPECT_EQ(SolveQuasiStatic(c, 2, kRho, kMu).status, QuasiStaticTwist::Status::kJammed) << dy;
  }
}

// Projected Gauss–Seidel on the same problem: sequential impulses at each contact's normal (clamped
// at 0) and tangent (clamped to the cone), iterated until they stop changing. An independent
// method; false where it does not converge.
bool GaussSeidel(const JawContact* c, double rho, double mu, Vec2* v, double* omega, int count = 2) {
  auto w = [](const Vec2& r, const Vec2& f) { return Eigen::Vector3d(f.x(), f.y(), Cross(r, f)); };
  const Eigen::Vector3d inverse_mass(1, 1, 1 / (rho * rho));
  Eigen::Vector3d xi = Eigen::Vector3d::Zero();
  double normal[kMaxQuasiStaticContacts] = {}, tangent[kMaxQuasiStaticContacts] = {};
  for (int iteration = 0; iteration < 200000; ++iteration) {
    double change = 0;
    for (int i = 0; i < count; ++i) {
      const Vec2 n = c[i].normal, t(-n.y(), n.x());
      const Eigen::Vector3d jn = w(c[i].r, n), jt = w(c[i].r, t);
      const double dn = -(jn.dot(xi) - n.dot(c[i].jaw_velocity)) / jn.dot(inverse_mass.cwiseProduct(jn));
      const double new_n = std::max(0.0, normal[i] + dn);
      xi += (new_n - normal[i]) * inverse_mass.cwiseProduct(jn);
      change = std::max(change, std::abs(new_n - normal[i]));
      normal[i] = new_n;
      const double dt = -(jt.dot(xi) - t.dot(c[i].jaw_velocity)) / jt.dot(inverse_mass.cwiseProduct(jt));
      const double new_t = std::clamp(tangent[i] + dt, -mu * normal[i], mu * normal[i]);
      xi += (new_t - tangent[i]) * inverse_mass.cwiseProduct(jt);
      change = std::max(change, std::abs(new_t - tangent[i]));
      tangent[i] = new_t;
    }
    if (change < 1e-14) {
      *v = Vec2(xi[0], xi[1]);
      *omega = xi[2];
      return true;
    }
  }
  return false;
}

TEST(QuasiStatic, AgreesWithProjectedGaussSeidelOnRandomTwoContactProblems) {
  std::mt19937_64 rng(29);
  std::uniform_real_distribution<double> coord(-50, 50), angle(-0.7, 0.7), unit(0, 1);
  int compared = 0, both_jaw1 = 0, ambiguous = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    JawContact c[2];
    const bool same_jaw = trial % 2 == 0;  // both on jaw 1 (pushing), or a squeeze across the jaws
    for (int i = 0; i < 2; ++i) {
      const bool jaw2 = !same_jaw && i == 1;
      const double a = angle(rng) + (jaw2 ? M_PI : 0);
      c[i].normal = Vec2(std::cos(a), std::sin(a));
      // Each contact behind the centre as its jaw sees it (jaw 1 at −x, jaw 2 at +x).
      c[i].r = Vec2((jaw2 ? 1 : -1) * (5 + 45 * unit(rng)), coord(rng));
      c[i].jaw_velocity = same_jaw ? Vec2(1, 0) : jaw2 ? Vec2(-1, 0) : Vec2(0, 0);
    }
    const double mu = 0.8 * unit(rng);
    Vec2 v;
    double omega;
    if (!GaussSeidel(c, kRho, mu, &v, &omega)) continue;
    const QuasiStaticTwist tw = SolveQuasiStatic(c, 2, kRho, mu);
    // Friction can make the quasi-static problem's answer non-unique (two contacts on one jaw that
    // could both stick, or turn); the solver says so rather than choose.
    if (tw.status == QuasiStaticTwist::Status::kAmbiguous) {
      ++ambiguous;
      continue;
    }
    ASSERT_EQ(tw.status, QuasiStaticTwist::Status::kMoves) << trial;
    EXPECT_NEAR((tw.v - v).norm(), 0, 1e-7) << trial;
    EXPECT_NEAR(kRho * (tw.omega - omega), 0, 1e-7) << trial;
    ++compared;
    both_jaw1 += same_jaw;
  }
  EXPECT_GT(compared, 1500);
  EXPECT_LT(ambiguous, compared / 20);
  EXPECT_GT(both_jaw1, 700);
}

// The squeeze's contacts (event_close.cc): three or four, on both jaws, jaw 1 still and jaw 2
// closing. Where the solver finds one motion, Gauss–Seidel converges to it; where it finds none, the
// jaws cannot close (Gauss–Seidel's twist then leaves a contact pressed into its jaw).
TEST(QuasiStatic, AgreesWithProjectedGaussSeidelOnSqueezesOfThreeAndFourContacts) {
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> coord(-50, 50), angle(-0.7, 0.7), unit(0, 1);
  int compared = 0, jammed = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const int count = 3 + trial % 2;
    JawContact c[kMaxQuasiStaticContacts];
    for (int i = 0; i < count; ++i) {
      const bool jaw2 = i == count - 1 || (count == 4 && i == 2 && trial % 4 == 1);
      const double a = angle(rng) + (jaw2 ? M_PI : 0);
      c[i].normal = Vec2(std::cos(a), std::sin(a));
      c[i].r = Vec2((jaw2 ? 1 : -1) * (5 + 45 * unit(rng)), coord(rng));
      c[i].jaw_velocity = jaw2 ? Vec2(-1, 0) : Vec2(0, 0);
    }
    const double mu = 0.8 * unit(rng);
    const QuasiStaticTwist tw = SolveQuasiStatic(c, count, kRho, mu);
    if (tw.status == QuasiStaticTwist::Status::kJammed) ++jammed;
    if (tw.status != QuasiStaticTwist::Status::kMoves) continue;
    Vec2 v;
    double omega;
    if (!GaussSeidel(c, kRho, mu, &v, &omega, count)) continue;
    EXPECT_NEAR((tw.v - v).norm(), 0, 1e-7) << trial;
    EXPECT_NEAR(kRho * (tw.omega - omega), 0, 1e-7) << trial;
    ++compared;
  }
  EXPECT_GT(compared, 300);
  EXPECT_GT(jammed, 100);
}

// A contact the squeeze lifts off changes nothing: a flush edge on jaw 1 above the centre, jaw 2's
// point below it, turns the part about the edge's lower end at the two bearing contacts' rate
// (ω = 1 / (B_y − A_y), ASqueezeTurnsThePart... above), the upper end lifting off.
TEST(QuasiStatic, AContactTheSqueezeLiftsOffChangesNothing) {
  const JawContact three[3] = {{Vec2(-30, 10), Vec2(1, 0), Vec2(0, 0)},
                               {Vec2(-30, 30), Vec2(1, 0), Vec2(0, 0)},
                               {Vec2(30, -40), Vec2(-1, 0), Vec2(-1, 0)}};
  const QuasiStaticTwist tw = SolveQuasiStatic(three, 3, kRho, kMu);
  ASSERT_EQ(tw.status, QuasiStaticTwist::Status::kMoves);
  EXPECT_EQ(tw.mode[1], ContactMode::kOff);
  EXPECT_NEAR(tw.omega, 1 / (-40.0 - 10.0), 1e-12);
  const JawContact two[2] = {three[0], three[2]};
  const QuasiStaticTwist pair = SolveQuasiStatic(two, 2, kRho, kMu);
  EXPECT_NEAR((tw.v - pair.v).norm(), 0, 1e-12);
  EXPECT_NEAR(tw.omega - pair.omega, 0, 1e-12);
}

}  // namespace
}  // namespace pushgrasp
