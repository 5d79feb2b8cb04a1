// Held at first touch, or squeezed until the contacts jam (event_close.h; docs/physics.md, "Held at
// first touch", "Squeezed until the contacts jam").
//
// Each jaw is modelled as Box2D has it (event_push.h): a flat face whose core segment lies a skin
// κ behind the face, |y| ≤ face_end, and two tip circles of radius R centred R behind the face at
// y = ±(h − R); the part is its convex cores, each point a disc of radius κ. A core point touches
// the face at gap 0 = its distance beyond the face line less κ, a tip at its distance from the
// circle's centre less R + κ.
#include "event_close.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>

#include "quasi_static.h"

namespace pushgrasp {
namespace {

constexpr double kBears = 1e-5;    // a contact this close to touching [diameters] bears (the carried
                                   // push's linearisation leaves less; Box2D's squeeze presses more)
constexpr int kRootTrials = 12;
constexpr double kRootTolerance = 1e-11;  // jaw 2 touches within this [diameters]
constexpr double kFlush = 1e-9;         // a tip contact's normal this near the face's [rad]: on the face's line
constexpr double kCarried = 0.02;  // the most travel [diameters] carried on to jaw 2 (the push hands
                                   // over once a bound of jaw 2's gap, widened past its ends, is
                                   // within reach: the gap itself may be a few steps more)

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kHorizon = 2 * kCarried;  // gaps are sought below this [diameters]: farther cores are skipped

// Calls add(u) with the other coordinate of the points of a convex polygon clipped to the band
// lo <= (its `axis` coordinate) <= hi that bound it: its vertices inside and where its edges cross
// the band's borders.
template <typename Add>
void ClipToBand(std::span<const Vec2> poly, int axis, double lo, double hi, const Add& add) {
  const int other = 1 - axis;
  Vec2 prev = poly.back();
  for (const Vec2& v : poly) {
    if (v[axis] >= lo && v[axis] <= hi) add(v[other]);
    for (const double border : {lo, hi})
      if ((prev[axis] - border) * (v[axis] - border) < 0)
        add(prev[other] + (v[other] - prev[other]) * (border - prev[axis]) / (v[axis] - prev[axis]));
    prev = v;
  }
}

// The extent in x of convex polygons clipped to a band of y.
struct Extent {
  double min_x = kInf, max_x = -kInf;
  void Add(std::span<const Vec2> poly, double lo, double hi) {
    ClipToBand(poly, 1, lo, hi, [this](double x) {
      min_x = std::min(min_x, x);
      max_x = std::max(max_x, x);
    });
  }
};
const Extent kNoExtent;  // (empty)

// Whether a convex polygon clipped to the band lo <= x <= hi reaches within |y| < reach.
bool ReachesInBandX(std::span<const Vec2> poly, double lo, double hi, double reach) {
  double min_y = kInf, max_y = -kInf;
  ClipToBand(poly, 0, lo, hi, [&](double y) {
    min_y = std::min(min_y, y);
    max_y = std::max(max_y, y);
  });
  return min_y < reach && max_y > -reach;
}

// A lower bound of p's distance from a convex polygon (counter-clockwise) outside it: the most it
// lies beyond any edge's line (separating axes).
double SeparationBound(std::span<const Vec2> poly, const Vec2& p) {
  double most = -kInf;
  Vec2 prev = poly.back();
  for (const Vec2& v : poly) {
    const Vec2 e = v - prev;
    most = std::max(most, Cross(p - prev, e) / e.norm());
    prev = v;
  }
  return most;
}

// A polygon's bounding box.
struct Box {
  Vec2 lo{0, 0}, hi{0, 0};
  void Fit(std::span<const Vec2> poly) {  // (no vertices: a box holding nothing)
    lo = Vec2(kInf, kInf), hi = Vec2(-kInf, -kInf);
    for (const Vec2& v : poly) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  }
  // p's distance from the box: a lower bound of its distance from the polygon (cheaper than
  // SeparationBound's); −∞ inside the box, where p may be inside the polygon.
  double Distance(const Vec2& p) const {
    const Vec2 out = (lo - p).cwiseMax(p - hi).cwiseMax(0.0);
    return out == Vec2(0, 0) ? -kInf : out.norm();
  }
};

// The point of a convex polygon nearest p, whether it is a vertex, which one (else the edge's first
// vertex), and whether p is inside.
struct Nearest {
  Vec2 point{0, 0};
  bool vertex = false, inside = true;
  int index = -1;
};
Nearest NearestPoint(std::span<const Vec2> poly, const Vec2& p) {
  Nearest best;
  double best_d2 = kInf;
  const int n = static_cast<int>(poly.size());
  Vec2 prev = poly.back();
  for (int i = 0; i < n; ++i) {
    const Vec2& v = poly[i];
    const Vec2 e = v - prev;
    if (Cross(e, p - prev) < 0) best.inside = false;  // counter-clockwise: p right of an edge is outside
    const double len2 = e.squaredNorm();
    const double t = len2 > 0 ? std::clamp((p - prev).dot(e) / len2, 0.0, 1.0) : 0.0;
    const Vec2 q = prev + t * e;
    if ((q - p).squaredNorm() < best_d2) {
      best_d2 = (q - p).squaredNorm();
      best.point = q;
      best.vertex = t == 0 || t == 1;
      best.index = t == 1 ? i : (i + n - 1) % n;
    }
    prev = v;
  }
  return best;
}

// A contact as the close sees it: how near touching it is, and the forces it can take (within
// half_angle of the axis, jaw → part).
struct Touching {
  Contact contact;
  double gap = 0;
  Vec2 axis{1, 0};
  double half_angle = 0;
  double excess = 0;  // its piece's (PushProblem::piece_excess)
  int feature = -1;   // which feature of which core: a vertex, or an edge against a tip (below)
  bool side_crest = false;  // a vertex within two skins of where the arc meets the end side (below)
};

// One jaw as the close sees it: its face line and which way it faces.
struct Jaw {
  int number = 1;   // 1 or 2
  double face = 0;  // the face's x (its real surface)
  double side = 1;  // +1: jaw 1 (the part at larger x), −1: jaw 2
};

class Geometry {
 public:
  explicit Geometry(const PushProblem& pb)
      : pb_(pb), kappa_(pb.skin), tip_y_(pb.half_length - pb.tip_radius), face_end_(tip_y_ - pb.skin),
        own_hull_(pb.pieces.empty() ? std::vector<Polygon>{pb.hull} : std::vector<Polygon>{}),
        cores_(pb.pieces.empty() ? own_hull_ : pb.pieces), cone_(std::atan(pb.mu)), mids_(cores_.size()),
        placed_(cores_.size()) {
    const PushPart derived = pb.prepared != nullptr ? PushPart{} : PreparePush(pb);
    const PushPart& part = pb.prepared != nullptr ? *pb.prepared : derived;
    bounds_.reserve(cores_.size());
    std::size_t vertices = 0;
    for (std::size_t k = 0; k < cores_.size(); ++k) {
      bounds_.push_back({part.bound_center[k], part.bound_radius[k]});
      placed_[k].first = vertices;
      vertices += cores_[k].size();
    }
    placed_vertices_.resize(vertices);
  }
  bool Valid() const { return face_end_ > 0 && pb_.tip_radius > 0; }
  // The farthest any point of the part (its skin included) lies from its centre of mass.
  double Reach() const {
    double reach = 0;
    for (const Bound& b : bounds_) reach = std::max(reach, b.mid.norm() + b.radius);
    return reach + kappa_;
  }
  // The part placed at a pose: the cores' bounding circles now, each core's vertices once asked for.
  // (Placed again at the same pose, nothing changes: the squeeze's steps ask twice.)
  void Place(const Vec2& center, double theta) {
    if (placed_any_ && center == center_ && theta == theta_) return;
    placed_any_ = true;
    theta_ = theta;
    co_ = std::cos(theta), si_ = std::sin(theta), center_ = center;
    for (std::size_t k = 0; k < cores_.size(); ++k) mids_[k] = Turn(bounds_[k].mid) + center;
    ++placement_;  // (every core's placed vertices and clip now out of date)
  }
  std::span<const Vec2> Core(std::size_t k) const { return {placed_vertices_.data() + Placed(k).first, cores_[k].size()}; }
  // ReachesInBandX of core k placed. (A core whose box lies beyond the band has no vertex in it and
  // no edge across it; one whose box lies beyond the reach, farther than rounding, clips to nothing
  // within it: the clip's points lie within its box but for rounding.)
  bool CoreReachesInBandX(std::size_t k, double lo, double hi, double reach) const {
    const Box& box = CoreBox(k);
    const double rounding = 1e-9 * pb_.diameter;
    if (box.hi.x() < lo || box.lo.x() > hi || box.lo.y() - rounding >= reach || box.hi.y() + rounding <= -reach) return false;
    return ReachesInBandX(Core(k), lo, hi, reach);
  }
  // Vertex i of core k placed (the same arithmetic as Placed's: the same bits), without placing
  // the whole core.
  Vec2 Vertex(std::size_t k, int i) const {
    return placed_[k].placed == placement_ ? placed_vertices_[placed_[k].first + i] : Vec2(Turn(cores_[k][i]) + center_);
  }
  // Core k's bounding box, placed.
  const Box& CoreBox(std::size_t k) const { return Placed(k).box; }
  // Core k placed, clipped to the face's span (Gap's and Contacts' for every jaw at this pose).
  const Extent& FaceBand(std::size_t k) const {
    PlacedCore& p = placed_[k];
    if (p.clipped != placement_) {
      p.band = Clip(k, -face_end_, face_end_);
      p.clipped = placement_;
    }
    return p.band;
  }
  // Core k placed, clipped to the band lo <= y <= hi (Extent::Add's). A core whose box lies within
  // the band has no edge across its borders (its clip is its vertices), one beyond it nothing in it.
  Extent Clip(std::size_t k, double lo, double hi) const {
    const Box& box = CoreBox(k);
    Extent e;
    if (box.hi.y() < lo || box.lo.y() > hi) return e;
    if (box.lo.y() >= lo && box.hi.y() <= hi) {
      for (const Vec2& v : Core(k)) e.min_x = std::min(e.min_x, v.x()), e.max_x = std::max(e.max_x, v.x());
      return e;
    }
    e.Add(Core(k), lo, hi);
    return e;
  }
  // How far core k's bounding circle lies beyond the jaw's face line (negative: across it).
  double Beyond(std::size_t k, const Jaw& jaw) const { return jaw.side * (mids_[k].x() - jaw.face) - bounds_[k].radius; }
  bool WithinBand(std::size_t k, double lo, double hi) const {
    return mids_[k].y() + bounds_[k].radius >= lo && mids_[k].y() - bounds_[k].radius <= hi;
  }
  // The jaw's face moved along x onto the placed part from near it, to its root of the gap by
  // secants (a face contact's gap changes one for one with the face's travel, a tip contact's by its
  // normal's x); false if it does not converge. `horizon`: as far as the face may have to go.
  bool Touch(const Jaw& jaw, double* face, double horizon = kHorizon) const {
    const double d = pb_.diameter;
    double f0 = *face, g0 = Gap({jaw.number, f0, jaw.side}, horizon * d);
    if (std::abs(g0) <= kRootTolerance * d) return true;
    double f1 = f0 + jaw.side * g0, g1 = Gap({jaw.number, f1, jaw.side}, horizon * d);
    for (int trial = 0; trial < kRootTrials && std::isfinite(g1); ++trial) {
      if (std::abs(g1) <= kRootTolerance * d) {
        *face = f1;
        return true;
      }
      if (!(g1 != g0)) break;
      const double f2 = f1 - g1 * (f1 - f0) / (g1 - g0);
      f0 = f1, g0 = g1, f1 = f2, g1 = Gap({jaw.number, f1, jaw.side}, horizon * d);
    }
    return false;
  }
  // The contact `was` (as Contacts found it) with the part placed now: its feature's point, normal
  // and gap. False where that feature no longer makes the contact (a vertex beyond the face's span
  // or the end side's, no longer the nearest feature of its core to the tip, or round past the tip
  // onto its end side).
  bool Follow(const Jaw& jaw, const Touching& was, Touching* now) const {
    const std::size_t core = static_cast<std::size_t>(was.feature / (4 * kMaxVertices));
    const int index = (was.feature % (4 * kMaxVertices)) / 4, m = static_cast<int>(cores_[core].size());
    // (A Runge–Kutta stage asks for two or three vertices of a core at a pose: placed alone.)
    const auto poly = [&](int i) { return Vertex(core, i); };
    *now = was;
    if (was.feature % 4 == kSideVertex) {
      const Vec2 v = poly(index);
      const double sign = was.contact.normal.y() > 0 ? 1 : -1;
      if (!OnSide(jaw, v)) return false;
      now->gap = sign * v.y() - pb_.half_length - kappa_;
      now->contact.point = Vec2(v.x(), sign * pb_.half_length);
      return true;
    }
    if (!was.contact.tip) {
      const Vec2 v = poly(index);
      if (!(std::abs(v.y()) <= face_end_)) return false;
      now->gap = jaw.side * (v.x() - jaw.face) - kappa_;
      now->contact.point = Vec2(jaw.face, v.y());
      return true;
    }
    const Vec2 center = TipCenter(jaw, was.contact.point.y() > 0 ? 1 : -1);
    Vec2 q = poly(index);
    if (was.feature % 4 == kVertex) {
      if ((center - q).dot(poly((index + 1) % m) - q) > 0 || (center - q).dot(poly((index + m - 1) % m) - q) > 0) return false;
    } else {
      const Vec2 e = poly((index + 1) % m) - q;
      const double t = (center - q).dot(e) / e.squaredNorm();
      if (!(t > 0 && t < 1)) return false;
      q += t * e;
    }
    const double distance = (q - center).norm();
    const Vec2 n = (q - center) / distance;
    if (!(n.x() * jaw.side > 0)) return false;  // round onto the end side
    now->gap = distance - pb_.tip_radius - kappa_;
    now->contact.point = center + pb_.tip_radius * n;
    now->contact.normal = n;
    now->axis = n;
    return true;
  }
  double Excess(std::size_t k) const { return k < pb_.piece_excess.size() ? pb_.piece_excess[k] : 0.0; }
  // Whether any of the placed part (its cores and their skin) lies between the two jaws' faces
  // within their length: Box2D ends the close as pushed_out once none does.
  bool MaterialBetween(double jaw1_face, double jaw2_face) const {
    const double reach = pb_.half_length + kappa_;
    for (std::size_t k = 0; k < cores_.size(); ++k) {
      if (!WithinBand(k, -reach, reach)) continue;
      // (A vertex of it within the band and between the faces is enough; else its clip decides.)
      for (const Vec2& v : Core(k))
        if (v.y() >= -reach && v.y() <= reach && v.x() + kappa_ >= jaw1_face && v.x() - kappa_ <= jaw2_face) return true;
      const Extent e = Clip(k, -reach, reach);
      if (e.max_x + kappa_ >= jaw1_face && e.min_x - kappa_ <= jaw2_face) return true;
    }
    return false;
  }
  // Whether the placed part comes within `tolerance` of the jaw behind its tips' centres (its ends
  // or back), where the contacts model no surface but Box2D's jaw has one.
  bool NearBehindTips(const Jaw& jaw, double tolerance) const {
    const double reach = pb_.half_length + kappa_ + tolerance, behind_tips = jaw.face - jaw.side * pb_.tip_radius,
                 back = jaw.face - jaw.side * (Thickness() + kappa_ + tolerance);
    for (std::size_t k = 0; k < cores_.size(); ++k)
      if (Beyond(k, jaw) <= -pb_.tip_radius + tolerance &&
          CoreReachesInBandX(k, std::min(behind_tips, back), std::max(behind_tips, back), reach))
        return true;
    return false;
  }
  double Thickness() const { return std::min(pb_.jaw_thickness, 2 * pb_.diameter); }  // (∞: as deep as matters)
  Vec2 TipCenter(const Jaw& jaw, double sign) const { return {jaw.face - jaw.side * pb_.tip_radius, sign * tip_y_}; }
  // The least gap of the placed part to the jaw: its face within the face's span, and its tips.
  // A core whose bounding circle is farther than the least gap so far cannot lessen it.
  // Within the face's span a core wholly behind the jaw's back is clear of it; one reaching from
  // there to in front of it passes through the jaw (−∞: the close is Box2D's).
  // Beyond `horizon`, any value at least that (a core farther cannot lessen it: it is not looked at).
  double Gap(const Jaw& jaw, double horizon = kInf) const {
    double gap = horizon;
    const double back = -(Thickness() + kappa_);
    for (std::size_t k = 0; k < cores_.size(); ++k) {
      if (!WithinBand(k, -face_end_, face_end_) || Beyond(k, jaw) - kappa_ >= gap) continue;
      const Extent& e = FaceBand(k);
      if (!(e.min_x <= e.max_x)) continue;  // the core misses the span
      const double near = jaw.side > 0 ? e.min_x - jaw.face : jaw.face - e.max_x;  // across the face line: < 0
      const double far = jaw.side > 0 ? e.max_x - jaw.face : jaw.face - e.min_x;
      if (far < back) continue;
      if (near < back) return -kInf;
      gap = std::min(gap, near - kappa_);
    }
    for (const double sign : {-1.0, 1.0}) {
      const Vec2 center = TipCenter(jaw, sign);
      for (std::size_t k = 0; k < cores_.size(); ++k) {
        if ((mids_[k] - center).norm() - bounds_[k].radius - pb_.tip_radius - kappa_ >= gap ||
            CoreBox(k).Distance(center) - pb_.tip_radius - kappa_ >= gap + 1e-9 * pb_.diameter ||
            SeparationBound(Core(k), center) - pb_.tip_radius - kappa_ >= gap)
          continue;
        const Nearest q = NearestPoint(Core(k), center);
        gap = std::min(gap, (q.inside ? -1 : 1) * (q.point - center).norm() - pb_.tip_radius - kappa_);  // signed: continuous
      }
    }
    return gap;
  }
  // Every point of the placed part within `tolerance` of touching the jaw, as Box2D reports one: on
  // the face at the face's line, on a tip at the circle, on an end side at its line; and its friction
  // cone, narrowed where Box2D may give it another normal (below).
  // False where the close is Box2D's: a vertex where the face meets the arc or at the jaw's back
  // corner, or the part reaching into the jaw behind its tips' centres.
  bool Contacts(const Jaw& jaw, double tolerance, std::vector<Touching>* out) const {
    const double cone = cone_;
    // Behind the tips' centres the jaw is a box of its thickness: the part, each core point a disc
    // of radius κ, must not reach into it there (an edge along a tip's side may touch where the
    // side begins, as the tip's circle does).
    const double reach = pb_.half_length + kappa_ - tolerance, behind_tips = jaw.face - jaw.side * pb_.tip_radius,
                 back = jaw.face - jaw.side * (Thickness() + kappa_);
    for (std::size_t k = 0; k < cores_.size(); ++k)
      if (Beyond(k, jaw) <= -pb_.tip_radius && CoreReachesInBandX(k, std::min(behind_tips, back), std::max(behind_tips, back), reach))
        return false;
    // Box2D's face fixture ends with its corner cut from a skin short of the arc: within two skins
    // of where the face meets the arc a contact may be with that corner, and its normal the face's or
    // (a vertex against the corner) the part's edge's. An edge lying over the crest is held whichever
    // of its normal and the face's Box2D gives it: its cone is the two cones' common part. A vertex
    // there is Box2D's to close.
    const double crest = 2 * kappa_;
    const Vec2 face_normal(jaw.side, 0);
    for (std::size_t k = 0; k < cores_.size(); ++k) {
      if (Beyond(k, jaw) - kappa_ > tolerance) continue;
      // Within the face's span a core wholly behind the jaw's back is clear of it; one reaching from
      // there to in front of it passes through the jaw (as Gap has them).
      const Extent& e = Beyond(k, jaw) < -(Thickness() + kappa_) ? FaceBand(k) : kNoExtent;
      if (e.min_x <= e.max_x) {
        const double near = jaw.side > 0 ? e.min_x - jaw.face : jaw.face - e.max_x;
        const double far = jaw.side > 0 ? e.max_x - jaw.face : jaw.face - e.min_x;
        if (far < -(Thickness() + kappa_)) continue;
        if (near < -(Thickness() + kappa_)) return false;
      }
      // (None of its vertices is nearer the face's line than its box's nearest x.)
      const Box& box = CoreBox(k);
      if (!(jaw.side * ((jaw.side > 0 ? box.lo.x() : box.hi.x()) - jaw.face) - kappa_ <= tolerance)) continue;
      for (const Vec2& v : Core(k)) {
        const double gap = jaw.side * (v.x() - jaw.face) - kappa_;
        if (!(std::abs(v.y()) <= face_end_ && gap <= tolerance)) continue;
        if (std::abs(v.y()) > tip_y_ - crest) return false;
        out->push_back({{jaw.number, Vec2(jaw.face, v.y()), face_normal, false}, gap, face_normal, cone, Excess(k),
                        Feature(k, static_cast<int>(&v - Core(k).data()), kVertex)});
      }
    }
    for (const double sign : {-1.0, 1.0}) {
      const Vec2 center = TipCenter(jaw, sign);
      for (std::size_t k = 0; k < cores_.size(); ++k) {
        // (Farther than rounding beyond the tolerance, the core's nearest point is not looked for.)
        if ((mids_[k] - center).norm() - bounds_[k].radius - pb_.tip_radius - kappa_ > tolerance ||
            CoreBox(k).Distance(center) - pb_.tip_radius - kappa_ > tolerance + 1e-9 * pb_.diameter)
          continue;
        const Nearest q = NearestPoint(Core(k), center);
        if (q.inside) return false;
        const double distance = (q.point - center).norm(), gap = distance - pb_.tip_radius - kappa_;
        if (!(gap <= tolerance)) continue;
        const Vec2 n = (q.point - center) / distance;
        if (!(n.x() * jaw.side > 0)) continue;  // behind the tip's centre: the end side's (below)
        Touching t{{jaw.number, center + pb_.tip_radius * n, n, true}, gap, n, cone, Excess(k),
                   Feature(k, q.index, q.vertex ? kVertex : kEdge), q.vertex && std::abs(n.x()) * pb_.tip_radius < crest};
        if (std::abs(n.y()) * pb_.tip_radius < crest) {
          if (q.vertex) return false;
          t.axis = (n + face_normal).normalized();
          t.half_angle -= 0.5 * std::acos(std::min(1.0, n.dot(face_normal)));
          if (!(t.half_angle > 0)) return false;
        }
        out->push_back(t);
      }
    }
    // The end sides behind the tips' centres: flat, at |y| = h, a core vertex touching at |y| = h + κ
    // (Box2D labels the contact a tip's). Near the jaw's back its back corner may make it: Box2D's.
    // (Where the arc meets the side, Box2D's cut corner lies a skin inside both: a vertex rounding
    // it is followed from the circle onto the side; held there, it is Box2D's, which may give it its
    // edge's normal as at the face's end.)
    for (std::size_t k = 0; k < cores_.size(); ++k) {
      if (std::abs(mids_[k].y()) + bounds_[k].radius < pb_.half_length + kappa_ - tolerance ||
          Beyond(k, jaw) > -pb_.tip_radius)  // (none of it behind the tips' centres)
        continue;
      // (Its box first: no vertex's gap is less than that of the box's least |y|, none lies deeper
      // behind the face than the box's farthest x.)
      const Box& box = CoreBox(k);
      const double least_y = box.lo.y() > 0 ? box.lo.y() : box.hi.y() < 0 ? -box.hi.y() : 0.0;
      const double deepest = jaw.side * (jaw.face - (jaw.side > 0 ? box.lo.x() : box.hi.x()));
      if (!(least_y - pb_.half_length - kappa_ <= tolerance) || deepest <= pb_.tip_radius) continue;
      for (const Vec2& v : Core(k)) {
        const double sign = v.y() > 0 ? 1 : -1, gap = sign * v.y() - pb_.half_length - kappa_;
        const double behind = jaw.side * (jaw.face - v.x());  // behind the face
        if (!(gap <= tolerance) || behind <= pb_.tip_radius || behind > Thickness() + kappa_) continue;
        if (!OnSide(jaw, v)) return false;
        const Vec2 n(0, sign);
        out->push_back({{jaw.number, Vec2(v.x(), sign * pb_.half_length), n, true}, gap, n, cone, Excess(k),
                        Feature(k, static_cast<int>(&v - Core(k).data()), kSideVertex), behind < pb_.tip_radius + crest});
      }
    }
    return true;
  }
  // Whether a core vertex lies along the end side's flat (behind the arc, which meets it tangent;
  // clear of the back corner by two skins).
  bool OnSide(const Jaw& jaw, const Vec2& v) const {
    const double behind = jaw.side * (jaw.face - v.x());
    return behind > pb_.tip_radius && behind <= Thickness() - 2 * kappa_;
  }

