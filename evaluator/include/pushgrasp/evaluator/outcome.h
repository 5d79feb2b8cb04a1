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

// What a sample must achieve to count as a success where one criterion is maximised (`rank`, `plan`,
// `tradeoff`; evaluation.success). Every quality result reports both when the lift is known (lift.h).
enum class Success {
  kForceClosure,  // the paper's: held in force closure in the plane
  kLift,          // also held when lifted (needs the part's mass properties and the grip force)
};
std::string_view ToString(Success success);  // "force_closure", "lift"
std::optional<Success> SuccessFromString(std::string_view name);

}  // namespace pushgrasp
