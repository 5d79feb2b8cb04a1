// The event engine's push (issue 29, stage 1) against theory: the pivot's closed forms against a fine
// numerical integration of the limit-surface ODE solved here from first principles, the push function
// (Goldberg), the stick/slip boundary, invariance, and the engine against Box2D on common starts.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "evaluator/src/event_push.h"
#include "pushgrasp/evaluator/part.h"
#include "pushgrasp/evaluator/simulator.h"
#include "test_parts.h"

namespace pushgrasp {
namespace {

using namespace pushgrasp::testing;

// The quasi-static twist of a part pushed at one contact, solved from the limit surface alone: the
// twist is λ·(f, τ/ρ²) (uniform pressure, about the centre), the force f = (fx, fy) at the contact
// offset r from the centre. Sticking: the material point at r moves with the jaw, (1, 0). Sliding
// with friction σμ·fx: the contact keeps the jaw's x speed. Returns (vx, vy, ω) per unit travel.
struct Twist {
  double vx, vy, omega;
};
Twist OwnTwist(const Vec2& r, double rho, bool sticking, double sigma, double mu) {
  const double rho2 = rho * rho;
  // Point velocity of the twist from force f: v + ω·(−r_y, r_x), v = f, ω = (r × f)/ρ².
  auto point_velocity = [&](double fx, double fy) {
    const double omega = (r.x() * fy - r.y() * fx) / rho2;
    return Vec2(fx - omega * r.y(), fy + omega * r.x());
  };
  if (sticking) {
    // Linear in f: solve point_velocity(f) = (1, 0) by its 2×2 matrix.
    const Vec2 ex = point_velocity(1, 0), ey = point_velocity(0, 1);
    const double det = ex.x() * ey.y() - ey.x() * ex.y();
    const double fx = ey.y() / det, fy = -ex.y() / det;
    return {fx, fy, (r.x() * fy - r.y() * fx) / rho2};
  }
  const Vec2 u = point_velocity(1, sigma * mu);
  const double lambda = 1 / u.x();
  return {lambda, lambda * sigma * mu, lambda * (r.x() * sigma * mu - r.y()) / rho2};
}
double OwnRate(const Vec2& r, double rho, bool sticking, double sigma, double mu) {
  return OwnTwist(r, rho, sticking, sigma, mu).omega;
}

// φ after jaw travel `s` from φ0, by RK4 on dφ/ds with `steps` steps (the skin κ offsets the contact
// from the core point: r = a·(cos φ, sin φ) − (κ, 0)).
double IntegratePhi(double a, double kappa, double rho, double mu, bool sticking, double sigma, double phi0,
                    double s, int steps) {
  auto f = [&](double phi) {
    return OwnRate(Vec2(a * std::cos(phi) - kappa, a * std::sin(phi)), rho, sticking, sigma, mu);
  };
  double phi = phi0;
  const double h = s / steps;
  for (int i = 0; i < steps; ++i) {
    const double k1 = f(phi), k2 = f(phi + 0.5 * h * k1), k3 = f(phi + 0.5 * h * k2), k4 = f(phi + h * k3);
    phi += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return phi;
}

// The sticking pivot's closed form travel equals the ODE's, with and without skin, on both sides.
TEST(EventPush, StickingPivotTravelMatchesTheLimitSurfaceOde) {
  for (const double kappa : {0.0, 0.14}) {
    for (const double phi0 : {Rad(170), Rad(-175), Rad(150), Rad(-120)}) {
      const Pivot pv{40, kappa, 30, 0.5};
      EXPECT_NEAR(pv.Rate(phi0, true, 0),
                  OwnRate(Vec2(40 * std::cos(phi0) - kappa, 40 * std::sin(phi0)), 30, true, 0, 0.5), 1e-15);
      const double s = 15;
      const double phi = IntegratePhi(40, kappa, 30, 0.5, true, 0, phi0, s, 20000);
      EXPECT_NEAR(pv.Travel(phi0, phi, true, 0), s, 1e-9) << "kappa " << kappa << " phi0 " << Deg(phi0);
      // κ = 0: tan(φ/2) = tan(φ0/2)·e^(−k·s), k = a/(ρ² + a²).
      if (kappa == 0) {
        const double k = 40.0 / (30.0 * 30.0 + 40.0 * 40.0);
        EXPECT_NEAR(std::tan(phi / 2), std::tan(phi0 / 2) * std::exp(-k * s), 1e-9 * std::abs(std::tan(phi / 2)));
      }
    }
  }
}

// The sliding pivot's closed form travel equals the ODE's, for both friction directions, across
// ψ = π (where the closed form switches to its 1/t branch) and with the skin.
TEST(EventPush, SlidingPivotTravelMatchesTheLimitSurfaceOde) {
  for (const double kappa : {0.0, 0.14}) {
    for (const double sigma : {-1.0, 1.0}) {
      for (const double phi0 : {Rad(100), Rad(-100), Rad(175), Rad(-178), Rad(135)}) {
        const double mu = 0.3, a = 50, rho = 25;
        const Pivot pv{a, kappa, rho, mu};
        const double s = 4;
        const double phi = IntegratePhi(a, kappa, rho, mu, false, sigma, phi0, s, 20000);
        const double t = sigma * mu * (a * std::cos(phi) - kappa) - a * std::sin(phi);
        if (!std::isfinite(phi) || rho * rho - a * std::sin(phi) * t <= 0) continue;  // jammed on the way
        EXPECT_NEAR(pv.Rate(phi0, false, sigma),
                    OwnRate(Vec2(a * std::cos(phi0) - kappa, a * std::sin(phi0)), rho, false, sigma, mu), 1e-15);
        EXPECT_NEAR(pv.Travel(phi0, phi, false, sigma), s, 1e-9)
            << "kappa " << kappa << " sigma " << sigma << " phi0 " << Deg(phi0) << " phi " << Deg(phi);
      }
    }
  }
}

// Stick/slip: the sticking contact needs |r_x·r_y|/(ρ² + r_x²), the ratio of the sticking force's
// components (solved here from the limit surface); where that equals μ both modes move alike, and
// the sliding solution's slip opposes its friction exactly where sticking would need more than μ.
TEST(EventPush, StickSlipBoundaryIsWhereTheStickingForceLeavesTheCone) {
  const double a = 45, rho = 28, kappa = 0.1;
  for (const double mu : {0.1, 0.3, 0.6}) {  // all below the most any angle needs here (0.68)
    const Pivot pv{a, kappa, rho, mu};
    int crossings = 0;
    for (double deg = 91; deg < 269; deg += 0.25) {
      const double phi = Rad(deg);
      const Vec2 r(a * std::cos(phi) - kappa, a * std::sin(phi));
      // The sticking force's direction, from the point-velocity map (independent of FrictionNeeded).
      const double rho2 = rho * rho;
      const double m11 = 1 + r.y() * r.y() / rho2, m12 = -r.x() * r.y() / rho2, m22 = 1 + r.x() * r.x() / rho2;
      const double det = m11 * m22 - m12 * m12;
      const double fx = m22 / det, fy = -m12 / det;
      EXPECT_NEAR(pv.FrictionNeeded(phi), std::abs(fy / fx), 1e-12);
      // Sliding with friction σμ along sign(fy): its slip velocity along the jaw has the sign of
      // −σ (friction opposing slip: consistent) exactly when sticking needs more than μ.
      const double sigma = fy >= 0 ? 1 : -1;
      const double omega = pv.Rate(phi, false, sigma);
      const double lambda = 1 + r.y() * omega;  // the core point keeps the jaw's x speed
      const double slip = lambda * sigma * mu + omega * r.x();
      if (std::abs(pv.FrictionNeeded(phi) - mu) > 1e-6) {
        EXPECT_EQ(slip * sigma < 0, pv.FrictionNeeded(phi) > mu) << "mu " << mu << " at " << deg << "°";
      }
      const double next = pv.FrictionNeeded(Rad(deg + 0.25));
      if ((pv.FrictionNeeded(phi) - mu) * (next - mu) < 0) {
        ++crossings;
        // Bisect the boundary and compare the two modes' rates there.
        double lo = phi, hi = Rad(deg + 0.25);
        for (int k = 0; k < 80; ++k) {
          const double mid = 0.5 * (lo + hi);
          ((pv.FrictionNeeded(mid) - mu) * (pv.FrictionNeeded(lo) - mu) > 0 ? lo : hi) = mid;
        }
        EXPECT_NEAR(pv.Rate(lo, true, 0), pv.Rate(lo, false, sigma), 1e-9 * std::abs(pv.Rate(lo, true, 0)));
      }
    }
    EXPECT_GT(crossings, 0) << "mu " << mu;
  }
}

// A push problem with jaws that cannot lose the part and no jaw 2 in reach.
PushProblem OpenProblem(const Polygon& outline, double mu, double theta, double skin = 0) {
  const Vec2 c = OwnCentroid(outline);
  const double d = OwnDiameter(outline);
  PushProblem pb;
  for (const Vec2& v : OwnHull(outline)) pb.hull.push_back(v - c);
  pb.skin = skin;
  pb.mean_radius = NumericMeanRadius(outline, c, 100);
  pb.mu = mu;
  pb.center = Vec2(0, 0);
  pb.theta = theta;
  pb.jaw1_face = -10 * d;
  pb.jaw2_face = 10 * d;
  pb.half_length = 4 * d;
  pb.tip_radius = 1;
  pb.max_travel = 80 * d;
  pb.diameter = d;
  return pb;
}

// Goldberg's push function: the push ends on the local minimum of the radius function reached by
// descending from the start, an edge flush on the face, the centre's foot strictly inside it; for
// every friction.
TEST(EventPush, EndsOnTheRadiusFunctionsLocalMinimumFlushWithTheCentreInside) {
  for (const NamedPolygon& np : AllTestPolygons()) {
    const Vec2 c = OwnCentroid(np.vertices);
    const double d = OwnDiameter(np.vertices);
    const CircleFunction r = [&](double psi) { return OwnRadius(np.vertices, c, psi); };
    const std::vector<double> maxima = LocalMaxima(r);
    for (const double mu : {0.0, 0.3, 1.0}) {
      int checked = 0;
      for (int k = 0; k < 72; ++k) {
        const double theta0 = Rad(5.0 * k + 1.3);
        if (DistanceToNearest(PushPsi(theta0), maxima) < Rad(0.5)) continue;  // on a watershed
        const PushProblem pb = OpenProblem(np.vertices, mu, theta0);
        const PushEnd end = AnalyticPush(pb);
        if (end.kind == PushEnd::Kind::kFallback) continue;  // counted below
        ++checked;
        ASSERT_EQ(end.kind, PushEnd::Kind::kHandOver) << np.name;
        EXPECT_LT(Deg(std::abs(AngleDiff(end.theta, TheoryPushTheta(np.vertices, c, theta0)))), 0.01)
            << np.name << " mu " << mu << " from " << Deg(theta0) << "°";
        // Flush: two hull vertices on the face, and the centre's foot strictly between them.
        std::vector<double> on_face;
        for (const Vec2& v : pb.hull) {
          const Vec2 p = Rotate(v, end.theta) + end.center;
          if (p.x() - end.jaw1_face < 1e-7 * d) on_face.push_back(p.y());
        }
        ASSERT_EQ(on_face.size(), 2u) << np.name << " from " << Deg(theta0) << "°";
        EXPECT_GT(end.center.y(), std::min(on_face[0], on_face[1]));
        EXPECT_LT(end.center.y(), std::max(on_face[0], on_face[1]));
      }
      EXPECT_GT(checked, 50) << np.name << " mu " << mu << ": too many fallbacks";
    }
  }
}

// Mason's stable push, which the event engine carries along instead of stepping Box2D's settle window
// (Box2dEngine::CloseFrom): the analytic push marks an end stable exactly when an edge lies flush on
// jaw 1 with the centre's foot strictly inside it; a push handed over short of that, near jaw 2, is
// not marked.
TEST(EventPush, MarksExactlyTheStableFlushEnds) {
  int stable = 0, unsettled = 0;
  for (const NamedPolygon& np : AllTestPolygons()) {
    const double d = OwnDiameter(np.vertices);
    for (const double mu : {0.0, 0.5}) {
      for (int k = 0; k < 36; ++k) {
        PushProblem pb = OpenProblem(np.vertices, mu, Rad(10.0 * k + 1.3));
        pb.jaw2_face = 0.75 * d;  // near: some pushes reach it before they settle
        pb.jaw2_reach = 0.01 * d;
        const PushEnd end = AnalyticPush(pb);
        if (end.kind == PushEnd::Kind::kFallback) continue;
        std::vector<double> on_face;
        for (const Vec2& v : pb.hull) {
          const Vec2 p = Rotate(v, end.theta) + end.center;
          if (p.x() - end.jaw1_face < 1e-7 * d) on_face.push_back(p.y());
        }
        const bool flush_inside = on_face.size() == 2 &&
                                  end.center.y() > std::min(on_face[0], on_face[1]) &&
                                  end.center.y() < std::max(on_face[0], on_face[1]);
        EXPECT_EQ(end.stable_flush, flush_inside) << np.name << " mu " << mu << " from " << 10 * k + 1.3 << "°";
        (end.stable_flush ? stable : unsettled) += 1;
      }
    }
  }
  EXPECT_GT(stable, 50);
  EXPECT_GT(unsettled, 20);
}

// Carried, not stepped: on the event engine a square the push turns flush is handed to the close
// exactly flush, as the stable push translates it (Mason), where Box2D's settle window leaves its
// solver's residual tilt; and the close from there holds it as Box2D's does.
TEST(EventPush, StablePushIsCarriedExactlyFlushIntoTheClose) {
  const Polygon square = {{0, 0}, {40, 0}, {40, 40}, {0, 40}};
  const Part part = MakePart("square", square);
  const Gripper g = LongJawGripper(OwnDiameter(square), 0.5);
  const Grasp grasp = CentredGrasp(part, 0, 3.0);
  SimulationOptions events;
  events.engine = Engine::kEvents;
  const Scene events_scene(part, g, events), box2d_scene(part, g, Box2dOptions());
  Simulator engine(events_scene), box2d(box2d_scene);
  int checked = 0;
  for (const double start : {-35.0, -20.0, -8.0, 12.0, 20.0, 33.0}) {
    const PoseError error{0, 0, Rad(start)};
    SimulationResult a, b;
    engine.Run(grasp, error, &a);
    ASSERT_FALSE(engine.FellBack()) << start;
    box2d.Run(grasp, error, &b);
    ASSERT_FALSE(a.phases.empty());
    ASSERT_EQ(a.phases[0].name, "push");
    const double tilt = std::remainder(a.phases[0].part_pose.theta, kPi / 2);  // 0: an edge flush on jaw 1
    EXPECT_LT(Deg(std::abs(tilt)), 1e-5) << "from " << start << "°";
    const double box2d_tilt = std::remainder(b.phases[0].part_pose.theta, kPi / 2);
    std::printf("[ carried ] from %+.0f°: tilt at the close's start %.1e° (Box2D's settle window %.1e°)\n", start,
                Deg(std::abs(tilt)), Deg(std::abs(box2d_tilt)));
    EXPECT_EQ(a.outcome, b.outcome) << "from " << start << "°";
    EXPECT_EQ(a.outcome, Outcome::kForceClosure) << "from " << start << "°";
    ++checked;
  }
  EXPECT_EQ(checked, 6);
}

// A square pushed onto its edge, rigidly joined to a small block that lies behind jaw 1's back (its
// centre of mass and ρ̄ given, the same with the block and without). While the block is clear of
// jaw 1 it changes nothing: the push ends as the square's alone, though the square's pushed edge is
// no longer an edge of the hull (the other core feature meeting the face is watched). Where the block
// comes within jaw 1's box (its back and thickness, with the skins) the push is handed to Box2D
// there, not run through it. (The old rule ran every sample with material behind jaw 1's face on
// Box2D from the start.)
PushProblem SquareWithBlockBehind(bool block, double jaw_thickness, double jaw1_face = -20) {
  PushProblem pb;
  const Polygon square{{-5, -5}, {5, -5}, {5, 5}, {-5, 5}}, rear{{-40, 20}, {-35, 20}, {-35, 26}, {-40, 26}};
  pb.pieces = {square};
  if (block) pb.pieces.push_back(rear);
  pb.hull = block ? Polygon{{-5, -5}, {5, -5}, {5, 5}, {-35, 26}, {-40, 26}, {-40, 20}} : square;
  pb.skin = 0.1;
  pb.mean_radius = 4;
  pb.mu = 0.3;
  pb.center = Vec2(0, 0);
  pb.theta = Rad(12);
  pb.jaw1_face = jaw1_face;
  pb.jaw2_face = 100;
  pb.half_length = 25;
  pb.tip_radius = 1;
  pb.max_travel = 1000;
  pb.diameter = 55;
  pb.jaw_thickness = jaw_thickness;
  return pb;
}
// The block's least clearance behind jaw 1's back (less the two skins) at a push state.
double BlockClearance(const PushProblem& pb, const Vec2& c, double theta, double face) {
  double front = -1e9;
  for (const Vec2& v : pb.pieces.at(1)) front = std::max(front, (Rotate(v, theta) + c).x());
  return face - pb.jaw_thickness - 2 * pb.skin - front;
}

TEST(EventPush, MaterialBehindJaw1sBackChangesNothingUntilItReachesTheJaw) {
  const PushEnd alone = AnalyticPush(SquareWithBlockBehind(false, 10));
  ASSERT_EQ(alone.kind, PushEnd::Kind::kHandOver) << alone.reason;
  ASSERT_TRUE(alone.stable_flush);
  ASSERT_NEAR(Deg(AngleDiff(alone.theta, 0)), 0, 1e-9);  // on the square's edge
  // With the block the square's pushed corner is inside the hull: the push on it is integrated (RK4)
  // until the other corner comes onto the face, where the two hold it (Box2D settles it).
  const PushProblem clear_pb = SquareWithBlockBehind(true, 10);
  const PushEnd clear = AnalyticPush(clear_pb);
  ASSERT_EQ(clear.kind, PushEnd::Kind::kHandOver) << clear.reason;
  EXPECT_NEAR(clear.theta, alone.theta, 1e-8);
  EXPECT_NEAR((clear.center - alone.center).norm(), 0, 1e-5);
  EXPECT_NEAR(clear.travel, alone.travel, 1e-5);
  // The block's clearance over the push: at the start and at the end.
  const double start = BlockClearance(clear_pb, clear_pb.center, clear_pb.theta, clear.jaw1_face - clear.travel);
  const double end = BlockClearance(clear_pb, clear.center, clear.theta, clear.jaw1_face);
  ASSERT_GT(start, end) << "the block nears jaw 1 as the square turns flush";
  ASSERT_GT(end, 0);
  // A thicker jaw 1 (starting at contact, its back clear of the block) whose back the block reaches
  // halfway: the push stops exactly there.
  const PushProblem reach_pb =
      SquareWithBlockBehind(true, 10 + end + 0.5 * (start - end), clear.jaw1_face - clear.travel - 1e-9);
  const PushEnd reach = AnalyticPush(reach_pb);
  ASSERT_EQ(reach.kind, PushEnd::Kind::kHandOver) << reach.reason;
  EXPECT_EQ(reach.reason, "the part reaches beside jaw 1's end");
  EXPECT_GT(reach.travel, 0);
  EXPECT_LT(reach.travel, alone.travel);
  EXPECT_NEAR(BlockClearance(reach_pb, reach.center, reach.theta, reach.jaw1_face), 0, 1e-6 * reach_pb.diameter);
}

// The push traced at every multiple of `step` of travel (for step records) and not: the same end,
// bit for bit, and the trace at exactly those travels short of it.
PushEnd Traced(PushProblem pb, double step) {
  const PushEnd plain = AnalyticPush(pb);
  pb.trace_step = step;
  const PushEnd traced = AnalyticPush(pb);
  EXPECT_TRUE(plain.trace.empty());
  EXPECT_EQ(plain.kind, traced.kind);
  EXPECT_EQ(plain.theta, traced.theta);
  EXPECT_EQ(plain.center, traced.center);
  EXPECT_EQ(plain.travel, traced.travel);
  EXPECT_EQ(traced.trace.size(), static_cast<std::size_t>(std::max(0.0, std::ceil(traced.travel / step) - 1)));
  for (std::size_t k = 0; k < traced.trace.size(); ++k) {
    EXPECT_NEAR(traced.trace[k].travel, (k + 1) * step, 1e-12 * pb.diameter) << k;
    EXPECT_NEAR(traced.trace[k].jaw1_face - traced.trace[k].travel, traced.jaw1_face - traced.travel, 1e-9 * pb.diameter) << k;
  }
  return traced;
}

// Checks a trace against a numerical integration (from travel 0 at `theta`, `c`) as it passes each
// traced travel, interpolated there between its steps: the part's angle to `degrees` and its centre
// to `distance`.
struct TraceCheck {
  const PushEnd& end;
  double degrees, distance;
  double last_travel, last_theta;
  Vec2 last_c;
  std::size_t next = 0;
  void At(double travel, double theta, const Vec2& c) {
    for (; next < end.trace.size() && end.trace[next].travel <= travel; ++next) {
      const double w = (end.trace[next].travel - last_travel) / (travel - last_travel);
      const double theta_at = last_theta + w * (theta - last_theta);
      const Vec2 c_at = last_c + w * (c - last_c);
      EXPECT_LT(Deg(std::abs(AngleDiff(theta_at, end.trace[next].theta))), degrees) << "at travel " << travel;
      EXPECT_LT((c_at - end.trace[next].center).norm(), distance) << "at travel " << travel;
    }
    last_travel = travel;
    last_theta = theta;
    last_c = c;
  }
};

// A whole push's closed-form end against a fine numerical integration of the same quasi-static
// model (a forward-Euler walk of the twist on the lowest vertex, re-chosen every step), and the push
// on its way there (its trace).
TEST(EventPush, WholePushMatchesANumericalIntegration) {
  for (const double mu : {0.0, 0.2, 0.6}) {
    for (const double theta0 : {Rad(10), Rad(-37), Rad(101)}) {
      const PushProblem pb = OpenProblem(TrianglePolygon(), mu, theta0, 0.1);
      const PushEnd end = Traced(pb, 0.004 * pb.diameter);
      ASSERT_NE(end.kind, PushEnd::Kind::kFallback) << end.reason;
      ASSERT_GT(end.trace.size(), 20u);
      TraceCheck trace{end, 0.02, 0.02, 0, pb.theta, pb.center};
      // Numerical: forward Euler in jaw travel; the contact is the lowest core point, the mode
      // the one the limit surface allows; at a flush edge it stops if the centre's foot is inside.
      Vec2 c = pb.center;
      double theta = pb.theta;
      const double h = 1e-4, flush = 1e-3;
      const int n = static_cast<int>(pb.hull.size());
      for (int step = 0; step < 4000000; ++step) {
        int low = 0;
        for (int i = 1; i < n; ++i)
          if ((Rotate(pb.hull[i], theta) + c).x() < (Rotate(pb.hull[low], theta) + c).x()) low = i;
        int second = -1;
        for (int i = 0; i < n; ++i)
          if (i != low && (Rotate(pb.hull[i], theta) - Rotate(pb.hull[low], theta)).x() < flush) second = i;
        if (second >= 0) {
          const double y1 = (Rotate(pb.hull[low], theta) + c).y(), y2 = (Rotate(pb.hull[second], theta) + c).y();
          if (c.y() > std::min(y1, y2) && c.y() < std::max(y1, y2)) break;
          if (std::abs(c.y() - y2) < std::abs(c.y() - y1)) low = second;
        }
        const Vec2 r = Rotate(pb.hull[low], theta) - Vec2(pb.skin, 0);
        const double need = std::abs(r.x() * r.y()) / (pb.mean_radius * pb.mean_radius + r.x() * r.x());
        const Twist t = OwnTwist(r, pb.mean_radius, need <= mu, r.x() * r.y() >= 0 ? 1 : -1, mu);
        c += h * Vec2(t.vx, t.vy);
        theta += h * t.omega;
        trace.At((step + 1) * h, theta, c);
      }
      EXPECT_EQ(trace.next, end.trace.size());
      EXPECT_LT(Deg(std::abs(AngleDiff(theta, end.theta))), 0.02) << "mu " << mu << " from " << Deg(theta0);
      EXPECT_NEAR(c.y(), end.center.y(), 0.02) << "mu " << mu << " from " << Deg(theta0);
    }
  }
}


// Jaw 1 as a contact sees it, solved here on its own: the flat face's core segment (x = F − κ,
// |y| ≤ h − R − κ, touching a core point at 2κ) and the tips' circles (centres (F − R, ±(h − R)),
// touching at R + κ). The nearest pair of a hull feature and a jaw feature: the contact's surface
// point and its normal (jaw → part).
struct OwnContact {
  Vec2 point, normal;
  double gap;  // distance less the touching distance
};
OwnContact OwnJawContact(const PushProblem& pb, const Vec2& c, double theta, double face) {
  const double k = pb.skin, r = pb.tip_radius, e = pb.half_length - r - k;
  double best = 1e300;
  OwnContact out{};
  auto offer = [&](const Vec2& core, const Vec2& jaw, double reach) {
    const double gap = (core - jaw).norm() - reach;
    if (gap < best) {
      best = gap;
      out.gap = gap;
      out.normal = (core - jaw).normalized();
      out.point = core - k * out.normal;
    }
  };
  auto nearest = [](const Vec2& p, const Vec2& a, const Vec2& b) {
    const double t = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
    return Vec2(a + t * (b - a));
  };
  const int n = static_cast<int>(pb.hull.size());
  for (int i = 0; i < n; ++i) {
    const Vec2 a = Rotate(pb.hull[i], theta) + c, b = Rotate(pb.hull[(i + 1) % n], theta) + c;
    offer(a, Vec2(face - k, std::clamp(a.y(), -e, e)), 2 * k);
    for (const double side : {-1.0, 1.0}) {
      const Vec2 end(face - k, side * e), tip(face - r, side * (pb.half_length - r));
      offer(nearest(end, a, b), end, 2 * k);
      offer(nearest(tip, a, b), tip, r + k);
    }
  }
  return out;
}

// The twist per unit of jaw travel at a contact with normal n (jaw → part), from the limit surface:
// sticking if the force that makes the contact point move with the jaw lies in the friction cone
// about n, else sliding on the cone's edge against the slip, the contact keeping the jaw's normal speed.
Twist OwnContactTwist(const Vec2& r, const Vec2& n, double rho, double mu) {
  const double rho2 = rho * rho;
  auto point_velocity = [&](const Vec2& f) {
    const double omega = (r.x() * f.y() - r.y() * f.x()) / rho2;
    return Vec2(f.x() - omega * r.y(), f.y() + omega * r.x());
  };
  const Vec2 t(-n.y(), n.x());
  const Vec2 ex = point_velocity(Vec2(1, 0)), ey = point_velocity(Vec2(0, 1));
  const double det = ex.x() * ey.y() - ey.x() * ex.y();
  const Vec2 f(ey.y() / det, -ex.y() / det);  // point_velocity(f) = (1, 0)
  if (f.dot(n) > 0 && std::abs(f.dot(t)) <= mu * f.dot(n))
    return {f.x(), f.y(), (r.x() * f.y() - r.y() * f.x()) / rho2};
  const double sigma = f.dot(t) >= 0 ? 1 : -1;
  const Vec2 g = n + sigma * mu * t;
  const double lambda = n.x() / point_velocity(g).dot(n);
  return {lambda * g.x(), lambda * g.y(), lambda * (r.x() * g.y() - r.y() * g.x()) / rho2};
}

// A problem whose first contact is on jaw 1's upper tip: a square turned so that one corner leads,
// placed with that corner at `corner_y` (the tip's circle spans h − R < y < h).
PushProblem TipProblem(double mu, double theta, double corner_y) {
  const Polygon square{{-20, -20}, {20, -20}, {20, 20}, {-20, 20}};
  PushProblem pb = OpenProblem(square, mu, theta, 0.14);
  pb.half_length = 30;
  pb.tip_radius = 5;
  int lead = 0;
  for (int i = 1; i < 4; ++i)
    if (Rotate(pb.hull[i], theta).x() < Rotate(pb.hull[lead], theta).x()) lead = i;
  pb.center = Vec2(0, corner_y - Rotate(pb.hull[lead], theta).y());
  pb.jaw2_face = 80;  // within reach after some push: the push ends by handing over near jaw 2
  pb.jaw2_reach = 0.5;
  return pb;
}

// A push that starts on jaw 1's rounded tip (a corner on the circle, then the corner or an edge
// rolling on it, possibly back onto the face) against an RK4 integration of the same quasi-static
// model with a far finer step, its contact found here from the geometry alone.
TEST(EventPush, TipContactPushMatchesANumericalIntegration) {
  int checked = 0;
  for (const double mu : {0.0, 0.2, 0.6}) {
    for (const double theta0 : {Rad(20), Rad(35), Rad(-25)}) {
      for (const double corner_y : {26.0, 28.5}) {
        const PushProblem pb = TipProblem(mu, theta0, corner_y);
        const PushEnd end = Traced(pb, 0.004 * pb.diameter);
        if (end.reason.find("crease") != std::string::npos) continue;  // counted, not solved
        ASSERT_EQ(end.kind, PushEnd::Kind::kHandOver) << end.reason << " mu " << mu << " from " << Deg(theta0);
        ++checked;
        // The first contact: jaw 1's face where the hull first meets it, by bisection.
        double lo = pb.jaw1_face, hi = 0;
        for (int b = 0; b < 200; ++b) {
          const double mid = 0.5 * (lo + hi);
          (OwnJawContact(pb, pb.center, pb.theta, mid).gap > 0 ? lo : hi) = mid;
        }
        Vec2 c = pb.center;
        double theta = pb.theta, face = hi;
        auto rate = [&](const Vec2& cc, double th, double f) {
          const OwnContact k = OwnJawContact(pb, cc, th, f);
          return OwnContactTwist(k.point - cc, k.normal, pb.mean_radius, mu);
        };
        // 400 steps per 0.004·d (1,000 per step of the solver's RK4): the difference shrinks as
        // 1/steps (the fixed step runs through the mode and feature changes the solver stops at).
        const int steps = static_cast<int>(std::ceil(end.travel / (0.004 * pb.diameter) * 400));
        const double h = end.travel / steps;
        TraceCheck trace{end, 5e-4, 2e-4, 0, pb.theta, pb.center};
        for (int i = 0; i < steps; ++i) {
          const Twist k1 = rate(c, theta, face);
          const Twist k2 = rate(c + 0.5 * h * Vec2(k1.vx, k1.vy), theta + 0.5 * h * k1.omega, face + 0.5 * h);
          const Twist k3 = rate(c + 0.5 * h * Vec2(k2.vx, k2.vy), theta + 0.5 * h * k2.omega, face + 0.5 * h);
          const Twist k4 = rate(c + h * Vec2(k3.vx, k3.vy), theta + h * k3.omega, face + h);
          c += h / 6 * Vec2(k1.vx + 2 * k2.vx + 2 * k3.vx + k4.vx, k1.vy + 2 * k2.vy + 2 * k3.vy + k4.vy);
          theta += h / 6 * (k1.omega + 2 * k2.omega + 2 * k3.omega + k4.omega);
          face += h;
          trace.At((i + 1) * h, theta, c);
        }
        EXPECT_EQ(trace.next, end.trace.size());
        EXPECT_NEAR(face, end.jaw1_face, 1e-9) << "mu " << mu << " from " << Deg(theta0);
        EXPECT_LT(Deg(std::abs(AngleDiff(theta, end.theta))), 5e-4) << "mu " << mu << " from " << Deg(theta0) << " y " << corner_y;
        EXPECT_LT((c - end.center).norm(), 2e-4) << "mu " << mu << " from " << Deg(theta0) << " y " << corner_y;
      }
    }
  }
  EXPECT_GE(checked, 14);
}

// A corner rolling over jaw 1's tip until the square's edge lies on the face's line: the tip step
// that meets the face there is cut by regula falsi on that pair's gap (the face's clearance of the
// edge's far end), to a bracket of 2·10⁻¹² d in travel, and the part comes to rest on the edge (a
// stable flush, its centre's foot inside). The closed-form root: the edge exactly on the line, the
// angle a multiple of 90°; the ends meet it to far below the 10⁻⁹ d at which the solver calls an
// edge flush.
TEST(EventPush, TipPushEndsWithTheEdgeFlushWhereTheRootIs) {
  int flush = 0;
  for (const double mu : {0.0, 0.2, 0.6, 1.0}) {
    for (const double theta0 : {Rad(5), Rad(10), Rad(20), Rad(35), Rad(-10), Rad(-25)}) {
      for (const double corner_y : {25.5, 26.0, 27.0, 28.5}) {
        PushProblem pb = TipProblem(mu, theta0, corner_y);
        pb.jaw2_face = 400;  // far: the push ends on the part itself
        const PushEnd end = AnalyticPush(pb);
        if (end.kind != PushEnd::Kind::kHandOver || !end.stable_flush) continue;
        ++flush;
        const double quarter = std::remainder(end.theta, kPi / 2);
        EXPECT_LT(std::abs(quarter) * 40, 1e-10 * pb.diameter) << "mu " << mu << " from " << Deg(theta0) << " y " << corner_y;
        // The edge on jaw 1's face: both its ends at the face (through both skins).
        double lowest = std::numeric_limits<double>::infinity(), second = lowest;
        for (const Vec2& v : pb.hull) {
          const double x = Rotate(v, end.theta).x() + end.center.x();
          if (x < lowest) {
            second = lowest;
            lowest = x;
          } else if (x < second) {
            second = x;
          }
        }
        EXPECT_NEAR(lowest - pb.skin, end.jaw1_face, 1e-10 * pb.diameter);
        EXPECT_NEAR(second - pb.skin, end.jaw1_face, 1e-10 * pb.diameter);
      }
    }
  }
  EXPECT_GE(flush, 40);  // 60 of the 96 starts
}

// Moving and turning the part and the grasp together changes nothing: the same outcome, the same
// pushes solved (or handed to Box2D), the same final contacts relative to the jaws, on the event engine
// (to Box2D's single precision).
TEST(EventPush, InvariantUnderMovingPartAndGraspTogether) {
  SimulationOptions options;
  options.engine = Engine::kEvents;
  const Polygon tape = TapeDispenserPolygon();
  const double turn = Rad(33), shift_x = 120, shift_y = -45;
  Polygon moved;
  for (const Vec2& v : tape) moved.push_back(Rotate(v, turn) + Vec2(shift_x, shift_y));
  const Part part = MakePart("tape", tape), moved_part = MakePart("moved", moved);
  const Scene scene(part, StandardGripper(), options), moved_scene(moved_part, StandardGripper(), options);
  Simulator sim(scene), moved_sim(moved_scene);
  Grasp grasp;
  grasp.center = Vec2(75, 30);  // the default scenario's grasp
  grasp.angle = 0;
  grasp.opening = 180;
  Grasp moved_grasp = grasp;
  moved_grasp.center = Rotate(grasp.center, turn) + Vec2(shift_x, shift_y);
  moved_grasp.angle = grasp.angle + turn;
  std::mt19937_64 rng(7);
  std::normal_distribution<double> normal;
  int analytic = 0;
  for (int k = 0; k < 40; ++k) {
    const PoseError error{0, 10 * normal(rng), Rad(10) * normal(rng)};
    SimulationResult a, b;
    sim.Run(grasp, error, &a);
    moved_sim.Run(moved_grasp, error, &b);
    EXPECT_EQ(a.outcome, b.outcome) << k;
    EXPECT_EQ(sim.FellBack(), moved_sim.FellBack()) << k;
    analytic += sim.FellBack() ? 0 : 1;
    ASSERT_EQ(a.phases.size(), b.phases.size());
    for (std::size_t p = 0; p < a.phases.size(); ++p) {
      EXPECT_NEAR(AngleDiff(a.phases[p].part_pose.theta, b.phases[p].part_pose.theta + turn), 0, 1e-4) << k;
      EXPECT_NEAR(a.phases[p].jaw1_x, b.phases[p].jaw1_x, 1e-3) << k;
      EXPECT_NEAR(a.phases[p].jaw2_x, b.phases[p].jaw2_x, 1e-3) << k;
    }
    EXPECT_NEAR(a.jaw_separation, b.jaw_separation, 1e-3) << k;
  }
  EXPECT_GT(analytic, 20);
}

// Box2D and the event engine on the same random starts of one grasp (dy ~ N(0, dy_std), dθ ~
// N(0, dtheta_std)): how many outcomes agree, how many starts the event engine solved itself (the
// others fell back), and on those the push's final angle difference [°], sorted.
struct EngineAgreement {
  int same = 0, solved = 0;
  std::vector<double> push_differences;
  double MedianPushDifference() const { return push_differences[push_differences.size() / 2]; }
};
EngineAgreement CompareWithBox2d(const Part& part, const Grasp& grasp, int n, unsigned seed, double dy_std,
                                 double dtheta_std_deg) {
  SimulationOptions events;
  events.engine = Engine::kEvents;
  const Scene box2d_scene(part, StandardGripper(), Box2dOptions()), events_scene(part, StandardGripper(), events);
  Simulator box2d(box2d_scene), engine(events_scene);
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> normal;
  EngineAgreement r;
  for (int k = 0; k < n; ++k) {
    const PoseError error{0, dy_std * normal(rng), Rad(dtheta_std_deg) * normal(rng)};
    SimulationResult a, b;
    box2d.Run(grasp, error, &a);
    engine.Run(grasp, error, &b);
    r.same += a.outcome == b.outcome;
    if (engine.FellBack()) continue;
    ++r.solved;
    if (!a.phases.empty() && !b.phases.empty())
      r.push_differences.push_back(Deg(std::abs(AngleDiff(a.phases[0].part_pose.theta, b.phases[0].part_pose.theta))));
  }
  std::sort(r.push_differences.begin(), r.push_differences.end());
  return r;
}

// The tape dispenser's grasp of these tests: across its centroid at 0°, 170 mm open.
Grasp TapeGrasp(const Part& part) {
  Grasp grasp;
  grasp.center = part.centroid;
  grasp.angle = 0;
  grasp.opening = 170;
  return grasp;
}

// The event engine against Box2D on common starts of the tape dispenser: the same outcomes but for
// a few near a watershed, and the push's final angle within Box2D's own resolution.
TEST(EventPush, AgreesWithBox2dOnCommonStarts) {
  const Part part = MakePart("tape", TapeDispenserPolygon());
  const Grasp grasp = TapeGrasp(part);
  const int n = 200;
  const EngineAgreement r = CompareWithBox2d(part, grasp, n, 11, 8, 5);
  ASSERT_GT(r.solved, n / 2);
  EXPECT_GE(r.same, n - 3);
  EXPECT_LT(r.MedianPushDifference(), 0.05);
}

// The event engine's step records (for animations): optional and changing nothing, one a step of
// travel numbered as the steps Box2D would take, and the push in them at each step where Box2D's own
// steps have it, within Box2D's resolution.
TEST(EventPush, StepRecordsShowThePushWhereBox2dStepsIt) {
  const Part part = MakePart("tape", TapeDispenserPolygon());
  const Grasp grasp = TapeGrasp(part);
  SimulationOptions events;
  events.engine = Engine::kEvents;
  const Scene box2d_scene(part, StandardGripper(), Box2dOptions()), events_scene(part, StandardGripper(), events);
  Simulator box2d(box2d_scene), engine(events_scene);
  std::mt19937_64 rng(5);
  std::normal_distribution<double> normal;
  std::vector<double> turn_differences;  // [°], at every push step both engines record
  int solved = 0;
  for (int k = 0; k < 100; ++k) {
    const PoseError error{0, 8 * normal(rng), Rad(5) * normal(rng)};
    SimulationResult stepped, plain, recorded;
    box2d.Run(grasp, error, &stepped, nullptr, true);
    engine.Run(grasp, error, &plain);
    engine.Run(grasp, error, &recorded, nullptr, true);
    solved += engine.FellBack() ? 0 : 1;
    EXPECT_TRUE(plain.step_records.empty());
    EXPECT_EQ(plain.outcome, recorded.outcome) << k;
    EXPECT_EQ(plain.steps, recorded.steps) << k;
    ASSERT_EQ(plain.phases.size(), recorded.phases.size()) << k;
    for (std::size_t p = 0; p < plain.phases.size(); ++p) {
      EXPECT_EQ(plain.phases[p].part_pose.theta, recorded.phases[p].part_pose.theta) << k;
      EXPECT_EQ(plain.phases[p].part_pose.y, recorded.phases[p].part_pose.y) << k;
    }
    ASSERT_EQ(recorded.step_records.size(), static_cast<std::size_t>(recorded.steps)) << k;
    for (std::size_t i = 0; i < recorded.step_records.size(); ++i) {
      const PhaseRecord& r = recorded.step_records[i];
      EXPECT_EQ(r.steps, static_cast<int>(i) + 1) << k;
      if (i > 0 && r.name == "push") EXPECT_NEAR(r.jaw1_x - recorded.step_records[i - 1].jaw1_x, 0.004 * part.diameter, 0.01 * part.diameter) << k << " step " << i;
      if (i < stepped.step_records.size() && r.name == "push" && stepped.step_records[i].name == "push")
        turn_differences.push_back(Deg(std::abs(AngleDiff(r.part_pose.theta, stepped.step_records[i].part_pose.theta))));
    }
    if (!recorded.phases.empty()) {
      EXPECT_EQ(recorded.step_records.back().part_pose.theta, recorded.phases.back().part_pose.theta) << k;
      EXPECT_EQ(recorded.step_records.back().jaw1_x, recorded.phases.back().jaw1_x) << k;
    }
  }
  ASSERT_GT(solved, 50);
  std::sort(turn_differences.begin(), turn_differences.end());
  ASSERT_GT(turn_differences.size(), 300u);
  // The bars for the push's end, at every step (measured: median 0.010°, p99 0.30°).
  EXPECT_LT(turn_differences[turn_differences.size() / 2], 0.05);
  EXPECT_LT(turn_differences[turn_differences.size() * 99 / 100], 0.5);
}

// The event engine against Box2D where the push meets jaw 1's rounded tips: a rectangle and a
// triangle longer than the jaw, grasped across (their pushed edge overhangs the jaw, so the first
// contact is a tip on the edge or a corner on a tip; stage 1 handed every one of these to Box2D).
// The same outcomes but for a few, few fallbacks, the push's final angle within Box2D's resolution.
TEST(EventPush, AgreesWithBox2dWhereThePushMeetsJaw1sTips) {
  const Polygon rectangle{{0, 0}, {120, 0}, {120, 40}, {0, 40}}, triangle{{0, 0}, {100, 0}, {50, 80}};
  for (const auto& [outline, opening] : {std::pair{rectangle, 100.0}, std::pair{triangle, 120.0}}) {
    const Part part = MakePart("long", outline);
    Grasp grasp;
    grasp.center = part.centroid;
    grasp.angle = Rad(90);
    grasp.opening = opening;
    const int n = 100;
    const EngineAgreement r = CompareWithBox2d(part, grasp, n, 5, 6, 5);
    ASSERT_FALSE(r.push_differences.empty());
    EXPECT_LE(n - r.solved, n / 20) << part.name;
    EXPECT_GE(r.same, n - 2) << outline.size();
    EXPECT_LT(r.MedianPushDifference(), 0.05) << outline.size();
  }
}

// A chevron whose V notch (90 wide) swallows the jaw (60 long): its hull's bottom edge spans the notch,
// so the jaw's two tips meet the notch's two sides. The push rocks the part from one tip to the other
// until both touch; vertices beside the jaw's ends, behind the face's line, are not on it (they used
// to be taken for a flush edge, and the push cycled between the tips to "too many pivots" on every
// start). Now the push is solved, with Box2D's outcomes and final push angles.
TEST(EventPush, AChevronOnBothTipsIsPushedWithoutCycling) {
  const Part part = MakePart("chevron", {{0, 0}, {45, 25}, {90, 0}, {90, 30}, {45, 55}, {0, 30}});
  Grasp grasp;
  grasp.center = part.centroid;
  grasp.angle = Rad(90);
  grasp.opening = 100;
  const int n = 40;
  const EngineAgreement r = CompareWithBox2d(part, grasp, n, 17, 3, 3);
  EXPECT_GE(r.solved, n - 2);
  EXPECT_EQ(r.same, n);
  ASSERT_FALSE(r.push_differences.empty());
  EXPECT_LT(r.MedianPushDifference(), 0.05);
}

// A kite grasped at 30° turns ~44° in the push, until a vertex sits in the crease between jaw 1's
// face and its tip (two contacts, one sliding). The solver does not go past that event; Box2D pushes
// on from its exact state rather than running the sample from the start (which it did for 42% of
// these starts before): every start is the engine's, with Box2D's outcomes, and the push's final
// angle as near the reference's as Box2D's own.
TEST(EventPush, AKiteInJaw1sCreaseIsPushedOnFromThereNotRunFromTheStart) {
  const Part part = MakePart("kite", {{0, 0}, {70, -20}, {110, 10}, {60, 45}});
  Grasp grasp;
  grasp.center = part.centroid;
  grasp.angle = Rad(30);
  grasp.opening = 160;
  SimulationOptions events, reference;
  events.engine = Engine::kEvents;
  reference.accuracy = Accuracy::kReference;
  const Scene box2d_scene(part, StandardGripper(), Box2dOptions()), events_scene(part, StandardGripper(), events),
      reference_scene(part, StandardGripper(), reference);
  Simulator box2d(box2d_scene), engine(events_scene), converged(reference_scene);
  std::mt19937_64 rng(23);
  std::normal_distribution<double> normal;
  const int n = 40;
  int same = 0;
  std::vector<double> box2d_off, events_off;  // |push angle − the reference's| [°]
  for (int k = 0; k < n; ++k) {
    const PoseError error{0, 6 * normal(rng), Rad(5) * normal(rng)};
    SimulationResult a, b, ref;
    box2d.Run(grasp, error, &a);
    engine.Run(grasp, error, &b);
    converged.Run(grasp, error, &ref);
    EXPECT_FALSE(engine.FellBack()) << k;
    same += a.outcome == b.outcome;
    const double theta = ref.phases.at(0).part_pose.theta;
    box2d_off.push_back(Deg(std::abs(AngleDiff(a.phases.at(0).part_pose.theta, theta))));
    events_off.push_back(Deg(std::abs(AngleDiff(b.phases.at(0).part_pose.theta, theta))));
  }
  EXPECT_GE(same, n - 1);
  std::sort(box2d_off.begin(), box2d_off.end());
  std::sort(events_off.begin(), events_off.end());
  // Medians: Box2D 0.07°, the events engine 0.03° (its push exact up to the crease).
  EXPECT_LT(events_off[n / 2], 0.05);
  EXPECT_LE(events_off[n / 2], box2d_off[n / 2]);
}

}  // namespace
}  // namespace pushgrasp
