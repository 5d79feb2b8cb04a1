// The close in closed form (issue 29, stage 3): where the push brings the part onto jaw 2 and the
// contacts that bear there are already in force closure, the squeeze moves nothing and the grasp is
// held where it first touches (docs/physics.md, "Held at first touch"); where they are not, the
// squeeze is followed until its contacts jam ("Squeezed until the contacts jam"). Gripper frame,
// user units, as event_push.h.
#pragma once

#include <optional>
#include <vector>

#include "event_push.h"
#include "pushgrasp/evaluator/force_closure.h"

namespace pushgrasp {

// The part during a squeeze, at jaw 2's travel from its first touch.
struct SqueezeState {
  Vec2 center{0, 0};
  double theta = 0;
  double travel = 0;
};

struct HeldGrasp {
  PushState at;                       // where jaw 2 first touches: the part, jaw 1's face, the travel
  double jaw2_face = 0;               // jaw 2's face where the part is held
  Vec2 center{0, 0};                  // the part where held: at's, unless squeezed
  double theta = 0;
  std::vector<SqueezeState> squeeze;  // the squeeze's steps, the last where held (none: held at first touch)
  std::vector<Contact> contacts;      // every touching point (within `touch_tolerance` of touching)
  // False: the squeeze met what it does not follow after `squeeze`'s steps; jaw2_face, center and
  // theta are its last step's, from which Box2D closes on (no contacts).
  bool held = true;
};

// After a push that ended within reach of jaw 2 (PushEnd::at_jaw2): the push carried on (farther,
// followed on) to jaw 2's first touch; after one handed over at an event it does not go past
// (PushEnd::reason: two contacts on jaw 1 of which one slides, ...): followed on from there to jaw
// 2's first touch; after one that ended resting flush on jaw 1
// (PushEnd::stable_flush): the part carried along unturned through Box2D's settle window
// (`settle_carry` of travel; 0: not, Box2D pushes on) and jaw 2 closed onto it. The grasp there, if
// its bearing contacts hold the part in force closure at μ and the squeeze cannot move it; where the
// squeeze moves it, the grasp where its contacts jam, if they are in force closure there; where the
// squeeze meets what it does not follow after a step or more, its last step (`held` false: Box2D
// closes on from there). Else nothing (Box2D closes it from the push's end, as where a contact is
// beside a jaw's end at first touch or the part passes behind a jaw). A point within
// `touch_tolerance` of touching is a contact, as Box2D counts one beside a contact that bears.
std::optional<HeldGrasp> HeldAtFirstTouch(const PushProblem& problem, const PushEnd& push, double touch_tolerance,
                                          double settle_carry);

}  // namespace pushgrasp