 private:
  const PushProblem& pb_;
  double kappa_, tip_y_, face_end_;
  std::vector<Polygon> own_hull_;       // the cores of a part given without pieces: its hull
  const std::vector<Polygon>& cores_;
  double cone_;  // the friction cone's half angle, atan μ
  struct Bound {
    Vec2 mid;
    double radius;
  };
  std::vector<Bound> bounds_;  // a circle about each core (part frame)
  Vec2 Turn(const Vec2& p) const { return {co_ * p.x() - si_ * p.y(), si_ * p.x() + co_ * p.y()}; }
  // Which feature of which core makes a contact: a vertex (on the face or a tip), an edge (on a tip),
  // or a vertex on the end side.
  enum Kind { kVertex = 0, kEdge = 1, kSideVertex = 2 };
  static int Feature(std::size_t core, int index, Kind kind) { return static_cast<int>(core) * 4 * kMaxVertices + index * 4 + kind; }
  static constexpr int kMaxVertices = 1 << 14;
  bool placed_any_ = false;
  double theta_ = 0, co_ = 1, si_ = 0;
  Vec2 center_{0, 0};
  std::vector<Vec2> mids_;  // the circles' centres, placed
  // A core placed at the pose, once asked for: its vertices and box; and its clip to the face's span.
  struct PlacedCore {
    std::size_t first = 0;  // its vertices' start in placed_vertices_
    Box box;
    Extent band;
    std::uint64_t placed = 0, clipped = 0;  // the placement its vertices and box, and its clip, are for
  };
  mutable std::vector<PlacedCore> placed_;
  std::uint64_t placement_ = 1;  // counts the poses placed at
  mutable std::vector<Vec2> placed_vertices_;  // every core's, one after another
  const PlacedCore& Placed(std::size_t k) const {
    PlacedCore& p = placed_[k];
    if (p.placed != placement_) {
      Vec2* out = placed_vertices_.data() + p.first;
      for (std::size_t i = 0; i < cores_[k].size(); ++i) out[i] = Turn(cores_[k][i]) + center_;
      p.box.Fit({out, cores_[k].size()});
      p.placed = placement_;
    }
    return p;
  }
};

// Whether the squeeze cannot move the part, given force closure: with jaw 1 still and jaw 2 closing,
// no quasi-static motion is consistent with the bearing contacts (force closure admits a static
// answer; this rules out a second, moving one, which Box2D would take: a part squeezed out over the
// jaws' tips). Contacts on the flat faces only: their spans along the faces overlap (a motion would
// press one jaw's contact into its jaw), or the two nearest ends jam. Else up to four points, which
// must jam (SolveQuasiStatic); more, with a tip among them, are Box2D's to close.
bool Wedged(const std::vector<Touching>& touching, double bears, const Vec2& center, const PushProblem& pb) {
  std::vector<const Contact*> points[2];  // each jaw's distinct bearing points (pieces share some)
  for (auto& p : points) p.reserve(touching.size());
  bool on_faces = true;
  for (const Touching& t : touching) {
    if (!(t.gap <= bears)) continue;
    const Contact& c = t.contact;
    const int j = c.jaw - 1;
    on_faces = on_faces && (!c.tip || std::abs(c.normal.y()) <= kFlush);  // (a flush edge over a tip's crest)
    if (std::none_of(points[j].begin(), points[j].end(), [&](const Contact* p) { return (p->point - c.point).norm() <= bears; }))
      points[j].push_back(&c);
  }
  if (points[0].empty() || points[1].empty()) return false;
  // Flat faces in force closure: the spans overlap, or the nearest ends are closer along the faces
  // than μ times the jaws' separation, where two contacts jam (tests/quasi_static_test.cc).
  if (on_faces) return true;
  if (points[0].size() + points[1].size() > kMaxQuasiStaticContacts) return false;
  JawContact contacts[kMaxQuasiStaticContacts];
  int count = 0;
  for (int j = 0; j < 2; ++j)
    for (const Contact* c : points[j]) contacts[count++] = {c->point - center, c->normal, j == 0 ? Vec2(0, 0) : Vec2(-1, 0)};
  return SolveQuasiStatic(contacts, count, pb.mean_radius, pb.mu).status == QuasiStaticTwist::Status::kJammed;
}

// Whether the bearing contacts are in force closure at μ (each cone as its two edges: ForceClosure's
// cones all have one μ).
bool InForceClosure(const std::vector<Touching>& touching, double bears) {
  std::vector<Contact> edges;
  edges.reserve(2 * touching.size());
  for (const Touching& t : touching) {
    if (!(t.gap <= bears)) continue;
    for (const double side : {-1.0, 1.0}) {
      Contact edge = t.contact;
      edge.normal = Rotate(t.axis, side * t.half_angle);
      edges.push_back(edge);
    }
  }
  return RaysResistEveryWrench(edges);
}

// The squeeze (docs/physics.md, "Squeezed until the contacts jam"): jaw 1 still, jaw 2 closing at
// unit speed (or, pushing, jaw 1 moving and jaw 2 still), the part moving at its contacts'
// quasi-static twist (SolveQuasiStatic), followed over the jaw's travel by Runge–Kutta steps (fourth
// order) within which no contact changes its feature or mode, and across such a change (found by
// bisecting the step on whether it stays within the contacts' features and modes) by one
// first-order step of at most kMinStep. A point that touches (found by regula falsi on its gap)
// joins the contacts, one whose twist lifts it off leaves them, until they jam (or, pushing, jaw 2
// is touched). Where the contacts do anything else (the moving jaw left without one, an ambiguous
// twist, a vertex where the face meets the arc or at a jaw's back corner, more than four, the step
// budget), or no part is left between the jaws, nothing: Box2D's to close (from the last step
// in `trace`).
class Squeeze {
 public:
  // `pushing`: jaw 1 pushes (jaw 2 still) until the part touches jaw 2, else jaw 2 closes (jaw 1
  // still).
  Squeeze(Geometry& part, const PushProblem& pb, double jaw1_face, double jaw2_face, bool pushing)
      : part_(part), pb_(pb), jaw1_face_(jaw1_face), jaw2_face_(jaw2_face), d_(pb.diameter), bears_(kBears * d_),
        reach_(part.Reach()), pushing_(pushing) {
    for (std::vector<Touching>& near : near_) near.reserve(kFewNear);
  }

