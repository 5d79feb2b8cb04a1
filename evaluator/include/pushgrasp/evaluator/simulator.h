// Quasi-static push-grasp simulation (an engine behind this interface: Box2D, or the event engine) and
// its result.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "pushgrasp/evaluator/error.h"
#include "pushgrasp/evaluator/fields.h"
#include "pushgrasp/evaluator/force_closure.h"
#include "pushgrasp/evaluator/outcome.h"
#include "pushgrasp/evaluator/part.h"
#include "pushgrasp/evaluator/scenario.h"
#include "pushgrasp/evaluator/variation.h"

namespace pushgrasp {

enum class Accuracy {
  kDefault,    // jaws start at contact, steps of 0.004 diameters
  kReference,  // converged: jaws start at the pre-grasp opening, steps of 0.00025 diameters, and every
               // window 4x longer and every tolerance 4x stricter (window_scale 4 on top of the options)
};
std::string_view ToString(Accuracy accuracy);

// What simulates the push-grasp (docs/physics.md, "Engines"). The reference accuracy is always Box2D.
enum class Engine {
  kBox2d,   // Box2D steps the whole push-grasp
  kEvents,  // the push in closed form between events, the close in Box2D; a sample the push cannot
            // solve exactly runs on Box2D from the start (a fallback, counted)
};
std::string_view ToString(Engine engine);  // "box2d", "events"
std::optional<Engine> EngineFromString(std::string_view name);

// Numerical settings. Lengths are fractions of the part's diameter so that they mean the same for
// every part and unit; every settle or stall test is over a window of jaw travel, never per step.
// They only confirm what mechanics decides: the push ends when the part rests stably on jaw 1 (an
// edge on the face, the centroid strictly between the contacts), the close when every contact sticks.
struct SimulationOptions {
  Accuracy accuracy = Accuracy::kDefault;
  Engine engine = Engine::kEvents;
  double step_scale = 1.0;      // multiplies every step length (0.5 halves the step)
  int max_steps = 20000;        // step budget for one push-grasp, in default steps (the reference gets
                                // as many of its 16x shorter ones as give the same travel); past it: not_settled
  double settle_travel = 0.05;        // push settled: resting stably on jaw 1 over this much jaw travel [diameters] ...
  double settle_rotation_deg = 0.05;  // ... while the part turned less than this [deg] ...
  double settle_slide = 0.0005;       // ... and slid along the jaw less than this [diameters]
  double stall_travel = 0.02;         // close static: over this much commanded travel [diameters] every
                                      // contact sticks, ...
  double stall_fraction = 0.01;       // ... jaw 2 moved under this part of it, and the part turned
                                      // and slid less than the settle limits
  double stick_margin = 0.001;        // a contact slides if its friction is over (1 − this)·μ·normal and
                                      // it moves along the contact faster than this times jaw 2's speed
  double window_scale = 1.0;          // multiplies every window above and divides every tolerance
  double friction_tolerance = 0.01;   // success: force closure at μ·(1 + this), so that a part resting
                                      // in limiting equilibrium (a contact on its cone's edge) is held
  double collision_tolerance = 0;     // > 0: the jaws touch the outline simplified within this
                                      // [diameters] (fewer convex pieces); 0: the outline itself
  // evaluation.success: what rank, plan and tradeoff maximise (SuccessIn, lift.h). Empty: the lift
  // when the part has mass properties, else force closure. The simulation itself never reads it.
  std::optional<Success> success = std::nullopt;

