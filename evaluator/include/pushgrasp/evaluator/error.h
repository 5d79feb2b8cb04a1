// The one exception type for bad input and configuration; simulation outcomes are values, not errors.
#pragma once

#include <stdexcept>
#include <string>
#include <utility>

namespace pushgrasp {

// Thrown for input the user can fix. `what()` is the full message, ready to print; it names the file,
// line and field when they are known, and what would be valid. field() is the one field to blame, as
// the config file spells its key ("gripper.friction", "simulation.step_scale", "grasp.opening"), so
// that a caller can point at it without reading the message.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
  InputError(std::string field, const std::string& message) : std::runtime_error(message), field_(std::move(field)) {}
  const std::string& field() const { return field_; }  // empty if no single field is to blame

 private:
  std::string field_;
};

}  // namespace pushgrasp
