// The Box2D engine: the quasi-static push-grasp stepped in Box2D (the only user of Box2D), whole, or
// its close from where an analytic push left the part.
#pragma once

#include <memory>
#include <optional>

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

 private:
  struct State;
  const Scene& scene_;
  std::unique_ptr<State> state_;
};

}  // namespace pushgrasp
