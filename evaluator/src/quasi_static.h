// The quasi-static twist of a part pressed by one to four jaw contacts (issue 29, stage 3's core):
// the motion Box2D's steps converge to, solved exactly. Each step starts at rest, so the part's twist
// per unit of jaw travel is ξ = M⁻¹·Σ wrenches, M = diag(1, 1, ρ̄²) (the limit surface), with Coulomb
// friction and non-penetration at every contact: a linear complementarity problem over at most four
// contacts, solved by trying every combination of contact modes (docs/physics.md, "Two contacts").
#pragma once

#include <array>

#include "pushgrasp/evaluator/geometry.h"

namespace pushgrasp {

struct JawContact {
  Vec2 r{0, 0};             // the contact point's offset from the centre of mass
  Vec2 normal{1, 0};        // unit, jaw → part
  Vec2 jaw_velocity{0, 0};  // the jaw's velocity at the point, per unit of commanded travel
};

// kSlidePositive: friction on the part along +t, t = the normal turned +90° (the part slips along −t).
enum class ContactMode { kOff, kStick, kSlidePositive, kSlideNegative };

inline constexpr int kMaxQuasiStaticContacts = 4;

struct QuasiStaticTwist {
  // kMoves: one motion, found; kJammed: no mode combination is consistent (the jaws cannot move on
  // without a force beyond every cone: a wedge); kAmbiguous: two combinations give different motions.
  enum class Status { kMoves, kJammed, kAmbiguous };
  Status status = Status::kJammed;
  Vec2 v{0, 0};  // the centre of mass's velocity per unit of travel
  double omega = 0;
  std::array<ContactMode, kMaxQuasiStaticContacts> mode{};  // kOff beyond the contacts given
  std::array<double, kMaxQuasiStaticContacts> normal_force{};   // the contacts' impulses (mass-normalised), ≥ 0
  std::array<double, kMaxQuasiStaticContacts> tangent_force{};  // along +t
};

// The twist at `count` (1 to kMaxQuasiStaticContacts) contacts, rotational radius ρ̄, friction μ ≥ 0.
QuasiStaticTwist SolveQuasiStatic(const JawContact* contacts, int count, double rho, double mu);

// The twist at one combination of modes, if it is consistent (its forces and velocities satisfy every
// mode's inequalities): where the modes are known, as along a squeeze between their changes.
bool SolveQuasiStaticModes(const JawContact* contacts, int count, double rho, double mu, const ContactMode* modes,
                           QuasiStaticTwist* out);

// Whether forces inside two contacts' friction cones sum to the wrench `target` = (f_x, f_y, τ), τ
// about the centre of mass: a small linear program over the cones' four edges, feasible iff one of
// its basic solutions is. (Both contacts sticking on jaw 1 while it carries the part along: target
// (1, 0, 0), the limit surface's wrench of a unit translation.)
bool ConesSupply(const JawContact* contacts, double mu, const Eigen::Vector3d& target);

}  // namespace pushgrasp