  // From travel 0 to where the contacts jam (closing) or the part first touches jaw 2 (pushing),
  // within `budget` of travel; each step's end in `trace`.
  std::optional<SqueezeState> Run(const SqueezeState& from, double budget, std::vector<SqueezeState>* trace) {
    SqueezeState s = from;
    Look at = Begin(s);
    double h = kStep * d_;
    double change = kInf;  // the travel by which a change lies (a step to it failed there), being approached
    double resume = 0;     // the step in use where it was met (0: none)
    int changes = 0;
    for (int step = 0; step < kMaxSteps; ++step) {
      if (pushing_ && at.ok && std::any_of(at.point, at.point + at.count, [](const Touching& t) { return t.contact.jaw == 2; }))
        return step > 0 ? std::optional<SqueezeState>(s) : std::nullopt;
      if (!pushing_ && at.ok && at.twist.status == QuasiStaticTwist::Status::kJammed) return s;
      if (!Moves(at) || !(at.second > 0)) return std::nullopt;
      // Resting on jaw 1's face as Box2D tests it: its settle window may end the push there (a part
      // turning slower than its tolerance rests), so it is Box2D's to push on.
      if (pushing_ && RestsOnJaw1Face(s, at)) return std::nullopt;
      h = std::min(h, budget - s.travel);
      if (!(h > 0)) return std::nullopt;
      if (pushing_) {
        // Jaw 2 is watched only within the look at a step's end, so a step must not carry a point
        // from beyond it through jaw 2 and back (a corner passing the tip): at most as far as the
        // clearance allows at the fastest any point can close it.
        part_.Place(s.center, s.theta);
        const double clear = part_.Gap(JawAt(1, s.travel)), rate = at.twist.v.norm() + std::abs(at.twist.omega) * reach_;
        if (clear > kLook * d_ && rate > 0) h = std::min(h, std::max((clear - 0.5 * kLook * d_) / rate, kMinStep * d_));
      }
      SqueezeState end;
      Look end_at;
      bool onto = false;  // onto other contacts (across a change, or touched)
      if (!Advance(s, at, h, &end, &end_at)) {
        if (h > kMinStep * d_) {
          // A contact changes its feature or mode within the step: closer to it, by bisection.
          if (!std::isfinite(change)) resume = h;
          change = s.travel + h;
          h *= 0.5;
          continue;
        }
        // At the change: across it in one first-order step, onto the contacts there.
        if (++changes > kMaxChanges) return std::nullopt;
        end = {s.center + h * at.twist.v, s.theta + h * at.twist.omega, s.travel + h};
        end_at = Begin(end);
        onto = true;
      } else if (end_at.second <= 0) {
        const std::optional<SqueezeState> touched = NextTouch(s, at, h, end_at.second);
        if (!touched) return std::nullopt;
        // A touch at once again is a point the twist grazes (lifted off, yet not away): a change.
        if (touched->travel - s.travel < kMinStep * d_ && ++changes > kMaxChanges) return std::nullopt;
        end = *touched;
        end_at = Begin(end);
        onto = true;  // (the change approached, if any, may be no more)
      }
      // Box2D's from the last step: closing, none of the part left between the jaws (squeezed out,
      // or the faces past each other: pushed_out); pushing, the part near jaw 2's ends or back
      // (Box2D's push ends where it touches them).
      part_.Place(end.center, end.theta);
      if (pushing_ ? part_.NearBehindTips(JawAt(1, end.travel), kLook * d_)
                   : !part_.MaterialBetween(jaw1_face_, JawAt(1, end.travel).face))
        return std::nullopt;
      s = end;
      at = end_at;
      trace->push_back(s);
      // Short of a change approached, half way to it (all the way once that is within kMinStep, so
      // that the step across it is at most kMinStep); else back up by doubling, past a change from
      // at least kResume of the step in use where it was met.
      const double left = change - s.travel;
      if (!onto && std::isfinite(change) && left > 0) {
        h = left > kMinStep * d_ ? 0.5 * left : left;
      } else {
        change = kInf;  // (past it, or none found up to it: the steps' ends differ by their errors)
        h = std::min(std::max(2 * h, kResume * resume), kStep * d_);
        resume = 0;
      }
    }
    return std::nullopt;
  }

