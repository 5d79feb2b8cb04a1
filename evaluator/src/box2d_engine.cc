// The Box2D engine: the quasi-static push-grasp in Box2D (the only user of Box2D).
//
// Momentum-free motion: the part and the closing jaw have their velocities zeroed after every step,
// so each step's twist is what the contact impulses give a body at rest. With the part's rotational
// inertia set to m·ρ̄², that twist follows v ∝ f, ω ∝ τ/ρ̄²: the ellipsoidal limit surface for uniform
// support pressure (Lynch, Maekawa, Tanie 1992).
//
// Box2D's tolerances are absolute, so the scene is simulated in a frame scaled to a fixed part
// diameter, with every fixture shrunk by Box2D's polygon skin: skin surfaces are the real surfaces.
// A jaw is a rectangle whose two face-side corners are rounded by the gripper's tip radius (circle
// fixtures), so that a contact on a tip gets the normal of the actual geometry; the rest of it is one
// convex fixture (Box2D's cost per step grows with the fixtures that move).
//
// Each phase ends on mechanics (docs/physics.md): the push when the part rests stably on jaw 1 or
// meets jaw 2, the close when every contact sticks and nothing moves, or when no part material is left
// between the jaw faces within the jaws' length (pushed_out). The verdict is ForceClosure over all
// final contacts.
#include "box2d_engine.h"

#include <box2d/box2d.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <optional>
#include <string>
#include <utility>

#include "pushgrasp/evaluator/force_closure.h"
#include "pushgrasp/evaluator/pregrasp.h"
#include "pushgrasp/evaluator/simulation_limits.h"
#include "turn.h"

namespace pushgrasp {

namespace {

constexpr double kSimDiameter = 8.0;  // part diameter in Box2D units: Box2D wants bodies of 0.1–10 units; large keeps the skin small
constexpr double kSkin = b2_polygonRadius;
constexpr int kVelocityIterations = 8;  // Box2D's defaults: more did not change outcomes
constexpr int kPositionIterations = 3;
// Jaw travel per step, in part diameters, before step_scale.
constexpr double kDefaultStep = 0.004;
constexpr double kReferenceStep = 0.00025;
// The reference's windows are this much longer and its tolerances this much stricter.
constexpr double kReferenceWindowScale = 4;
// A part of more than kAllFixturesUpTo pieces keeps as Box2D fixtures only the pieces near a jaw:
// every step Box2D moves every fixture's box, re-queries its broad phase and collides every pair
// whose boxes touch, which at hundreds of pieces is most of the step and from three pieces on costs
// more than the checks that drop them. Before every step, a piece becomes a fixture when it comes
// within kNearJaw diameters of a jaw's box plus twice the most the part moved relative to that jaw
// in the step before, and stops being one beyond twice that from both: a jaw moves 0.004 diameters
// a step, so no piece reaches a jaw unseen. A part of one or two pieces keeps them all: there the
// checks cost more than the fixtures they drop (measured on the bundled parts, bench/RESULTS.md).
// kNearJaw is the slack for a step moving more than the one before; 0.005 (a step and a quarter)
// instead of 0.02 kept every outcome and made fewer fixtures (bench/RESULTS.md, chosen on WavyOutline).
constexpr std::size_t kAllFixturesUpTo = 2;
constexpr double kNearJaw = 0.005;
// Normals closer than this are one edge's: Box2D reports a flush edge's normal from either shape,
// which differ by the edge's tilt within the contact tolerance (a few 0.01°) [rad].
constexpr double kSameNormal = 0.5 * std::numbers::pi / 180;

b2Vec2 ToB2(const Vec2& v) { return {static_cast<float>(v.x()), static_cast<float>(v.y())}; }
Vec2 FromB2(const b2Vec2& v) { return {v.x, v.y}; }

// A circle holding a convex piece (part frame about the body's origin, user units).
struct Bound {
  Vec2 center;
  double radius;
};

// Smallest and largest x of part material between the jaw faces within the jaws' length.
struct StripExtent {
  double min_x = std::numeric_limits<double>::infinity();
  double max_x = -std::numeric_limits<double>::infinity();
  bool empty() const { return min_x > max_x; }
};

// Ring of (travel, value) samples to look back one window of jaw travel.
class TravelWindow {
 public:
  void Clear() { samples_.clear(); }
  void Add(double travel, double a, double b) { samples_.push_back({travel, a, b}); }
  // True if the samples span `window` of travel and both values changed less than the limits over it.
  bool Still(double window, double max_da, double max_db) {
    if (samples_.empty()) return false;
    const Sample& now = samples_.back();
    // Drop samples older than one window, keeping the last one at or before its start.
    size_t first = 0;
    while (first + 1 < samples_.size() && now.travel - samples_[first + 1].travel >= window) ++first;
    if (first > 0) samples_.erase(samples_.begin(), samples_.begin() + static_cast<long>(first));
    const Sample& then = samples_.front();
    if (now.travel - then.travel < window) return false;
    for (const Sample& s : samples_)
      if (std::abs(s.a - then.a) >= max_da || std::abs(s.b - then.b) >= max_db) return false;
    return true;
  }

 private:
  struct Sample { double travel, a, b; };
  std::vector<Sample> samples_;
};

// Whether a jaw-part contact slid in the step just solved: Coulomb sliding is friction on the cone
// (Box2D clamps a sliding contact's friction impulse to μ times its normal impulse) and motion along
// the contact. Friction on the cone without motion is impending slip, kinematically blocked (a tip
// wedged against a slope while jaw 1 holds the part): static. Points where one straight edge touches
// one jaw (its face and the start of a tip's arc; two pieces meeting at a vertex) slide together and
// the solver splits their load arbitrarily, so the test is on the resultant of each jaw's points with
// a common normal (within kSameNormal).
class SlipListener : public b2ContactListener {
 public:
  const b2Body* part = nullptr;
  double mu = 0;
  double margin = 0;  // sticking: friction under (1 − margin)·μ·normal, or slip under margin·jaw_speed
  double jaw_speed = 0;  // jaw 2's commanded travel per step [sim units]

  void Clear() { count_ = 0; }
  bool Slipped() const {
    for (int i = 0; i < count_; ++i) {
      const Vec2 n = groups_[i].normal.normalized();
      const double fn = groups_[i].force.dot(n), ft = std::abs(Cross(n, groups_[i].force));
      if (fn > 0 && ft >= (1 - margin) * mu * fn && groups_[i].slip > margin * jaw_speed) return true;
    }
    return false;
  }
  void PostSolve(b2Contact* contact, const b2ContactImpulse* impulse) override {
    const bool part_is_a = contact->GetFixtureA()->GetBody() == part;
    if (!part_is_a && contact->GetFixtureB()->GetBody() != part) return;
    const b2Body* jaw = (part_is_a ? contact->GetFixtureB() : contact->GetFixtureA())->GetBody();
    b2WorldManifold wm;
    contact->GetWorldManifold(&wm);
    const Vec2 normal = FromB2(wm.normal) * (part_is_a ? -1.0 : 1.0);  // jaw into part
    const Vec2 tangent(normal.y(), -normal.x());                          // Box2D's, turned with it
    int g = 0;
    while (g < count_ && (groups_[g].jaw != jaw || groups_[g].first_normal.dot(normal) < std::cos(kSameNormal))) ++g;
    if (g == count_) {
      if (count_ == kMaxGroups) return;
      groups_[count_++] = {jaw, normal, Vec2(0, 0), Vec2(0, 0), 0};
    }
    for (int k = 0; k < impulse->count; ++k) {
      groups_[g].force += impulse->normalImpulses[k] * normal + impulse->tangentImpulses[k] * tangent;
      groups_[g].normal += impulse->normalImpulses[k] * normal;
      // The bodies hold the solved velocities here (dt = 1: travel per step).
      const b2Vec2 v = part->GetLinearVelocityFromWorldPoint(wm.points[k]) - jaw->GetLinearVelocityFromWorldPoint(wm.points[k]);
      groups_[g].slip = std::max(groups_[g].slip, std::abs(FromB2(v).dot(tangent)));
    }
  }

