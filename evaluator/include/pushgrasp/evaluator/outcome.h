// The ways one push-grasp can end.
#pragma once

#include <array>
#include <optional>
#include <string_view>

namespace pushgrasp {

enum class Outcome {
  kForceClosure,     // success: held in force closure
  kJawLandsOnPart,   // a jaw overlaps the part at the pre-grasp pose
  kMissed,           // the part is not between the jaws
  kPushedOut,        // the part left the jaws' lateral extent
  kNoForceClosure,   // held between the jaws, but Nguyen's test fails
  kNotSettled,       // the step budget ran out
};

inline constexpr std::array<Outcome, 6> kAllOutcomes = {
    Outcome::kForceClosure, Outcome::kJawLandsOnPart, Outcome::kMissed,
    Outcome::kPushedOut,    Outcome::kNoForceClosure, Outcome::kNotSettled};

std::string_view ToString(Outcome outcome);
std::optional<Outcome> OutcomeFromString(std::string_view name);

}  // namespace pushgrasp
