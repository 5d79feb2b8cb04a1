// The push in closed form (docs/physics.md, "The event engine's push" derives every formula here).
//
// While jaw 1 alone touches the part, the part pivots on one vertex of its contact hull; the twist
// follows the ellipsoidal limit surface, (v, ω) ∝ (f, τ/ρ̄²), about the centre of mass (this model's
// centre of friction). A pivot's angle φ (of the vertex's offset from the centre) moves monotonically,
// so every segment is solved in φ: the travel s(φ) in closed form, the pose from it, and the events
// (the next vertex flush, stick ↔ slip, the contact nearing a tip, jaw 2) as the first φ where an
// event's predicate turns true, bracketed on a grid of φ and bisected to the last bit.
#include "event_push.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace pushgrasp {
namespace {

constexpr double kPi = std::numbers::pi;
// Tolerances, in part diameters.
constexpr double kTipMargin = 0.01;  // a contact this close to a jaw's rounded tip, or hull material
                                     // this close to jaw 2's end beside its flat face: Box2D decides
constexpr double kFootBand = 0.0005;  // a flush edge whose centre of mass projects this close to an end
                                      // is on a watershed (Box2D's solver decides it there)
constexpr double kOnFace = 1e-9;      // a second vertex this close to the face is on it (a flush edge)
constexpr int kMaxSegments = 64;      // more pivots than any hull needs: something is cycling
constexpr int kBracketGrid = 64;      // the events are bracketed on this many steps of φ per segment
constexpr int kBisections = 64;       // halvings of a bracket: to the last bit of φ

int Sign(double v) { return v > 0 ? 1 : v < 0 ? -1 : 0; }

// ∫ dψ / (q + p·sin ψ) for p > |q| (no constant): with t = tan(ψ/2) and W = √(p² − q²),
// (1/W)·ln|(t + q/(p + W)) / (q·t + p + W)|, written in 1/t where |t| > 1 so that ψ = π is finite.
double SlidingIntegral(double psi, double q, double p) {
  const double w = std::sqrt(p * p - q * q);
  const double c1 = q / (p + w), c2 = p + w;
  const double t = std::tan(0.5 * psi);
  if (std::abs(t) <= 1) return (std::log(std::abs(t + c1)) - std::log(std::abs(q * t + c2))) / w;
  const double u = 1 / t;
  return (std::log(std::abs(1 + c1 * u)) - std::log(std::abs(q + c2 * u))) / w;
}

// The smallest step dir·Δ > 0 from `from` to an angle congruent to `to` (mod `period`).
double StepTo(double from, double to, int dir, double period) {
  double d = std::fmod(dir * (to - from), period);
  if (d <= 0) d += period;
  return dir * d;
}

}  // namespace

double Pivot::FrictionNeeded(double phi) const {
  const double rx = a * std::cos(phi) - kappa, ry = a * std::sin(phi);
  return std::abs(rx * ry) / (rho * rho + rx * rx);
}

double Pivot::Rate(double phi, bool sticking, double sigma) const {
  const double rx = a * std::cos(phi) - kappa, ry = a * std::sin(phi);
  if (sticking) return -ry / (rho * rho + rx * rx + ry * ry);
  const double t = sigma * mu * rx - ry;
  return t / (rho * rho - ry * t);
}

double Pivot::Travel(double phi0, double phi, bool sticking, double sigma) const {
  if (sticking) {
    // ds/dφ = −(ρ̄² + a² + κ² − 2aκ·cos φ) / (a·sin φ)
    const double b = rho * rho + a * a + kappa * kappa;
    return -b / a * (std::log(std::abs(std::tan(0.5 * phi))) - std::log(std::abs(std::tan(0.5 * phi0)))) +
           2 * kappa * (std::log(std::abs(std::sin(phi))) - std::log(std::abs(std::sin(phi0))));
  }
  // ds/dφ = ρ̄²/T − a·sin φ, T = σμ(a·cos φ − κ) − a·sin φ = −(q + p·sin(φ − β)),
  // q = σμκ, p = a·√(1 + μ²), β = atan(σμ).
  const double q = sigma * mu * kappa, p = a * std::sqrt(1 + mu * mu), beta = std::atan(sigma * mu);
  return -rho * rho * (SlidingIntegral(phi - beta, q, p) - SlidingIntegral(phi0 - beta, q, p)) +
         a * (std::cos(phi) - std::cos(phi0));
}

