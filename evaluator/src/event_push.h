// The push in closed form (issue 29, stage 1): while only jaw 1 touches the part, the quasi-static
// push is a sequence of vertex pivots, each sticking or sliding, between events found by bracketed
// root-finding (docs/physics.md, "The event engine's push"). Gripper frame, user units; the part's
// pose is its centre of mass (the limit surface's centre in this model) and its angle.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "pushgrasp/evaluator/geometry.h"

namespace pushgrasp {

struct PushPart;

struct PushProblem {
  Polygon hull;             // the contact hull: cores of the part's convex pieces about the centre of
                            // mass, part frame (counter-clockwise)
  std::vector<Polygon> pieces;  // the cores themselves (convex, counter-clockwise): what jaw 1's tips
                                // meet on a non-convex part; empty: the hull's
  std::vector<double> piece_excess;  // per piece: how far its surface lies outside the real one (a
                                    // sliver too thin to shrink by the skin keeps its outline), else 0
  double skin = 0;          // every core point is a disc of this radius (Box2D's polygon skin)
  double mean_radius = 0;   // ρ̄ about the centre of mass: rotational inertia m·ρ̄²
  double mu = 0;            // jaw friction
  Vec2 center{0, 0};        // the centre of mass at the start
  double theta = 0;         // the part's angle at the start
  double jaw1_face = 0;     // jaw 1's face at the start (at or short of the part)
  double jaw2_face = 0;     // jaw 2's face (it stands still during the push)
  double half_length = 0;   // the jaws' half length
  double tip_radius = 0;    // the jaws' rounded tips
  double jaw_thickness = std::numeric_limits<double>::infinity();  // jaw 1's depth behind its face (∞:
                                                                   // every core behind it is beside its end)
  double max_travel = 0;    // the step budget's travel; a longer push is handed to Box2D
  double jaw2_reach = 0;    // hand over once the part comes this close to jaw 2 (Box2D pushes the rest)
  double diameter = 1;      // the part's: the scale of every tolerance
  double trace_step = 0;    // > 0: PushEnd::trace holds the push at every multiple of this travel
  // PreparePush(*this) kept by a caller that pushes the same part many times; null: derived per push.
  const PushPart* prepared = nullptr;
};

// What the push derives from the part alone (its hull, pieces and diameter).
struct PushPart {
  std::vector<std::vector<int>> on_hull;  // each core vertex's index on the hull, or -1
  std::vector<Vec2> bound_center;         // a circle about each core (margin: rounding)
  std::vector<double> bound_radius;
  double hull_radius = 0;                 // a circle about the centre of mass holding the hull
  double part_radius = 0;                 // and one holding every core's circle
  bool strictly_convex = false;           // the hull turns left at every vertex, once round
};
PushPart PreparePush(const PushProblem& problem);

// The push at one travel from first contact: the centre of mass, the angle, jaw 1's face.
struct PushState {
  Vec2 center{0, 0};
  double theta = 0;
  double jaw1_face = 0;
  double travel = 0;
};

struct PushEnd {
  // kHandOver: Box2D pushes on from this exact state, to its own end test: the part rests on an
  // edge with its centre's foot inside (Box2D's settle window), jaw 2 is within Box2D's look-ahead
  // (its approach to contact), or the push met an event the solver does not go past (`reason`).
  // kFallback: Box2D runs the sample from the start.
  enum class Kind { kHandOver, kFallback };
  Kind kind = Kind::kFallback;
  std::string reason;       // kFallback: what the solver does not handle exactly; kHandOver: the event
                            // it does not go past, where Box2D pushes on (empty: the push's end)
  Vec2 center{0, 0};        // the centre of mass at the end
  double theta = 0;
  double jaw1_face = 0;
  double travel = 0;        // jaw 1's travel from first contact
  // kHandOver on Mason's stable push (an edge flush on jaw 1's face, the centre of mass's foot
  // strictly inside it): from here jaw 1 carries the part along unturned (Box2D's settle window).
  bool stable_flush = false;
  bool at_jaw2 = false;     // kHandOver within jaw 2's reach (PushProblem::jaw2_reach), the part
  Vec2 velocity{0, 0};      // then moving at this twist per unit of jaw travel (its centre of
  double omega = 0;         // mass's velocity, its angular velocity)
  int segments = 0;         // closed-form segments solved
  // With PushProblem::trace_step: the push at each of its multiples short of `travel` (for step
  // records; tracing changes nothing else).
  std::vector<PushState> trace;
};

PushEnd AnalyticPush(const PushProblem& problem);

// The closed forms, for the tests. A pivot on the core point w = a·(cos φ, sin φ) from the centre of
// mass, touching jaw 1's face (normal +x, moving at +x) through a skin κ: the contact's offset from
// the centre is r = w − (κ, 0).
struct Pivot {
  double a = 0, kappa = 0, rho = 0, mu = 0;
  // Friction the sticking contact needs: |r_x·r_y| / (ρ̄² + r_x²) (it sticks while that is ≤ μ).
  double FrictionNeeded(double phi) const;
  // dφ/ds: sticking −r_y/(ρ̄² + |r|²); sliding (sigma = ±1, friction σμ·f_n along +y)
  // T/(ρ̄² − a·sin φ·T), T = σμ·r_x − r_y.
  double Rate(double phi, bool sticking, double sigma) const;
  // Jaw travel from φ0 to φ, in closed form (the integral of 1/Rate).
  double Travel(double phi0, double phi, bool sticking, double sigma) const;
};

}  // namespace pushgrasp
