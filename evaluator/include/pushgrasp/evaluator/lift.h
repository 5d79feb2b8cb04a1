// The lift: whether a push-grasp that ends in force closure in the plane still holds the part when the
// gripper lifts it (gravity normal to the plane), and the tip pinches a user should see without mass
// properties. The model and its sources: docs/physics.md, "The lift".
//
// Each jaw's contacts make one patch on its face: as wide along the jaw as the span of its contact
// points (an edge lying flush: its length on the face; one vertex or a rounded tip: a line, width 0,
// the elastic width neglected) and as high as the part's thickness, under uniform pressure with the
// grip force as its normal force N. Lifting hangs the weight W = m·g at the centre of mass:
//  - along the faces, each jaw carries the share of W that balances the moments about the other jaw
//    (statics along the grip line, exact for two patches), against its friction μ·N;
//  - about the grip line (through the two patch centres), W times the centre of mass's distance d from
//    it must be carried by the patches' torsional friction. A uniform-pressure patch spins under at
//    most μ·N·ρ̄, ρ̄ its mean distance from its centre; carrying a shear f as well it holds at most
//    μ·N·ρ̄·√(1 − (f/μN)²): the ellipsoidal limit surface of a uniform patch (Goyal, Ruina and
//    Papadopoulos 1991; Howe and Cutkosky 1996, "Practical force-motion models for sliding
//    manipulation").
// Held if both jaws' shares fit their friction and W·d fits the two patches' torsion. Units: lengths in
// the scenario's unit, forces in newtons; the comparisons do not depend on the unit.
#pragma once

#include <optional>
#include <vector>

#include "pushgrasp/evaluator/error.h"
#include "pushgrasp/evaluator/force_closure.h"
#include "pushgrasp/evaluator/outcome.h"
#include "pushgrasp/evaluator/part.h"
#include "pushgrasp/evaluator/scenario.h"
#include "pushgrasp/evaluator/simulator.h"
#include "pushgrasp/evaluator/variation.h"

namespace pushgrasp {

inline constexpr double kGravity = 9.80665;  // standard gravity [m/s²]: weight [N] = mass [kg] × this

// The part's mass [kg]: mass_properties.mass, else density × area × thickness (in m³); 0 if not given.
double PartMass(const Part& part);

// The lift is checked: the part has mass properties (and so the gripper a grip force).
inline bool LiftKnown(const Part& part) { return part.mass_properties.Given(); }
// What rank, plan and tradeoff maximise for this scene: its options' success, else the lift when the
// part has mass properties, else force closure.
Success SuccessIn(const Scene& scene);

// Mean distance from the centre of a uniform a × b rectangle (either side may be 0: a segment's is a/4).
double PatchMeanRadius(double a, double b);

struct LiftCheck {
  bool held = false;
  double com_distance = 0;      // centre of mass from the grip line [unit]
  double moment = 0;            // W·com_distance [N·unit]
  double torsion_capacity = 0;  // what the two patches carry about the line, given their shear [N·unit]
  double weight = 0;            // W [N]
  double shear[2] = {0, 0};     // each jaw's share of W along its face [N]
  double friction = 0;          // μ·N, what each jaw's face can carry [N]
};
// The lift check of final contacts (gripper frame, both jaws touching) with the centre of mass at
// `center_of_mass` (gripper frame), friction μ, mass [kg], thickness [unit] and grip force [N].
LiftCheck CheckLift(const std::vector<Contact>& contacts, const Vec2& center_of_mass, double mu, double mass,
                    double thickness, double grip_force);

// A tip pinch: some jaw touches the part with its rounded tip only, and the centre of mass lies outside
// the strip the jaws span across the closing axis (|y| > jaw_length/2 in the gripper frame). In the
// plane it can be force closure; lifted, the part swings out about the tips.
bool TipPinch(const std::vector<Contact>& contacts, const Vec2& center_of_mass, double jaw_length);

// One sample's verdicts beyond its outcome.
struct SampleLift {
  bool force_closure = false;    // the outcome was force closure
  bool tip_pinch = false;        // a force-closure sample that is a TipPinch
  std::optional<bool> held;      // a force-closure sample with the lift known: whether it holds
  bool Counts(Success success) const;  // a success under `success`: force closure, or held as well
};
// The verdicts of a simulated sample (`result` from Simulator::Run with detail) on its own body and
// friction (`variation`, as the Monte Carlo drew it; the mass stays the nominal part's).
SampleLift CheckSample(const Scene& scene, const SimulationResult& result, const PartVariation& variation);

}  // namespace pushgrasp