 private:
  static constexpr int kMaxGroups = 16;
  struct Group {
    const b2Body* jaw;
    Vec2 first_normal;
    Vec2 force;   // resultant on the part
    Vec2 normal;  // normal-impulse-weighted normal
    double slip;  // fastest motion of the part along the contact, relative to the jaw [sim units per step]
  };
  Group groups_[kMaxGroups];
  int count_ = 0;
};

// Whether a grasp that is static by the stall window, but not held, still creeps towards its friction
// cones' edges. Slowness is not rest: a part pinched on a jaw tip can turn a hundredth of a degree per
// window, below every stall tolerance, while the friction it needs falls steadily towards μ (with two
// contacts, rest puts the segment between them inside or on both cones, so a need above μ is a slip
// that has not ended). So the friction needed (over μ) is looked at once per stall window while the
// grasp stays static, and the part creeps on while that need still falls: by more than kResolution
// of itself over the window, and fast enough to reach its next bound (the held bound, or μ once held
// within the tolerance) within kHorizon of commanded travel at its current rate. A part whose need no
// longer falls is at rest, held or not.
class CreepWatch {
 public:
  void Clear() { looks_ = 0; }
  // The need at a look `window` of commanded travel [diameters] after the last one (or the first
  // look); true while the part creeps on towards `bound`, the need it is heading for.
  bool CreepsOn(double need, double bound, double window) {
    const double fall = need_ - need;
    need_ = need;
    if (looks_++ == 0) return std::isfinite(need);  // no friction would do: nothing to creep towards
    return fall > kResolution * need && need - bound < fall / window * kHorizon;
  }

 private:
  // Ten times FrictionNeeded's relative accuracy: a smaller fall over a window is rounding, not motion.
  static constexpr double kResolution = 10 * kFrictionNeededTolerance;
  // The most commanded travel a creep may still need at its current rate [diameters]; a need falling
  // slower is taken as still. Set from the budget, not fitted: an eighth of the 80 diameters the
  // default's 20,000 steps of 0.004 allow, so that following a creep stays well inside them.
  static constexpr double kHorizon = 10;
  int looks_ = 0;
  double need_ = 0;  // at the last look
};

}  // namespace

struct Box2dEngine::State {
  // Fixed for the scene, in simulation units (part frame relative to the centroid, scaled).
  const Scene* scene = nullptr;
  double scale = 1;  // simulation units per user unit
  std::vector<b2PolygonShape> piece_shapes;
  // Per piece: how far its Box2D surface lies outside the real one [user units]; a skin for a sliver
  // that could not be shrunk (so the jaws' reported positions are corrected by it), else 0.
  std::vector<double> piece_excess;
  std::vector<Polygon> pieces_local;  // unshrunk pieces about the body's origin, user units
  std::vector<Bound> piece_bounds;    // a circle around each of them
  double part_reach = 0;              // the farthest any of them reaches from the body's origin
  Polygon hull_local;                 // hull about the body's origin, user units
  // The body: the nominal part's, or a sample's (PartVariation) until the next run without one.
  Vec2 body_origin{0, 0};  // part-frame point at the body's origin, its centre of mass
  double mean_radius = 0;  // ρ̄ about it [user units]
  bool varied_body = false;
  double mu = 0;           // this run's jaw-part friction
  // Jaw fixtures in the jaw's frame; [0] is jaw 1 (face at +x), [1] jaw 2 (face at −x).
  b2PolygonShape jaw_body[2];   // the jaw but its tips: back face, ends, flat face, cut inside the tips
  b2CircleShape jaw_tip[2][2];  // the rounded tips
  double tip_radius = 0;        // as modelled [user units]
  double step = 0;              // jaw travel per step [sim units]
  double window_scale = 1;      // the options' times the reference's
  bool reference = false;

  // Per run.
  std::optional<b2World> world;
  b2Body* jaw1 = nullptr;
  b2Body* jaw2 = nullptr;
  b2Body* part = nullptr;
  b2Body* ground = nullptr;  // anchors jaw 2's joint
  std::vector<b2Fixture*> piece_fixtures;  // per piece, its fixture or (culled, far from the jaws) none
  bool cull = false;                       // only pieces near a jaw are fixtures: fewer boxes and pairs (kAllFixturesUpTo)
  Vec2 cull_offset{0, 0};                  // the body's position and angle the step before [user units]
  double cull_theta = 0;
  double cull_jaw_x[2] = {0, 0};           // the jaws' centres' x then [user units]
  // Per jaw, the summed bounds of the part's motion relative to it over all checks so far [user
  // units]: no gap to that jaw changed by more since a piece's last check. Per piece and jaw, when it
  // must be checked again: a piece without a fixture once odometer + near passes `due_free` for
  // either jaw (its gap then, plus the odometer then), one with a fixture once odometer − 2·near
  // passes `due_fixture` for both (the odometer then, less its gap). Until then its check would
  // decide as it did: the same fixtures at the same steps.
  double odometer[2] = {0, 0};
  std::vector<std::array<double, 2>> due_free, due_fixture;
  const b2Fixture* body_fixture[2] = {nullptr, nullptr};  // jaw_body's (fixtures copy their shapes)
  SlipListener slips;
  TravelWindow history, stall, slide;  // the settle and stall tests' look-back windows
  CreepWatch creep;                    // the close's: a static grasp that is not held yet
  std::vector<Contact> final_contacts;  // the close's last read-out, at the grasp's end: the verdict's input
  bool held_at_rest = false;            // HeldAtRest of final_contacts
  bool analytic_rest = false;           // the event engine's close: it ends at rest by the model (Close)
  double half_length = 0, half_opening = 0;  // user units
  int steps = 0;
  int step_budget = 0;  // max_steps in default steps' travel: the reference's are shorter, so more of them
  const char* phase = "push";
  SimulationResult* detail = nullptr;
  bool record_steps = false;  // into detail->step_records
  Pose2 start;                // this run's start (Begin): the part frame's pose, ...
  Vec2 centroid_start{0, 0};  // ... and the body's origin
  Polygon contact_hull;       // the hull of the pieces' Box2D cores about the body's origin [user units]
  std::vector<Polygon> contact_pieces;  // those cores, each convex
  PushPart push_part;         // the event push's part data for these cores (Begin), ...
  bool push_part_ready = false;  // ... derived once per body
  std::vector<Polygon> placed;   // Begin's pieces at the start pose (kept: no allocation per sample)

  Outcome Finish(Outcome outcome) {
    if (detail) {
      detail->outcome = outcome;
      detail->steps = steps;
    }
    return outcome;
  }
  // The close from the world as it is, and the verdict.
  Outcome CloseAndJudge(bool reached_jaw2);

  double jaw_half_x_user = 0;
  double step_user() const { return step / scale; }
  // The steps Push's settle window ends after, its history spanning the window from the first
  // step's sample.
  int SettleWindowSteps() const {
    return static_cast<int>(std::ceil(scene->options().settle_travel * window_scale * kSimDiameter / step - 1e-9)) + 1;
  }
  // Jaws placed at contact start with this much overlap [user units], so that Box2D has the contact
  // from the first step instead of running a step into the part.
  double contact_overlap() const { return 0.5 * b2_linearSlop / scale; }

  // Pose of the part in the gripper frame, user units, from the body.
  Pose2 PartPoseNow() const { return PartPoseAt(FromB2(part->GetPosition()) / scale, part->GetAngle()); }
  // ... with the body's origin (the centre of mass) at `center` and the angle `theta`.
  Pose2 PartPoseAt(const Vec2& center, double theta) const {
    const Vec2 t = center - Rotate(body_origin, theta);
    return {t.x(), t.y(), theta};
  }
  double Jaw1Face() const { return jaw1->GetPosition().x / scale + jaw_half_x_user; }
  double Jaw2Face() const { return jaw2->GetPosition().x / scale - jaw_half_x_user; }
  // Depth by which the solver lets `jaw` overlap the part (user units). Rigid jaws cannot, so the
  // faces are reported this much further back, where the part's surface is.
  double Overlap(b2Body* jaw) const {
    double overlap = -std::numeric_limits<double>::infinity();
    for (b2ContactEdge* e = jaw->GetContactList(); e; e = e->next) {
      if (e->other != part || !e->contact->IsTouching()) continue;
      b2WorldManifold wm;
      e->contact->GetWorldManifold(&wm);
      const double excess = Excess(e->contact);
      for (int k = 0; k < e->contact->GetManifold()->pointCount; ++k)
        overlap = std::max(overlap, std::max(0.0, -static_cast<double>(wm.separations[k]) / scale) - excess);
    }
    return std::isinf(overlap) ? 0.0 : overlap;
  }
  // The excess of the part's piece in a jaw-part contact (fixture user data: piece index + 1).
  double Excess(b2Contact* contact) const {
    b2Fixture* f = contact->GetFixtureA()->GetBody() == part ? contact->GetFixtureA() : contact->GetFixtureB();
    const std::uintptr_t piece = f->GetUserData().pointer;
    return piece > 0 ? piece_excess[piece - 1] : 0.0;
  }
  double Jaw1Surface() const { return Jaw1Face() - Overlap(jaw1); }
  double Jaw2Surface() const { return Jaw2Face() + Overlap(jaw2); }

