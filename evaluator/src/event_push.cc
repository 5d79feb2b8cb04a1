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

#include "quasi_static.h"
#include "turn.h"

namespace pushgrasp {
namespace {

constexpr double kPi = std::numbers::pi;
// Tolerances, in part diameters.
constexpr double kTipMargin = 0.01;  // hull material this close to jaw 2's end beside its flat face:
                                     // Box2D decides
constexpr double kFootBand = 0.0005;  // a flush edge whose centre of mass projects this close to an end
                                      // is on a watershed (Box2D's solver decides it there)
constexpr double kOnFace = 1e-9;      // a second vertex this close to the face is on it (a flush edge)
constexpr int kMaxSegments = 64;      // more pivots than any hull needs: something is cycling
constexpr int kBracketGrid = 32;      // the events are bracketed on this many steps of φ per segment
constexpr int kBisections = 64;       // halvings of a bracket: to the last bit of φ
constexpr double kOffTipNormal = 1e-6;  // a tip contact whose normal's x is this small: off the tip
constexpr double kTipStep = 0.01;     // the tip contacts' RK4 step in jaw travel (2.5 of Box2D's)
constexpr double kApart = 1e-6;       // core points this far apart are two contacts
constexpr int kTipBisections = 32;    // halvings of a tip step at an event: to 2e-12 of the diameter
constexpr double kNear = 1e-6;        // an event's test of a contact looks no farther (bounding circles cull the rest)
constexpr double kNoLimit = std::numeric_limits<double>::infinity();
constexpr double kHeldBand = 0.01;    // two contacts held at μ·(1 ± it) differently: a watershed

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

// Regula falsi's weights on a bracket [lo, hi] whose ends' levels have opposite signs: the trial
// point, and after each trial which end it replaced. An end kept twice in a row has its level scaled
// by `keep`, so that the bracket closes from both sides: Illinois' ½, or Anderson and Björck's
// factor (AndersonBjorck).
struct Illinois {
  double w_lo = 1, w_hi = 1;
  int moved = 0;  // the end the last trial replaced: −1 lo, +1 hi
  double Trial(double lo, double hi, double g_lo, double g_hi) const {
    return lo + (hi - lo) * (w_lo * g_lo) / (w_lo * g_lo - w_hi * g_hi);
  }
  void ReplacedHi(double keep = 0.5) {
    w_hi = 1;
    if (moved == 1) w_lo *= keep;
    moved = 1;
  }
  void ReplacedLo(double keep = 0.5) {
    w_lo = 1;
    if (moved == -1) w_hi *= keep;
    moved = -1;
  }
};

// Anderson and Björck's factor for the kept end: 1 − g_new/g_old, of the replaced end's levels after
// and before the trial; ½ (Illinois') where that is not in (0, 1) or either level is not known.
double AndersonBjorck(double g_new, double g_old) {
  const double m = 1 - g_new / g_old;
  return m > 0 && m < 1 ? m : 0.5;
}

// The smallest step dir·Δ > 0 from `from` to an angle congruent to `to` (mod `period`).
double StepTo(double from, double to, int dir, double period) {
  double d = std::fmod(dir * (to - from), period);
  if (d <= 0) d += period;
  return dir * d;
}

// Jaw 1 as the part's core hull meets it (docs/physics.md, "Contacts on jaw 1's tips"): the core
// segment of its flat face (x = F − κ, |y| ≤ face_end: the hull's core touches it at 2κ, both skins)
// and its tips' circles (centres (F − R, ±(h − R)): touching at R + κ). Box2D's jaw hexagon less
// these lies inside the circles.
enum Piece { kFacePiece, kUpperTip, kLowerTip, kPieces };

struct Touch {
  double gap = 0;    // distance less the contact distance (0: touching, < 0: overlapping)
  Vec2 core{0, 0};   // the part's core point nearest the piece
  Vec2 jaw{0, 0};    // the piece's core point nearest the part
  Vec2 normal{1, 0}; // jaw → part
  int vertex = -1;   // the hull vertex at `core`, or -1 inside an edge
  // The pair: its core, and the core's vertex (-1: inside the edge) and edge.
  int core_index = -1, core_vertex = -1, core_edge = -1;
};

// The nearest point of segment ab to p, and whether it is an end (0: a, 1: b, -1: inside).
Vec2 NearestOnSegment(const Vec2& p, const Vec2& a, const Vec2& b, int* end) {
  const Vec2 e = b - a;
  const double len2 = e.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(e) / len2, 0.0, 1.0) : 0.0;
  *end = t == 0 ? 0 : t == 1 ? 1 : -1;
  return a + t * e;
}

// The gap of core vertex v to jaw 1's flat face (its core segment at x = F − κ, |y| ≤ face_end,
// nearest point `on_face`), signed where v lies across the segment's line within its span (so that
// a step that carries a vertex through the face sees it there) but for material deeper than jaw 1
// is thick (behind its back, which the face never meets): the distance less the touching 2κ.
double FaceGap(const Vec2& v, const Vec2& on_face, double F, double kappa, double thickness) {
  const double distance = (v - on_face).norm();
  const double across = v.x() - (F - kappa);
  return (across < 0 && across > -thickness && on_face.y() == v.y() ? -distance : distance) - 2 * kappa;
}

// The quasi-static twist per unit of jaw travel (v, ω) at one contact: surface point p, normal n
// (jaw → part), offset r = p − c. Sticking: p moves with the jaw, (1, 0). Sliding (σ = ±1): the
// force on the cone's edge n + σμ·t, t = n rotated +90°; p keeps the jaw's speed along n.
struct Twist {
  Vec2 v{0, 0};
  double omega = 0;
  bool ok = false;  // a compressive push with slip opposing friction (the mode holds)
};
Twist ContactTwist(const Vec2& r, const Vec2& n, double rho, double mu, int sigma) {
  const double rho2 = rho * rho;
  const Vec2 t(-n.y(), n.x());
  Twist tw;
  if (sigma == 0) {
    tw.omega = -r.y() / (rho2 + r.squaredNorm());
    tw.v = Vec2(1 + tw.omega * r.y(), -tw.omega * r.x());
    const Vec2 f(rho2 + r.x() * r.x(), r.x() * r.y());  // the sticking force's direction
    tw.ok = f.dot(n) > 0 && std::abs(f.dot(t)) <= mu * f.dot(n);
    return tw;
  }
  const Vec2 f = n + sigma * mu * t;
  const double w = Cross(r, f) / rho2;
  const Vec2 u = f + w * Vec2(-r.y(), r.x());  // the contact point's velocity per unit force
  const double lambda = n.x() / u.dot(n);
  tw.v = lambda * f;
  tw.omega = lambda * w;
  const double slip = (lambda * u - Vec2(1, 0)).dot(t);
  tw.ok = u.dot(n) > 0 && lambda > 0 && sigma * slip <= 0;
  return tw;
}

// Whether two contacts on jaw 1 (surface points p, normals n, jaw → part) can push the part along
// with the jaw, both sticking: forces in their friction cones whose sum is the limit surface's
// wrench of a pure translation with the jaw, (1, 0, 0) about the centre c.
bool HeldByTwo(const Vec2 p[2], const Vec2 n[2], const Vec2& c, double mu) {
  const JawContact contacts[2] = {{p[0] - c, n[0], Vec2(1, 0)}, {p[1] - c, n[1], Vec2(1, 0)}};
  return ConesSupply(contacts, mu, Eigen::Vector3d(1, 0, 0));
}

}  // namespace

namespace {

// Pivot::FrictionNeeded from φ's cosine and sine (the grid takes them once per φ).
double NeedAt(const Pivot& pv, double cos_phi, double sin_phi) {
  const double rx = pv.a * cos_phi - pv.kappa, ry = pv.a * sin_phi;
  return std::abs(rx * ry) / (pv.rho * pv.rho + rx * rx);
}

// Pivot::Travel from one φ0 to many φ: the φ0 terms once.
struct TravelFrom {
  TravelFrom(const Pivot& pv, double phi0, bool sticking, double sigma) : pv(pv), sticking(sticking) {
    if (sticking) {
      b = pv.rho * pv.rho + pv.a * pv.a + pv.kappa * pv.kappa;
      log_tan0 = std::log(std::abs(std::tan(0.5 * phi0)));
      log_sin0 = std::log(std::abs(std::sin(phi0)));
    } else {
      // ds/dφ = ρ̄²/T − a·sin φ, T = σμ(a·cos φ − κ) − a·sin φ = −(q + p·sin(φ − β)),
      // q = σμκ, p = a·√(1 + μ²), β = atan(σμ).
      q = sigma * pv.mu * pv.kappa;
      p = pv.a * std::sqrt(1 + pv.mu * pv.mu);
      beta = std::atan(sigma * pv.mu);
      integral0 = SlidingIntegral(phi0 - beta, q, p);
      cos0 = std::cos(phi0);
    }
  }
  double operator()(double phi, double cos_phi, double sin_phi) const {
    // ds/dφ = −(ρ̄² + a² + κ² − 2aκ·cos φ) / (a·sin φ)
    if (sticking)
      return -b / pv.a * (std::log(std::abs(std::tan(0.5 * phi))) - log_tan0) +
             2 * pv.kappa * (std::log(std::abs(sin_phi)) - log_sin0);
    return -pv.rho * pv.rho * (SlidingIntegral(phi - beta, q, p) - integral0) + pv.a * (cos_phi - cos0);
  }
  const Pivot& pv;
  bool sticking;
  double b = 0, log_tan0 = 0, log_sin0 = 0, q = 0, p = 0, beta = 0, integral0 = 0, cos0 = 0;
};

}  // namespace

