// Turns a part and a gripper into a list of pre-grasp poses worth trying: the rules that propose
// grasps, the filters that drop some (each counted with its reason), and the stable ids.
//
// Generation. Closing-axis angles θ come from three rules:
//   hull_edge     the pushing jaw (jaw 1, pushing along +axis) is flush with a hull edge: the edge's
//                 outward normal points along −axis, θ = normal + 180°;
//   diameter_min  local minima of the width along the closing axis, W(θ) = W(θ + 180°), so both θ and
//                 θ + 180° (on a polygon they lie at hull-edge normals; those where jaw 1 is flush are
//                 already hull_edge, the rest have jaw 2 flush);
//   grid          θ = 0, step, 2·step, ... below 360°.
// Angles of the first two rules are rounded to 1e-9° (an edge along an axis gives exactly 90°).
// Per angle, with u the closing axis and v its left normal (the gripper frame's +y): `offsets`
// lateral positions s of the gripper origin from the part's extreme along −v to its extreme along +v
// (both included, so grasps that catch only a corner are there), measured from the centroid (one
// offset: s = 0, through the centroid). Along u the origin sits at the middle of the part's extent, so
// the clearance splits evenly between the jaws and neither lands on the part:
//   center = centroid + s·v + (mid-extent along u − centroid·u)·u,
//   opening = min(max_opening, W(θ) + clearance).
// Angle θ and θ + 180° are different push-grasps (jaw 1 pushes).
//
// Filters, applied to each proposed grasp in this order, the first that applies counted:
//   too_wide           W(θ) > max_opening: the part does not fit between the jaws;
//   jaw_lands_on_part  PreGraspOutcome: a jaw would come down on the part;
//   missed             PreGraspOutcome: no part of the part between the jaw faces;
//   duplicate          the same grasp as one already kept, within the tolerances, directly or mapped
//                      by a symmetry of the part (symmetry.h explains which symmetries count).
// The filters use the same PreGraspOutcome as the simulator, so a kept candidate never ends as
// jaw_lands_on_part or missed at the nominal pose.
//
// Order and ids. Grasps are screened rule by rule (hull_edge, diameter_min, grid), each rule by
// increasing angle and each angle by increasing s; so when several rules give one angle, the first
// rule names it, and of grasps related by symmetry the first is kept. The kept candidates are then
// sorted by angle, then by s, and numbered c000, c001, ... (more digits past 1000): the same part,
// gripper and options give the same ids on every run.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "pushgrasp/candidates/candidate.h"
#include "pushgrasp/evaluator/error.h"
#include "pushgrasp/evaluator/fields.h"
#include "pushgrasp/evaluator/part.h"
#include "pushgrasp/evaluator/scenario.h"

namespace pushgrasp {

struct CandidateOptions {
  double angle_step_deg = 15;  // step of the uniform grid of closing-axis angles [deg], in [0.01, 360]
  int offsets = 7;             // lateral jaw positions per angle, across the part's extent, >= 1
  // Added to the part's width for the opening [length, the config's unit]. Unset: clearance_diameters
  // times the part's diameter.
  std::optional<double> clearance;
  double clearance_diameters = 0.2;  // the default clearance [part diameters]; leaves room for ~10° of
                                     // rotation error of an elongated part before a jaw lands on it
  double lateral_margin = 0;   // widens the span of offsets past the extent on each side [length]
  bool dedup_symmetry = true;  // grasps related by a symmetry of the part are duplicates
  double angle_tolerance_deg = 0.01;  // duplicates: closing axes within this [deg] ...
  double position_tolerance = 1e-3;   // ... and centers and openings within this [part diameters]
  double symmetry_tolerance = 1e-3;   // a symmetry maps each vertex within this of one [part diameters]

  // The first invalid field and its valid range; empty if valid.
  FieldError Validate() const;
  // The clearance for `part` [length].
  double ClearanceFor(const Part& part) const;
};

// The `candidates:` section's keys (fields.h); the other fields are the library's only.
template <typename O, typename Visit>
  requires ConfigOf<O, CandidateOptions>
void VisitConfigKeys(O& o, Visit&& visit) {
  visit(FieldSpec{.key = "angle_step_deg", .unit = "deg", .min = 0.01, .max = 360, .doc = "step of the grid of closing-axis angles over [0, 360); --angle-step-deg overrides it"},
        o.angle_step_deg);
  visit(FieldSpec{.key = "offsets", .kind = FieldKind::kInteger, .min = 1, .max = 10000,
                  .doc = "lateral jaw positions per angle across the part's extent; angles x offsets <= 1000000"},
        o.offsets);
  visit(FieldSpec{.key = "clearance", .unit = "length", .min = 0,
                  .doc = "added to the part's width for the opening (capped at max_opening); unset (null): 0.2 part diameters"},
        o.clearance);
  visit(FieldSpec{.key = "lateral_margin", .unit = "length", .min = 0, .doc = "widens the span of offsets past the extent on each side"},
        o.lateral_margin);
}

enum class FilterReason { kTooWide, kJawLandsOnPart, kMissed, kDuplicate };
inline constexpr std::array<FilterReason, 4> kAllFilterReasons = {
    FilterReason::kTooWide, FilterReason::kJawLandsOnPart, FilterReason::kMissed, FilterReason::kDuplicate};
std::string_view ToString(FilterReason reason);  // "too_wide", "jaw_lands_on_part", "missed", "duplicate"

struct CandidateSet {
  std::vector<Candidate> candidates;  // the kept ones, in id order
  int generated = 0;                  // grasps proposed by all rules; generated = kept + filtered
  std::array<int, kAllFilterReasons.size()> filtered{};  // by FilterReason
  int symmetries = 1;                 // size of the part's symmetry group used (1: none but identity)
  double clearance = 0;               // the clearance used [length]

  int kept() const { return static_cast<int>(candidates.size()); }
  int count(FilterReason reason) const { return filtered[static_cast<int>(reason)]; }
};

// Candidates for `part` held by `gripper`. Throws InputError if `options` are invalid.
CandidateSet GenerateCandidates(const Part& part, const Gripper& gripper, const CandidateOptions& options = {});

// Why `grasp` would be dropped at the nominal pose (kTooWide or PreGraspOutcome's verdict), or nothing
// if the push can start. Also for candidates supplied by hand.
std::optional<FilterReason> ScreenGrasp(const Part& part, const Gripper& gripper, const Grasp& grasp);

// Where a grasp sits in the generator's terms: the closing-axis angle, the lateral offset s of the
// center from the centroid along v, and the clearance added to the width for the opening. The
// refinement (planner/refine.h) moves grasps in these coordinates.
struct GraspPlacement {
  double angle_deg = 0;
  double lateral = 0;    // s [length]
  double clearance = 0;  // opening − W(θ) [length]
};

// The grasp the generator makes for `placement` (center at the middle of the extent along u, opening
// min(max_opening, W(θ) + clearance)), with no id and source kUser.
Candidate PlaceGrasp(const Part& part, const Gripper& gripper, const GraspPlacement& placement);
// The placement of `candidate` (its opening may be below the width: the clearance is then negative).
GraspPlacement PlacementOf(const Part& part, const Candidate& candidate);

}  // namespace pushgrasp