  void SetBody(const std::vector<Polygon>& pieces, const Polygon& hull, const Vec2& origin, double rho);
  // Jaw 1's face at `jaw1_face` if given, else at contact (default) or at the pre-grasp opening.
  void SetUpWorld(const Grasp& grasp, const Pose2& start, const Vec2& centroid_start,
                  std::optional<double> jaw1_face = std::nullopt);
  std::optional<Outcome> Push(bool* reached_jaw2);
  std::optional<Outcome> Close(bool reached_jaw2);
  void StartJaw2Motor();
  // Every touching point; with `bearing_only`, those the jaw overlaps (Box2D counts a point as
  // touching up to its skins' distance apart; the squeeze presses the ones that bear into the jaw).
  std::vector<Contact> ReadContacts(bool bearing_only = false) const;

  void StepWorld();
  void UpdatePieceFixtures(bool* any_destroyed);
  b2Fixture* AddPieceFixture(std::size_t i);
  void SetPartMass();
  // The analytic push's step records: the trace at each step's travel up to the push's end, then
  // the part carried on from there to `end` in a straight line, `end` at the last (jaw 2 stands at
  // the opening until the close).
  void RecordPushStep(const Grasp& grasp, const PushState& at, int step) {
    detail->step_records.push_back({"push", PartPoseAt(at.center, at.theta), at.jaw1_face, 0.5 * grasp.opening, step});
  }
  // A squeeze's steps 1 to `squeeze_steps` after the push's `push_steps` (FinishHeld's records).
  void RecordSqueezeSteps(const HeldGrasp& held, int push_steps, int squeeze_steps);
  void RecordPushSteps(const Grasp& grasp, const PushEnd& push, const PushState& end, int push_steps) {
    const PushState from{push.center, push.theta, push.jaw1_face, push.travel};
    for (int step = 1; step <= push_steps; ++step) {
      const double travel = step * step_user();
      if (step == push_steps || !(travel <= push.travel || end.travel > push.travel)) {
        RecordPushStep(grasp, end, step);
      } else if (travel <= push.travel) {
        RecordPushStep(grasp, step <= static_cast<int>(push.trace.size()) ? push.trace[step - 1] : from, step);
      } else {
        const double f = (travel - push.travel) / (end.travel - push.travel);
        RecordPushStep(grasp, {from.center + f * (end.center - from.center), from.theta + f * (end.theta - from.theta),
                               from.jaw1_face + f * (end.jaw1_face - from.jaw1_face), travel},
                       step);
      }
    }
  }
  void Record(const char* name) {
    if (detail) detail->phases.push_back({name, PartPoseNow(), Jaw1Surface(), Jaw2Surface(), steps});
  }
  StripExtent Between(double face1, double face2) const;
  StripExtent BetweenNow() const { return Between(Jaw1Face(), Jaw2Face()); }
  // Whether any part material is between the jaws now (BetweenNow() not empty, found sooner).
  bool MaterialBetweenNow();
  std::size_t last_between = 0;  // the piece MaterialBetweenNow found last: where it looks first (a hint only)
  mutable std::size_t extreme_pieces[2] = {0, 0};  // the pieces Between found at the extent's ends (a hint only)
  // Face contacts' extent along jaw `j`'s face [user units]; lo > hi if there are none. With
  // `tip_crests`, also a tip's contacts whose normal is the face's: a flat edge on the arc's crest,
  // where the arc meets the face line.
  void FaceInterval(int j, double* lo, double* hi, bool tip_crests = false) const;
  bool RestsStablyOnJaw1() const;
  // A contact of jaw `j`'s body fixture on its flat face: the normal (jaw into part) points forward,
  // within 45° (an end face's is across, the back face's backward; the cuts inside the tips touch only
  // where they meet the face or an end, within a skin).
  bool OnFace(int j, b2Contact* contact, const b2WorldManifold& wm) const {
    const double sign = contact->GetFixtureA()->GetBody() == (j == 0 ? jaw1 : jaw2) ? 1.0 : -1.0;
    return sign * wm.normal.x * (j == 0 ? 1.0 : -1.0) > std::abs(wm.normal.y);
  }
  // Whether a face contact of the body fixture at `p` with `normal` (jaw into part) lies where the
  // flat face ends and the tip's arc begins (within two skins of it) with its normal tilted towards
  // the jaw's end: there only the arc has such a normal (on the flat face a normal tilts by at most a
  // flush edge's few 0.01°; tilted towards the face's middle at its end, the face would cut the part).
  bool AtFaceEndOnTheArc(const Vec2& p, const Vec2& normal, double face_half_length) const {
    return std::abs(p.y()) >= face_half_length - 2 * kSkin / scale && normal.y() * p.y() > 0 &&
           std::abs(normal.y()) > std::sin(kSameNormal);
  }
  // A contact whose normal (jaw into part) is jaw `j`'s face normal, within kSameNormal.
  bool OnCrest(int j, b2Contact* contact, const b2WorldManifold& wm) const {
    const double sign = contact->GetFixtureA()->GetBody() == (j == 0 ? jaw1 : jaw2) ? 1.0 : -1.0;
    return sign * wm.normal.x * (j == 0 ? 1.0 : -1.0) >= std::cos(kSameNormal);
  }
  // A contact of jaw `j`'s body fixture on one of its ends (beside a tip): the normal is across.
  static bool OnEnd(const b2WorldManifold& wm) { return std::abs(wm.normal.y) >= std::abs(wm.normal.x); }
  bool FrictionlessEquilibrium() const;
};

namespace {

// Jaw shapes for a jaw of `thickness` x `length` (sim units) whose face is at `side`·thickness/2:
// the tips' circles, and a hexagon for the rest: the rectangle, a skin inside its sides, with each
// tip's corner cut off from a skin short of where the arc meets the flat face to a skin short of where
// it meets the end. With its skin the hexagon then reaches the face and the end exactly where the arc
// does and lies strictly inside the circle between (radius >= 3 skins): a contact on the rounded tip
// is the circle's alone, with the normal of the arc.
void MakeJawShapes(double thickness, double length, double radius, double side, b2PolygonShape* body,
                   b2CircleShape tips[2]) {
  const double hx = 0.5 * thickness, hy = 0.5 * length;
  b2Vec2 hexagon[6];
  for (int k = 0; k < 2; ++k) {
    const double sign = k == 0 ? -1 : 1;
    hexagon[3 * k] = ToB2(Vec2(-side * (hx - kSkin), sign * (hy - kSkin)));                // back corner
    hexagon[3 * k + 1] = ToB2(Vec2(side * (hx - radius - kSkin), sign * (hy - kSkin)));   // on the end
    hexagon[3 * k + 2] = ToB2(Vec2(side * (hx - kSkin), sign * (hy - radius - kSkin)));   // on the face
  }
  body->Set(hexagon, 6);  // Set orders the vertices (their hull)
  for (int k = 0; k < 2; ++k) {
    const double sign = k == 0 ? -1 : 1;
    tips[k].m_radius = static_cast<float>(radius);
    tips[k].m_p.Set(static_cast<float>(side * (hx - radius)), static_cast<float>(sign * (hy - radius)));
  }
}

}  // namespace

// The part's body from its pieces and hull (part frame) about `origin`, its centre of mass.
void Box2dEngine::State::SetBody(const std::vector<Polygon>& pieces, const Polygon& hull, const Vec2& origin, double rho) {
  State& s = *this;
  s.body_origin = origin;
  s.mean_radius = rho;
  s.push_part_ready = false;
  s.pieces_local.clear();
  s.piece_bounds.clear();
  s.part_reach = 0;
  s.piece_excess.clear();
  s.piece_shapes.clear();
  s.hull_local.clear();
  for (const Polygon& piece : pieces) {
    Polygon local;
    for (const Vec2& p : piece) local.push_back(p - origin);
    s.pieces_local.push_back(local);
    Vec2 center(0, 0);  // the vertices' mean: defined for any piece, however thin
    for (const Vec2& p : local) center += p / static_cast<double>(local.size());
    double radius = 0;
    for (const Vec2& p : local) radius = std::max(radius, (p - center).norm());
    // Grown by far more than rounding in placing the piece, so that the skips it allows are exact.
    s.piece_bounds.push_back({center, radius + 1e-9 * kSimDiameter / s.scale});
    s.part_reach = std::max(s.part_reach, center.norm() + s.piece_bounds.back().radius);
    for (Vec2& p : local) p *= s.scale;
    // A sliver that cannot be shrunk for Box2D keeps its outline (and so gains a skin's thickness)
    // rather than leave a hole a jaw could pass through.
    bool grown = false;
    std::vector<b2Vec2> verts;
    for (const Vec2& p : SimulatorShape(local, &grown)) verts.push_back(ToB2(p));
    s.piece_excess.push_back(grown ? kSkin / s.scale : 0.0);
    if (verts.empty()) {
      // Too small for Box2D even unshrunk: a triangle around its centroid with edges of a slop.
      const Vec2 c = Centroid(local);
      for (int k = 0; k < 3; ++k) verts.push_back(ToB2(c + b2_linearSlop * Direction(2 * std::numbers::pi * k / 3)));
    }
    b2PolygonShape shape;
    shape.Set(verts.data(), static_cast<int32>(verts.size()));
    s.piece_shapes.push_back(shape);
  }
  for (const Vec2& p : hull) s.hull_local.push_back(p - origin);
  Polygon cores;
  s.contact_pieces.clear();
  for (const b2PolygonShape& shape : s.piece_shapes) {
    s.contact_pieces.emplace_back();
    for (int k = 0; k < shape.m_count; ++k) s.contact_pieces.back().push_back(FromB2(shape.m_vertices[k]) / s.scale);
    cores.insert(cores.end(), s.contact_pieces.back().begin(), s.contact_pieces.back().end());
  }
  s.contact_hull = ConvexHull(cores);
}

Box2dEngine::Box2dEngine(const Scene& scene) : scene_(scene), state_(std::make_unique<State>()) {
  State& s = *state_;
  s.scene = &scene;
  const Part& part = scene.part();
  const Gripper& g = scene.gripper();
  s.scale = kSimDiameter / part.diameter;
  s.SetBody(part.pieces, part.hull, part.centroid, part.mean_radius);
  s.jaw_half_x_user = 0.5 * g.jaw_thickness;
  // The tip radius as modelled: at least three skins (so that the face fixture keeps a core), at most
  // what leaves the back fixture one.
  const double t = g.jaw_thickness * s.scale, l = g.jaw_length * s.scale;
  const double radius = std::clamp(g.tip_radius * s.scale, 3 * kSkin, std::max(3 * kSkin, std::min(t, 0.5 * l) - 3 * kSkin));
  s.tip_radius = radius / s.scale;
  for (int j = 0; j < 2; ++j) MakeJawShapes(t, l, radius, j == 0 ? 1 : -1, &s.jaw_body[j], s.jaw_tip[j]);
  const SimulationOptions& o = scene.options();
  s.reference = o.accuracy == Accuracy::kReference;
  const double step = s.reference ? kReferenceStep : kDefaultStep;
  s.step = step * o.step_scale * kSimDiameter;
  s.window_scale = o.window_scale * (s.reference ? kReferenceWindowScale : 1.0);
  const double per_default_step = s.reference ? std::round(kDefaultStep / kReferenceStep) : 1.0;  // 16 for the reference
  s.step_budget = static_cast<int>(std::min<double>(o.max_steps * per_default_step, std::numeric_limits<int>::max()));
}

Box2dEngine::~Box2dEngine() = default;

namespace {

// The x-extent of the pieces, placed by (angle, offset), that reach into the open box
// face1 < x < face2, |y| < half_length: a convex piece clipped to the strip |y| <= half_length spans
// the x-range of its vertices inside the strip and of the points where its edges cross the strip's
// borders. Pieces within a slop of the box are not in it. Allocates nothing: it runs every step. A
// piece whose bounding circle is outside the box, or within the extent found so far, cannot change it
// and is skipped (the same result, without walking its vertices). With `extremes`, the pieces that
// held the smallest and the largest x the call before (a hint only) are tried first, so that the skip
// spares most others, and are updated. With `first_found`, only whether the box holds material: the
// pieces are tried from *first_found on, the first in the box ends the search (its extent is
// returned, not empty) and is remembered there for the next call.
StripExtent ExtentBetween(const std::vector<Polygon>& pieces, const std::vector<Bound>& bounds, double angle,
                          const Vec2& offset, double half_length, double face1, double face2, double slop,
                          std::size_t* first_found = nullptr, std::size_t* extremes = nullptr) {
  StripExtent e;
  if (face2 - face1 <= 2 * slop) return e;  // the jaws have met
  const double c = std::cos(angle), sn = std::sin(angle);
  auto place = [&](const Vec2& p) { return Vec2(c * p.x() - sn * p.y() + offset.x(), sn * p.x() + c * p.y() + offset.y()); };
  const size_t start = first_found != nullptr && *first_found < pieces.size() ? *first_found : 0;
  const size_t leads = extremes != nullptr ? 2 : 0;
  size_t min_piece = 0, max_piece = 0;
  for (size_t visited = 0; visited < leads + pieces.size(); ++visited) {
    size_t k = 0;
    if (visited < leads) {
      k = extremes[visited];
      if (k >= pieces.size() || (visited == 1 && k == extremes[0])) continue;
    } else {
      k = (start + visited - leads) % pieces.size();
      if (leads > 0 && (k == extremes[0] || k == extremes[1])) continue;  // tried first
    }
    const Vec2 center = place(bounds[k].center);
    const double r = bounds[k].radius;
    if (std::abs(center.y()) - r > half_length || center.x() - r >= face2 || center.x() + r <= face1) continue;
    if (center.x() - r >= e.min_x && center.x() + r <= e.max_x) continue;
    const Polygon& piece = pieces[k];
    StripExtent p;
    auto take = [&](double x) {
      p.min_x = std::min(p.min_x, x);
      p.max_x = std::max(p.max_x, x);
    };
    const size_t n = piece.size();
    Vec2 a = place(piece[n - 1]);
    for (size_t i = 0; i < n; ++i) {
      const Vec2 b = place(piece[i]);
      if (std::abs(b.y()) <= half_length) take(b.x());
      for (const double border : {-half_length, half_length}) {
        if ((a.y() - border) * (b.y() - border) < 0) take(a.x() + (b.x() - a.x()) * (border - a.y()) / (b.y() - a.y()));
      }
      a = b;
    }
    if (p.empty() || p.min_x >= face2 - slop || p.max_x <= face1 + slop) continue;
    if (p.min_x < e.min_x) min_piece = k;
    if (p.max_x > e.max_x) max_piece = k;
    e.min_x = std::min(e.min_x, p.min_x);
    e.max_x = std::max(e.max_x, p.max_x);
    if (first_found != nullptr) {
      *first_found = k;
      return e;
    }
  }
  if (extremes != nullptr && !e.empty()) {
    extremes[0] = min_piece;
    extremes[1] = max_piece;
  }
  return e;
}

bool Touching(b2Body* a, b2Body* b) {
  for (b2ContactEdge* e = a->GetContactList(); e; e = e->next)
    if (e->other == b && e->contact->IsTouching()) return true;
  return false;
}

}  // namespace

bool Box2dEngine::State::MaterialBetweenNow() {
  return !ExtentBetween(pieces_local, piece_bounds, part->GetAngle(), FromB2(part->GetPosition()) / scale,
                        half_length, Jaw1Face(), Jaw2Face(), b2_linearSlop / scale, &last_between)
              .empty();
}

StripExtent Box2dEngine::State::Between(double face1, double face2) const {
  return ExtentBetween(pieces_local, piece_bounds, part->GetAngle(), FromB2(part->GetPosition()) / scale, half_length,
                       face1, face2, b2_linearSlop / scale, nullptr, extreme_pieces);
}

void Box2dEngine::State::FaceInterval(int j, double* lo, double* hi, bool tip_crests) const {
  *lo = std::numeric_limits<double>::infinity();
  *hi = -*lo;
  b2Body* jaw = j == 0 ? jaw1 : jaw2;
  for (b2ContactEdge* e = jaw->GetContactList(); e; e = e->next) {
    if (e->other != part || !e->contact->IsTouching()) continue;
    const bool body = e->contact->GetFixtureA() == body_fixture[j] || e->contact->GetFixtureB() == body_fixture[j];
    if (!body && !tip_crests) continue;
    b2WorldManifold wm;
    e->contact->GetWorldManifold(&wm);
    if (body ? !OnFace(j, e->contact, wm) : !OnCrest(j, e->contact, wm)) continue;
    for (int k = 0; k < e->contact->GetManifold()->pointCount; ++k) {
      *lo = std::min(*lo, static_cast<double>(wm.points[k].y) / scale);
      *hi = std::max(*hi, static_cast<double>(wm.points[k].y) / scale);
    }
  }
}

// Mason's stable push: the part touches jaw 1's face over an interval (an edge flush, to Box2D's
// contact tolerance) that strictly contains the centroid's projection.
bool Box2dEngine::State::RestsStablyOnJaw1() const {
  double lo, hi;
  FaceInterval(0, &lo, &hi);
  const double y = part->GetPosition().y / scale;
  return lo < y && y < hi;
}

// Frictionless jaws hold the part only where the squeeze forces are collinear and the width is at
// a local minimum: the face intervals overlap, and a single point on one jaw lies strictly inside
// the other's interval (vertex against vertex is a width maximum). A flat edge resting on a tip's
// crest pushes along the face normal there as on the face: it counts (a part flush on both jaws and
// overhanging their ends rests on the crests alone).
bool Box2dEngine::State::FrictionlessEquilibrium() const {
  double lo1, hi1, lo2, hi2;
  FaceInterval(0, &lo1, &hi1, true);
  FaceInterval(1, &lo2, &hi2, true);
  return lo1 < hi2 && lo2 < hi1;
}

// With culling: makes the pieces near a jaw fixtures and drops those far from both (see kNearJaw).
void Box2dEngine::State::UpdatePieceFixtures(bool* any_destroyed) {
  const double theta = part->GetAngle(), c = std::cos(theta), sn = std::sin(theta);
  const Vec2 offset = FromB2(part->GetPosition()) / scale;
  auto place = [&](const Vec2& p) { return Vec2(c * p.x() - sn * p.y() + offset.x(), sn * p.x() + c * p.y() + offset.y()); };
  // Per jaw, near: within kNearJaw, plus twice the most any point of the part moved relative to that
  // jaw in the last step (the same again may come in the next): a jaw pushing the part moves with it.
  const double jaw_x[2] = {jaw1->GetPosition().x / scale, jaw2->GetPosition().x / scale};
  const double jaw_y[2] = {jaw1->GetPosition().y / scale, jaw2->GetPosition().y / scale};
  const double turn = std::abs(theta - cull_theta) * part_reach;
  const double rounding = 1e-9 * kSimDiameter / scale;  // the sums' rounding, far above it
  double near[2], free_limit[2], fixture_limit[2];
  for (int j = 0; j < 2; ++j) {
    const double motion = (offset - cull_offset - Vec2(jaw_x[j] - cull_jaw_x[j], 0)).norm() + turn;
    near[j] = kNearJaw * kSimDiameter / scale + 2 * motion;
    odometer[j] += motion;
    free_limit[j] = odometer[j] + near[j] + rounding;
    fixture_limit[j] = odometer[j] - 2 * near[j] + rounding;
    cull_jaw_x[j] = jaw_x[j];
  }
  cull_offset = offset;
  cull_theta = theta;
  const double grown = kSkin / scale;  // a sliver's fixture reaches a skin beyond it
  // Lower bounds of the distances between each jaw box and a region of x in [x0, x1], y in [y0, y1].
  auto gaps_to_jaws = [&](double x0, double x1, double y0, double y1, double gap[2]) {
    for (int j = 0; j < 2; ++j) {
      const double jx = jaw_x[j], jy = jaw_y[j];
      const double gx = std::max({0.0, x0 - (jx + jaw_half_x_user), (jx - jaw_half_x_user) - x1});
      const double gy = std::max({0.0, y0 - (jy + half_length), (jy - half_length) - y1});
      gap[j] = std::max(gx, gy);
    }
  };
  for (std::size_t i = 0; i < piece_shapes.size(); ++i) {
    const bool fixture = piece_fixtures[i] != nullptr;
    const bool due = fixture ? due_fixture[i][0] <= fixture_limit[0] && due_fixture[i][1] <= fixture_limit[1]
                             : due_free[i][0] <= free_limit[0] || due_free[i][1] <= free_limit[1];
    if (!due) continue;
    const Vec2 center = place(piece_bounds[i].center);
    const double r = piece_bounds[i].radius + grown;
    double gap[2];
    gaps_to_jaws(center.x() - r, center.x() + r, center.y() - r, center.y() + r, gap);
    if (gap[0] <= 2 * near[0] || gap[1] <= 2 * near[1]) {  // the circle is not far: the piece's own extent decides
      double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
      for (const Vec2& local : pieces_local[i]) {
        const Vec2 p = place(local);
        x0 = std::min(x0, p.x());
        x1 = std::max(x1, p.x());
        y0 = std::min(y0, p.y());
        y1 = std::max(y1, p.y());
      }
      gaps_to_jaws(x0 - grown, x1 + grown, y0 - grown, y1 + grown, gap);
    }
    if (!fixture && (gap[0] < near[0] || gap[1] < near[1])) {
      piece_fixtures[i] = AddPieceFixture(i);
    } else if (fixture && gap[0] > 2 * near[0] && gap[1] > 2 * near[1]) {
      part->DestroyFixture(piece_fixtures[i]);
      piece_fixtures[i] = nullptr;
      *any_destroyed = true;
    }
    // A fixture's gaps are its own extent's here (its circle is within 2·near of a jaw, else it was
    // just dropped).
    for (int j = 0; j < 2; ++j) {
      due_free[i][j] = gap[j] + odometer[j];
      due_fixture[i][j] = odometer[j] - gap[j];
    }
  }
}

b2Fixture* Box2dEngine::State::AddPieceFixture(std::size_t i) {
  b2FixtureDef f;
  f.shape = &piece_shapes[i];
  f.userData.pointer = i + 1;
  f.friction = static_cast<float>(mu);
  f.density = 0;  // the mass is set once (SetPartMass): Box2D's own mass computation asserts on tiny pieces
  return part->CreateFixture(&f);
}

void Box2dEngine::State::SetPartMass() {
  const double rho = mean_radius * scale;
  b2MassData part_mass{1.0f, b2Vec2(0, 0), static_cast<float>(rho * rho)};
  part->SetMassData(&part_mass);
}

void Box2dEngine::State::StepWorld() {
  if (cull) {
    bool any_destroyed = false;
    UpdatePieceFixtures(&any_destroyed);
    if (any_destroyed) SetPartMass();  // DestroyFixture recomputes the mass from the (zero) densities
  }
  world->Step(1.0f, kVelocityIterations, kPositionIterations);
  part->SetLinearVelocity(b2Vec2(0, 0));
  part->SetAngularVelocity(0);
  jaw2->SetLinearVelocity(b2Vec2(0, 0));
  ++steps;
  if (record_steps)
    detail->step_records.push_back({phase, PartPoseNow(), Jaw1Surface(), Jaw2Surface(), steps});
}

void Box2dEngine::State::SetUpWorld(const Grasp& grasp, const Pose2& start, const Vec2& centroid_start,
                                    std::optional<double> jaw1_face) {
  const Gripper& g = scene->gripper();
  half_length = 0.5 * g.jaw_length;
  half_opening = 0.5 * grasp.opening;
  steps = 0;
  // Jaws start at contact (default) or at the pre-grasp opening (reference).
  const StripExtent extent = ExtentBetween(pieces_local, piece_bounds, start.theta, centroid_start, half_length,
                                           -half_opening, half_opening, 0, nullptr, extreme_pieces);
  const double jaw1_start =
      jaw1_face ? *jaw1_face : reference ? -half_opening : std::max(-half_opening, extent.min_x + contact_overlap());

  // A fresh world for every run: Box2D's contact order depends on its broad-phase history, so reusing
  // a world would make results depend on earlier samples (and so on the thread count).
  world.emplace(b2Vec2(0, 0));
  world->SetAllowSleeping(false);  // kinematic jaws would fall asleep
  world->SetContinuousPhysics(false);  // steps are far shorter than any body
  slips = SlipListener{};
  slips.mu = mu;
  slips.margin = scene->options().stick_margin / window_scale;
  slips.jaw_speed = step;
  world->SetContactListener(&slips);

  b2BodyDef ground_def;
  ground = world->CreateBody(&ground_def);

  auto add_jaw_fixtures = [&](b2Body* jaw, int j) {
    b2FixtureDef f;
    f.friction = static_cast<float>(mu);  // mixed as √(μ·μ), exactly μ in IEEE arithmetic
    f.density = 0;  // the mass is set once below: Box2D's own mass computation asserts on tiny shapes
    f.shape = &jaw_body[j];
    body_fixture[j] = jaw->CreateFixture(&f);
    for (int k = 0; k < 2; ++k) {
      f.shape = &jaw_tip[j][k];
      jaw->CreateFixture(&f);
    }
  };
  b2BodyDef jaw1_def;
  jaw1_def.type = b2_kinematicBody;
  jaw1_def.position = ToB2(Vec2(jaw1_start - jaw_half_x_user, 0) * scale);
  jaw1 = world->CreateBody(&jaw1_def);
  add_jaw_fixtures(jaw1, 0);

  // While jaw 1 pushes, jaw 2 cannot move (the part can only push it back, which it resists), so it is
  // a static body until the close makes it dynamic (StartJaw2Motor): Box2D solves nothing for it.
  b2BodyDef jaw2_def;
  jaw2_def.type = b2_staticBody;
  jaw2_def.fixedRotation = true;
  jaw2_def.position = ToB2(Vec2(half_opening + jaw_half_x_user, 0) * scale);
  jaw2 = world->CreateBody(&jaw2_def);
  add_jaw_fixtures(jaw2, 1);

  b2BodyDef part_def;
  part_def.type = b2_dynamicBody;
  part_def.position = ToB2(centroid_start * scale);
  part_def.angle = static_cast<float>(start.theta);
  part = world->CreateBody(&part_def);
  piece_fixtures.assign(piece_shapes.size(), nullptr);
  cull = piece_shapes.size() > kAllFixturesUpTo;
  cull_offset = centroid_start;
  cull_theta = start.theta;
  cull_jaw_x[0] = jaw1->GetPosition().x / scale;
  cull_jaw_x[1] = jaw2->GetPosition().x / scale;
  if (cull) {
    odometer[0] = odometer[1] = 0;
    const double never = std::numeric_limits<double>::infinity();
    due_free.assign(piece_shapes.size(), {-never, -never});  // check every piece first
    due_fixture.assign(piece_shapes.size(), {never, never});
    bool any_destroyed = false;
    UpdatePieceFixtures(&any_destroyed);
  } else {
    for (std::size_t i = 0; i < piece_shapes.size(); ++i) piece_fixtures[i] = AddPieceFixture(i);
  }
  SetPartMass();
}

// Jaw 2 becomes a dynamic body sliding along the closing axis, driven by a force-limited motor (no
// limit: a rigid one would jam the part).
void Box2dEngine::State::StartJaw2Motor() {
  jaw2->SetType(b2_dynamicBody);
  // SetType drops jaw 2's contacts without telling the world to look for new ones; a move does.
  jaw2->SetTransform(jaw2->GetPosition(), 0);
  if (cull) {
    // Skipping jaw 2's free travel placed it, and that placement will not come again in the next step:
    // the culling's motion bound leaves it out; the odometer counts it, so the pieces it brought
    // near are checked.
    const double placed_x = jaw2->GetPosition().x / scale;
    odometer[1] += std::abs(placed_x - cull_jaw_x[1]);
    cull_jaw_x[1] = placed_x;
  }
  b2MassData jaw_mass{1.0f, b2Vec2(0, 0), 0.0f};
  jaw2->SetMassData(&jaw_mass);
  const float speed = static_cast<float>(step);  // dt = 1: travel per step
  // Enough to move jaw and a free part at full speed; more only pushes jaw 2 deeper into the part
  // each step, which the position solver then spends steps undoing.
  const float max_force = 3.0f * speed;
  b2PrismaticJointDef joint_def;
  joint_def.Initialize(ground, jaw2, jaw2->GetPosition(), b2Vec2(-1, 0));
  joint_def.enableMotor = true;
  joint_def.motorSpeed = speed;
  joint_def.maxMotorForce = max_force;
  world->CreateJoint(&joint_def);
}

// Phase 1: jaw 1 advances until the part rests stably on it over the settle window, or the part
// reaches jaw 2. A part balanced on a vertex is not at rest, however slowly it turns: it is pushed on.
std::optional<Outcome> Box2dEngine::State::Push(bool* reached_jaw2) {
  const SimulationOptions& o = scene->options();
  const double window = o.settle_travel * window_scale * kSimDiameter;
  const double max_rotation = o.settle_rotation_deg / window_scale * std::numbers::pi / 180.0;
  const double max_slide = o.settle_slide / window_scale * kSimDiameter;
  phase = "push";
  history.Clear();
  double travel = 0;
  *reached_jaw2 = false;
  for (;;) {
    if (steps >= step_budget) { Record("push"); return Outcome::kNotSettled; }
    // Within a step of jaw 2, advance only to contact: a kinematic jaw 1 would otherwise squeeze the
    // part into jaw 2 by up to a step, and the close phase would spend many steps undoing it.
    double advance = step;
    const double theta = part->GetAngle();
    const double hull_max_x = Support(hull_local, Vec2(std::cos(theta), -std::sin(theta))) + part->GetPosition().x / scale;
    if (!reference && hull_max_x > Jaw2Face() - 2 * step_user()) {
      const double room = Jaw2Face() - BetweenNow().max_x;
      if (room < step_user()) advance = std::max(0.0, room + contact_overlap()) * scale;
    }
    jaw1->SetLinearVelocity(b2Vec2(static_cast<float>(advance), 0));
    StepWorld();
    travel += advance;
    if (!MaterialBetweenNow()) { Record("push"); return Outcome::kPushedOut; }
    if (advance < step || Touching(part, jaw2)) { *reached_jaw2 = true; break; }
    if (RestsStablyOnJaw1()) {
      history.Add(travel, part->GetAngle(), part->GetPosition().y);
      if (history.Still(window, max_rotation, max_slide)) break;
    } else {
      history.Clear();
    }
  }
  jaw1->SetLinearVelocity(b2Vec2(0, 0));
  Record("push");
  return std::nullopt;
}

// Phase 2: jaw 2, force-limited, advances until the grasp is static: over the stall window both
// jaws touch the part, every contact sticks (frictionless: the part is in equilibrium), jaw 2 has
// stopped and the part neither turns nor slides. A static grasp that is not held yet is followed
// while it still creeps towards its cones' edges (CreepWatch).
std::optional<Outcome> Box2dEngine::State::Close(bool reached_jaw2) {
  const SimulationOptions& o = scene->options();
  const double stall_window = o.stall_travel * window_scale * kSimDiameter;
  const double max_rotation = o.settle_rotation_deg / window_scale * std::numbers::pi / 180.0;
  const double max_slide = o.settle_slide / window_scale * kSimDiameter;
  const double max_jaw_motion = o.stall_fraction / window_scale * stall_window;
  if (!reached_jaw2 && !reference) {
    // Skip jaw 2's free travel: move it to just short of the part.
    const double face = std::min(half_opening, BetweenNow().max_x - contact_overlap());
    jaw2->SetTransform(ToB2(Vec2(face + jaw_half_x_user, 0) * scale), 0);
  }
  phase = "close";
  slips.part = part;  // sticking matters only here
  StartJaw2Motor();
  stall.Clear();
  slide.Clear();
  creep.Clear();
  const bool frictionless = !(mu > 0);
  const double held_below = 1 + o.friction_tolerance;  // HeldAtRest's bound on FrictionNeeded / μ
  double commanded = 0, static_since = 0, looked_at = 0;
  for (;;) {
    if (steps >= step_budget) { Record("close"); return Outcome::kNotSettled; }
    slips.Clear();
    StepWorld();
    commanded += step;
    if (!MaterialBetweenNow()) { Record("close"); return Outcome::kPushedOut; }
    const bool held = Touching(part, jaw1) && Touching(part, jaw2) &&
                      (frictionless ? FrictionlessEquilibrium() : !slips.Slipped());
    if (!held) static_since = commanded;
    if (held && analytic_rest && !frictionless) {
      // The event engine's static test (stage 2, docs/physics.md "Engines"): the contacts that bear
      // the squeeze, in force closure at μ, balance it with forces strictly inside their cones, so
      // the part is at rest by the model; the stall window need not prove it.
      if (ForceClosure(ReadContacts(true), mu)) {
        final_contacts = ReadContacts();
        held_at_rest = true;
        break;
      }
    }
    stall.Add(commanded, jaw2->GetPosition().x, part->GetAngle());
    slide.Add(commanded, part->GetPosition().y, 0);
    if (!(commanded - static_since >= stall_window && stall.Still(stall_window, max_jaw_motion, max_rotation) &&
          slide.Still(stall_window, max_slide, 1))) {
      creep.Clear();  // it moves: a creep is followed over consecutive static windows only
      continue;
    }
    // Static since the last look, less than a window ago: nothing new to look at (frictionless jaws
    // end at the first static window; they have no cone to creep towards).
    if (!frictionless && commanded - looked_at < stall_window) continue;
    final_contacts = ReadContacts();
    held_at_rest = HeldAtRest(final_contacts, mu, o.friction_tolerance);
    // It ends held strictly (at μ itself), or when the creep ends: at rest, or too slow to reach its
    // next bound, the held one, μ·(1 + tolerance), while not held, and μ itself once held within the
    // tolerance: the cone's edge it creeps towards, so that a success's friction margin is its rest's,
    // not where a look fell.
    if (frictionless || (held_at_rest && ForceClosure(final_contacts, mu)) ||
        !creep.CreepsOn(FrictionNeeded(final_contacts) / mu, held_at_rest ? 1.0 : held_below,
                        stall_window / kSimDiameter))
      break;
    looked_at = commanded;
  }
  Record("close");
  return std::nullopt;
}

// Every touching point between a jaw and the part, in the gripper frame. Points on a jaw's flat
// face lie on its surface line; points on a tip lie on its circle; each normal is Box2D's, from the
// actual geometry of the two shapes.
std::vector<Contact> Box2dEngine::State::ReadContacts(bool bearing_only) const {
  std::vector<Contact> contacts;
  const double surface[2] = {Jaw1Surface(), Jaw2Surface()};
  const double face_half_length = half_length - tip_radius;
  for (int j = 0; j < 2; ++j) {
    b2Body* jaw = j == 0 ? jaw1 : jaw2;
    for (b2ContactEdge* e = jaw->GetContactList(); e; e = e->next) {
      if (e->other != part || !e->contact->IsTouching()) continue;
      b2WorldManifold wm;
      e->contact->GetWorldManifold(&wm);
      const bool jaw_is_a = e->contact->GetFixtureA()->GetBody() == jaw;
      const b2Fixture* fixture = jaw_is_a ? e->contact->GetFixtureA() : e->contact->GetFixtureB();
      const b2Shape* shape = fixture->GetShape();
      const Vec2 normal = (FromB2(wm.normal) * (jaw_is_a ? 1.0 : -1.0)).normalized();
      // On the jaw's end, not its flat face or back: the rounded tip or the end face behind it.
      const bool on_face = fixture == body_fixture[j] && OnFace(j, e->contact, wm);
      const bool tip = fixture != body_fixture[j] || OnEnd(wm);
      for (int k = 0; k < e->contact->GetManifold()->pointCount; ++k) {
        if (bearing_only && !(wm.separations[k] < 0)) continue;
        Vec2 p = FromB2(wm.points[k]) / scale;
        // The body's corner where the face meets the cut inside the tip's circle, touched through
        // the solver's overlap by a part edge lying on the arc: a tip contact, where the arc begins.
        const bool arc = on_face && AtFaceEndOnTheArc(p, normal, face_half_length);
        if (on_face) {
          p = Vec2(surface[j], std::clamp(p.y(), -face_half_length, face_half_length));
        } else if (shape->GetType() == b2Shape::e_circle) {
          const auto* circle = static_cast<const b2CircleShape*>(shape);
          // On the part's surface, as the face points are: the solver's overlap taken off the radius.
          p = FromB2(jaw->GetWorldPoint(circle->m_p)) / scale +
              (tip_radius + wm.separations[k] / scale + Excess(e->contact)) * normal;
        }
        contacts.push_back({j + 1, p, normal, tip || arc});
      }
    }
  }
  return contacts;
}

std::optional<Outcome> Box2dEngine::Begin(const Grasp& grasp, const PoseError& error, const PartVariation* variation,
                                          PushProblem* push, bool trace) {
  State& s = *state_;
  const Part& part = scene_.part();
  const Gripper& g = scene_.gripper();
  // The sample's friction and body, else the nominal ones (restored after a varied run).
  s.mu = variation && variation->VariesFriction() ? variation->friction : g.friction;
  if (variation && variation->VariesBody()) {
    s.SetBody(variation->pieces, variation->hull, variation->center_of_mass, variation->mean_radius);
    s.varied_body = true;
  } else if (s.varied_body) {
    s.SetBody(part.pieces, part.hull, part.centroid, part.mean_radius);
    s.varied_body = false;
  }

  // The pose error places the part frame (about the nominal centroid); the body sits at its origin.
  s.start = PartPose(part.centroid, grasp, error);
  const Pose2& start = s.start;
  const Turn turn(start.theta);
  s.centroid_start = turn(s.body_origin) + Vec2(start.x, start.y);
  const Vec2& centroid_start = s.centroid_start;

  // Pre-grasp checks on the exact geometry, of the pieces that can change their answer. A piece whose
  // bounding circle lies beyond the jaws' boxes in x or y is separated from them and from the gap
  // between them along one of the boxes' own edges (coordinates compared exactly); one whose circle
  // lies inside the gap overlaps only the gap, so one such piece answers for all.
  const double half_opening = 0.5 * grasp.opening, half_length = 0.5 * g.jaw_length;
  std::vector<Polygon>& placed = s.placed;
  std::size_t count = 0;
  bool inside_placed = false;
  for (std::size_t k = 0; k < s.pieces_local.size(); ++k) {
    const Vec2 center = turn(s.piece_bounds[k].center) + centroid_start;
    const double r = s.piece_bounds[k].radius, x = std::abs(center.x()), y = std::abs(center.y());
    if (x - r >= half_opening + g.jaw_thickness || y - r >= half_length) continue;
    const bool inside = x + r < half_opening && y + r < half_length;
    if (inside && inside_placed) continue;
    inside_placed = inside_placed || inside;
    if (count == placed.size()) placed.emplace_back();
    Transform(s.pieces_local[k], start.theta, centroid_start, &placed[count++]);
  }
  placed.resize(count);
  s.steps = 0;
  if (const std::optional<Outcome> decided = PreGraspOutcome(placed, g, grasp.opening)) return decided;
  if (push) {
    push->hull = s.contact_hull;
    push->pieces = s.contact_pieces;
    push->piece_excess = s.piece_excess;
    push->skin = kSkin / s.scale;
    push->mean_radius = s.mean_radius;
    push->mu = s.mu;
    push->center = centroid_start;
    push->theta = start.theta;
    push->jaw1_face = -half_opening;
    push->jaw2_face = half_opening;
    push->half_length = half_length;
    push->tip_radius = s.tip_radius;
    push->jaw_thickness = g.jaw_thickness;
    push->max_travel = s.step_budget * s.step / s.scale;
    push->diameter = part.diameter;
    push->trace_step = trace ? s.step_user() : 0;
    if (!s.push_part_ready) {
      s.push_part = PreparePush(*push);
      s.push_part_ready = true;
    }
    push->prepared = &s.push_part;
    // Box2D pushes the last half step to jaw 2 (its approach to contact, one step): its close starts
    // from its own contact history (docs/physics.md, "Engines").
    push->jaw2_reach = 0.5 * s.step_user();
  }
  return std::nullopt;
}

Outcome Box2dEngine::Run(const Grasp& grasp, const PoseError& error, SimulationResult* detail,
                         const PartVariation* variation, bool record_steps) {
  State& s = *state_;
  if (detail) *detail = SimulationResult{};
  s.detail = detail;
  s.record_steps = detail != nullptr && record_steps;
  if (const std::optional<Outcome> decided = Begin(grasp, error, variation, nullptr)) return s.Finish(*decided);
  s.analytic_rest = false;
  s.SetUpWorld(grasp, s.start, s.centroid_start);
  bool reached_jaw2 = false;
  if (const std::optional<Outcome> ended = s.Push(&reached_jaw2)) return s.Finish(*ended);
  return s.CloseAndJudge(reached_jaw2);
}

Outcome Box2dEngine::CloseFrom(const Grasp& grasp, const PushEnd& push, SimulationResult* detail, bool record_steps) {
  State& s = *state_;
  if (detail) *detail = SimulationResult{};
  s.detail = detail;
  s.record_steps = detail != nullptr && record_steps;
  // The part where the push left it, jaw 1 touching it as at a Box2D start (a slop's half inside).
  const Pose2 pose{0, 0, push.theta};
  s.analytic_rest = !s.reference;
  // The budget is jaw travel: the analytic push's counts as the steps it replaced.
  const int push_steps = static_cast<int>(std::ceil(push.travel / s.step_user()));
  auto record_push = [&](const PushState& at, int step) { s.RecordPushStep(grasp, at, step); };
  if (s.record_steps) s.RecordPushSteps(grasp, push, {push.center, push.theta, push.jaw1_face, push.travel}, push_steps);
  if (const double carried = SettleCarry(grasp, push); carried > 0) {
    const int window_steps = s.SettleWindowSteps();
    if (s.record_steps)
      for (int step = 1; step <= window_steps; ++step) {
        const double moved = step * s.step_user();
        record_push({push.center + Vec2(moved, 0), push.theta, push.jaw1_face + moved, push.travel + moved}, push_steps + step);
      }
    s.SetUpWorld(grasp, pose, push.center + Vec2(carried, 0), push.jaw1_face + carried + s.contact_overlap());
    s.steps = push_steps + window_steps;
    s.Record("push");
    return s.CloseAndJudge(false);
  }
  s.SetUpWorld(grasp, pose, push.center, push.jaw1_face + s.contact_overlap());
  s.steps = push_steps;
  bool reached_jaw2 = false;
  if (const std::optional<Outcome> ended = s.Push(&reached_jaw2)) return s.Finish(*ended);
  return s.CloseAndJudge(reached_jaw2);
}

void Box2dEngine::State::RecordSqueezeSteps(const HeldGrasp& held, int push_steps, int squeeze_steps) {
  // The squeeze at each of Box2D's steps, between the steps it was solved at.
  const double squeezed = held.squeeze.back().travel;
  const double jaw2_touch = held.jaw2_face + squeezed;  // jaw 2's face at its first touch
  SqueezeState before{held.at.center, held.at.theta, 0};
  std::size_t next = 0;
  for (int step = 1; step <= squeeze_steps; ++step) {
    const double travel = std::min(step * step_user(), squeezed);
    while (next + 1 < held.squeeze.size() && held.squeeze[next].travel < travel) before = held.squeeze[next++];
    const SqueezeState& after = held.squeeze[next];
    const double f = after.travel > before.travel ? (travel - before.travel) / (after.travel - before.travel) : 1.0;
    detail->step_records.push_back({"close",
                                    PartPoseAt(before.center + f * (after.center - before.center),
                                               before.theta + f * (after.theta - before.theta)),
                                    held.at.jaw1_face, jaw2_touch - travel, push_steps + step});
  }
}

Outcome Box2dEngine::FinishHeld(const Grasp& grasp, const PushEnd& push, const HeldGrasp& held, SimulationResult* detail,
                                bool record_steps) {
  State& s = *state_;
  if (detail) *detail = SimulationResult{};
  s.detail = detail;
  const int push_steps = static_cast<int>(std::ceil(held.at.travel / s.step_user()));
  // The squeeze's steps (its travel in Box2D's), and the close's step in which Box2D finds it held.
  const double squeezed = held.squeeze.empty() ? 0.0 : held.squeeze.back().travel;
  const int squeeze_steps = static_cast<int>(std::ceil(squeezed / s.step_user()));
  s.steps = push_steps + squeeze_steps + 1;
  if (detail) {
    const PhaseRecord push_record{"push", s.PartPoseAt(held.at.center, held.at.theta), held.at.jaw1_face,
                                  0.5 * grasp.opening, push_steps};
    const PhaseRecord close_record{"close", s.PartPoseAt(held.center, held.theta), held.at.jaw1_face, held.jaw2_face, s.steps};
    if (record_steps) {
      s.RecordPushSteps(grasp, push, held.at, push_steps);
      if (squeeze_steps > 0) s.RecordSqueezeSteps(held, push_steps, squeeze_steps);
      detail->step_records.push_back(close_record);
    }
    detail->phases = {push_record, close_record};
    detail->contacts = held.contacts;
    detail->jaw_separation = held.jaw2_face - held.at.jaw1_face;
  }
  return s.Finish(Outcome::kForceClosure);
}

Outcome Box2dEngine::CloseFromSqueeze(const Grasp& grasp, const PushEnd& push, const HeldGrasp& squeezed,
                                      SimulationResult* detail, bool record_steps) {
  State& s = *state_;
  if (detail) *detail = SimulationResult{};
  s.detail = detail;
  s.record_steps = detail != nullptr && record_steps;
  s.analytic_rest = !s.reference;
  const int push_steps = static_cast<int>(std::ceil(squeezed.at.travel / s.step_user()));
  const int squeeze_steps = static_cast<int>(std::ceil(squeezed.squeeze.back().travel / s.step_user()));
  if (s.record_steps) {
    s.RecordPushSteps(grasp, push, squeezed.at, push_steps);
    s.RecordSqueezeSteps(squeezed, push_steps, squeeze_steps);
  }
  if (detail)
    detail->phases.push_back({"push", s.PartPoseAt(squeezed.at.center, squeezed.at.theta), squeezed.at.jaw1_face,
                              0.5 * grasp.opening, push_steps});
  s.SetUpWorld(grasp, Pose2{0, 0, squeezed.theta}, squeezed.center, squeezed.at.jaw1_face + s.contact_overlap());
  s.jaw2->SetTransform(ToB2(Vec2(squeezed.jaw2_face - s.contact_overlap() + s.jaw_half_x_user, 0) * s.scale), 0);
  s.steps = push_steps + squeeze_steps;
  return s.CloseAndJudge(true);
}

double Box2dEngine::TouchTolerance() const { return b2_linearSlop / state_->scale; }

double Box2dEngine::SettleCarry(const Grasp& grasp, const PushEnd& push) const {
  const State& s = *state_;
  if (!push.stable_flush || s.reference) return 0;
  // Resting stably on jaw 1, the part is carried along unturned: Push's settle window would end
  // after its steps with the part moved that far along +x, unless jaw 2 is within reach by then.
  // So the close starts there instead (docs/physics.md, "Engines").
  const int window_steps = s.SettleWindowSteps();
  const double carried = window_steps * s.step_user();
  const double half_opening = 0.5 * grasp.opening;  // jaw 2's face until the close
  const double room = half_opening - ExtentBetween(s.pieces_local, s.piece_bounds, push.theta, push.center,
                                                   0.5 * scene_.gripper().jaw_length, push.jaw1_face + s.contact_overlap(),
                                                   half_opening, b2_linearSlop / s.scale, nullptr, s.extreme_pieces)
                                         .max_x;
  const int push_steps = static_cast<int>(std::ceil(push.travel / s.step_user()));
  return room > carried + 3 * s.step_user() && push_steps + window_steps < s.step_budget ? carried : 0;
}

Outcome Box2dEngine::State::CloseAndJudge(bool reached_jaw2) {
  if (const std::optional<Outcome> ended = Close(reached_jaw2)) return Finish(*ended);
  // Phase 3: the wrench test over every final contact, counting a limiting equilibrium as held (the
  // close ended on it).
  if (detail) {
    detail->jaw_separation = Jaw2Surface() - Jaw1Surface();
    detail->contacts = std::move(final_contacts);
  }
  return Finish(held_at_rest ? Outcome::kForceClosure : Outcome::kNoForceClosure);
}

std::unique_ptr<SimulationEngine> MakeBox2dEngine(const Scene& scene) { return std::make_unique<Box2dEngine>(scene); }

}  // namespace pushgrasp

// Box2D 2.4.1 times every step for b2World::GetProfile: about 20 gettimeofday calls a step, a fifth of
// the run time where the clock is a system call. Nothing reads the profile, so the timers are made
// no-ops: these definitions take precedence over the library's, which calls them through its PLT
// (measured 1.35x per sample, outcomes bit-identical).
b2Timer::b2Timer() {}
void b2Timer::Reset() {}
float b2Timer::GetMilliseconds() const { return 0.0f; }