 private:
  static constexpr int kMax = kMaxQuasiStaticContacts;
  static constexpr std::size_t kFewNear = 8;  // room for the points near a jaw (seldom more)
  static constexpr double kStep = 0.03;     // the longest step [diameters of travel]
  static constexpr double kMinStep = 1e-4;  // a feature or mode change is not sought closer [diameters]
  // Past a change, steps grow back (doubling) from at least this much of the step in use where it was
  // met: four doublings short of it (the steps just past it keep tracing the contacts there; at once
  // back to it, fewer of a squeeze's steps trace a corner along a jaw's end side).
  static constexpr double kResume = 1.0 / 16;
  static constexpr double kLook = 2e-4;     // points this near touching [diameters] are looked at
  static constexpr int kMaxSteps = 400;
  static constexpr int kMaxChanges = 16;    // changes crossed (or touches repeated), before it is Box2D's

  struct Look {
    bool ok = false;       // every contact followed
    int count = 0;
    Touching point[kMax];
    double second = kInf;  // the least gap of any other point
    QuasiStaticTwist twist;
  };
  // Whether `count` contacts move the part at the twist, none of them off.
  static bool Moves(const QuasiStaticTwist& twist, int count) {
    if (twist.status != QuasiStaticTwist::Status::kMoves) return false;
    for (int i = 0; i < count; ++i)
      if (twist.mode[i] == ContactMode::kOff) return false;
    return true;
  }
  static bool Moves(const Look& at) { return at.ok && Moves(at.twist, at.count); }
  static bool Same(const Look& a, const Look& b) {
    if (!Moves(b) || a.count != b.count || a.twist.mode != b.twist.mode) return false;
    for (int i = 0; i < a.count; ++i)
      if (a.point[i].feature != b.point[i].feature || a.point[i].contact.jaw != b.point[i].contact.jaw) return false;
    return true;
  }
  // The contacts at s: those `prev` followed (each by its feature), else every distinct point
  // that bears; their twist in prev's modes if `same_modes` (not consistent: status kJammed), else
  // in whichever modes hold.
  Look LookAt(const SqueezeState& s, const Look* prev, bool same_modes = false) const {
    Look at;
    part_.Place(s.center, s.theta);
    const double same_point = 1e-9 * d_;
    // (Looked at again at the same state, as Begin does after a touch or a lift-off, the points
    // near the jaws are the same.)
    if (!near_valid_ || !SameState(s, near_state_)) {
      near_valid_ = true;
      near_state_ = s;
      near_ok_ = true;
      for (int j = 0; j < 2 && near_ok_; ++j) {
        near_[j].clear();
        near_ok_ = part_.Contacts(JawAt(j, s.travel), kLook * d_, &near_[j]);
      }
    }
    if (!near_ok_) return at;
    auto followed_near = [&](const Touching& t) {
      for (int i = 0; i < at.count; ++i)
        if (at.point[i].contact.jaw == t.contact.jaw && (at.point[i].contact.point - t.contact.point).norm() <= same_point)
          return true;
      return false;
    };
    if (prev) {
      for (int i = 0; i < prev->count; ++i) {
        const std::vector<Touching>& near = near_[prev->point[i].contact.jaw - 1];
        const auto t = std::find_if(near.begin(), near.end(), [&](const Touching& t) { return t.feature == prev->point[i].feature; });
        if (t == near.end()) return at;
        at.point[at.count++] = *t;
      }
    } else {
      for (int j = 0; j < 2; ++j)
        for (const Touching& t : near_[j]) {
          if (!(t.gap <= bears_) || followed_near(t)) continue;
          if (at.count == kMax) return at;
          at.point[at.count++] = t;
        }
    }
    // (An edge over a tip's crest moves on the tip's circle, with its own normal; where it jams it is
    // held only with either normal Box2D may give it: InForceClosure's narrowed cone.)
    JawContact contacts[kMax];
    for (int i = 0; i < at.count; ++i) {
      const Touching& t = at.point[i];
      contacts[i] = {t.contact.point - s.center, t.contact.normal, JawVelocity(t.contact.jaw - 1)};
    }
    for (int j = 0; j < 2; ++j)
      for (const Touching& t : near_[j])
        if (!followed_near(t)) at.second = std::min(at.second, t.gap - LiftedAt(t));
    if (!same_modes)
      at.twist = SolveQuasiStatic(contacts, at.count, pb_.mean_radius, pb_.mu);
    else if (!SolveQuasiStaticModes(contacts, at.count, pb_.mean_radius, pb_.mu, prev->twist.mode.data(), &at.twist))
      at.twist.status = QuasiStaticTwist::Status::kJammed;
    at.ok = true;
    return at;
  }
  // The contacts from s on: every point that bears, less those the twist lifts off. Jaw 1 keeps
  // one; jaw 2, closing, may push the part alone (it is then pushed as jaw 1 pushes it, onto jaw 1).
  Look Begin(const SqueezeState& s) const {
    Look at = LookAt(s, nullptr);
    if (!at.ok || at.twist.status != QuasiStaticTwist::Status::kMoves) return at;
    Look kept = at;
    kept.count = 0;
    bool on[2] = {false, false};
    for (int i = 0; i < at.count; ++i)
      if (at.twist.mode[i] != ContactMode::kOff) {
        kept.point[kept.count++] = at.point[i];
        on[at.point[i].contact.jaw - 1] = true;
      }
    if (pushing_ ? !on[0] : !on[1]) {
      at.ok = false;  // the moving jaw left without a contact: the part left at rest, Box2D's
      return at;
    }
    for (int i = 0; i < at.count; ++i)
      if (at.twist.mode[i] == ContactMode::kOff) Lift(at.point[i]);
    if (kept.count == at.count) return at;
    // Lifted off: looked at again without them (the twist is the same: they bore nothing).
    return LookAt(s, &kept);
  }
  // The contacts `at` follows at s (a Runge–Kutta stage: their features only), their twist in at's
  // modes: false unless each is followed and their twist moves the part in those modes (the stage
  // is then the same as `at`, in Same's terms: the same features, jaws and modes).
  bool Stage(const SqueezeState& s, const Look& at, QuasiStaticTwist* twist) const {
    part_.Place(s.center, s.theta);
    JawContact contacts[kMax];
    for (int i = 0; i < at.count; ++i) {
      const int j = at.point[i].contact.jaw - 1;
      Touching now;
      if (!part_.Follow(JawAt(j, s.travel), at.point[i], &now)) return false;
      contacts[i] = {now.contact.point - s.center, now.contact.normal, JawVelocity(j)};
    }
    return SolveQuasiStaticModes(contacts, at.count, pb_.mean_radius, pb_.mu, at.twist.mode.data(), twist) &&
           Moves(*twist, at.count) && twist->mode == at.twist.mode;
  }
  // One step of length h from s (looked at: `at`); false where a contact's feature or mode changes.
  bool Advance(const SqueezeState& s, const Look& at, double h, SqueezeState* end, Look* end_at) const {
    auto moved = [&](const QuasiStaticTwist& k, double by) {
      return SqueezeState{s.center + by * k.v, s.theta + by * k.omega, s.travel + by};
    };
    QuasiStaticTwist k2, k3, k4;
    if (!Stage(moved(at.twist, 0.5 * h), at, &k2) || !Stage(moved(k2, 0.5 * h), at, &k3) || !Stage(moved(k3, h), at, &k4))
      return false;
    QuasiStaticTwist mean;
    mean.v = (at.twist.v + 2 * k2.v + 2 * k3.v + k4.v) / 6;
    mean.omega = (at.twist.omega + 2 * k2.omega + 2 * k3.omega + k4.omega) / 6;
    *end = moved(mean, h);
    *end_at = LookAt(*end, &at, true);
    return Same(at, *end_at);
  }
  // Another point touches within the step of length h from s: where its gap is 0 (Illinois).
  std::optional<SqueezeState> NextTouch(const SqueezeState& s, const Look& at, double h, double gap_h) const {
    double lo = 0, g_lo = at.second, hi = h, g_hi = gap_h;
    int kept = 0;  // which end the last two estimates kept (Illinois: halve the other's gap)
    for (int trial = 0; trial < 60; ++trial) {
      // (A gap beyond those looked at is +∞: halve the step towards it.)
      const double x = !std::isfinite(g_lo) || g_lo == g_hi ? 0.5 * (lo + hi) : lo + (hi - lo) * g_lo / (g_lo - g_hi);
      SqueezeState end;
      Look end_at;
      if (!Advance(s, at, x, &end, &end_at)) return std::nullopt;
      const double g = end_at.second;
      if (std::abs(g) <= kRootTolerance * d_ || hi - lo <= kRootTolerance * d_) return end;
      if (g > 0) {
        lo = x, g_lo = g;
        if (kept == 1) g_hi *= 0.5;
        kept = 1;
      } else {
        hi = x, g_hi = g;
        if (kept == -1) g_lo *= 0.5;
        kept = -1;
      }
    }
    return std::nullopt;
  }

