// The event engine's close (issue 29, stage 3): held at jaw 2's first touch, or squeezed until its
// contacts jam. Against theory (two point contacts are in force closure iff the segment between them
// lies inside both friction cones; a tilted square is squeezed flat at its width), against the
// reference on the same starts, and against Box2D's close from the same push's end, on the tape
// dispenser and on parts invented here.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <random>
#include <vector>

#include "evaluator/src/box2d_engine.h"
#include "evaluator/src/event_close.h"
#include "pushgrasp/evaluator/part.h"
#include "pushgrasp/evaluator/simulator.h"
#include "test_parts.h"

namespace pushgrasp {
namespace {

using namespace pushgrasp::testing;

// One start's push and its held grasp, if any (or the squeeze it handed back to Box2D).
struct Start {
  PushProblem problem;
  PushEnd push;
  std::optional<HeldGrasp> held, handed_back;
};
std::optional<Start> Push(Box2dEngine& engine, const Grasp& grasp, const PoseError& error, double mu_override = 0) {
  Start s;
  if (engine.Begin(grasp, error, nullptr, &s.problem)) return std::nullopt;
  s.push = AnalyticPush(s.problem);
  if (mu_override > 0) s.problem.mu = mu_override;
  s.held = HeldAtFirstTouch(s.problem, s.push, engine.TouchTolerance(), engine.SettleCarry(grasp, s.push));
  if (s.held && !s.held->held) std::swap(s.held, s.handed_back);
  return s;
}

struct Case {
  const char* name;
  Polygon outline;
  Grasp (*grasp)(const Part&);
  double dy_std, dtheta_std_deg;
};
// A case's pose errors, one per Next(), drawn from `seed`: across the closing axis, and turned.
class Errors {
 public:
  Errors(const Case& c, unsigned seed) : dy_std_(c.dy_std), dtheta_std_(Rad(c.dtheta_std_deg)), rng_(seed) {}
  PoseError Next() {
    const double dy = dy_std_ * normal_(rng_);
    return {0, dy, dtheta_std_ * normal_(rng_)};
  }