  // The first field outside its declared range (VisitConfigKeys below), empty if valid.
  FieldError Validate() const;
};

// The `simulation:` section's keys, in one fixed order (fields.h).
template <typename O, typename Visit>
  requires ConfigOf<O, SimulationOptions>
void VisitConfigKeys(O& o, Visit&& visit) {
  visit(FieldSpec{.key = "accuracy", .kind = FieldKind::kChoice, .doc = "default: jaws start at contact, steps of 0.004 diameters; reference: the converged setting (Box2D, 16x shorter steps)",
                  .choices = EnumNames<Accuracy, 2>},
        o.accuracy);
  visit(FieldSpec{.key = "engine", .kind = FieldKind::kChoice,
                  .doc = "box2d: Box2D throughout; events: the push in closed form between events (docs/physics.md, Engines)",
                  .choices = EnumNames<Engine, 2>},
        o.engine);
  visit(FieldSpec{.key = "step_scale", .min = 0, .min_open = true, .doc = "multiplies every step length (0.5 halves the step)"}, o.step_scale);
  visit(FieldSpec{.key = "max_steps", .kind = FieldKind::kInteger, .unit = "steps", .min = 1,
                  .doc = "step budget of one push-grasp, in default steps (reference takes 16x as many); past it: not_settled"},
        o.max_steps);
  visit(FieldSpec{.key = "settle_travel", .unit = "diameters", .min = 0, .min_open = true,
                  .doc = "push settled: resting stably on jaw 1 over this much jaw travel"},
        o.settle_travel);
  visit(FieldSpec{.key = "settle_slide", .unit = "diameters", .min = 0, .min_open = true,
                  .doc = "... while sliding along the jaw less than this"},
        o.settle_slide);
  visit(FieldSpec{.key = "settle_rotation_deg", .unit = "deg", .min = 0, .min_open = true, .doc = "... and turning less than this"},
        o.settle_rotation_deg);
  visit(FieldSpec{.key = "stall_travel", .unit = "diameters", .min = 0, .min_open = true,
                  .doc = "close static: every contact sticks over this much commanded travel"},
        o.stall_travel);
  visit(FieldSpec{.key = "stall_fraction", .min = 0, .max = 1, .min_open = true, .max_open = true,
                  .doc = "... while jaw 2 moves under this fraction of it"},
        o.stall_fraction);
  visit(FieldSpec{.key = "stick_margin", .min = 0, .max = 1, .max_open = true,
                  .doc = "a contact slides if its friction is over (1 - this) mu normal"},
        o.stick_margin);
  visit(FieldSpec{.key = "window_scale", .min = 0, .min_open = true, .doc = "multiplies every window and divides every tolerance"},
        o.window_scale);
  visit(FieldSpec{.key = "friction_tolerance", .min = 0, .max = 1, .max_open = true,
                  .doc = "success: force closure at mu (1 + this)"},
        o.friction_tolerance);
  visit(FieldSpec{.key = "collision_tolerance", .unit = "diameters", .min = 0, .max = 0.01,
                  .doc = "> 0: the jaws touch the outline simplified within this; 0: the outline itself"},
        o.collision_tolerance);
}

// The engine that runs: `engine`, except that the reference accuracy is always Box2D's.
inline Engine EngineInUse(const SimulationOptions& options) {
  return options.accuracy == Accuracy::kReference ? Engine::kBox2d : options.engine;
}

struct PhaseRecord {
  std::string name;  // "push" or "close"
  Pose2 part_pose;   // at the end of the phase, in the gripper frame
  double jaw1_x = 0, jaw2_x = 0;  // jaw faces' x in the gripper frame
  int steps = 0;                  // simulation steps taken by the end of the phase
};

struct SimulationResult {
  Outcome outcome = Outcome::kNotSettled;
  std::vector<PhaseRecord> phases;  // the phases that ran, in order
  std::vector<Contact> contacts;    // final contacts (tip: on a jaw's rounded tip, else on a flat face)
  double jaw_separation = 0;        // distance between the jaw faces at the end
  int steps = 0;                    // simulation steps taken (engine events: the analytic push's travel
                                    // counts as the steps it replaced, so that max_steps stays travel)
  Engine engine = Engine::kBox2d;   // the engine that ran it
  bool fell_back = false;           // engine events: the sample ran on Box2D from the start
  std::vector<PhaseRecord> step_records;  // if Run's record_steps: after every step, named by its phase
};

// Empty if the scene's lift inputs can be used: the mass properties each finite and >= 0, not both a
// density and a mass, a thickness with one of them (or neither), a grip force > 0 with them, and
// success kLift only with them; else the key to blame (part.thickness, part.density, part.mass,
// gripper.grip_force, evaluation.success) and what it must be. Scene's constructor throws it.
FieldError ValidateLift(const Part& part, const Gripper& gripper, const SimulationOptions& options);

// Immutable, shareable description of what is simulated: the part, the gripper and the options.
// One Scene serves every thread; each thread owns its Simulator.
class Scene {
 public:
  // Throws InputError with the field (CheckGripper's, "simulation.step_scale", ...) for a gripper or
  // options no simulation can take, and ValidateForSimulation's for what Box2D cannot resolve.
  Scene(Part part, Gripper gripper, SimulationOptions options = {});
  // The part as simulated: with options.collision_tolerance > 0 its pieces are the simplified
  // outline's (the outline, hull and mass properties stay the part's own).
  const Part& part() const { return part_; }
  const Gripper& gripper() const { return gripper_; }
  const SimulationOptions& options() const { return options_; }
  // What the jaws touch: the outline, or its simplification (SimplifyOutline) within
  // collision_tolerance, and how far that lies from the outline at most [part units].
  const Polygon& collision_outline() const { return collision_outline_; }
  double collision_deviation() const { return collision_deviation_; }

 private:
  Part part_;
  Polygon collision_outline_;
  double collision_deviation_ = 0;
  Gripper gripper_;
  SimulationOptions options_;
};

class SimulationEngine;

// Per-thread mutable simulation state. Not thread-safe; cheap to keep and reuse across samples.
class Simulator {
 public:
  explicit Simulator(const Scene& scene);  // `scene` must outlive the simulator
  ~Simulator();
  Simulator(const Simulator&) = delete;
  Simulator& operator=(const Simulator&) = delete;

  // One push-grasp at the grasp's nominal pose plus `error`. Fills `detail` if given. `variation`, if
  // given, replaces the jaws' friction and the part's body for this run (variation.h). Deterministic:
  // the result depends only on the scene, the grasp, the error and the variation, never on earlier runs.
  // `record_steps` (with `detail`) also records the state after every step in detail->step_records,
  // for animations; off, the stepping loop does no extra work.
  Outcome Run(const Grasp& grasp, const PoseError& error, SimulationResult* detail = nullptr,
              const PartVariation* variation = nullptr, bool record_steps = false);
  // Whether the last Run's sample was handed to Box2D from the start (engine events only).
  bool FellBack() const;

 private:
  const Scene& scene_;
  std::unique_ptr<SimulationEngine> engine_;
};

}  // namespace pushgrasp