  // Whether the part's centre of mass lies strictly between its contacts on jaw 1's face (Box2D's
  // RestsStablyOnJaw1, under which its settle window runs); carried on a face and a tip contact,
  // say, Box2D pushes it on to jaw 2, and so does the squeeze.
  bool RestsOnJaw1Face(const SqueezeState& s, const Look& at) const {
    double lo = kInf, hi = -kInf;
    for (int i = 0; i < at.count; ++i) {
      const Contact& c = at.point[i].contact;
      if (c.jaw != 1 || c.tip) continue;
      lo = std::min(lo, c.point.y());
      hi = std::max(hi, c.point.y());
    }
    return lo < s.center.y() && s.center.y() < hi;
  }
  // Jaw j (0: jaw 1) at a travel, and its velocity per unit of travel.
  Jaw JawAt(int j, double travel) const {
    return j == 0 ? Jaw{1, jaw1_face_ + (pushing_ ? travel : 0.0), 1} : Jaw{2, jaw2_face_ - (pushing_ ? 0.0 : travel), -1};
  }
  Vec2 JawVelocity(int j) const { return pushing_ ? Vec2(j == 0 ? 1 : 0, 0) : Vec2(j == 0 ? 0 : -1, 0); }

  // A point the twist lifts off may overlap its jaw by up to kBears: it touches again where its gap
  // falls back to where it left, not at once (LiftedAt: the gap, below 0, it left at, less the
  // root's tolerance; else 0).
  struct Lifted {
    int jaw, feature;
    double gap;
  };
  void Lift(const Touching& t) const {
    const double gap = std::min(0.0, t.gap) - kRootTolerance * d_;
    for (Lifted& l : lifted_)
      if (l.jaw == t.contact.jaw && l.feature == t.feature) {
        l.gap = gap;
        return;
      }
    lifted_.push_back({t.contact.jaw, t.feature, gap});
  }
  double LiftedAt(const Touching& t) const {
    for (const Lifted& l : lifted_)
      if (l.jaw == t.contact.jaw && l.feature == t.feature) return l.gap;
    return 0.0;
  }