PushEnd AnalyticPush(const PushProblem& pb) {
  PushEnd end;
  auto fallback = [&](const char* why) {
    end.kind = PushEnd::Kind::kFallback;
    end.reason = why;
    return end;
  };
  // Box2D pushes on from this exact state (docs/physics.md, "Engines").
  auto hand_over = [&](const Vec2& center, double theta, double face, double travel, int segments) {
    end.kind = PushEnd::Kind::kHandOver;
    end.center = center;
    end.theta = theta;
    end.jaw1_face = face;
    end.travel = travel;
    end.segments = segments;
    return end;
  };
  const Polygon& hull = pb.hull;
  const int n = static_cast<int>(hull.size());
  const double d = pb.diameter, kappa = pb.skin, mu = pb.mu;
  const double flat = pb.half_length - pb.tip_radius - kTipMargin * d;  // a contact's |y| stays under it
  const double strip = pb.half_length + kTipMargin * d;                 // jaw 2 watched within |y| <= it
  const double face_end = pb.half_length - pb.tip_radius - pb.skin;     // where the flat face's contacts end
  if (n < 3 || !(pb.mean_radius > 0) || flat <= 0) return fallback("degenerate part or jaws");

  // The state: the centre of mass, the angle, jaw 1's face, the travel since first contact.
  Vec2 c = pb.center;
  double theta = pb.theta, face = 0, travel = 0;
  auto placed = [&](int i, const Vec2& center, double angle) -> Vec2 { return Rotate(hull[i], angle) + center; };

  // Jaw 2's clearance: its face less the farthest core point (plus skin) of the hull clipped to the
  // strip it spans, widened by the margin (whatever feature of jaw 2 that point would meet).
  auto jaw2_gap = [&](const Vec2& center, double angle) {
    double best = -std::numeric_limits<double>::infinity();
    Vec2 prev = placed(n - 1, center, angle);
    for (int i = 0; i < n; ++i) {
      const Vec2 v = placed(i, center, angle);
      if (std::abs(v.y()) <= strip) best = std::max(best, v.x());
      for (const double border : {-strip, strip})
        if ((prev.y() - border) * (v.y() - border) < 0)
          best = std::max(best, prev.x() + (v.x() - prev.x()) * (border - prev.y()) / (v.y() - prev.y()));
      prev = v;
    }
    return std::isfinite(best) ? pb.jaw2_face - (best + kappa) : std::numeric_limits<double>::infinity();
  };

  // First contact: the hull's lowest x.
  int pivot = 0;
  for (int i = 1; i < n; ++i)
    if (placed(i, c, theta).x() < placed(pivot, c, theta).x()) pivot = i;
  face = placed(pivot, c, theta).x() - kappa;
  if (face < pb.jaw1_face) return fallback("the part reaches behind jaw 1's face at the start");
  if (jaw2_gap(c, theta) <= pb.jaw2_reach) return fallback("the part starts within reach of jaw 2");
  int lifted = -1;  // a vertex just lifted off the face by the pivot (not its next flush)

  for (int segment = 0; segment < kMaxSegments; ++segment) {
    end.segments = segment;
    // The vertices on the face: the pivot, and a second one if an edge is flush.
    int flush = -1;
    for (int i = 0; i < n; ++i)
      if (i != pivot && placed(i, c, theta).x() - kappa - face < kOnFace * d) {
        if (flush >= 0) return fallback("three vertices on jaw 1's face");
        flush = i;
      }
    const double pivot_y = placed(pivot, c, theta).y();
    if (std::abs(pivot_y) > flat) return fallback("a contact near jaw 1's tip");
    if (flush >= 0) {
      // An edge reaching past the flat face's end touches it up to there (and the tip's circle at
      // its top): the contacts span the edge clipped to the face, as Box2D's face contacts do.
      const double other_y = placed(flush, c, theta).y();
      const bool overhangs = std::abs(other_y) > flat;
      const double reach = overhangs ? std::copysign(std::min(std::abs(other_y), face_end), other_y) : other_y;
      const double lo = std::min(pivot_y, reach), hi = std::max(pivot_y, reach);
      if (c.y() > lo + kFootBand * d && c.y() < hi - kFootBand * d) {
        // Mason's stable push: the part rests on the edge, and is pushed on with it (Box2D's settle
        // window, which also gives its solver the contacts' history).
        return hand_over(c, theta, face, travel, segment + 1);
      }
      if (c.y() >= lo - kFootBand * d && c.y() <= hi + kFootBand * d)
        return fallback("a flush edge on a watershed");
      // The part tips onto the end nearer its centre of mass; the other end lifts.
      const bool other_nearer = std::abs(c.y() - other_y) < std::abs(c.y() - pivot_y);
      if (other_nearer && overhangs) return fallback("a part tipping over jaw 1's tip");
      lifted = other_nearer ? pivot : flush;
      if (other_nearer) pivot = flush;
    }

    // The pivot's angle φ and its mode.
    const Vec2 w0 = Rotate(hull[pivot], theta);
    const Pivot pv{w0.norm(), kappa, pb.mean_radius, mu};
    const double phi0 = std::atan2(w0.y(), w0.x());
    if (std::abs(w0.y()) < kOnFace * d) return fallback("balanced on a vertex");
    const int stick_dir = Sign(pv.Rate(phi0, true, 0));
    // At a mode change the need equals μ: the mode is the one just past it.
    const double probe = std::abs(pv.FrictionNeeded(phi0) - mu) <= 1e-12 * (1 + mu) ? phi0 + stick_dir * 1e-7 : phi0;
    const bool sticking = pv.FrictionNeeded(probe) <= mu;
    const double rx = pv.a * std::cos(probe) - kappa, ry = pv.a * std::sin(probe);
    const double sigma = sticking ? 0.0 : Sign(rx * ry);
    auto jammed = [&](double phi) {  // a sliding pivot whose limit surface gives no compressive push
      if (sticking) return false;
      const double sy = pv.a * std::sin(phi), t = sigma * mu * (pv.a * std::cos(phi) - kappa) - sy;
      return pb.mean_radius * pb.mean_radius - sy * t <= 0;
    };
    if (jammed(phi0)) return fallback("a sliding contact that jams");
    const int dir = Sign(pv.Rate(phi0, sticking, sigma));
    if (dir == 0) return fallback("a pivot that does not turn");
    if (lifted >= 0) {  // the lifted end must rise off the face under this pivot's turn
      const Vec2 e = placed(lifted, c, theta) - placed(pivot, c, theta);
      if (-e.y() * dir <= 0) return fallback("a flush edge whose ends do not part");
    }

    // How far φ can go: the next neighbour flush, or the asymptote where the pivot stops turning.
    double phi_end = std::numeric_limits<double>::quiet_NaN();
    for (const int j : {(pivot + 1) % n, (pivot + n - 1) % n}) {
      if (j == lifted) continue;
      const Vec2 e = Rotate(hull[j] - hull[pivot], theta);
      const double gamma = std::atan2(e.y(), e.x());
      const double phi = phi0 + StepTo(gamma, dir * kPi / 2, dir, 2 * kPi);
      if (std::isnan(phi_end) || dir * (phi - phi_end) < 0) phi_end = phi;
    }
    double asymptote;
    if (sticking) {
      asymptote = phi0 + StepTo(phi0, 0, dir, kPi);  // r_y = 0
    } else {
      const double q = sigma * mu * kappa, p = pv.a * std::sqrt(1 + mu * mu), beta = std::atan(sigma * mu);
      const double psi1 = std::asin(-q / p), psi0 = phi0 - beta;  // T = 0
      asymptote = phi0 + dir * std::min(std::abs(StepTo(psi0, psi1, dir, 2 * kPi)),
                                        std::abs(StepTo(psi0, kPi - psi1, dir, 2 * kPi)));
    }
    const bool reaches_flush = dir * (phi_end - asymptote) < 0;
    const double phi_limit = reaches_flush ? phi_end : asymptote - dir * 1e-9;

    // The pose at φ, in closed form.
    const Vec2 c0 = c;
    const double theta0 = theta, face0 = face, travel0 = travel, qy0 = placed(pivot, c, theta).y();
    struct State {
      Vec2 c{0, 0};
      double theta = 0, face = 0, travel = 0, qy = 0;
    };
    auto at = [&](double phi) {
      State st;
      const double ds = pv.Travel(phi0, phi, sticking, sigma);
      st.face = face0 + ds;
      st.travel = travel0 + ds;
      st.theta = theta0 + (phi - phi0);
      const Vec2 w = pv.a * Direction(phi);
      if (sticking) {  // the contact's material point moves with the jaw: the core rolls on its skin
        st.qy = qy0 + kappa * (phi - phi0);
        st.c = Vec2(st.face + kappa - w.x(), st.qy - w.y());
      } else {  // the centre moves along the force, on the friction cone's edge
        const double cx = st.face + kappa - w.x();
        st.c = Vec2(cx, c0.y() + sigma * mu * (cx - c0.x()));
        st.qy = st.c.y() + w.y();
      }
      return st;
    };
    // The events as predicates of φ, false at φ0.
    enum Event { kMode, kTip, kJaw2, kBudget, kJam, kEvents };
    auto happened = [&](int event, double phi) {
      switch (event) {
        case kMode: return sticking ? pv.FrictionNeeded(phi) > mu : pv.FrictionNeeded(phi) <= mu;
        case kTip: return std::abs(at(phi).qy) > flat;
        case kJaw2: {
          const State st = at(phi);
          return jaw2_gap(st.c, st.theta) <= pb.jaw2_reach;
        }
        case kBudget: return at(phi).travel > pb.max_travel;
        case kJam: return jammed(phi);
      }
      return false;
    };
    double prev = phi0, hit = phi_limit;
    int event = -1;
    for (int k = 1; k <= kBracketGrid && event < 0; ++k) {
      const double phi = phi0 + (phi_limit - phi0) * k / kBracketGrid;
      for (int e = 0; e < kEvents; ++e) {
        if (!happened(e, phi)) continue;
        double lo = prev, hi = phi;  // the predicate is false at lo, true at hi
        for (int b = 0; b < kBisections; ++b) {
          const double mid = 0.5 * (lo + hi);
          if (mid == lo || mid == hi) break;
          (happened(e, mid) ? hi : lo) = mid;
        }
        if (event < 0 || dir * (hi - hit) < 0) {
          event = e;
          hit = hi;
        }
      }
      prev = phi;
    }
    if (event < 0 && !reaches_flush) return fallback("a pivot that tends to rest on no event");
    // Where the pivot ends (at a flush: the edge exactly vertical).
    const State st = at(event < 0 ? phi_end : hit);
    c = st.c;
    theta = st.theta;
    face = st.face;
    travel = st.travel;
    if (!std::isfinite(travel) || !std::isfinite(c.x()) || !std::isfinite(c.y())) return fallback("a singular segment");
    switch (event) {
      case -1:
        lifted = -1;  // the neighbour is on the face (its edge vertical): the loop's flush test finds it
        break;
      case kMode: lifted = -1; break;
      case kTip: return fallback("a contact slides to jaw 1's tip");
      case kJaw2:  // Box2D makes the contact (with any feature of jaw 2)
        return hand_over(c, theta, face, travel, segment + 1);
      case kBudget: return fallback("the push outlasts the step budget");
      case kJam: return fallback("a sliding contact that jams");
    }
  }
  return fallback("too many pivots");
}

}  // namespace pushgrasp
