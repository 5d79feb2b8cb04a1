// Quasi-static push-grasp in Box2D (the only user of Box2D).
//
// Momentum-free motion: the part and the closing jaw have their velocities zeroed after every step,
// so each step's twist is what the contact impulses give a body at rest. With the part's rotational
// inertia set to m·ρ̄², that twist follows v ∝ f, ω ∝ τ/ρ̄²: the ellipsoidal limit surface for uniform
// support pressure (Lynch, Maekawa, Tanie 1992).
//
// Box2D's tolerances are absolute, so the scene is simulated in a frame scaled to a fixed part
// diameter, with every fixture shrunk by Box2D's polygon skin: skin surfaces are the real surfaces.
#include "pushgrasp/evaluator/simulator.h"

#include <box2d/box2d.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>

#include "pushgrasp/evaluator/force_closure.h"
#include "pushgrasp/evaluator/pregrasp.h"
#include "pushgrasp/evaluator/simulation_limits.h"

namespace pushgrasp {

std::string_view ToString(Accuracy accuracy) {
  return accuracy == Accuracy::kReference ? "reference" : "default";
}

std::string SimulationOptions::Validate() const {
  auto positive = [](double v) { return std::isfinite(v) && v > 0; };
  if (!positive(step_scale)) return "step_scale must be a finite number > 0";
  if (max_steps < 1) return "max_steps must be at least 1";
  if (!positive(settle_travel)) return "settle_travel must be a finite number > 0";
  if (!positive(settle_rotation_deg)) return "settle_rotation_deg must be a finite number > 0";
  if (!positive(settle_slide)) return "settle_slide must be a finite number > 0";
  if (!positive(stall_travel)) return "stall_travel must be a finite number > 0";
  if (!positive(stall_fraction) || stall_fraction >= 1) return "stall_fraction must be in (0, 1)";
  return {};
}

Scene::Scene(Part part, Gripper gripper, SimulationOptions options)
    : part_(std::move(part)), gripper_(gripper), options_(options) {
  ValidateForSimulation(part_, gripper_);  // Box2D aborts on what it cannot simulate: refuse it first
}

namespace {

constexpr double kSimDiameter = 8.0;  // part diameter in Box2D units: Box2D wants bodies of 0.1–10 units; large keeps the skin small
constexpr double kSkin = b2_polygonRadius;
constexpr int kVelocityIterations = 8;  // Box2D's defaults: more did not change outcomes
constexpr int kPositionIterations = 3;
// Jaw travel per step, in part diameters, before step_scale.
constexpr double kDefaultStep = 0.004;
constexpr double kReferenceStep = 0.00025;
// Contact normals this close to the jaw's own normal are face contacts [rad].
constexpr double kFaceNormalTolerance = 2.0 * std::numbers::pi / 180.0;

b2Vec2 ToB2(const Vec2& v) { return {static_cast<float>(v.x()), static_cast<float>(v.y())}; }
Vec2 FromB2(const b2Vec2& v) { return {v.x, v.y}; }

// Smallest and largest x of the part inside the jaws' lateral strip |y| <= half_length.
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

}  // namespace

struct Simulator::State {
  // Fixed for the scene, in simulation units (part frame relative to the centroid, scaled).
  double scale = 1;  // simulation units per user unit
  std::vector<b2PolygonShape> piece_shapes;
  std::vector<Polygon> pieces_local;  // unshrunk pieces about the centroid, user units
  Polygon hull_local;                 // hull about the centroid, user units
  b2PolygonShape jaw_shape;
  double step = 0;  // jaw travel per step [sim units]

  // Per run.
  std::optional<b2World> world;
  b2Body* jaw1 = nullptr;
  b2Body* jaw2 = nullptr;
  b2Body* part = nullptr;
  b2PrismaticJoint* joint = nullptr;
  std::vector<Polygon> scratch;  // pieces in the gripper frame
  TravelWindow history, stall, slide;  // the settle and stall tests' look-back windows

