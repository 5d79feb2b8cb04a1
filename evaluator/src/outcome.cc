// Names of outcomes, as they appear in JSON, CSV and on the command line.
#include "pushgrasp/evaluator/outcome.h"

namespace pushgrasp {

std::string_view ToString(Outcome outcome) {
  switch (outcome) {
    case Outcome::kForceClosure: return "force_closure";
    case Outcome::kJawLandsOnPart: return "jaw_lands_on_part";
    case Outcome::kMissed: return "missed";
    case Outcome::kPushedOut: return "pushed_out";
    case Outcome::kNoForceClosure: return "no_force_closure";
    case Outcome::kNotSettled: return "not_settled";
  }
  return "unknown";
}

std::optional<Outcome> OutcomeFromString(std::string_view name) {
  for (Outcome o : kAllOutcomes)
    if (ToString(o) == name) return o;
  return std::nullopt;
}

std::string_view ToString(Success success) { return success == Success::kLift ? "lift" : "force_closure"; }

std::optional<Success> SuccessFromString(std::string_view name) {
  for (Success s : {Success::kForceClosure, Success::kLift})
    if (ToString(s) == name) return s;
  return std::nullopt;
}

}  // namespace pushgrasp
