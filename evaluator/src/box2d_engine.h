// The Box2D engine: the quasi-static push-grasp stepped in Box2D (the only user of Box2D), whole, or
// its close from where an analytic push left the part.
#pragma once

#include <memory>
#include <optional>

#include "event_close.h"
#include "event_push.h"
#include "simulation_engine.h"

namespace pushgrasp {

class Box2dEngine final : public SimulationEngine {
 public:
  explicit Box2dEngine(const Scene& scene);  // `scene` must outlive the engine
  ~Box2dEngine() override;

  Outcome Run(const Grasp& grasp, const PoseError& error, SimulationResult* detail, const PartVariation* variation,
              bool record_steps) override;

  // For the event engine. Begin starts a run: the variation's friction and body (else the nominal
  // ones), the pre-grasp checks; the outcome if they decide it, else the push as the analytic solver
  // needs it, in exactly the model Box2D simulates (its pieces' cores and skin, ρ̄, μ, the jaws);
  // `trace`: with the trace step at Box2D's step travel (for step records).
  std::optional<Outcome> Begin(const Grasp& grasp, const PoseError& error, const PartVariation* variation,
                               PushProblem* push, bool trace = false);
  // After Begin: Box2D's push on from where the analytic push handed it over (to its own end
  // test), its close and the verdict. `record_steps` records the analytic push's trace as the steps
  // it replaced, then Box2D's.
  Outcome CloseFrom(const Grasp& grasp, const PushEnd& push, SimulationResult* detail, bool record_steps);
  // After Begin: the grasp HeldAtFirstTouch found (at jaw 2's first touch, or where its squeeze
  // jammed), in force closure, recorded as Box2D's push to the first touch, the squeeze at Box2D's
  // steps, and one step of its close.
  Outcome FinishHeld(const Grasp& grasp, const PushEnd& push, const HeldGrasp& held, SimulationResult* detail,
                     bool record_steps);
  // After Begin: a squeeze HeldAtFirstTouch followed to where it handed back (HeldGrasp::held
  // false), recorded as FinishHeld records one, and Box2D's close on from its last step (both jaws
  // touching the part a slop's half inside, as CloseFrom starts jaw 1), and the verdict.
  Outcome CloseFromSqueeze(const Grasp& grasp, const PushEnd& push, const HeldGrasp& squeezed, SimulationResult* detail,
                           bool record_steps);
  // Box2D's resting overlap of a contact that bears [user units]: a point this close to touching
  // touches (HeldAtFirstTouch's tolerance).
  double TouchTolerance() const;
  // After a push that ends resting stably flush on jaw 1: the travel Box2D's settle window carries
  // the part along before the close [user units], or 0 where jaw 2 is within reach by then and
  // Box2D pushes on (CloseFrom's carry, HeldAtFirstTouch's `settle_carry`).
  double SettleCarry(const Grasp& grasp, const PushEnd& push) const;

 private:
  struct State;
  const Scene& scene_;
  std::unique_ptr<State> state_;
};

}  // namespace pushgrasp
