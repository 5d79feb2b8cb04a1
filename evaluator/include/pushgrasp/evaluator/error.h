// The one exception type for bad input and configuration; simulation outcomes are values, not errors.
#pragma once

#include <stdexcept>
#include <string>
#include <utility>

namespace pushgrasp {

// What an options struct's Validate() refuses: its first invalid field and what that field must be,
// apart from each other, so that a caller points at the field (a YAML key, a flag) without reading
// the message; empty if everything is valid. InputError, below, carries the field as field(),
// spelled as the config file spells its key ("gripper.friction", "simulation.step_scale",
// "grasp.opening"), for the same reason; its what() is the full message, ready to print, naming the
// file, line and field when they are known, and what would be valid.
struct FieldError {
  FieldError() = default;  // valid
  FieldError(std::string field, std::string problem, std::string section = {})
      : field(std::move(field)), problem(std::move(problem)), section(std::move(section)) {}

  std::string field;    // the struct's field as its config key spells it ("budget"); empty if valid
  std::string problem;  // what it must be, usually with the value given: "must be >= 1, got 0"
  // The config section of a struct nested in the one validated (PlanOptions' "planner"), or the one a
  // library call names when it throws; empty for the validated struct's own fields.
  std::string section;

  explicit operator bool() const { return !field.empty(); }  // true if something is invalid
  // The config key: "planner.budget", or the bare field without a section.
  std::string key() const { return section.empty() ? field : section + "." + field; }
  // "planner.budget must be >= 1, got 0"; "" if valid.
  std::string message() const { return field.empty() ? std::string() : key() + " " + problem; }
  operator std::string() const { return message(); }  // for callers that only print it
  // This error with `name` as its section unless it has one already.
  FieldError In(const std::string& name) const {
    FieldError e = *this;
    if (e.section.empty()) e.section = name;
    return e;
  }
};
// Thrown for input the user can fix.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
  InputError(std::string field, const std::string& message) : std::runtime_error(message), field_(std::move(field)) {}
  explicit InputError(const FieldError& error) : InputError(error.key(), error.message()) {}
  const std::string& field() const { return field_; }  // empty if no single field is to blame

 private:
  std::string field_;
};

}  // namespace pushgrasp
