// The event engine's close (issue 29, stage 2) against theory: it ends once the contacts that bear
// the squeeze are in force closure at μ (docs/physics.md, "Engines"), where the stepped close still
// spends its stall window; where the friction needed is more than μ, it steps the close on like
// Box2D. The theory: two flat faces squeezing a part need friction g / w (the contacts' offset along
// the faces over the jaws' separation).
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "pushgrasp/evaluator/force_closure.h"
#include "pushgrasp/evaluator/part.h"
#include "pushgrasp/evaluator/simulator.h"
#include "test_parts.h"

namespace pushgrasp {
namespace {

using namespace pushgrasp::testing;

int CloseSteps(const SimulationResult& r) { return r.phases.at(1).steps - r.phases.at(0).steps; }

// Both engines on one start, the part's edge at x = 0 flush on jaw 1 from the start.
struct BothEngines {
  SimulationResult box2d, events;
  int stall_steps = 0;  // the stepped close's least steps: its stall window
};
BothEngines RunBoth(const Polygon& outline) {
  const Part part = MakePart("part", outline);
  SimulationOptions events;
  events.engine = Engine::kEvents;
  const Scene box2d_scene(part, StandardGripper(), Box2dOptions()), events_scene(part, StandardGripper(), events);
  const Grasp grasp = CentredGrasp(part, 0, 3);
  BothEngines both;
  both.box2d = RunOnce(box2d_scene, grasp, PoseError{0, 0, 0});
  both.events = RunOnce(events_scene, grasp, PoseError{0, 0, 0});
  both.stall_steps = static_cast<int>(std::ceil(box2d_scene.options().stall_travel / 0.004 - 1e-9));
  return both;
}

TEST(EventEngine, AGraspThatNeedsNoFrictionEndsAtItsFirstBearingStep) {
  // A 40 × 30 rectangle squeezed across its 40: both long edges flush, g = 0.
  const BothEngines r = RunBoth({{0, 0}, {40, 0}, {40, 30}, {0, 30}});
  ASSERT_EQ(r.box2d.outcome, Outcome::kForceClosure);
  ASSERT_EQ(r.events.outcome, Outcome::kForceClosure);
  EXPECT_GE(CloseSteps(r.box2d), r.stall_steps);
  EXPECT_LE(CloseSteps(r.events), 2);
  EXPECT_NEAR(FrictionNeeded(r.events.contacts), 0, 1e-9);
  EXPECT_EQ(r.events.contacts.size(), r.box2d.contacts.size());
  EXPECT_NEAR(r.events.jaw_separation, r.box2d.jaw_separation, 1e-3);
  EXPECT_NEAR(r.events.jaw_separation, 40, 0.01);
}

TEST(EventEngine, AGraspNeedingLessThanMuEndsAtItsFirstBearingStep) {
  // A triangle on its base (0,0)–(0,12), its centroid's foot inside the base (a stable push), apex
  // (14, 17) 5 beyond the base's end: g / w = 5 / 14 ≈ 0.36 < μ = 0.5.
  const BothEngines r = RunBoth({{0, 0}, {14, 17}, {0, 12}});
  ASSERT_EQ(r.box2d.outcome, Outcome::kForceClosure);
  ASSERT_EQ(r.events.outcome, Outcome::kForceClosure);
  EXPECT_NEAR(FrictionNeeded(r.box2d.contacts), 5.0 / 14, 0.015);
  EXPECT_NEAR(FrictionNeeded(r.events.contacts), 5.0 / 14, 0.015);
  EXPECT_GE(CloseSteps(r.box2d), r.stall_steps);
  EXPECT_LE(CloseSteps(r.events), 2);
}

TEST(EventEngine, AGraspNeedingMoreThanMuIsSteppedOnLikeBox2d) {
  // The apex 8.4 beyond the base's end, (14, 20.4) (the centroid's foot, y = 10.8, still on the
  // base): g / w = 0.6 > μ. No step of the squeeze is in force closure, so none ends it early.
  const BothEngines r = RunBoth({{0, 0}, {14, 20.4}, {0, 12}});
  EXPECT_EQ(r.events.outcome, r.box2d.outcome);
  EXPECT_GE(CloseSteps(r.events), r.stall_steps);
}

// On the tape dispenser at the default uncertainty: every close that ended before a stall window
// could have had its bearing contacts in force closure at μ, so its final contacts (a superset) are
// too; and the outcomes are Box2D's.
TEST(EventEngine, EveryEarlyEndIsHeldAtMuAndKeepsBox2dsOutcome) {
  const Part part = MakePart("tape", TapeDispenserPolygon());
  SimulationOptions events;
  events.engine = Engine::kEvents;
  const Scene box2d_scene(part, StandardGripper(), Box2dOptions()), events_scene(part, StandardGripper(), events);
  Simulator box2d(box2d_scene), engine(events_scene);
  Grasp grasp;
  grasp.center = Vec2(75, 30);  // the default scenario's grasp
  grasp.angle = 0;
  grasp.opening = 180;
  const int stall_steps = static_cast<int>(std::ceil(events_scene.options().stall_travel / 0.004 - 1e-9));
  std::mt19937_64 rng(3);
  std::normal_distribution<double> normal;
  int early = 0, same = 0;
  const int n = 100;
  for (int k = 0; k < n; ++k) {
    const PoseError error{0, 10 * normal(rng), Rad(10) * normal(rng)};
    SimulationResult a, b;
    box2d.Run(grasp, error, &a);
    engine.Run(grasp, error, &b);
    same += a.outcome == b.outcome;
    if (b.phases.size() < 2 || CloseSteps(b) >= stall_steps) continue;
    ++early;
    EXPECT_EQ(b.outcome, Outcome::kForceClosure) << k;
    EXPECT_TRUE(ForceClosure(b.contacts, StandardGripper().friction)) << k;
  }
  EXPECT_GT(early, n / 2);  // the default's usual close: held where jaw 2 arrives
  EXPECT_GE(same, n - 2);
}

}  // namespace
}  // namespace pushgrasp