 private:
  double dy_std_, dtheta_std_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_;
};

Grasp DefaultGrasp(const Part&) {
  Grasp g;
  g.center = Vec2(75, 30);  // the default scenario's
  g.angle = 0;
  g.opening = 180;
  return g;
}
Grasp Across(const Part& part) { return CentredGrasp(part, 0, 1.3); }
Grasp WideOpen(const Part& part) { return CentredGrasp(part, 0, 1.9); }  // room to settle flush on jaw 1
// The tape dispenser at the default uncertainty, and parts invented for this test (not in any
// benchmark): an irregular pentagon, a slanted, notched block, a dart (a V) at wide uncertainty,
// where the jaws often close on its arms' ends near their tips and squeeze it out, a slab with room
// to settle flush on jaw 1 before jaw 2 closes onto it, and a plank longer than the jaws, whose
// flush edges lie over both tips' crests.
std::vector<Case> Cases() {
  return {{"tape", TapeDispenserPolygon(), DefaultGrasp, 10, 10},
          {"pentagon", {{0, 0}, {70, 8}, {85, 45}, {30, 70}, {-10, 35}}, Across, 8, 8},
          {"notched", {{0, 0}, {60, -6}, {66, 30}, {40, 34}, {36, 22}, {22, 24}, {18, 40}, {-4, 36}}, Across, 6, 10},
          {"dart", {{0, 0}, {40, 20}, {80, -5}, {75, 22}, {40, 48}, {-6, 25}}, Across, 25, 30},
          {"slab", {{0, 0}, {70, 0}, {72, 35}, {-3, 33}}, WideOpen, 6, 8},
          {"plank", {{0, 0}, {48, 1}, {47, 90}, {-1, 89}}, WideOpen, 3, 3}};
}

// The held grasp is where the reference (Box2D at 16x shorter steps, longer windows, stricter
// tolerances) ends the same start: held in force closure, the part at the same angle (the issue's
// bars for the final angle: median 0.05°, p99 0.5°), the jaws as far apart. Box2D's default steps end
// it held too, though their close turns such a part by up to ~0.5° (its warm-started friction
// creeps) where the reference's turns it by less than 0.001°. Most starts of each part are held so.
TEST(EventClose, HeldAtFirstTouchIsWhereTheReferenceEndsTheGrasp) {
  int squeezes = 0;
  int resting = 0;      // held where jaw 2 closed onto a part resting flush on jaw 1
  int over_crests = 0;  // ... with its edges flush over the tips' crests
  for (const Case& c : Cases()) {
    const Part part = MakePart(c.name, c.outline);
    SimulationOptions reference = Box2dOptions(), events;
    reference.accuracy = Accuracy::kReference;
    events.engine = Engine::kEvents;
    const Scene box2d_scene(part, StandardGripper(), Box2dOptions()), reference_scene(part, StandardGripper(), reference),
        events_scene(part, StandardGripper(), events);
    Box2dEngine engine(box2d_scene);
    Simulator box2d(box2d_scene), converged(reference_scene), event_engine(events_scene);
    const Grasp grasp = c.grasp(part);
    Errors errors(c, 17);
    std::vector<double> turn;  // |Δθ| against the reference's [°]
    const int n = 60;
    int held = 0;
    for (int k = 0; k < n; ++k) {
      const PoseError error = errors.Next();
      const std::optional<Start> s = Push(engine, grasp, error);
      if (!s || !s->held) continue;
      ++held;
      resting += s->push.stable_flush;
      over_crests += std::any_of(s->held->contacts.begin(), s->held->contacts.end(),
                                 [](const Contact& t) { return t.tip && std::abs(t.normal.y()) < 1e-6; });
      SimulationResult stepped, fine, solved;
      box2d.Run(grasp, error, &stepped);
      converged.Run(grasp, error, &fine);
      event_engine.Run(grasp, error, &solved);
      EXPECT_EQ(stepped.outcome, Outcome::kForceClosure) << c.name << " " << k;
      ASSERT_EQ(fine.outcome, Outcome::kForceClosure) << c.name << " " << k;
      // The engine reports exactly the held grasp, one step after the push.
      ASSERT_EQ(solved.outcome, Outcome::kForceClosure) << c.name << " " << k;
      ASSERT_EQ(solved.phases.size(), 2u);
      EXPECT_EQ(solved.phases[1].part_pose.theta, s->held->theta);
      EXPECT_EQ(solved.phases[1].jaw1_x, s->held->at.jaw1_face);
      EXPECT_EQ(solved.phases[1].jaw2_x, s->held->jaw2_face);
      EXPECT_EQ(solved.jaw_separation, s->held->jaw2_face - s->held->at.jaw1_face);
      EXPECT_EQ(solved.contacts.size(), s->held->contacts.size());
      // Held at first touch: one step after the push; squeezed: its travel's steps after it too.
      const bool squeezed = !s->held->squeeze.empty();
      squeezes += squeezed;
      if (squeezed)
        EXPECT_GT(solved.steps, solved.phases[0].steps + 1);
      else
        EXPECT_EQ(solved.steps, solved.phases[0].steps + 1);
      turn.push_back(Deg(std::abs(AngleDiff(solved.phases[1].part_pose.theta, fine.phases.back().part_pose.theta))));
      EXPECT_NEAR(solved.jaw_separation, fine.jaw_separation, 0.002 * part.diameter) << c.name << " " << k;
      // Where it is: where the reference ends it; but a part resting flush on jaw 1 is carried
      // farther by the reference's longer settle window, so there where Box2D's close from the
      // same push's end (what the held grasp replaces) leaves it.
      SimulationResult closed;
      engine.CloseFrom(grasp, s->push, &closed, false);
      EXPECT_EQ(closed.outcome, Outcome::kForceClosure) << c.name << " " << k;
      const PhaseRecord& where = (s->push.stable_flush ? closed : fine).phases.back();
      EXPECT_NEAR(solved.phases[1].part_pose.x, where.part_pose.x, 0.008 * part.diameter) << c.name << " " << k;
      EXPECT_NEAR(solved.phases[1].jaw1_x, where.jaw1_x, 0.008 * part.diameter) << c.name << " " << k;
      // (Box2D's squeeze takes more steps than its travel: its warm-started friction creeps.)
      if (!squeezed) {
        EXPECT_LE(std::abs(solved.steps - closed.steps), 8) << c.name << " " << k;
      }
      for (const int jaw : {1, 2}) {
        const auto on = [jaw](const Contact& t) { return t.jaw == jaw; };
        EXPECT_GT(std::count_if(solved.contacts.begin(), solved.contacts.end(), on), 0);
        EXPECT_GT(std::count_if(fine.contacts.begin(), fine.contacts.end(), on), 0);
      }
    }
    EXPECT_GT(held, n / 3) << c.name;
    std::sort(turn.begin(), turn.end());
    ASSERT_FALSE(turn.empty());
    EXPECT_LT(turn[turn.size() / 2], 0.05) << c.name;
    EXPECT_LT(turn[turn.size() * 99 / 100], 0.5) << c.name;
  }
  EXPECT_GT(resting, 20);
  EXPECT_GT(over_crests, 20);
  EXPECT_GT(squeezes, 8);
}

// A square turned between the jaws, a corner on each, is squeezed flat: jaw 2 turns it about its
// contacts until a side lies flush, where it is held at the square's width (the reference agrees),
// whatever the friction lets the corners do on the way.
TEST(EventClose, ATiltedSquareIsSqueezedFlatAtItsWidth) {
  const Part part = MakePart("square", {{0, 0}, {60, 0}, {60, 60}, {0, 60}});
  Gripper gripper = StandardGripper();
  gripper.jaw_length = 100;  // the corners stay on the faces
  SimulationOptions reference = Box2dOptions(), events;
  reference.accuracy = Accuracy::kReference;
  events.engine = Engine::kEvents;
  const Scene box2d_scene(part, gripper, Box2dOptions()), events_scene(part, gripper, events),
      reference_scene(part, gripper, reference);
  Box2dEngine engine(box2d_scene);
  int squeezed = 0;
  for (const double opening : {86.0, 90.0})
    for (double tilt = 14; tilt <= 26; tilt += 2) {
      const Grasp grasp{part.centroid, 0, opening};
      const PoseError error{0, 0, Rad(tilt)};
      const std::optional<Start> s = Push(engine, grasp, error);
      ASSERT_TRUE(s);
      if (!s->held || s->held->squeeze.empty()) continue;
      ++squeezed;
      const SimulationResult solved = RunOnce(events_scene, grasp, error), fine = RunOnce(reference_scene, grasp, error);
      ASSERT_EQ(solved.outcome, Outcome::kForceClosure) << opening << " " << tilt;
      EXPECT_EQ(fine.outcome, Outcome::kForceClosure) << opening << " " << tilt;
      EXPECT_NEAR(std::remainder(solved.phases.back().part_pose.theta, Rad(90)), 0, 1e-6) << opening << " " << tilt;
      EXPECT_NEAR(solved.jaw_separation, 60, 1e-6 * part.diameter) << opening << " " << tilt;
      EXPECT_LT(Deg(std::abs(AngleDiff(solved.phases.back().part_pose.theta, fine.phases.back().part_pose.theta))), 0.05);
      EXPECT_NEAR(solved.jaw_separation, fine.jaw_separation, 0.002 * part.diameter);
    }
  EXPECT_GE(squeezed, 6);
}

// A case at 0.3·d / 30°: its part and grasp, Box2D's engine for the push, and the reference's and
// the events engine's simulators.
struct Wide {
  static SimulationOptions Reference() {
    SimulationOptions o = Box2dOptions();
    o.accuracy = Accuracy::kReference;
    return o;
  }
  static SimulationOptions Events() {
    SimulationOptions o;
    o.engine = Engine::kEvents;
    return o;
  }
  explicit Wide(const Case& base)
      : c(base), part(MakePart(c.name, c.outline)), grasp(c.grasp(part)), box2d_scene(part, StandardGripper(), Box2dOptions()),
        reference_scene(part, StandardGripper(), Reference()), events_scene(part, StandardGripper(), Events()),
        engine(box2d_scene), converged(reference_scene), event_engine(events_scene) {
    c.dy_std = 0.3 * part.diameter;
    c.dtheta_std_deg = 30;
  }
  Case c;
  Part part;
  Grasp grasp;
  Scene box2d_scene, reference_scene, events_scene;
  Box2dEngine engine;
  Simulator converged, event_engine;
};

// Where the squeeze meets what it does not follow (a vertex where the face meets the arc, or at a
// jaw's back corner), Box2D closes on from its last step: the records run on from there without a
// jump, jaw 2 where the squeeze left it, and the outcome is the reference's. On the dart (its arms
// squeezed out over the tips) and the tape dispenser at 0.3·d / 30°.
TEST(EventClose, ASqueezeHandedBackClosesOnFromItsLastStep) {
  const std::vector<Case> cases = {Cases()[0], Cases()[3]};
  int handed_back = 0, agree = 0;
  for (const Case& base : cases) {
    Wide w(base);
    const Case& c = w.c;
    const Part& part = w.part;
    const Grasp& grasp = w.grasp;
    Errors errors(c, 29);
    for (int k = 0; k < 150; ++k) {
      const PoseError error = errors.Next();
      const std::optional<Start> s = Push(w.engine, grasp, error);
      if (!s || !s->handed_back) continue;
      const HeldGrasp& h = *s->handed_back;
      ASSERT_FALSE(h.squeeze.empty());
      EXPECT_TRUE(h.contacts.empty());
      ++handed_back;
      SimulationResult solved, fine;
      w.event_engine.Run(grasp, error, &solved, nullptr, true);
      w.converged.Run(grasp, error, &fine);
      agree += solved.outcome == fine.outcome;
      // The records: the push to jaw 2's first touch, the squeeze's steps to its last (jaw 2 where the
      // squeeze left it), then Box2D's from there, each a step after the last, none a jump.
      ASSERT_FALSE(solved.phases.empty());
      EXPECT_EQ(solved.phases[0].jaw1_x, h.at.jaw1_face) << c.name << " " << k;
      const auto& records = solved.step_records;
      std::size_t last = records.size();
      for (std::size_t i = 0; i < records.size(); ++i) {
        if (i > 0) {
          EXPECT_EQ(records[i].steps, records[i - 1].steps + 1) << c.name << " " << k;
        }
        if (std::abs(records[i].jaw2_x - h.jaw2_face) <= 1e-9 * part.diameter) last = i;
      }
      ASSERT_LT(last + 1, records.size()) << c.name << " " << k;
      const PhaseRecord &a = records[last], &b = records[last + 1];
      EXPECT_LT(std::abs(b.jaw2_x - a.jaw2_x), 0.01 * part.diameter) << c.name << " " << k;
      EXPECT_LT((Vec2(b.part_pose.x, b.part_pose.y) - Vec2(a.part_pose.x, a.part_pose.y)).norm(), 0.01 * part.diameter)
          << c.name << " " << k;
      EXPECT_LT(Deg(std::abs(AngleDiff(b.part_pose.theta, a.part_pose.theta))), 1.0) << c.name << " " << k;
    }
  }
  EXPECT_GT(handed_back, 10);
  EXPECT_GE(agree, handed_back * 95 / 100);
}

// Whether at some step of a squeeze (held or handed back) a core vertex of the part touches a jaw's
// end side: |y| = h + κ (its skin), behind the tip's centre, in front of the jaw's back.
bool SqueezedAlongAnEndSide(const PushProblem& pb, const HeldGrasp& h) {
  const std::vector<Polygon> cores = pb.pieces.empty() ? std::vector<Polygon>{pb.hull} : pb.pieces;
  const double jaw2_start = h.jaw2_face + h.squeeze.back().travel;  // the squeeze's start (no sliver's excess here)
  for (const SqueezeState& st : h.squeeze)
    for (const Polygon& core : cores)
      for (const Vec2& corner : core) {
        const Vec2 v = Rotate(corner, st.theta) + st.center;
        const double behind[2] = {h.at.jaw1_face - v.x(), v.x() - (jaw2_start - st.travel)};
        for (const double b : behind)
          if (std::abs(std::abs(v.y()) - pb.half_length - pb.skin) <= 1e-6 * pb.diameter && b > pb.tip_radius &&
              b < pb.jaw_thickness)
            return true;
      }
  return false;
}

// Behind a tip's centre the jaw's surface is its flat end side (|y| = h), which the arc meets
// tangent: a squeeze that rounds a tip carries its contact on along the side (before, it handed the
// close back to Box2D where the contact's normal came within 3° of the side's). On the tape
// dispenser and the dart at 0.3·d / 30°, grasps squeezed along an end side end as the reference
// ends them (those found are all handed back later, at what the squeeze does not follow).
TEST(EventClose, ASqueezeAlongAJawsEndSideEndsWhereTheReferenceDoes) {
  const std::vector<Case> cases = {Cases()[0], Cases()[3]};
  int along = 0, agree = 0;
  for (const Case& base : cases) {
    Wide w(base);
    const Case& c = w.c;
    const Part& part = w.part;
    const Grasp& grasp = w.grasp;
    Errors errors(c, 31);
    for (int k = 0; k < 400; ++k) {
      const PoseError error = errors.Next();
      const std::optional<Start> s = Push(w.engine, grasp, error);
      if (!s) continue;
      const std::optional<HeldGrasp>& h = s->held ? s->held : s->handed_back;
      if (!h || h->squeeze.empty() || !SqueezedAlongAnEndSide(s->problem, *h)) continue;
      ++along;
      SimulationResult solved, fine;
      w.event_engine.Run(grasp, error, &solved);
      w.converged.Run(grasp, error, &fine);
      agree += solved.outcome == fine.outcome;
      if (solved.outcome == Outcome::kForceClosure && fine.outcome == Outcome::kForceClosure) {
        EXPECT_NEAR(solved.jaw_separation, fine.jaw_separation, 0.002 * part.diameter) << c.name << " " << k;
      }
    }
  }
  EXPECT_GE(along, 5);
  EXPECT_GE(agree, along * 95 / 100);
}

// A push followed on watches jaw 2 within its look only at a step's end, so a step must not carry a
// corner from beyond the look past jaw 2's tip and back: on this tape-dispenser sample (the engine
// benchmark's default wide cell, sample 803) a tip contact slides while a corner passes within
// 0.2 mm of jaw 2's tip, which the reference's push stops at. The followed push ends where the
// reference's does, and so does the grasp.
TEST(EventClose, APushFollowedOnStopsWhereACornerPassingJaw2TouchesIt) {
  const Part part = MakePart("tape", TapeDispenserPolygon());
  SimulationOptions reference = Box2dOptions(), events;
  reference.accuracy = Accuracy::kReference;
  events.engine = Engine::kEvents;
  const Grasp grasp = DefaultGrasp(part);
  const PoseError error{0, -62.105213643162926, Rad(52.850801009399881)};
  const SimulationResult fine = RunOnce(Scene(part, StandardGripper(), reference), grasp, error);
  const SimulationResult solved = RunOnce(Scene(part, StandardGripper(), events), grasp, error);
  ASSERT_EQ(fine.outcome, Outcome::kForceClosure);
  EXPECT_EQ(solved.outcome, fine.outcome);
  ASSERT_FALSE(solved.phases.empty());
  EXPECT_NEAR(solved.phases[0].jaw1_x, fine.phases[0].jaw1_x, 0.002 * part.diameter);
  EXPECT_NEAR(solved.jaw_separation, fine.jaw_separation, 0.002 * part.diameter);
}

// Force closure at first touch is not enough where the squeeze can also move the part: a chevron
// whose arm ends meet both jaws near their lower tips (one of the engine benchmark's samples) is in
// force closure there, yet the quasi-static squeeze has a consistent motion too, and Box2D (default
// and reference) squeezes it out over the tips. Such a touch is Box2D's to close, so both engines end
// it as the reference does.
TEST(EventClose, APartTheSqueezeCanMoveIsNotHeld) {
  const Part part = MakePart("chevron", {{0, 0}, {45, 25}, {90, 0}, {90, 30}, {45, 55}, {0, 30}});
  const Grasp grasp{part.centroid, Rad(90), 100};
  const PoseError error{0, -43.73979323220496, Rad(-66.782258891459335)};
  const Scene box2d_scene(part, StandardGripper(), Box2dOptions());
  SimulationOptions reference = Box2dOptions(), events;
  reference.accuracy = Accuracy::kReference;
  events.engine = Engine::kEvents;
  Box2dEngine engine(box2d_scene);
  const std::optional<Start> s = Push(engine, grasp, error);
  ASSERT_TRUE(s && s->push.at_jaw2);
  EXPECT_FALSE(s->held);
  const SimulationResult fine = RunOnce(Scene(part, StandardGripper(), reference), grasp, error);
  EXPECT_EQ(fine.outcome, Outcome::kPushedOut);
  EXPECT_EQ(RunOnce(Scene(part, StandardGripper(), events), grasp, error).outcome, fine.outcome);
}

// Two point contacts hold a part in force closure iff the segment between them lies strictly inside
// both friction cones (Nguyen 1988): the angle β_k between each contact's normal and the segment
// towards the other is below atan μ. Every held grasp with one point on each jaw has tan β < μ for
// the larger β; and the same push judged at μ just below that tan β is not held, just above it is.
// (An edge over a tip's crest must be held with either normal Box2D may give it: its own, the
// face's.)
TEST(EventClose, TwoPointsAreHeldExactlyInsideTheFrictionCones) {
  int two_points = 0, on_tips = 0, bracketed = 0;
  for (const Case& c : Cases()) {
    const Part part = MakePart(c.name, c.outline);
    const Scene scene(part, StandardGripper(), Box2dOptions());
    Box2dEngine engine(scene);
    const Grasp grasp = c.grasp(part);
    Errors errors(c, 23);
    for (int k = 0; k < 150; ++k) {
      const PoseError error = errors.Next();
      const std::optional<Start> s = Push(engine, grasp, error);
      if (!s || !s->held) continue;
      std::vector<Contact> on[2];
      for (const Contact& t : s->held->contacts) {
        if (!t.tip) {
          EXPECT_EQ(t.point.x(), t.jaw == 1 ? s->held->at.jaw1_face : s->held->jaw2_face);
        }
        on[t.jaw - 1].push_back(t);
      }
      if (on[0].size() != 1 || on[1].size() != 1) continue;
      ++two_points;
      on_tips += on[0][0].tip || on[1][0].tip;
      // Over a tip's crest (within two skins of where the arc meets the face) Box2D may give the
      // contact the face's normal instead: held must hold with both.
      const Vec2 segment = (on[1][0].point - on[0][0].point).normalized();
      double cos_beta = 1;
      for (int j = 0; j < 2; ++j) {
        const Contact& t = on[j][0];
        const Vec2 towards = j == 0 ? segment : Vec2(-segment);
        cos_beta = std::min(cos_beta, t.normal.dot(towards));
        if (t.tip && std::abs(t.normal.y()) * s->problem.tip_radius < 2 * s->problem.skin)
          cos_beta = std::min(cos_beta, Vec2(j == 0 ? 1 : -1, 0).dot(towards));
      }
      ASSERT_GT(cos_beta, 0) << c.name << " " << k;
      const double tan_beta = std::sqrt(1 - cos_beta * cos_beta) / cos_beta;
      EXPECT_LT(tan_beta, s->problem.mu) << c.name << " " << k;
      // (Judged at another μ the push on to jaw 2 is that μ's, which moves the contacts a little.)
      if (tan_beta < 0.1) continue;
      // (Below it the squeeze may still turn the part onto a third point, where it is held.)
      const std::optional<Start> below = Push(engine, grasp, error, 0.9 * tan_beta);
      EXPECT_TRUE(!below->held || !below->held->squeeze.empty()) << c.name << " " << k;
      EXPECT_TRUE(Push(engine, grasp, error, 1.1 * tan_beta)->held) << c.name << " " << k;
      ++bracketed;
    }
  }
  EXPECT_GT(two_points, 50);
  EXPECT_GT(on_tips, 5);
  EXPECT_GT(bracketed, 20);
}

}  // namespace
}  // namespace pushgrasp