  // Pose of the part in the gripper frame, user units, from the body.
  Pose2 PartPoseNow(const Vec2& centroid) const {
    const double theta = part->GetAngle();
    const Vec2 c = FromB2(part->GetPosition()) / scale;
    const Vec2 t = c - Rotate(centroid, theta);
    return {t.x(), t.y(), theta};
  }
  double Jaw1Face() const { return jaw1->GetPosition().x / scale + jaw_half_x_user; }
  double Jaw2Face() const { return jaw2->GetPosition().x / scale - jaw_half_x_user; }
  // Depth by which the solver lets `jaw` overlap the part (user units). Rigid jaws cannot, so the
  // faces are reported this much further back, where the part's surface is.
  double Overlap(b2Body* jaw) const {
    double overlap = 0;
    for (b2ContactEdge* e = jaw->GetContactList(); e; e = e->next) {
      if (e->other != part || !e->contact->IsTouching()) continue;
      b2WorldManifold wm;
      e->contact->GetWorldManifold(&wm);
      for (int k = 0; k < e->contact->GetManifold()->pointCount; ++k)
        overlap = std::max(overlap, -static_cast<double>(wm.separations[k]) / scale);
    }
    return overlap;
  }
  double Jaw1Surface() const { return Jaw1Face() - Overlap(jaw1); }
  double Jaw2Surface() const { return Jaw2Face() + Overlap(jaw2); }
  double jaw_half_x_user = 0;
};

Simulator::Simulator(const Scene& scene) : scene_(scene), state_(std::make_unique<State>()) {
  State& s = *state_;
  const Part& part = scene.part();
  const Gripper& g = scene.gripper();
  s.scale = kSimDiameter / part.diameter;
  for (const Polygon& piece : part.pieces) {
    Polygon local;
    for (const Vec2& p : piece) local.push_back(p - part.centroid);
    s.pieces_local.push_back(local);
    for (Vec2& p : local) p *= s.scale;
    // A sliver thinner than two skins cannot be shrunk; it keeps its outline (and so gains a skin's
    // thickness) rather than leave a hole a jaw could pass through.
    Polygon core = ShrinkConvex(local, kSkin);
    if (core.empty()) core = local;
    // Box2D welds vertices closer than half a slop and needs 3 left; drop near-duplicates first.
    std::vector<b2Vec2> verts;
    for (const Vec2& p : core)
      if (verts.empty() || (FromB2(verts.back()) - p).norm() > b2_linearSlop) verts.push_back(ToB2(p));
    if (verts.size() > 3 && (FromB2(verts.front()) - FromB2(verts.back())).norm() <= b2_linearSlop) verts.pop_back();
    if (verts.size() < 3) {
      // Too small for Box2D even unshrunk: a triangle around its centroid with edges of a slop.
      const Vec2 c = Centroid(local);
      verts.clear();
      for (int k = 0; k < 3; ++k) verts.push_back(ToB2(c + b2_linearSlop * Direction(2 * std::numbers::pi * k / 3)));
    }
    b2PolygonShape shape;
    shape.Set(verts.data(), static_cast<int32>(verts.size()));
    s.piece_shapes.push_back(shape);
  }
  for (const Vec2& p : part.hull) s.hull_local.push_back(p - part.centroid);
  s.jaw_half_x_user = 0.5 * g.jaw_thickness;
  s.jaw_shape.SetAsBox(static_cast<float>(0.5 * g.jaw_thickness * s.scale - kSkin),
                       static_cast<float>(0.5 * g.jaw_length * s.scale - kSkin));
  const SimulationOptions& o = scene.options();
  const double step = o.accuracy == Accuracy::kReference ? kReferenceStep : kDefaultStep;
  s.step = step * o.step_scale * kSimDiameter;
}

Simulator::~Simulator() = default;

namespace {

// The x-extent of the pieces, placed by (angle, offset), clipped to the strip |y| <= half_length:
// vertices inside the strip and the points where edges cross its borders. Allocates nothing, since
// it runs inside the stepping loop.
StripExtent ExtentInStrip(const std::vector<Polygon>& pieces, double angle, const Vec2& offset,
                          double half_length) {
  StripExtent e;
  const double c = std::cos(angle), sn = std::sin(angle);
  auto place = [&](const Vec2& p) { return Vec2(c * p.x() - sn * p.y() + offset.x(), sn * p.x() + c * p.y() + offset.y()); };
  auto take = [&](double x) {
    e.min_x = std::min(e.min_x, x);
    e.max_x = std::max(e.max_x, x);
  };
  for (const Polygon& piece : pieces) {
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
  }
  return e;
}

bool Touching(b2Body* a, b2Body* b) {
  for (b2ContactEdge* e = a->GetContactList(); e; e = e->next)
    if (e->other == b && e->contact->IsTouching()) return true;
  return false;
}

}  // namespace

Outcome Simulator::Run(const Grasp& grasp, const PoseError& error, SimulationResult* detail) {
  State& s = *state_;
  const Part& part = scene_.part();
  const Gripper& g = scene_.gripper();
  const SimulationOptions& o = scene_.options();
  const double half_length = 0.5 * g.jaw_length;
  const double half_opening = 0.5 * grasp.opening;
  const double mu = g.friction;

  const Pose2 start = PartPose(part.centroid, grasp, error);
  const Vec2 centroid_start = Rotate(part.centroid, start.theta) + Vec2(start.x, start.y);
  s.scratch.clear();
  for (const Polygon& piece : s.pieces_local) s.scratch.push_back(Transformed(piece, start.theta, centroid_start));

  auto finish = [&](Outcome outcome) {
    if (detail) detail->outcome = outcome;
    return outcome;
  };
  const bool record_steps = detail != nullptr && detail->record_steps;
  if (detail) {
    *detail = SimulationResult{};
    detail->record_steps = record_steps;
  }

  // Pre-grasp checks on the exact geometry.
  if (const std::optional<Outcome> decided = PreGraspOutcome(s.scratch, g, grasp.opening)) return finish(*decided);

  // Jaws start at contact (default) or at the pre-grasp opening (reference).
  const bool reference = o.accuracy == Accuracy::kReference;
  // User units. Jaws placed at contact start with this much overlap, so that Box2D has the contact
  // from the first step instead of running a step into the part.
  const double contact_overlap = 0.5 * b2_linearSlop / s.scale;
  const double gap = -contact_overlap;
  const StripExtent extent = ExtentInStrip(s.pieces_local, start.theta, centroid_start, half_length);
  const double jaw1_start = reference ? -half_opening : std::max(-half_opening, extent.min_x - gap);

  // A fresh world for every run: Box2D's contact order depends on its broad-phase history, so reusing
  // a world would make results depend on earlier samples (and so on the thread count).
  s.world.emplace(b2Vec2(0, 0));
  b2World& world = *s.world;
  world.SetAllowSleeping(false);  // kinematic jaws would fall asleep
  world.SetContinuousPhysics(false);  // steps are far shorter than any body

  b2BodyDef ground_def;
  b2Body* ground = world.CreateBody(&ground_def);

  const double jaw_half_x = 0.5 * g.jaw_thickness;
  b2FixtureDef jaw_fixture;
  jaw_fixture.shape = &s.jaw_shape;
  jaw_fixture.friction = static_cast<float>(mu);  // mixed as √(μ·μ), exactly μ in IEEE arithmetic
  jaw_fixture.density = 1;

  b2BodyDef jaw1_def;
  jaw1_def.type = b2_kinematicBody;
  jaw1_def.position = ToB2(Vec2(jaw1_start - jaw_half_x, 0) * s.scale);
  s.jaw1 = world.CreateBody(&jaw1_def);
  s.jaw1->CreateFixture(&jaw_fixture);

  b2BodyDef jaw2_def;
  jaw2_def.type = b2_dynamicBody;
  jaw2_def.fixedRotation = true;
  jaw2_def.position = ToB2(Vec2(half_opening + jaw_half_x, 0) * s.scale);
  s.jaw2 = world.CreateBody(&jaw2_def);
  s.jaw2->CreateFixture(&jaw_fixture);
  b2MassData jaw_mass{1.0f, b2Vec2(0, 0), 0.0f};
  s.jaw2->SetMassData(&jaw_mass);

  b2BodyDef part_def;
  part_def.type = b2_dynamicBody;
  part_def.position = ToB2(centroid_start * s.scale);
  part_def.angle = static_cast<float>(start.theta);
  s.part = world.CreateBody(&part_def);
  for (const b2PolygonShape& shape : s.piece_shapes) {
    b2FixtureDef f;
    f.shape = &shape;
    f.friction = static_cast<float>(mu);
    f.density = 1;
    s.part->CreateFixture(&f);
  }
  const double rho = part.mean_radius * s.scale;
  b2MassData part_mass{1.0f, b2Vec2(0, 0), static_cast<float>(rho * rho)};
  s.part->SetMassData(&part_mass);

  // Jaw 2 slides along the closing axis, driven by a force-limited motor; while jaw 1 pushes, a
  // limit keeps it from backing off.
  const float speed = static_cast<float>(s.step);  // dt = 1: travel per step
  // Enough to move jaw and a free part at full speed; more only pushes jaw 2 deeper into the part
  // each step, which the position solver then spends steps undoing.
  const float max_force = 3.0f * speed;
  b2PrismaticJointDef joint_def;
  joint_def.Initialize(ground, s.jaw2, s.jaw2->GetPosition(), b2Vec2(-1, 0));
  joint_def.enableLimit = true;
  joint_def.lowerTranslation = 0;
  joint_def.upperTranslation = 1e6f;
  joint_def.enableMotor = true;
  joint_def.motorSpeed = 0;
  joint_def.maxMotorForce = max_force;
  s.joint = static_cast<b2PrismaticJoint*>(world.CreateJoint(&joint_def));

  const double diameter_sim = kSimDiameter;
  const double window = o.settle_travel * diameter_sim;
  const double stall_window = o.stall_travel * diameter_sim;
  const double max_rotation = o.settle_rotation_deg * std::numbers::pi / 180.0;
  const double max_slide = o.settle_slide * diameter_sim;
  int steps = 0;

  // User units: more than a fresh contact can overlap (a few steps of jaw and part motion) plus the
  // solver's slop, so that only a jaw really going past the part counts.
  const double tolerance = (std::max(4 * s.step, 0.01 * kSimDiameter) + 2 * b2_linearSlop) / s.scale;
  auto ExtentInStripNow = [&] {
    return ExtentInStrip(s.pieces_local, s.part->GetAngle(), FromB2(s.part->GetPosition()) / s.scale, half_length);
  };
  // Extents of the part's hull in the gripper frame: support along the world axes seen in the part.
  auto HullMaxX = [&] {
    const double theta = s.part->GetAngle();
    return Support(s.hull_local, Vec2(std::cos(theta), -std::sin(theta))) + s.part->GetPosition().x / s.scale;
  };
  auto pushed_out = [&] {
    const double theta = s.part->GetAngle();
    const Vec2 up(std::sin(theta), std::cos(theta));
    const double y = s.part->GetPosition().y / s.scale;
    return y - Support(s.hull_local, -up) >= half_length || y + Support(s.hull_local, up) <= -half_length;
  };
  const char* phase = "push";
  auto step_world = [&] {
    world.Step(1.0f, kVelocityIterations, kPositionIterations);
    s.part->SetLinearVelocity(b2Vec2(0, 0));
    s.part->SetAngularVelocity(0);
    s.jaw2->SetLinearVelocity(b2Vec2(0, 0));
    ++steps;
    if (record_steps)
      detail->step_records.push_back({phase, s.PartPoseNow(part.centroid), s.Jaw1Surface(), s.Jaw2Surface(), steps});
  };
  auto record = [&](const char* name) {
    if (detail) detail->phases.push_back({name, s.PartPoseNow(part.centroid), s.Jaw1Surface(), s.Jaw2Surface(), steps});
  };
  auto end_run = [&](Outcome outcome) {
    if (detail) detail->steps = steps;
    return finish(outcome);
  };

  // Phase 1: push. Jaw 1 advances until the part's pose relative to it settles or the part reaches jaw 2.
  TravelWindow& history = s.history;
  history.Clear();
  double travel = 0;
  bool reached_jaw2 = false;
  const double step_user = s.step / s.scale;
  for (;;) {
    if (steps >= o.max_steps) { record("push"); return end_run(Outcome::kNotSettled); }
    // Within a step of jaw 2, advance only to contact: a kinematic jaw 1 would otherwise squeeze the
    // part into jaw 2 by up to a step, and the close phase would spend many steps undoing it.
    double advance = s.step;
    if (!reference && HullMaxX() > s.Jaw2Face() - 2 * step_user) {
      const double room = s.Jaw2Face() - ExtentInStripNow().max_x;
      if (room < step_user) advance = std::max(0.0, room + contact_overlap) * s.scale;
    }
    s.jaw1->SetLinearVelocity(b2Vec2(static_cast<float>(advance), 0));
    step_world();
    travel += advance;
    if (pushed_out()) { record("push"); return end_run(Outcome::kPushedOut); }
    if (advance < s.step || Touching(s.part, s.jaw2)) { reached_jaw2 = true; break; }
    if (Touching(s.part, s.jaw1)) {
      history.Add(travel, s.part->GetAngle(), s.part->GetPosition().y);
      if (history.Still(window, max_rotation, max_slide)) break;
    } else {
      history.Clear();
      // Jaw 1 has gone past part of the part: that part is beside the jaw, off its end.
      if (s.Jaw1Face() > ExtentInStripNow().min_x + tolerance) { record("push"); return end_run(Outcome::kPushedOut); }
    }
  }
  s.jaw1->SetLinearVelocity(b2Vec2(0, 0));
  record("push");

  // Phase 2: close. Jaw 2, force-limited, advances until it stalls with the part held.
  if (!reached_jaw2 && !reference) {
    // Skip jaw 2's free travel: move it to just short of the part.
    const double face = std::min(half_opening, ExtentInStripNow().max_x + gap);
    s.jaw2->SetTransform(ToB2(Vec2(face + jaw_half_x, 0) * s.scale), 0);
  }
  // Closing, jaw 2 is held by its motor's force alone: a rigid limit would jam the part.
  phase = "close";
  s.joint->EnableLimit(false);
  s.joint->SetMotorSpeed(speed);
  TravelWindow &stall = s.stall, &slide = s.slide;
  stall.Clear();
  slide.Clear();
  double commanded = 0;
  for (;;) {
    if (steps >= o.max_steps) { record("close"); return end_run(Outcome::kNotSettled); }
    step_world();
    commanded += s.step;
    if (pushed_out()) { record("close"); return end_run(Outcome::kPushedOut); }
    if (s.Jaw2Face() - s.Jaw1Face() <= 0) { record("close"); return end_run(Outcome::kPushedOut); }
    // Held: jaw 2 has stopped and the part neither turns nor slides along the jaws. A part that is
    // not in equilibrium keeps slipping, however slowly jaw 2 creeps.
    if (!Touching(s.part, s.jaw2) && s.Jaw2Face() < ExtentInStripNow().max_x - tolerance) {
      record("close");
      return end_run(Outcome::kPushedOut);
    }
    stall.Add(commanded, s.jaw2->GetPosition().x, s.part->GetAngle());
    slide.Add(commanded, s.part->GetPosition().y, 0);
    if (Touching(s.part, s.jaw1) && Touching(s.part, s.jaw2) &&
        stall.Still(stall_window, o.stall_fraction * stall_window, max_rotation) &&
        slide.Still(stall_window, max_slide, 1)) {
      break;
    }
  }
  record("close");

  // Phase 3: Nguyen's test on the final contacts. Contacts lie on the jaw faces: on the face's line
  // and within the jaw's length (Box2D's points sit between the two skins).
  const double jaw_x[2] = {s.Jaw1Surface(), s.Jaw2Surface()};
  const double separation = jaw_x[1] - jaw_x[0];
  struct JawContacts {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;  // face interval along y
    std::vector<ContactRegion> corners;  // a jaw corner on a part edge: the edge's normal
  } jaw_contacts[2];
  for (int j = 0; j < 2; ++j) {
    b2Body* jaw = j == 0 ? s.jaw1 : s.jaw2;
    const Vec2 jaw_normal(j == 0 ? 1 : -1, 0);
    JawContacts& jc = jaw_contacts[j];
    for (b2ContactEdge* e = jaw->GetContactList(); e; e = e->next) {
      if (e->other != s.part || !e->contact->IsTouching()) continue;
      b2WorldManifold wm;
      e->contact->GetWorldManifold(&wm);
      const bool jaw_is_a = e->contact->GetFixtureA()->GetBody() == jaw;
      const Vec2 normal = (FromB2(wm.normal) * (jaw_is_a ? 1.0 : -1.0)).normalized();
      const bool face = std::acos(std::clamp(normal.dot(jaw_normal), -1.0, 1.0)) < kFaceNormalTolerance;
      for (int k = 0; k < e->contact->GetManifold()->pointCount; ++k) {
        const Vec2 p(jaw_x[j], std::clamp(static_cast<double>(wm.points[k].y) / s.scale, -half_length, half_length));
        if (face) {
          jc.lo = std::min(jc.lo, p.y());
          jc.hi = std::max(jc.hi, p.y());
        } else {
          jc.corners.push_back({p, p, normal});
        }
        if (detail) detail->contacts.push_back({j + 1, p, face ? jaw_normal : normal});
      }
    }
  }
  if (detail) {
    detail->jaw_separation = separation;
    detail->steps = steps;
  }
  auto regions = [&](const JawContacts& jc, int j) {
    std::vector<ContactRegion> r = jc.corners;
    if (jc.lo <= jc.hi) r.push_back({Vec2(jaw_x[j], jc.lo), Vec2(jaw_x[j], jc.hi), Vec2(j == 0 ? 1 : -1, 0)});
    return r;
  };
  const JawContacts &c1 = jaw_contacts[0], &c2 = jaw_contacts[1];
  bool closure = c1.lo <= c1.hi && c2.lo <= c2.hi &&
                 ParallelJawForceClosure(c1.lo, c1.hi, c2.lo, c2.hi, separation, mu);
  if (!closure) {
    for (const ContactRegion& r1 : regions(c1, 0))
      for (const ContactRegion& r2 : regions(c2, 1)) closure = closure || TwoContactForceClosure(r1, r2, mu);
  }
  return end_run(closure ? Outcome::kForceClosure : Outcome::kNoForceClosure);
}

}  // namespace pushgrasp

