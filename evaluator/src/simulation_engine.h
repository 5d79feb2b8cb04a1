// The seam between Simulator and the mechanics behind it: one engine runs a whole push-grasp.
// Box2D's (box2d_engine.h) steps it; the event engine (event_engine.cc) solves the push in closed
// form and hands the close, or a sample it cannot solve exactly, to Box2D (docs/physics.md, "Engines").
#pragma once

#include <memory>

#include "pushgrasp/evaluator/simulator.h"

namespace pushgrasp {

class SimulationEngine {
 public:
  virtual ~SimulationEngine() = default;
  // One push-grasp, as Simulator::Run promises it.
  virtual Outcome Run(const Grasp& grasp, const PoseError& error, SimulationResult* detail,
                      const PartVariation* variation, bool record_steps) = 0;
  // Whether the last Run handed its sample to Box2D from the start.
  virtual bool FellBack() const { return false; }
};

std::unique_ptr<SimulationEngine> MakeBox2dEngine(const Scene& scene);
std::unique_ptr<SimulationEngine> MakeEventEngine(const Scene& scene);

}  // namespace pushgrasp
