// One candidate pre-grasp pose: a grasp with a stable id and the rule that proposed it.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "pushgrasp/evaluator/geometry.h"
#include "pushgrasp/evaluator/scenario.h"

namespace pushgrasp {

// Which generation rule proposed a candidate (see generator.h). kUser marks hand-written rows.
enum class CandidateSource {
  kHullEdge,     // "hull_edge": the pushing jaw is flush with a hull edge
  kDiameterMin,  // "diameter_min": a local minimum of the width along the closing axis
  kGrid,         // "grid": the uniform grid of closing-axis angles
  kUser,         // "user": supplied by hand in a candidate file
};
std::string_view ToString(CandidateSource source);
std::optional<CandidateSource> CandidateSourceFromString(std::string_view name);

// The angle is kept in degrees, as files and users see it, so that a written and re-read list is
// bit-identical; ToGrasp() converts it to the libraries' radians.
struct Candidate {
  std::string id;          // stable name, e.g. "c007"
  Vec2 center{0, 0};       // gripper origin in the part frame [length]
  double angle_deg = 0;    // closing-axis direction in the part frame [deg], in [0, 360) if generated
  double opening = 0;      // distance between the jaw faces before closing [length]
  CandidateSource source = CandidateSource::kUser;

  Grasp ToGrasp() const;
  bool operator==(const Candidate&) const = default;
};

}  // namespace pushgrasp
