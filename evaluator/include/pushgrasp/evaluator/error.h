// The one exception type for bad input and configuration; simulation outcomes are values, not errors.
#pragma once

#include <stdexcept>
#include <string>

namespace pushgrasp {

// Thrown for input the user can fix. `what()` is the full message, ready to print; it names the file,
// line and field when they are known, and what would be valid.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace pushgrasp