  Geometry& part_;
  const PushProblem& pb_;
  double jaw1_face_, jaw2_face_, d_, bears_, reach_;
  bool pushing_;
  mutable std::vector<Touching> near_[2];  // the points near each jaw at near_state_ (LookAt's)
  mutable SqueezeState near_state_;
  mutable bool near_valid_ = false, near_ok_ = false;
  static bool SameState(const SqueezeState& a, const SqueezeState& b) {
    const auto bits = [](double x) { return std::bit_cast<std::uint64_t>(x); };
    return bits(a.center.x()) == bits(b.center.x()) && bits(a.center.y()) == bits(b.center.y()) &&
           bits(a.theta) == bits(b.theta) && bits(a.travel) == bits(b.travel);
  }
  mutable std::vector<Lifted> lifted_;
};

}  // namespace

std::optional<HeldGrasp> HeldAtFirstTouch(const PushProblem& pb, const PushEnd& push, double touch_tolerance,
                                          double settle_carry) {
  // (A push handed over at an event it does not go past, `reason`, is followed on as below.)
  const bool pushes_on = !push.reason.empty();
  if (!(push.kind == PushEnd::Kind::kHandOver && (push.at_jaw2 || push.stable_flush || pushes_on) && pb.mu > 0 &&
        pb.mean_radius > 0))
    return std::nullopt;
  Geometry part(pb);
  if (!part.Valid()) return std::nullopt;
  const double d = pb.diameter, bears = kBears * d;
  Jaw jaw2{2, pb.jaw2_face, -1};

  // The contacts on jaw 1 at a pose (jaw 1's face at `face`), and their twist per unit of travel.
  // (Room for the few contacts a jaw has, so that collecting them seldom reallocates.)
  constexpr std::size_t kFewContacts = 8;
  std::vector<Touching> pushing;
  pushing.reserve(kFewContacts);
  auto twist_at = [&](const Vec2& center, double theta, double* face) -> std::optional<QuasiStaticTwist> {
    part.Place(center, theta);
    if (!part.Touch({1, *face, 1}, face)) return std::nullopt;
    pushing.clear();
    if (!part.Contacts({1, *face, 1}, bears, &pushing)) return std::nullopt;
    JawContact bearing[2];
    int count = 0;
    for (const Touching& t : pushing) {
      const Contact& c = t.contact;
      const Vec2 r = c.point - center;
      bool known = false;  // two pieces share the point
      for (int k = 0; k < count; ++k) known = known || (bearing[k].r - r).norm() <= bears;
      if (known) continue;
      if (count == 2) return std::nullopt;
      bearing[count++] = JawContact{r, c.normal, Vec2(1, 0)};
    }
    if (count == 0) return std::nullopt;
    const QuasiStaticTwist twist = SolveQuasiStatic(bearing, count, pb.mean_radius, pb.mu);
    if (twist.status != QuasiStaticTwist::Status::kMoves) return std::nullopt;
    return twist;
  };
  // The travel at which the part, carried on at the twist (v, ω), first touches jaw 2: the root of
  // jaw 2's gap, which falls smoothly at about the jaw's speed (a min of such gaps: concave, one
  // root), by secants; NaN beyond `limit` or where they do not converge (the nearest feature
  // changes at the root: Box2D's to close).
  auto touch = [&](const Vec2& v, double omega, double limit) {
    auto gap_after = [&](double s) {
      part.Place(push.center + v * s, push.theta + omega * s);
      return part.Gap(jaw2, limit + kHorizon * d);
    };
    double s0 = 0, g0 = gap_after(s0);
    if (!(g0 > 0)) return std::numeric_limits<double>::quiet_NaN();
    double s1 = g0, g1 = gap_after(s1);
    for (int trial = 0; trial < kRootTrials; ++trial) {
      if (std::abs(g1) <= kRootTolerance * d) return s1 >= 0 && s1 <= limit ? s1 : std::numeric_limits<double>::quiet_NaN();
      if (!(g1 != g0)) break;
      const double s2 = s1 - g1 * (s1 - s0) / (g1 - g0);
      if (!(s2 >= 0 && s2 <= limit)) break;
      s0 = s1, g0 = g1, s1 = s2, g1 = gap_after(s2);
    }
    return std::numeric_limits<double>::quiet_NaN();
  };

  part.Place(push.center, push.theta);
  if (!part.Contacts({1, push.jaw1_face, 1}, bears, &pushing) || pushing.empty()) return std::nullopt;
  const std::size_t start_contacts = pushing.size();
  HeldGrasp held;
  PushState& at = held.at;
  held.jaw2_face = pb.jaw2_face;
  bool pushed_on = false;
  if (push.stable_flush) {
    // Resting flush on jaw 1, the part is carried along unturned through Box2D's settle window
    // (`settle_carry`; 0: jaw 2 is within reach by then, and Box2D pushes on), and jaw 2 closes onto
    // it: its first touch is the root of its gap in its position.
    if (!(settle_carry > 0)) return std::nullopt;
    at = {push.center + Vec2(settle_carry, 0), push.theta, push.jaw1_face + settle_carry, push.travel + settle_carry};
    part.Place(at.center, at.theta);
    double face = pb.jaw2_face;
    if (!part.Touch({2, face, -1}, &face, kInf) || !(face <= pb.jaw2_face)) return std::nullopt;
    held.jaw2_face = jaw2.face = face;
  } else {
    // Carried on to jaw 2 at the push's twist where it handed over. Within one of Box2D's steps
    // that is Box2D's own resolution (its steps are first order); farther (Heun's method: second
    // order) at the mean of it and the twist there, which must keep the push's contacts and mode.
    auto carry = [&] {
      const double s0 = touch(push.velocity, push.omega, kCarried * d);
      if (!(s0 >= 0)) return false;
      Vec2 v = push.velocity;
      double omega = push.omega, s = s0;
      if (s0 > 2 * pb.jaw2_reach) {
        double face = push.jaw1_face;
        const std::optional<QuasiStaticTwist> start = twist_at(push.center, push.theta, &face);
        double face0 = push.jaw1_face + s0;
        const std::optional<QuasiStaticTwist> end = twist_at(push.center + v * s0, push.theta + omega * s0, &face0);
        if (!start || !end || end->mode != start->mode || pushing.size() != start_contacts) return false;
        v = 0.5 * (start->v + end->v);
        omega = 0.5 * (start->omega + end->omega);
        s = touch(v, omega, kCarried * d);
        if (!(s >= 0)) return false;
      }
      at.center = push.center + v * s;
      at.theta = push.theta + omega * s;
      at.jaw1_face = push.jaw1_face + s;
      part.Place(at.center, at.theta);
      if (!part.Touch({1, at.jaw1_face, 1}, &at.jaw1_face)) return false;
      at.travel = push.travel + (at.jaw1_face - push.jaw1_face);
      return true;
    };
    if (pushes_on || !carry()) {
      // Farther (the push hands over on a bound of jaw 2's gap, widened past its ends), or a change
      // on the way: the push followed on as the squeeze is (Squeeze, pushing) to jaw 2's first
      // touch, as the reference pushes (Box2D's default steps stop short where the part's extent
      // within the strip reaches jaw 2's face line, up to a few hundredths of d short).
      Squeeze pushed(part, pb, push.jaw1_face, pb.jaw2_face, true);
      std::vector<SqueezeState> trace;
      const std::optional<SqueezeState> end =
          pushed.Run({push.center, push.theta, 0}, pb.max_travel - push.travel - 2 * pb.jaw2_reach, &trace);
      if (!end) return std::nullopt;
      at = {end->center, end->theta, push.jaw1_face + end->travel, push.travel + end->travel};
      pushed_on = true;
    }
  }
  if (!(at.jaw1_face >= push.jaw1_face - bears && at.travel + 2 * pb.jaw2_reach <= pb.max_travel))  // and the close's step
    return std::nullopt;

  // The contacts then: jaw 1's as in the push (no other reached it on the way), jaw 2's first ones;
  // those that bear must hold the part in force closure at μ.
  std::vector<Touching> touching;
  touching.reserve(kFewContacts);
  const Jaw jaw1{1, at.jaw1_face, 1};
  if (!part.Contacts(jaw1, std::max(touch_tolerance, bears), &touching)) return std::nullopt;
  std::size_t on_jaw1 = 0;
  for (const Touching& t : touching) on_jaw1 += t.gap <= bears;
  if ((on_jaw1 != start_contacts && !pushed_on) || !part.Contacts(jaw2, std::max(touch_tolerance, bears), &touching))
    return std::nullopt;
  held.center = at.center;
  held.theta = at.theta;
  auto on_side_crest = [&] {
    return std::any_of(touching.begin(), touching.end(), [&](const Touching& t) { return t.gap <= bears && t.side_crest; });
  };
  if (on_side_crest()) return std::nullopt;
  if (!InForceClosure(touching, bears) || !Wedged(touching, bears, held.center, pb)) {
    // The squeeze moves the part: followed until its contacts jam.
    Squeeze squeeze(part, pb, at.jaw1_face, held.jaw2_face, false);
    const std::optional<SqueezeState> end =
        squeeze.Run({at.center, at.theta, 0}, pb.max_travel - at.travel - 2 * pb.jaw2_reach, &held.squeeze);
    if (end) held.squeeze.push_back(*end);
    if (held.squeeze.empty()) return std::nullopt;
    held.center = held.squeeze.back().center;
    held.theta = held.squeeze.back().theta;
    held.jaw2_face -= held.squeeze.back().travel;
    if (!end) {
      // Followed exactly up to its last step: Box2D closes on from there, not from the first touch.
      held.held = false;
      return held;
    }
    part.Place(held.center, held.theta);
    touching.clear();
    if (!part.Contacts(jaw1, std::max(touch_tolerance, bears), &touching) ||
        !part.Contacts({2, held.jaw2_face, -1}, std::max(touch_tolerance, bears), &touching) ||
        !InForceClosure(touching, bears))  // (and wedged: the squeeze ended where its contacts jam)
      return std::nullopt;
    if (on_side_crest()) {  // jammed there: Box2D's, from where the squeeze ended
      held.held = false;
      return held;
    }
  }
  // Every touching point, as Box2D counts one: within its resting overlap. Where a touching piece is
  // a sliver Box2D could not shrink, its surface lies its excess outside the real one: the jaws are
  // reported where the real surface is, as Box2D reports them (by the least excess of each jaw's
  // points), and the points on it.
  double excess[2] = {kInf, kInf};
  for (const Touching& t : touching)
    if (t.gap <= touch_tolerance) excess[t.contact.jaw - 1] = std::min(excess[t.contact.jaw - 1], t.excess);
  at.jaw1_face += std::isfinite(excess[0]) ? excess[0] : 0.0;
  held.jaw2_face -= std::isfinite(excess[1]) ? excess[1] : 0.0;
  for (const Touching& t : touching) {
    if (!(t.gap <= touch_tolerance)) continue;
    Contact c = t.contact;
    if (c.tip)
      c.point += t.excess * c.normal;
    else
      c.point.x() = c.jaw == 1 ? at.jaw1_face : held.jaw2_face;
    held.contacts.push_back(c);
  }
  return held;
}

}  // namespace pushgrasp
