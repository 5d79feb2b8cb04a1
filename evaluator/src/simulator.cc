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
  if (const FieldError error = ValidateLift(part_, gripper_, options_)) throw InputError(error);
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

namespace {

std::string Got(const char* rule, double value) {
  std::ostringstream out;
  out << rule << ", got " << value;
  return out.str();
}

bool NonNegative(double v) { return std::isfinite(v) && v >= 0; }

}  // namespace

FieldError ValidateLift(const Part& part, const Gripper& gripper, const SimulationOptions& options) {
  const MassProperties& m = part.mass_properties;
  if (!NonNegative(m.thickness))
    return {"part.thickness", Got("must be a finite number >= 0 (the extrusion's depth in the scenario's unit; 0: not given)", m.thickness)};
  if (!NonNegative(m.density))
    return {"part.density", Got("must be a finite number >= 0 [kg/m³] (0: not given)", m.density)};
  if (!NonNegative(m.mass)) return {"part.mass", Got("must be a finite number >= 0 [kg] (0: not given)", m.mass)};
  if (!(std::isfinite(m.metres_per_unit) && m.metres_per_unit > 0))
    return {"units", Got("must give a length unit of a finite number > 0 metres", m.metres_per_unit)};
  if (m.density > 0 && m.mass > 0) return {"part.mass", "must not be given with part.density: give one of them"};
  if (m.thickness > 0 && !m.Given())
    return {"part.thickness", "needs part.density [kg/m³] or part.mass [kg] for the lift check"};
  if (m.thickness == 0 && (m.density > 0 || m.mass > 0))
    return {"part.thickness", "must be > 0 (the extrusion's depth) with part.density or part.mass"};
  if (m.Given() && !(gripper.grip_force > 0))
    return {"gripper.grip_force",
            Got("must be > 0 [N] with the part's mass properties (the lift check's squeeze)", gripper.grip_force)};
  if (options.success == Success::kLift && !m.Given())
    return {"evaluation.success", "lift needs part.thickness with part.density or part.mass, and gripper.grip_force"};
  return {};
}

}  // namespace pushgrasp
