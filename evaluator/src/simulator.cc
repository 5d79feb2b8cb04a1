// Simulator and Scene: what is simulated, and the engine that simulates it (simulation_engine.h):
// Box2D's, or the event engine, which solves the push in closed form and hands the close to Box2D.
// The reference accuracy is always Box2D's: it is what the engines are measured against.
#include "pushgrasp/evaluator/simulator.h"

#include <cmath>
#include <optional>
#include <sstream>
#include <string>
#include <utility>

#include "pushgrasp/evaluator/decomposition.h"
#include "pushgrasp/evaluator/error.h"
#include "pushgrasp/evaluator/simulation_limits.h"
#include "simulation_engine.h"

namespace pushgrasp {

std::string_view ToString(Accuracy accuracy) {
  return accuracy == Accuracy::kReference ? "reference" : "default";
}

std::string_view ToString(Engine engine) { return engine == Engine::kEvents ? "events" : "box2d"; }

std::optional<Engine> EngineFromString(std::string_view name) {
  for (const Engine e : {Engine::kBox2d, Engine::kEvents})
    if (ToString(e) == name) return e;
  return std::nullopt;
}

FieldError SimulationOptions::Validate() const { return CheckDeclaredRanges(*this); }

Scene::Scene(Part part, Gripper gripper, SimulationOptions options)
    : part_(std::move(part)), gripper_(gripper), options_(options) {
  if (const FieldError error = options_.Validate()) throw InputError(error.In("simulation"));
  collision_outline_ = part_.outline;
  if (options_.collision_tolerance > 0) {
    const double tolerance = options_.collision_tolerance * part_.diameter;
    Polygon simplified = SimplifyOutline(part_.outline, tolerance, &collision_deviation_);
    std::optional<std::pair<int, int>> crossing;
    if (simplified.size() < 3 || (crossing = FindSelfIntersection(simplified))) {
      std::ostringstream msg;
      msg << "simulation.collision_tolerance: " << options_.collision_tolerance << " diameters (" << tolerance
          << " in the part's units) is too coarse for this outline: simplified, it "
          << (crossing ? "crosses itself" : "keeps fewer than 3 vertices")
          << " (a feature thinner than twice the tolerance); use a smaller tolerance, or 0";
      throw InputError("simulation.collision_tolerance", msg.str());
    }
    part_.pieces = ConvexDecomposition(simplified);
    collision_outline_ = std::move(simplified);
  }
  ValidateForSimulation(part_, gripper_);  // Box2D aborts on what it cannot simulate: refuse it first
  CheckGripper(gripper_);
}

Simulator::Simulator(const Scene& scene)
    : scene_(scene),
      engine_(EngineInUse(scene.options()) == Engine::kEvents ? MakeEventEngine(scene) : MakeBox2dEngine(scene)) {}

Simulator::~Simulator() = default;

Outcome Simulator::Run(const Grasp& grasp, const PoseError& error, SimulationResult* detail,
                       const PartVariation* variation, bool record_steps) {
  return engine_->Run(grasp, error, detail, variation, record_steps);
}

bool Simulator::FellBack() const { return engine_->FellBack(); }

}  // namespace pushgrasp