double Pivot::FrictionNeeded(double phi) const { return NeedAt(*this, std::cos(phi), std::sin(phi)); }

double Pivot::Rate(double phi, bool sticking, double sigma) const {
  const double rx = a * std::cos(phi) - kappa, ry = a * std::sin(phi);
  if (sticking) return -ry / (rho * rho + rx * rx + ry * ry);
  const double t = sigma * mu * rx - ry;
  return t / (rho * rho - ry * t);
}

double Pivot::Travel(double phi0, double phi, bool sticking, double sigma) const {
  return TravelFrom(*this, phi0, sticking, sigma)(phi, std::cos(phi), std::sin(phi));
}

PushPart PreparePush(const PushProblem& pb) {
  PushPart part;
  const Polygon& hull = pb.hull;
  const int n = static_cast<int>(hull.size());
  const double d = pb.diameter;
  const std::vector<Polygon> own_hull{hull};
  const std::vector<Polygon>& cores = pb.pieces.empty() ? own_hull : pb.pieces;
  for (const Polygon& piece : cores) {
    part.on_hull.emplace_back();
    for (const Vec2& v : piece) {
      int index = -1;
      for (int i = 0; i < n; ++i)
        if ((hull[i] - v).norm() <= 1e-12 * d) index = i;
      part.on_hull.back().push_back(index);
    }
  }
  for (const Polygon& poly : cores) {
    Vec2 mid(0, 0);
    for (const Vec2& v : poly) mid += v / static_cast<double>(poly.size());
    double radius = 0;
    for (const Vec2& v : poly) radius = std::max(radius, (v - mid).norm());
    part.bound_center.push_back(mid);
    part.bound_radius.push_back(radius * (1 + 1e-12) + 1e-12 * d);
  }
  for (const Vec2& v : hull) part.hull_radius = std::max(part.hull_radius, v.norm());
  part.hull_radius = part.hull_radius * (1 + 1e-12) + 1e-9 * d;
  for (std::size_t k = 0; k < cores.size(); ++k)
    part.part_radius = std::max(part.part_radius, part.bound_center[k].norm() + part.bound_radius[k]);
  part.part_radius = part.part_radius * (1 + 1e-12) + 1e-9 * d;
  double turned = 0;
  bool left = n >= 3;
  for (int i = 0; i < n && left; ++i) {
    const Vec2 e1 = hull[(i + 1) % n] - hull[i], e2 = hull[(i + 2) % n] - hull[(i + 1) % n];
    left = Cross(e1, e2) > 0;
    turned += std::atan2(Cross(e1, e2), e1.dot(e2));
  }
  part.strictly_convex = left && std::abs(turned - 2 * kPi) < 1e-6;
  return part;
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
  const double rho = pb.mean_radius, tip_r = pb.tip_radius;
  const double strip = pb.half_length + kTipMargin * d;          // jaw 2 watched within |y| <= it
  const double face_end = pb.half_length - tip_r - kappa;        // the flat face's core segment: |y| <= it
  const double tip_y = pb.half_length - tip_r;                   // the tips' centres, at x = F − R
  if (n < 3 || !(rho > 0) || face_end <= 0) return fallback("degenerate part or jaws");

  // The state: the centre of mass, the angle, jaw 1's face, the travel since first contact.
  Vec2 c = pb.center;
  double theta = pb.theta, face = 0, travel = 0;
  // Box2D pushes on from an event the solver does not go past: two contacts on jaw 1 of which one
  // slides, three, or the part beside jaw 1's end. Up to there the push is exact, so Box2D need
  // not run it from the start (docs/physics.md, "What falls back").
  auto pushes_on = [&](const char* why, int segments) {
    end.reason = why;
    return hand_over(c, theta, face, travel, segments);
  };
  // With a trace step: the push at each of its multiples of travel in (from, to], from the
  // segment's own solution (`state_at`, a travel's state) so that the trace is the push itself.
  auto trace_between = [&](double from, double to, const auto& state_at) {
    if (!(pb.trace_step > 0)) return;
    for (double k = std::floor(from / pb.trace_step); k * pb.trace_step <= to; ++k)
      if (k * pb.trace_step > from) end.trace.push_back(state_at(k * pb.trace_step));
  };
  // What jaw 1's tips meet: the convex cores (the hull's for a part given without them).
  std::vector<Polygon> own_hull;
  if (pb.pieces.empty()) own_hull.push_back(hull);
  const std::vector<Polygon>& cores = pb.pieces.empty() ? own_hull : pb.pieces;
  const PushPart derived = pb.prepared != nullptr ? PushPart{} : PreparePush(pb);
  const PushPart& part = pb.prepared != nullptr ? *pb.prepared : derived;
  const std::vector<std::vector<int>>& on_hull = part.on_hull;
  // Every pair of a core feature and a feature of jaw 1's piece: fn(core point, jaw point, their
  // gap (distance less the distance at which they touch), the core, the core's vertex at the core
  // point or -1, the core's edge it lies on).
  // A core whose bounding circle is farther than `*cutoff` (plus the touching distance) is skipped:
  // none of its pairs can come nearer.
  const std::vector<Vec2>& bound_center = part.bound_center;
  const std::vector<double>& bound_radius = part.bound_radius;
  const double hull_radius = part.hull_radius, part_radius = part.part_radius;
  // The part placed at one pose, the last one asked (a step's searches, its end-side test and jaw 2's
  // clearance share it): the angle's cosine and sine, and the cores' bounding centres and each core's
  // vertices once asked for.
  struct Placed {
    Vec2 center{std::numeric_limits<double>::quiet_NaN(), 0};
    double angle = std::numeric_limits<double>::quiet_NaN();
    Turn turn{0};
    std::vector<Vec2> mids;
    bool mids_done = false;
    std::vector<std::vector<Vec2>> cores;
    std::vector<char> core_done;
  } placed_at;
  placed_at.mids.resize(cores.size());
  placed_at.cores.resize(cores.size());
  placed_at.core_done.resize(cores.size());
  auto place = [&](const Vec2& center, double angle) -> Placed& {
    if (!(center == placed_at.center && angle == placed_at.angle)) {
      if (!(angle == placed_at.angle)) placed_at.turn = Turn(angle);
      placed_at.center = center;
      placed_at.angle = angle;
      placed_at.mids_done = false;
      std::fill(placed_at.core_done.begin(), placed_at.core_done.end(), 0);
    }
    return placed_at;
  };
  auto placed_mids = [&](Placed& at) -> const std::vector<Vec2>& {
    if (!at.mids_done) {
      for (std::size_t k = 0; k < cores.size(); ++k) at.mids[k] = at.turn(bound_center[k]) + at.center;
      at.mids_done = true;
    }
    return at.mids;
  };
  auto placed_core = [&](Placed& at, std::size_t k) -> const std::vector<Vec2>& {
    std::vector<Vec2>& out = at.cores[k];
    if (!at.core_done[k]) {
      out.resize(cores[k].size());
      for (std::size_t i = 0; i < out.size(); ++i) out[i] = at.turn(cores[k][i]) + at.center;
      at.core_done[k] = 1;
    }
    return out;
  };
  auto placed = [&](int i, const Vec2& center, double angle) -> Vec2 { return place(center, angle).turn(hull[i]) + center; };
  // One core at the pose, for the pair tests, which need two or three of its vertices: each taken
  // from the placed core where that is placed, else turned alone (the same arithmetic: the same bits).
  struct CoreAt {
    Placed& at;
    std::size_t k;
    const Polygon& core;
    int size() const { return static_cast<int>(core.size()); }
    Vec2 operator[](int i) const { return at.core_done[k] ? at.cores[k][i] : Vec2(at.turn(core[i]) + at.center); }
  };
  auto core_at = [&](const Vec2& center, double angle, int k) {
    return CoreAt{place(center, angle), static_cast<std::size_t>(k), cores[k]};
  };

  // Jaw 2's clearance: its face less the farthest core point (plus skin) of the hull clipped to the
  // strip it spans, widened by the margin (whatever feature of jaw 2 that point would meet).
  auto with_crossings = [&](const Vec2& a, const Vec2& b, double best) {  // edge a→b's crossings of the borders
    for (const double border : {-strip, strip})
      if ((a.y() - border) * (b.y() - border) < 0)
        best = std::max(best, a.x() + (b.x() - a.x()) * (border - a.y()) / (b.y() - a.y()));
    return best;
  };
  int jaw2_top = 0;  // the hull vertex farthest along x at the last pose asked
  auto jaw2_gap = [&](const Vec2& center, double angle) {
    const Turn& turn = place(center, angle).turn;
    if (part.strictly_convex) {
      // On a strictly convex hull x rises to one vertex and falls again: climbed to from the last
      // pose's. Where it lies in the strip, clear of both neighbours, only it and its two edges'
      // crossings can be the farthest (every other point lies nearer than the neighbours): the
      // loop's own values, so the same bits.
      auto at = [&](int i) -> Vec2 { return turn(hull[i]) + center; };
      int i = jaw2_top;
      Vec2 v = at(i);
      for (int climbed = 0; climbed < n; ++climbed) {
        const Vec2 up = at((i + 1) % n), down = at((i + n - 1) % n);
        if (up.x() > v.x() && up.x() >= down.x()) {
          i = (i + 1) % n, v = up;
        } else if (down.x() > v.x()) {
          i = (i + n - 1) % n, v = down;
        } else {
          jaw2_top = i;
          if (std::abs(v.y()) <= strip && v.x() - std::max(up.x(), down.x()) > 1e-12 * d)
            return pb.jaw2_face - (with_crossings(v, up, with_crossings(down, v, v.x())) + kappa);
          break;
        }
      }
    }
    double best = -std::numeric_limits<double>::infinity();
    Vec2 prev = turn(hull[n - 1]) + center;
    for (int i = 0; i < n; ++i) {
      const Vec2 v = turn(hull[i]) + center;
      if (std::abs(v.y()) <= strip) best = std::max(best, v.x());
      best = with_crossings(prev, v, best);
      prev = v;
    }
    return std::isfinite(best) ? pb.jaw2_face - (best + kappa) : std::numeric_limits<double>::infinity();
  };

  // The cores are visited nearest bounding circle first, so that the cutoff (a caller's best gap so
  // far) soon skips the rest.
  std::vector<std::pair<double, int>> core_order(cores.size());  // (its circle's least gap, the core)
  auto for_each_pair = [&](int piece, const Vec2& center, double angle, double F, const double* cutoff, const auto& fn) {
    // The part's own bounding circle (about its centre of mass) first: a piece far from it meets no core.
    int e = -1;
    const double part_far = piece == kFacePiece
                                ? (center - NearestOnSegment(center, Vec2(F - kappa, -face_end), Vec2(F - kappa, face_end), &e)).norm() - 2 * kappa
                                : (center - Vec2(F - tip_r, piece == kUpperTip ? tip_y : -tip_y)).norm() - tip_r - kappa;
    if (part_far - part_radius > *cutoff) return;
    Placed& at = place(center, angle);
    for (std::size_t k = 0; k < cores.size(); ++k) {
      const Vec2 mid = placed_mids(at)[k];
      int e = -1;
      const double far = piece == kFacePiece
                             ? (mid - NearestOnSegment(mid, Vec2(F - kappa, -face_end), Vec2(F - kappa, face_end), &e)).norm() - 2 * kappa
                             : (mid - Vec2(F - tip_r, piece == kUpperTip ? tip_y : -tip_y)).norm() - tip_r - kappa;
      core_order[k] = {far - bound_radius[k], static_cast<int>(k)};
    }
    // In the order of a sort, taking each next nearest in turn: most searches visit one or two.
    for (std::size_t visited = 0; visited < core_order.size(); ++visited) {
      // (The pairs' own order, spelt out: cheaper than their synthesized three-way comparison.)
      auto next = std::min_element(core_order.begin() + visited, core_order.end(), [](const auto& a, const auto& b) {
        return a.first < b.first || (a.first == b.first && a.second < b.second);
      });
      std::iter_swap(core_order.begin() + visited, next);
      const auto [least, k] = core_order[visited];
      if (least > *cutoff) break;  // and so are the rest
      const std::vector<Vec2>& core_placed = placed_core(at, k);
      const int m = static_cast<int>(core_placed.size());
      if (piece == kFacePiece) {
        const Vec2 ka(F - kappa, -face_end), kb(F - kappa, face_end);
        for (int i = 0; i < m; ++i) {
          int e = -1;
          const Vec2 v = core_placed[i];
          const Vec2 on_face = NearestOnSegment(v, ka, kb, &e);
          fn(v, on_face, FaceGap(v, on_face, F, kappa, pb.jaw_thickness), k, i, i);
          const Vec2 w = core_placed[(i + 1) % m];
          for (const Vec2& end : {ka, kb}) {
            const Vec2 q = NearestOnSegment(end, v, w, &e);
            if (e < 0) fn(q, end, (q - end).norm() - 2 * kappa, k, -1, i);  // an edge's ends are the vertices, above
          }
        }
      } else {
        const Vec2 tc(F - tip_r, piece == kUpperTip ? tip_y : -tip_y);
        bool inside = true;
        for (int i = 0; i < m && inside; ++i) {
          const Vec2 &a = core_placed[i], &b = core_placed[(i + 1) % m];
          inside = Cross(b - a, tc - a) > 0;
        }
        // The circle's centre inside a core: overlapping by its depth and more.
        double reach = tip_r + kappa;
        if (inside) {
          double nearest = std::numeric_limits<double>::infinity();
          for (int i = 0; i < m; ++i) {
            int e = -1;
            nearest = std::min(nearest, (NearestOnSegment(tc, core_placed[i], core_placed[(i + 1) % m], &e) - tc).norm());
          }
          reach += 2 * nearest;
        }
        for (int i = 0; i < m; ++i) {
          int e = -1;
          const int j = (i + 1) % m;
          const Vec2 q = NearestOnSegment(tc, core_placed[i], core_placed[j], &e);
          fn(q, tc, (q - tc).norm() - reach, k, e == 0 ? i : e == 1 ? j : -1, i);
        }
      }
    }
  };
  // How the cores meet one of jaw 1's pieces with jaw 1's face at F: the nearest pair, and the gap
  // of the nearest pair elsewhere (a second contact where it reaches 0).
  // (`limit`: only pairs nearer than it are looked for; none: a gap of +∞.)
  auto nearest = [&](int piece, const Vec2& center, double angle, double F, double limit, const Vec2* apart_from) {
    Touch best;
    best.gap = limit;
    int best_k = -1, best_i = -1, best_edge = -1;
    for_each_pair(piece, center, angle, F, &best.gap, [&](const Vec2& core, const Vec2& jaw, double gap, int k, int i, int edge) {
      if (gap < best.gap && (apart_from == nullptr || (core - *apart_from).norm() > kApart * d)) {
        best.gap = gap;
        best.core = core;
        best.jaw = jaw;
        best.vertex = i < 0 ? -1 : on_hull[k][i];
        best_k = k;
        best_i = i;
        best_edge = edge;
      }
    });
    best.core_index = best_k;
    best.core_vertex = best_i;
    best.core_edge = best_edge;
    // (Onto the face's line within its span the normal is the face's, the part on either side.)
    best.normal = piece == kFacePiece && best.core.y() == best.jaw.y() ? Vec2(1, 0) : (best.core - best.jaw).normalized();
    return best;
  };
  // One pair's gap (a Touch's core feature and jaw piece) at another pose, as for_each_pair has it
  // (but for a tip's centre inside the core).
  auto pair_gap = [&](int piece, const Vec2& center, double angle, double F, const Touch& pair) {
    const CoreAt poly = core_at(center, angle, pair.core_index);
    const int m = poly.size();
    const Vec2 &a = poly[pair.core_edge], &b = poly[(pair.core_edge + 1) % m];
    int e = -1;
    if (piece == kFacePiece) {
      const Vec2 ka(F - kappa, -face_end), kb(F - kappa, face_end);
      if (pair.core_vertex >= 0) {
        const Vec2& v = poly[pair.core_vertex];
        return FaceGap(v, NearestOnSegment(v, ka, kb, &e), F, kappa, pb.jaw_thickness);
      }
      return std::min((NearestOnSegment(ka, a, b, &e) - ka).norm(), (NearestOnSegment(kb, a, b, &e) - kb).norm()) - 2 * kappa;
    }
    const Vec2 tc(F - tip_r, piece == kUpperTip ? tip_y : -tip_y);
    const Vec2 q = pair.core_vertex >= 0 ? poly[pair.core_vertex] : NearestOnSegment(tc, a, b, &e);
    return (q - tc).norm() - (tip_r + kappa);
  };
  // How far one pair's core feature is from handing the contact to another feature of its core, at
  // another pose (negative: past it): at a vertex, the jaw point's projection onto either edge's line
  // short of entering it; inside an edge, the distance to its nearer end.
  auto pair_slack = [&](int piece, const Vec2& center, double angle, double F, const Touch& pair) {
    const CoreAt poly = core_at(center, angle, pair.core_index);
    const int m = poly.size();
    int e = -1;
    if (pair.core_vertex >= 0) {
      const Vec2 &u = poly[(pair.core_vertex + m - 1) % m], &v = poly[pair.core_vertex], &w = poly[(pair.core_vertex + 1) % m];
      const Vec2 jaw = piece == kFacePiece ? NearestOnSegment(v, Vec2(F - kappa, -face_end), Vec2(F - kappa, face_end), &e)
                                           : Vec2(F - tip_r, piece == kUpperTip ? tip_y : -tip_y);
      return std::min(-(jaw - v).dot(w - v) / (w - v).norm(), (jaw - v).dot(v - u) / (v - u).norm());
    }
    const Vec2 &a = poly[pair.core_edge], &b = poly[(pair.core_edge + 1) % m];
    const Vec2 jaw = piece == kFacePiece ? Vec2(F - kappa, pair.jaw.y() > 0 ? face_end : -face_end)
                                         : Vec2(F - tip_r, piece == kUpperTip ? tip_y : -tip_y);
    const double len = (b - a).norm(), t = (jaw - a).dot(b - a) / (len * len);
    return std::min(t, 1 - t) * len;
  };
  // One pair at another pose, as for_each_pair has it (NaN gap where a tip's centre lies inside the
  // core: the search decides there): its edge's point nearest the jaw point (a vertex pair is its
  // core's edge that the search found it on), and the feature that is now.
  auto pair_touch = [&](int piece, const Vec2& center, double angle, double F, const Touch& pair) {
    const CoreAt poly = core_at(center, angle, pair.core_index);
    const int m = poly.size();
    const int i = pair.core_edge, j = (i + 1) % m;
    Touch t = pair;
    int e = -1;
    if (piece == kFacePiece) {
      const Vec2 ka(F - kappa, -face_end), kb(F - kappa, face_end);
      if (pair.core_vertex >= 0) {
        t.core = poly[pair.core_vertex];
        t.jaw = NearestOnSegment(t.core, ka, kb, &e);
      } else {
        t.jaw = pair.jaw.y() > 0 ? kb : ka;
        t.core = NearestOnSegment(t.jaw, poly[i], poly[j], &e);
        if (e >= 0) t.gap = std::numeric_limits<double>::quiet_NaN();  // onto a vertex: the search's pair
      }
      if (!std::isnan(t.gap))
        t.gap = pair.core_vertex >= 0 ? FaceGap(t.core, t.jaw, F, kappa, pb.jaw_thickness) : (t.core - t.jaw).norm() - 2 * kappa;
    } else {
      t.jaw = Vec2(F - tip_r, piece == kUpperTip ? tip_y : -tip_y);
      const Vec2 a = poly[i], b = poly[j];  // (each placed once)
      t.core = NearestOnSegment(t.jaw, a, b, &e);
      t.core_vertex = e == 0 ? i : e == 1 ? j : -1;
      // Inside an edge with the centre behind its line: deep in the core or inside it (the search).
      t.gap = e < 0 && Cross(b - a, t.jaw - a) > 0 ? std::numeric_limits<double>::quiet_NaN()
                                                    : (t.core - t.jaw).norm() - (tip_r + kappa);
    }
    t.vertex = t.core_vertex < 0 ? -1 : on_hull[pair.core_index][t.core_vertex];
    t.normal = piece == kFacePiece && t.core.y() == t.jaw.y() ? Vec2(1, 0) : (t.core - t.jaw).normalized();
    return t;
  };
  auto touch = [&](int piece, const Vec2& center, double angle, double F, double limit = kNoLimit) {
    return nearest(piece, center, angle, F, limit, nullptr);
  };
  // The nearest pair away from `first`'s core: a second contact.
  auto second_touch = [&](int piece, const Vec2& center, double angle, double F, const Touch& first,
                          double limit = kNoLimit) { return nearest(piece, center, angle, F, limit, &first.core); };
  auto second_gap = [&](int piece, const Vec2& center, double angle, double F, const Touch& first,
                        double limit = kNoLimit) {
    const Touch t = second_touch(piece, center, angle, F, first, limit);
    return t.gap < limit ? t.gap : kNoLimit;
  };
  // Two contacts on jaw 1 at once: if both can stick, the part is pushed along with the jaw and Box2D
  // pushes on (its settle window, as on a stable edge); if neither friction 1% lower nor 1% higher
  // decides it, a watershed, which falls back; else a contact slides, and Box2D pushes on.
  auto two_contacts = [&](const Touch& a, const Touch& b, const char* sliding) {
    const Vec2 p[2] = {a.core - kappa * a.normal, b.core - kappa * b.normal}, nn[2] = {a.normal, b.normal};
    if (HeldByTwo(p, nn, c, mu * (1 - kHeldBand))) return pushes_on("two contacts on jaw 1 that both stick", end.segments + 1);
    if (HeldByTwo(p, nn, c, mu * (1 + kHeldBand))) return fallback("two contacts on jaw 1 at a stick/slip watershed");
    return pushes_on(sliding, end.segments + 1);
  };

  // Core material at jaw 1's ends or back (behind its tips' centres, within its length and its
  // thickness, each widened by the skins): a contact the tips' model does not have. Farther behind,
  // a core is clear of jaw 1 (the push moves jaw 1 away from it) until it comes this near.
  // Each core against that box by separating axes (the box's and the core's edges').
  // (A core whose bounding circle lies wholly in front of it or behind it is skipped.)
  const double back_margin = 2 * kappa + 1e-9 * d;
  auto beside_end = [&](const Vec2& center, double angle, double F) {
    // (No core reaches farther back than the part's circle: the box's back clipped there.)
    const double x0 = std::max(F - pb.jaw_thickness - back_margin, center.x() - 2 * part_radius);
    const double x1 = F - tip_r, y1 = pb.half_length + kappa;
    Placed& at = place(center, angle);
    for (std::size_t k = 0; k < cores.size(); ++k) {
      const double mid_x = placed_mids(at)[k].x();
      if (mid_x - bound_radius[k] > x1 + 1e-9 * d || mid_x + bound_radius[k] < x0 ||
          std::abs(placed_mids(at)[k].y()) - bound_radius[k] > y1 + 1e-9 * d)  // (beyond the box's ends)
        continue;
      const std::vector<Vec2>& poly = placed_core(at, k);
      const int m = static_cast<int>(poly.size());
      double lo_x = kNoLimit, hi_x = -kNoLimit, lo_y = kNoLimit, hi_y = -kNoLimit;
      for (const Vec2& p : poly) {
        lo_x = std::min(lo_x, p.x());
        hi_x = std::max(hi_x, p.x());
        lo_y = std::min(lo_y, p.y());
        hi_y = std::max(hi_y, p.y());
      }
      if (hi_x <= x0 || lo_x >= x1 || hi_y <= -y1 || lo_y >= y1) continue;
      bool separated = false;
      for (int i = 0; i < m && !separated; ++i) {
        const Vec2 &a = poly[i], &b = poly[(i + 1) % m];
        const Vec2 out(b.y() - a.y(), a.x() - b.x());  // outward (counter-clockwise)
        separated = true;
        for (const Vec2& corner : {Vec2(x0, -y1), Vec2(x1, -y1), Vec2(x1, y1), Vec2(x0, y1)})
          separated = separated && (corner - a).dot(out) >= 0;
      }
      if (!separated) return true;
    }
    return false;
  };

  // A core vertex within the flat face's span come onto its line (past the rounding of a flush end;
  // signed, so that no step carries one through unseen), but `own` (a contact's vertex, or its
  // edge's two) and the material deeper than jaw 1 is thick (behind its back): with hull material
  // behind the face's line, the hull no longer says which vertex meets the face next. `found`, if
  // given, gets it.
  auto onto_face = [&](const Vec2& center, double angle, double F, const Touch* own, Touch* found) {
    Placed& at = place(center, angle);
    const double back = -(pb.jaw_thickness + 2 * kappa);
    for (std::size_t k = 0; k < cores.size(); ++k) {
      const double mid_x = placed_mids(at)[k].x() - kappa - F;
      if (mid_x - bound_radius[k] > 0 || mid_x + bound_radius[k] < back) continue;
      const std::vector<Vec2>& poly = placed_core(at, k);
      const int m = static_cast<int>(poly.size());
      for (int i = 0; i < m; ++i) {
        if (own != nullptr && static_cast<int>(k) == own->core_index &&
            (i == own->core_vertex || (own->core_vertex < 0 && (i == own->core_edge || i == (own->core_edge + 1) % m))))
          continue;
        const double depth = poly[i].x() - kappa - F;
        if (std::abs(poly[i].y()) <= face_end && depth < -kOnFace * d && depth > back) {
          if (found != nullptr) {
            *found = Touch{};
            found->core = poly[i];
            found->jaw = Vec2(F - kappa, poly[i].y());
            found->gap = depth;
            found->core_index = static_cast<int>(k);
            found->core_vertex = i;
            found->core_edge = i;
            found->vertex = on_hull[k][i];
          }
          return true;
        }
      }
    }
    return false;
  };

  // First contact: the least jaw travel at which a piece of jaw 1 meets a feature of the cores, each
  // pair in closed form (a point moving along +x meets a vertex's disc or an edge's offset line).
  double first = std::numeric_limits<double>::infinity();
  const Turn turn0(theta);
  for (const Polygon& poly : cores) {
    const int m = static_cast<int>(poly.size());
    auto at = [&](int i) -> Vec2 { return turn0(poly[i % m]) + c; };
    double front = -kNoLimit;  // a core wholly behind jaw 1's back never meets its face
    for (int i = 0; i < m; ++i) front = std::max(front, at(i).x());
    if (front + kappa < pb.jaw1_face - pb.jaw_thickness) continue;
    // A point at height y moving along +x, `lead` ahead of jaw 1's face, first `reach` from the core.
    auto meet = [&](double y, double reach, double lead) {
      for (int i = 0; i < m; ++i) {
        const Vec2 a = at(i), b = at(i + 1);
        if (std::abs(a.y() - y) <= reach) first = std::min(first, a.x() - std::sqrt(reach * reach - (a.y() - y) * (a.y() - y)) - lead);
        const Vec2 e = b - a, out = Vec2(e.y(), -e.x()).normalized();  // the outward normal (counter-clockwise)
        if (out.x() >= 0) continue;
        const double x = a.x() + (reach - (y - a.y()) * out.y()) / out.x();
        const double t = (Vec2(x, y) - reach * out - a).dot(e) / e.squaredNorm();
        if (t > 0 && t < 1) first = std::min(first, x - lead);
      }
    };
    for (int i = 0; i < m; ++i)
      if (std::abs(at(i).y()) <= face_end) first = std::min(first, at(i).x() - kappa);
    for (const double sign : {-1.0, 1.0}) {
      meet(sign * face_end, 2 * kappa, -kappa);  // the face's ends: core at F − κ
      meet(sign * tip_y, tip_r + kappa, -tip_r);
    }
  }
  if (!std::isfinite(first)) return fallback("the part beside jaw 1");
  face = first;
  if (face < pb.jaw1_face) return fallback("the part reaches behind jaw 1's face at the start");
  if (jaw2_gap(c, theta) <= pb.jaw2_reach) return fallback("the part starts within reach of jaw 2");
  int lifted = -1;  // a vertex just lifted off the face by the pivot (not its next flush)
  bool far_end = false;  // a flush edge's turn about its end farther from the centre
  bool tip_refused = false;  // a flush edge's turn over the tip pressed its other end into the face
  int pivot = -1;   // the vertex on jaw 1's flat face; -1: the contact is on a tip (or the face's end)
  {
    const Touch t = touch(kFacePiece, c, theta, face);
    if (t.vertex >= 0 && std::abs(t.jaw.y()) < face_end && t.gap <= kOnFace * d) pivot = t.vertex;
  }
  if (pivot >= 0) face = placed(pivot, c, theta).x() - kappa;  // exactly

  // A contact on a tip's circle or the face's end, integrated (docs/physics.md, "Contacts on jaw 1's
  // tips"): until the contact is back on the flat face (pivot set, kFace) or an edge lies flush on
  // its line (pivot one of its ends, kFlush), else `end` says why it stopped (kDone).
  enum class TipExit { kFace, kFlush, kDone };
  auto tip_push = [&](int& segment) {
    Touch t[kPieces];
    for (int p = 0; p < kPieces; ++p) t[p] = touch(p, c, theta, face);
    // The touching piece; at a tie of the face's end and a tip (an edge flush past the face's end)
    // the tip, which alone holds once the edge turns about it.
    int active = kFacePiece;
    for (const int p : {kUpperTip, kLowerTip})
      if (t[p].gap <= t[active].gap + kOnFace * d) active = p;
    bool initially[kPieces];  // the other pieces touching at the start: an event only if overlapped
    for (int p = 0; p < kPieces; ++p) initially[p] = p != active && t[p].gap <= kOnFace * d;
    const bool second_initially = second_gap(active, c, theta, face, t[active]) <= kOnFace * d;
    // The mode the limit surface allows at a contact: 0 sticking, ±1 sliding with friction along ±t,
    // 2 none (a jam).
    auto mode_at = [&](const Touch& tc, const Vec2& center) {
      const Vec2 r = tc.core - kappa * tc.normal - center;
      if (ContactTwist(r, tc.normal, rho, mu, 0).ok) return 0;
      const Vec2 f(rho * rho + r.x() * r.x(), r.x() * r.y());
      const int sigma = f.dot(Vec2(-tc.normal.y(), tc.normal.x())) >= 0 ? 1 : -1;
      if (ContactTwist(r, tc.normal, rho, mu, sigma).ok) return sigma;
      if (ContactTwist(r, tc.normal, rho, mu, -sigma).ok) return -sigma;
      return 2;
    };
    struct S {
      Vec2 c{0, 0};
      double theta = 0, face = 0, travel = 0;
    };
    int mode = mode_at(t[active], c);
    // The active piece's touch, kept for the last pose asked: a step's event test and the next step's
    // first slope ask at the same pose.
    S touched_at{Vec2(kNoLimit, kNoLimit)};
    Touch touched;
    auto touch_active = [&](const S& st) {
      if (!(st.c == touched_at.c && st.theta == touched_at.theta && st.face == touched_at.face)) {
        touched = touch(active, st.c, st.theta, st.face);
        touched_at = st;
      }
      return touched;
    };
    auto same_pair = [&](const Touch& a, const Touch& b) {
      return a.core_index == b.core_index && a.core_vertex == b.core_vertex && a.core_edge == b.core_edge &&
             (active != kFacePiece || a.core_vertex >= 0 || (a.jaw.y() > 0) == (b.jaw.y() > 0));
    };
    // second_gap(active, …, kNear·d) at a state, kept for the last state asked (a step's event test
    // and the next step's start ask at the same state). While the contact is the same pair, the
    // least gap of the others found at some state bounds it as the other pieces' clearance does.
    S second_at{Vec2(kNoLimit, kNoLimit)};
    double second_there = kNoLimit;
    double second_clear = -kNoLimit;
    S second_clear_at;
    Touch second_clear_pair;
    auto second_near = [&](const S& st, const Touch& ta) {
      if (!(st.c == second_at.c && st.theta == second_at.theta && st.face == second_at.face)) {
        const double moved = (st.c - second_clear_at.c - Vec2(st.face - second_clear_at.face, 0)).norm() +
                             part_radius * std::abs(st.theta - second_clear_at.theta);
        if (same_pair(ta, second_clear_pair) && second_clear - moved > 2 * kNear * d) {
          second_there = kNoLimit;
        } else {
          const double g = second_gap(active, st.c, st.theta, st.face, ta);
          second_clear = g;
          second_clear_at = st;
          second_clear_pair = ta;
          second_there = g < kNear * d ? g : kNoLimit;
        }
        second_at = st;
      }
      return second_there;
    };
    // What the other pieces' searches at kNear·d find (kNoLimit: nothing), without searching while
    // the part cannot have come that near: a piece's least gap found at some state, less how far any
    // core point can have moved against the piece since (the centre's displacement less the jaw's,
    // and the part's radius times its turn), bounds its gap.
    struct Clearance {
      double gap = -kNoLimit;
      S at;
    };
    Clearance clear[kPieces];
    auto near_gap = [&](int p, const S& st) {
      const Clearance& k = clear[p];
      const double moved = (st.c - k.at.c - Vec2(st.face - k.at.face, 0)).norm() + part_radius * std::abs(st.theta - k.at.theta);
      if (k.gap - moved > 2 * kNear * d) return kNoLimit;
      const double g = touch(p, st.c, st.theta, st.face).gap;
      clear[p] = {g, st};
      return g < kNear * d ? g : kNoLimit;
    };
    auto slope = [&](const Touch& tc, const S& st, Vec2* v) {
      const Twist tw = ContactTwist(tc.core - kappa * tc.normal - st.c, tc.normal, rho, mu, mode);
      *v = tw.v;
      return tw.omega;
    };
    auto rate = [&](const S& st, Vec2* v) { return slope(touch_active(st), st, v); };
    // Within a step the contact is the step's first one (`pair`, at s0) unless a second feature of
    // the part is within kNear·d of the piece there (`alone` false: then each slope searches): a step
    // whose end finds another feature is an event, cut where it changes (below). Where the pair
    // cannot say (a tip's centre inside its edge's line), the search.
    auto pair_at = [&](const Touch& pair, bool alone, const S& st) {
      if (!alone) return touch(active, st.c, st.theta, st.face);
      const Touch t = pair_touch(active, st.c, st.theta, st.face, pair);
      return std::isnan(t.gap) ? touch(active, st.c, st.theta, st.face) : t;
    };
    // RK4 in jaw travel from s0 (whose rate is w1, v1), then the contact made exact along its normal.
    auto rk4 = [&](const S& s0, const Touch& pair, bool alone, double w1, const Vec2& v1, double h, Touch* at_end) {
      Vec2 v2, v3, v4;
      const S s2{s0.c + 0.5 * h * v1, s0.theta + 0.5 * h * w1, s0.face + 0.5 * h};
      const double w2 = slope(pair_at(pair, alone, s2), s2, &v2);
      const S s3{s0.c + 0.5 * h * v2, s0.theta + 0.5 * h * w2, s0.face + 0.5 * h};
      const double w3 = slope(pair_at(pair, alone, s3), s3, &v3);
      const S s4{s0.c + h * v3, s0.theta + h * w3, s0.face + h};
      const double w4 = slope(pair_at(pair, alone, s4), s4, &v4);
      S s1{s0.c + h / 6 * (v1 + 2 * v2 + 2 * v3 + v4), s0.theta + h / 6 * (w1 + 2 * w2 + 2 * w3 + w4), s0.face + h,
           s0.travel + h};
      *at_end = touch(active, s1.c, s1.theta, s1.face);
      return s1;
    };
    auto advance = [&](const S& s0, const Touch& pair, bool alone, double w1, const Vec2& v1, double h) {
      Touch tc;
      S s1 = rk4(s0, pair, alone, w1, v1, h, &tc);
      // The search at the step's end found another pair: the step is taken again searching at each
      // slope (as without the pair), so that the contact changes within it as the geometry has it.
      // But for another vertex onto the flat face (a second contact, not a change of feature): the
      // step stays on its own contact, so that the event test sees the other vertex past the line.
      if (alone && !same_pair(tc, pair)) {
        const Touch own = active == kFacePiece && pair.core_vertex >= 0 && tc.core_vertex >= 0 && std::abs(tc.core.y()) < face_end
                              ? pair_touch(active, s1.c, s1.theta, s1.face, pair)
                              : Touch{.gap = std::numeric_limits<double>::quiet_NaN()};
        if (std::isnan(own.gap)) s1 = rk4(s0, pair, false, w1, v1, h, &tc);
        else tc = own;
      }
      s1.c -= tc.gap * tc.normal;
      // The contact there is the end's pair moved with the part (the correction only moves it along
      // its normal): the event test's touch, without another search.
      const Touch moved = pair_touch(active, s1.c, s1.theta, s1.face, tc);
      if (!std::isnan(moved.gap)) {
        touched = moved;
        touched_at = s1;
      }
      return s1;
    };
    // The trace over an accepted step from s0 to `to`: the same step cut at each trace travel (the
    // active touch kept for the pose it was found at, as without the trace).
    auto trace_step = [&](const S& s0, const Touch& pair, bool alone, double w1, const Vec2& v1, const S& to) {
      const Touch kept = touched;
      const S kept_at = touched_at;
      trace_between(s0.travel, to.travel, [&](double at_travel) {
        const S st = advance(s0, pair, alone, w1, v1, at_travel - s0.travel);
        return PushState{st.c, st.theta, st.face, st.travel};
      });
      touched = kept;
      touched_at = kept_at;
    };
    int feature = t[active].vertex;  // the core feature in contact: a hull vertex, or -1 (an edge)
    int features = 0;
    enum TipEvent { kNone, kModeChange, kFeature, kOther, kOnto, kBackOnFace, kBesideEnd, kOffTip, kReachJaw2, kOverBudget };
    // On the flat face another vertex onto its line (onto_face): the nearest pair alone cannot tell,
    // for past that line the other vertex is the nearer. The contact the step started on is set by
    // the loop below.
    const Touch* step_contact = nullptr;
    // The events that end on a threshold, as functions of the state where event_at reached them
    // (NaN where it did not): positive before the event, at most 0 from it on. A bracket of one of
    // them is closed by regula falsi (below).
    struct Measures {
      double off_tip = std::numeric_limits<double>::quiet_NaN();  // kOffTip's
      double jaw2 = std::numeric_limits<double>::quiet_NaN();     // kReachJaw2's
      double stick = std::numeric_limits<double>::quiet_NaN();    // kModeChange's from sticking: μ·f_n − |f_t|
      double feature = std::numeric_limits<double>::quiet_NaN();  // kFeature's: the contact's slack, − once moved
      double other = std::numeric_limits<double>::quiet_NaN();    // kOther's: the watched gap (below)
      int other_piece = -1;  // kOther's piece, kPieces: a second feature on the active one
    };
    // While a kOther bracket is closed, the gap of the pair that met (with the piece, kPieces: a
    // second feature on the active piece) is measured at every trial, as kOther's function.
    int watch = -1;
    Touch watched;
    // While a kFeature bracket is closed, the slack of the contact at its start, as its function.
    bool feature_watched = false;
    Touch feature_pair;
    auto watched_level = [&](const S& at_state) {
      const double g = pair_gap(watch < kPieces ? watch : active, at_state.c, at_state.theta, at_state.face, watched);
      return (watch < kPieces ? initially[watch] : second_initially) ? g + kOnFace * d : g;
    };
    auto event_at = [&](const S& st, Measures* m) {
      *m = Measures{};
      const Touch ta = touch_active(st);
      // Past the tip's quarter jaw 1 no longer pushes there: the part is left beside it (the limit
      // surface's push vanishes as the normal turns to ±y, so this comes before the mode).
      if (active != kFacePiece) m->off_tip = ta.normal.x() - kOffTipNormal;
      if (active != kFacePiece && ta.normal.x() <= kOffTipNormal) return kOffTip;
      if (active == kFacePiece && step_contact != nullptr && onto_face(st.c, st.theta, st.face, step_contact, nullptr))
        return kOnto;
      if (mode == 0) {  // the sticking force (mode_at's) leaving the cone
        const Vec2 r = ta.core - kappa * ta.normal - st.c;
        const Vec2 f(rho * rho + r.x() * r.x(), r.x() * r.y());
        m->stick = mu * f.dot(ta.normal) - std::abs(f.dot(Vec2(-ta.normal.y(), ta.normal.x())));
      }
      if (mode_at(ta, st.c) != mode) return kModeChange;
      // From a vertex onto an edge or back: the twist's derivative jumps, so a step ends there.
      if (feature_watched) m->feature = pair_slack(active, st.c, st.theta, st.face, feature_pair);
      if (ta.vertex != feature) return kFeature;
      if (watch >= 0) m->other = watched_level(st);
      for (int p = 0; p < kPieces; ++p) {
        if (p == active) continue;
        const double g = near_gap(p, st);
        if (initially[p] ? g < -kOnFace * d : g <= 0) {
          m->other_piece = p;
          return kOther;
        }
      }
      const double g2 = second_near(st, ta);
      if (second_initially ? g2 < -kOnFace * d : g2 <= 0) {
        m->other_piece = kPieces;
        return kOther;
      }
      // Back on the flat face's inside, by more than the face loop's own test needs (a band, so that
      // the two never hand a contact at the face's end to and fro).
      if (active == kFacePiece && ta.vertex >= 0 && std::abs(placed(ta.vertex, st.c, st.theta).y()) < face_end - kOnFace * d)
        return kBackOnFace;
      if (beside_end(st.c, st.theta, st.face)) return kBesideEnd;
      const double jaw2 = jaw2_gap(st.c, st.theta);
      m->jaw2 = jaw2 - pb.jaw2_reach;
      if (jaw2 <= pb.jaw2_reach) return kReachJaw2;
      if (st.travel > pb.max_travel) return kOverBudget;
      return kNone;
    };
    auto measure = [](TipEvent event, const Measures& m) {
      return event == kOffTip       ? m.off_tip
             : event == kReachJaw2  ? m.jaw2
             : event == kModeChange ? m.stick
             : event == kFeature    ? m.feature
             : event == kOther      ? m.other
                                    : std::numeric_limits<double>::quiet_NaN();
    };
    if (mode == 2) {
      fallback("a tip contact that jams");
      return TipExit::kDone;
    }
    S st{c, theta, face, travel};
    auto keep = [&] {
      c = st.c;
      theta = st.theta;
      face = st.face;
      travel = st.travel;
    };
    const double h = kTipStep * d;
    const double resolution = std::ldexp(h, -kTipBisections);  // the bisection's bracket at its end
    Measures st_measures;  // st's, where known
    for (;;) {
      Vec2 v1;
      const double w1 = rate(st, &v1);  // every trial step below starts from st
      const Touch step_pair = touch_active(st);
      step_contact = &step_pair;
      const bool alone = !(second_near(st, step_pair) < kNoLimit);
      S next = advance(st, step_pair, alone, w1, v1, h);
      Measures m_hi, m_lo = st_measures;
      TipEvent next_event = event_at(next, &m_hi);
      if (next_event == kNone) {
        trace_step(st, step_pair, alone, w1, v1, next);
        st = next;
        st_measures = m_hi;
        continue;
      }
      // No event after lo, one after hi (the state `next`, its event `next_event`). Bisection, or
      // where the event at hi is a threshold known at both ends, regula falsi with Anderson and
      // Björck's weights (Illinois' on a change of mode; its function falls smoothly through 0: a
      // few trials instead of 32 halvings), to the same bracket.
      double lo = 0, hi = h;
      Illinois weights;
      bool falsi = false;
      // kFeature's and kOther's functions, watched from here on: at the bracket's ends now, then at
      // every trial (event_at).
      S s_lo = st;
      auto watch_event = [&] {
        feature_watched = next_event == kFeature;
        if (feature_watched) {  // the contact at the step's start: its slack
          feature_pair = touch(active, st.c, st.theta, st.face);
          m_lo.feature = pair_slack(active, s_lo.c, s_lo.theta, s_lo.face, feature_pair);
          m_hi.feature = pair_slack(active, next.c, next.theta, next.face, feature_pair);
        }
        watch = next_event == kOther ? m_hi.other_piece : -1;
        if (watch >= 0) {  // the pair that met: its gap
          if (watch < kPieces) {
            watched = touch(watch, next.c, next.theta, next.face);
          } else {
            const Touch ta = touch(active, next.c, next.theta, next.face);
            watched = second_touch(active, next.c, next.theta, next.face, ta);
          }
          m_lo.other = watched_level(s_lo);
          m_hi.other = watched_level(next);
        }
      };
      watch_event();
      // The trials' levels for Anderson and Björck's weights (fewer trials than Illinois' to the
      // same bracket); none on a change of mode, whose brackets keep Illinois' weights (with
      // Anderson and Björck's the state there, nearer the root, more often has the tip contact jam:
      // on the engine benchmark 4 more fallbacks).
      auto level = [&](const Measures& m) { return next_event == kModeChange ? kNoLimit : measure(next_event, m); };
      for (int b = 0; falsi ? hi - lo > resolution && b < 4 * kTipBisections : b < kTipBisections; ++b) {
        double mid = 0.5 * (lo + hi);
        const double g_lo = measure(next_event, m_lo), g_hi = measure(next_event, m_hi);
        if (g_lo > 0 && g_hi <= 0) {
          // Kept half the resolution inside the bracket: once one end sits on the root, the next
          // trial lands beyond it and closes the bracket.
          const double x = std::clamp(weights.Trial(lo, hi, g_lo, g_hi), lo + 0.5 * resolution, hi - 0.5 * resolution);
          if (x > lo && x < hi) {
            mid = x;
            falsi = true;
          }
        }
        if (mid == lo || mid == hi) break;
        const S trial = advance(st, step_pair, alone, w1, v1, mid);
        Measures m_trial;
        const TipEvent trial_event = event_at(trial, &m_trial);
        if (trial_event != kNone) {
          const bool other_event = trial_event != next_event || (trial_event == kOther && m_trial.other_piece != watch);
          if (trial_event != next_event) weights.w_lo = 1;
          const double g_new = level(m_trial);
          hi = mid;
          next = trial;
          next_event = trial_event;
          m_hi = m_trial;
          if (other_event) watch_event();
          weights.ReplacedHi(AndersonBjorck(g_new, g_hi));
        } else {
          lo = mid;
          s_lo = trial;
          m_lo = m_trial;
          weights.ReplacedLo(AndersonBjorck(level(m_trial), g_lo));
        }
      }
      watch = -1;
      feature_watched = false;
      trace_step(st, step_pair, alone, w1, v1, next);
      st = next;
      st_measures = Measures{};  // an event's state: its measures are not all known
      keep();
      if (!std::isfinite(travel) || !std::isfinite(c.x()) || !std::isfinite(c.y())) {
        fallback("a singular segment");
        return TipExit::kDone;
      }
      const Touch ta = touch_active(st);
      switch (next_event) {
        case kNone:
        case kModeChange:
          mode = mode_at(ta, c);
          if (mode == 2) {
            fallback("a tip contact that jams");
            return TipExit::kDone;
          }
          if (++segment >= kMaxSegments) {
            fallback("too many pivots");
            return TipExit::kDone;
          }
          continue;
        case kFeature:
          feature = ta.vertex;
          if (++features > 4 * n + kMaxSegments) {
            fallback("too many pivots");
            return TipExit::kDone;
          }
          continue;
        case kOther: {
          // An edge flush on the face's line (within the face or past its end) ends it; another
          // meeting of two pieces is the crease between the face's end and a tip, or both tips.
          int on_line = 0, lowest = 0;
          for (int i = 0; i < n; ++i) {
            const Vec2 v = placed(i, c, theta);
            if (std::abs(v.x() - kappa - face) < kOnFace * d) ++on_line;
            if (v.x() < placed(lowest, c, theta).x()) lowest = i;
          }
          if (on_line >= 2) {
            pivot = lowest;
            face = placed(pivot, c, theta).x() - kappa;
            return TipExit::kFlush;
          }
          // The contacts now: every piece touching, and a second feature on the active one.
          std::vector<Touch> contacts;
          for (int p = 0; p < kPieces; ++p) {
            const Touch tp = touch(p, c, theta, face);
            if (tp.gap <= kOnFace * d) contacts.push_back(tp);
          }
          const Touch extra = second_touch(active, c, theta, face, ta);
          if (extra.gap <= kOnFace * d) contacts.push_back(extra);
          const char* why = contacts.size() != 2 ? "three contacts on jaw 1"
                            : extra.gap <= kOnFace * d ? "two features of the part sliding on one piece of jaw 1"
                            : touch(kFacePiece, c, theta, face).gap <= kOnFace * d
                                ? "a contact sliding on the crease of jaw 1's face and tip"
                                : "a part sliding on both of jaw 1's tips";
          if (contacts.size() == 2) two_contacts(contacts[0], contacts[1], why);
          else pushes_on(why, segment + 1);
          return TipExit::kDone;
        }
        case kBackOnFace:
          pivot = ta.vertex;
          return TipExit::kFace;
        case kOnto: {  // two contacts on the face: the step's own, and the other vertex
          Touch own = pair_touch(active, st.c, st.theta, st.face, *step_contact), other;
          if (std::isnan(own.gap)) own = ta;
          onto_face(st.c, st.theta, st.face, step_contact, &other);
          two_contacts(own, other, "two contacts on jaw 1's face, one inside the part's hull");
          return TipExit::kDone;
        }
        case kBesideEnd:
          pushes_on("the part reaches beside jaw 1's end", segment + 1);
          return TipExit::kDone;
        case kOffTip:  // the part is left beside jaw 1: Box2D pushes on (and decides where it goes)
          hand_over(c, theta, face, travel, segment + 1);
          return TipExit::kDone;
        case kReachJaw2:
          end.at_jaw2 = true;
          end.omega = rate(st, &end.velocity);
          hand_over(c, theta, face, travel, segment + 1);
          return TipExit::kDone;
        case kOverBudget:
          fallback("the push outlasts the step budget");
          return TipExit::kDone;
      }
    }
  };

  for (int segment = 0; segment < kMaxSegments; ++segment) {
    end.segments = segment;
    if (pivot < 0) {
      const double travel0 = travel;
      const TipExit exit = tip_push(segment);
      if (exit == TipExit::kDone) return end;
      lifted = -1;
      if (exit == TipExit::kFace) continue;
      // Back flush at once: the turn over the tip would press the edge's other end into the face.
      tip_refused = travel - travel0 <= kOnFace * d;
    }
    // The vertices on the face: the pivot, and a second one if an edge is flush. Hull behind the
    // face's line lies beside jaw 1's end: then the tips and the end side are watched too.
    int flush = -1;
    bool beside = false;
    for (int i = 0; i < n; ++i) beside = beside || placed(i, c, theta).x() - kappa - face < -kOnFace * d;
    for (int i = 0; i < n; ++i)
      if (i != pivot && std::abs(placed(i, c, theta).x() - kappa - face) < kOnFace * d) {
        if (flush >= 0) return fallback("three vertices on jaw 1's face");
        flush = i;
      }
    const double pivot_y = placed(pivot, c, theta).y();
    bool ghost = false;  // the flush hull edge spans a concavity over a tip: its far end touches nothing
    if (flush >= 0 && std::abs(placed(flush, c, theta).y()) > face_end && std::abs(pivot_y) < face_end) {
      const int tip = placed(flush, c, theta).y() > 0 ? kUpperTip : kLowerTip;
      if (touch(tip, c, theta, face).gap > kOnFace * d && touch(kFacePiece, c, theta, face).vertex == pivot) {
        ghost = true;
        beside = true;  // the far end lies beside jaw 1's end: the tips and the end side are watched
        lifted = flush;  // (not a neighbour to turn flush: it is on the line already)
        flush = -1;
      }
    }
    if (flush >= 0) {
      // An edge reaching past the flat face's end touches it up to there (and the tip's circle at
      // its top): the contacts span the edge clipped to the face, as Box2D's face contacts do.
      const double other_y = placed(flush, c, theta).y();
      const double reach_p = std::clamp(pivot_y, -face_end, face_end), reach_o = std::clamp(other_y, -face_end, face_end);
      const double lo = std::min(reach_p, reach_o), hi = std::max(reach_p, reach_o);
      if (c.y() > lo + kFootBand * d && c.y() < hi - kFootBand * d) {
        // Mason's stable push: the part rests on the edge, and is pushed on with it (Box2D's settle
        // window, which CloseFrom skips where it cannot meet jaw 2).
        end.stable_flush = true;
        return hand_over(c, theta, face, travel, segment + 1);
      }
      if (c.y() >= lo - kFootBand * d && c.y() <= hi + kFootBand * d)
        return fallback("a flush edge on a watershed");
      // The part tips onto the end of the contacts nearer its centre of mass; the other end lifts.
      // (The far end instead when the nearer one's turn would not lift the other: docs/physics.md.)
      const bool other_nearer = (std::abs(c.y() - reach_o) < std::abs(c.y() - reach_p)) != (far_end || tip_refused);
      if (std::abs(other_nearer ? other_y : pivot_y) > face_end) {  // over the tip: it turns on the tip
        if (tip_refused) return fallback("a flush edge past the face's end that turns about neither end");
        pivot = -1;
        far_end = false;
        continue;
      }
      tip_refused = false;
      lifted = other_nearer ? pivot : flush;
      if (other_nearer) pivot = flush;
    } else if (std::abs(pivot_y) > face_end) {
      pivot = -1;  // the vertex is past the flat face
      continue;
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
    // A sliding pivot whose limit surface gives no compressive push (φ's cosine and sine).
    auto jammed_at = [&](double cos_phi, double sin_phi) {
      if (sticking) return false;
      const double sy = pv.a * sin_phi, t = sigma * mu * (pv.a * cos_phi - kappa) - sy;
      return pb.mean_radius * pb.mean_radius - sy * t <= 0;
    };
    if (jammed_at(std::cos(phi0), std::sin(phi0))) return fallback("a sliding contact that jams");
    const int dir = Sign(pv.Rate(phi0, sticking, sigma));
    if (dir == 0) return fallback("a pivot that does not turn");
    if (lifted >= 0 && !ghost) {  // the lifted end must rise off the face under this pivot's turn
      const Vec2 e = placed(lifted, c, theta) - placed(pivot, c, theta);
      if (-e.y() * dir <= 0) {
        if (far_end) return fallback("a flush edge whose ends do not part");
        far_end = true;  // try the turn about the other end
        std::swap(pivot, lifted);
        --segment;
        continue;
      }
    }
    far_end = false;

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
    // The grid tests every event at one φ: its cosine and sine are taken once there, the pose solved
    // once where an event needs it.
    struct Trig {
      double phi = std::numeric_limits<double>::quiet_NaN(), cos = 0, sin = 0;
    } trig;
    auto trig_at = [&](double phi) -> const Trig& {
      if (phi != trig.phi) trig = {phi, std::cos(phi), std::sin(phi)};
      return trig;
    };
    const TravelFrom travel_to(pv, phi0, sticking, sigma);
    double last_phi = std::numeric_limits<double>::quiet_NaN();
    State last;
    auto at = [&](double phi) {
      if (phi == last_phi) return last;
      State st;
      const Trig& tr = trig_at(phi);
      const double ds = travel_to(phi, tr.cos, tr.sin);
      st.face = face0 + ds;
      st.travel = travel0 + ds;
      st.theta = theta0 + (phi - phi0);
      const Vec2 w(pv.a * tr.cos, pv.a * tr.sin);
      if (sticking) {  // the contact's material point moves with the jaw: the core rolls on its skin
        st.qy = qy0 + kappa * (phi - phi0);
        st.c = Vec2(st.face + kappa - w.x(), st.qy - w.y());
      } else {  // the centre moves along the force, on the friction cone's edge
        const double cx = st.face + kappa - w.x();
        st.c = Vec2(cx, c0.y() + sigma * mu * (cx - c0.x()));
        st.qy = st.c.y() + w.y();
      }
      last_phi = phi;
      last = st;
      return st;
    };
    // The events as predicates of φ, false at φ0.
    enum Event { kMode, kTip, kJaw2, kBudget, kJam, kTipTouch, kFaceTouch, kBesideEnd, kEvents };
    // Sticking, the travel grows with φ all the way to phi_limit (ds/dφ keeps its sign before the
    // asymptote), so the segment's end bounds it: where that rules out the step budget and jaw 2
    // (the hull within its circle about the centre), the grid need not solve the pose.
    const double travel_bound = sticking ? travel_to(phi_limit, std::cos(phi_limit), std::sin(phi_limit)) + 1e-9 * d : kNoLimit;
    auto happened = [&](int event, double phi) {
      switch (event) {
        case kMode: {
          const Trig& tr = trig_at(phi);
          return sticking ? NeedAt(pv, tr.cos, tr.sin) > mu : NeedAt(pv, tr.cos, tr.sin) <= mu;
        }
        case kTip: return std::abs(sticking ? qy0 + kappa * (phi - phi0) : at(phi).qy) > face_end;
        case kJaw2: {
          if (travel_bound < kNoLimit &&
              pb.jaw2_face - (face0 + travel_bound + kappa - pv.a * trig_at(phi).cos + hull_radius + kappa) > pb.jaw2_reach)
            return false;
          const State st = at(phi);
          if (pb.jaw2_face - (st.c.x() + hull_radius + kappa) > pb.jaw2_reach) return false;
          return jaw2_gap(st.c, st.theta) <= pb.jaw2_reach;
        }
        case kBudget: return travel0 + travel_bound <= pb.max_travel ? false : at(phi).travel > pb.max_travel;
        case kJam: {
          const Trig& tr = trig_at(phi);
          return jammed_at(tr.cos, tr.sin);
        }
        case kTipTouch: {
          if (!beside) return false;
          const State st = at(phi);
          return touch(kUpperTip, st.c, st.theta, st.face).gap <= 0 || touch(kLowerTip, st.c, st.theta, st.face).gap <= 0;
        }
        case kFaceTouch: {
          if (!beside) return false;
          const State st = at(phi);
          return onto_face(st.c, st.theta, st.face, nullptr, nullptr);  // (the pivot's own depth is 0)
        }
        case kBesideEnd: {
          if (!beside) return false;
          const State st = at(phi);
          return beside_end(st.c, st.theta, st.face);
        }
      }
      return false;
    };
    // The events that end on a threshold as levels of φ: the predicate is level > 0 (level ≥ 0 where
    // it is ≤ or ≥: `reached_at_zero`), the same comparison rearranged; NaN for the others.
    auto level = [&](int event, double phi) {
      switch (event) {
        case kMode: {
          const Trig& tr = trig_at(phi);
          return sticking ? NeedAt(pv, tr.cos, tr.sin) - mu : mu - NeedAt(pv, tr.cos, tr.sin);
        }
        case kTip: return std::abs(at(phi).qy) - face_end;
        case kJaw2: {
          const State st = at(phi);
          return pb.jaw2_reach - jaw2_gap(st.c, st.theta);
        }
        case kBudget: return at(phi).travel - pb.max_travel;
      }
      return std::numeric_limits<double>::quiet_NaN();
    };
    auto reached_at_zero = [&](int event) { return event == kJaw2 || (event == kMode && !sticking); };
    double prev = phi0, hit = phi_limit;
    int event = -1;
    for (int k = 1; k <= kBracketGrid && event < 0; ++k) {
      const double phi = phi0 + (phi_limit - phi0) * k / kBracketGrid;
      for (int e = 0; e < kEvents; ++e) {
        if (!happened(e, phi)) continue;
        // The predicate is false at lo, true at hi. Closed to the last bit of φ: by regula falsi
        // with the Illinois weights where the event has a level (a bisection every fourth trial
        // keeps the bracket halving), else by bisection; where the predicate turns once in the
        // bracket both end on the same last bit.
        double lo = prev, hi = phi;
        double g_lo = level(e, lo), g_hi = level(e, hi);
        const bool falsi = !std::isnan(g_hi);
        Illinois weights;
        for (int b = 0; b < (falsi ? 4 * kBisections : kBisections); ++b) {
          double mid = 0.5 * (lo + hi);
          if (mid == lo || mid == hi) break;
          if (falsi && b % 4 != 3) {
            // A trial that rounds onto an end (or past it) puts the root within a bit of that end:
            // the next double inside is tried, which closes the bracket if it holds the event.
            const double x = weights.Trial(lo, hi, g_lo, g_hi), past_lo = (x - lo) * (hi - lo);
            if ((x - lo) * (x - hi) < 0) mid = x;
            else if (past_lo <= 0) mid = std::nextafter(lo, hi);
            else if (past_lo > 0) mid = std::nextafter(hi, lo);  // (NaN: the midpoint)
          }
          if (!falsi) {
            (happened(e, mid) ? hi : lo) = mid;
            continue;
          }
          const double g = level(e, mid);
          if (reached_at_zero(e) ? g >= 0 : g > 0) {
            hi = mid;
            g_hi = g;
            weights.ReplacedHi();
          } else {
            lo = mid;
            g_lo = g;
            weights.ReplacedLo();
          }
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
    const double phi_final = event < 0 ? phi_end : hit;
    const State st = at(phi_final);
    // The trace: φ at each trace travel by bisection (the travel is monotone in φ within a segment).
    trace_between(travel0, st.travel, [&](double at_travel) {
      double lo = phi0, hi = phi_final;
      for (int b = 0; b < kBisections; ++b) {
        const double mid = 0.5 * (lo + hi);
        if (mid == lo || mid == hi) break;
        (at(mid).travel < at_travel ? lo : hi) = mid;
      }
      const State sh = at(hi);
      return PushState{sh.c, sh.theta, sh.face, sh.travel};
    });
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
      case kTip:  // on to the face's end: integrated from here
        pivot = -1;
        break;
      case kJaw2: {  // Box2D makes the contact (with any feature of jaw 2)
        end.at_jaw2 = true;
        const Twist tw = ContactTwist(placed(pivot, c, theta) - Vec2(kappa, 0) - c, Vec2(1, 0), rho, mu,
                                      sticking ? 0 : static_cast<int>(sigma));
        end.velocity = tw.v;
        end.omega = tw.omega;
        return hand_over(c, theta, face, travel, segment + 1);
      }
      case kBudget: return fallback("the push outlasts the step budget");
      case kJam: return fallback("a sliding contact that jams");
      case kTipTouch: {
        Touch on_face;
        on_face.core = placed(pivot, c, theta);
        on_face.normal = Vec2(1, 0);
        for (const int p : {kUpperTip, kLowerTip}) {
          const Touch tp = touch(p, c, theta, face);
          if (tp.gap <= kOnFace * d) return two_contacts(on_face, tp, "a contact sliding on jaw 1's face and tip at once");
        }
        return pushes_on("the part meets jaw 1's tip beside its face contact", segment + 1);
      }
      case kFaceTouch: {
        Touch on_face;
        on_face.core = placed(pivot, c, theta);
        on_face.normal = Vec2(1, 0);
        Touch other;
        onto_face(c, theta, face, nullptr, &other);
        return two_contacts(on_face, other, "two contacts on jaw 1's face, one of them not the pivot's hull neighbour");
      }
      case kBesideEnd: return pushes_on("the part reaches beside jaw 1's end", segment + 1);
    }
  }
  return fallback("too many pivots");
}

}  // namespace pushgrasp
