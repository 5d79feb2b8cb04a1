// The accuracy grids of `sweep` and `tradeoff`: "LIST" or "a:b:n" flag values, the paper's default
// grid, target qualities, and the number formatting both print with.
#pragma once

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <string>
#include <system_error>
#include <vector>

#include "pushgrasp/evaluator/error.h"
#include "pushgrasp/evaluator/quality.h"

namespace pushgrasp {

// The paper's grid: 10 × 10, position 0.055·d to 1.11·d, orientation 5° to 60°, 100 samples a cell.
inline constexpr double kPaperPositionLow = 0.055, kPaperPositionHigh = 1.11;  // part diameters
inline constexpr double kPaperOrientationLow = 5, kPaperOrientationHigh = 60;  // degrees
inline constexpr int kPaperSteps = 10;

inline std::vector<double> Linspace(double a, double b, std::int64_t n) {
  if (n == 1) return {a};
  std::vector<double> values;
  for (std::int64_t k = 0; k < n; ++k)  // the last one exactly b
    values.push_back(k == n - 1 ? b : a + (b - a) * static_cast<double>(k) / static_cast<double>(n - 1));
  return values;
}

inline std::string Trim(const std::string& text) {
  const auto begin = text.find_first_not_of(" \t");
  if (begin == std::string::npos) return "";
  return text.substr(begin, text.find_last_not_of(" \t") - begin + 1);
}

inline std::vector<std::string> Split(const std::string& text, char separator) {
  std::vector<std::string> pieces;
  std::size_t begin = 0;
  for (std::size_t end; (end = text.find(separator, begin)) != std::string::npos; begin = end + 1)
    pieces.push_back(Trim(text.substr(begin, end - begin)));
  pieces.push_back(Trim(text.substr(begin)));
  return pieces;
}

// Values per grid axis: a million cells at most, allocated before any work.
inline constexpr std::int64_t kMaxGridValues = 1000;

// "LIST" (comma-separated numbers >= 0) or "a:b:n" (n from 1 to kMaxGridValues values from a to b inclusive).
inline std::vector<double> ParseGrid(const std::string& flag, const std::string& text) {
  const auto fail = [&](const std::string& why) -> void {
    throw InputError(flag + " '" + text + "': " + why +
                     "; expected a comma-separated list of numbers >= 0 (e.g. 5,10,20) or a:b:n, n >= 1 "
                     "values from a to b inclusive (e.g. 5:60:10)");
  };
  const auto number = [&](const std::string& piece) {
    double value = 0;
    const std::string digits = !piece.empty() && piece[0] == '+' ? piece.substr(1) : piece;
    const char* end = digits.data() + digits.size();
    const auto [stop, error] = std::from_chars(digits.data(), end, value);
    if (digits.empty() || error != std::errc() || stop != end || !std::isfinite(value))
      fail(piece.empty() ? "a value is missing" : "'" + piece + "' is not a finite number");
    if (value < 0) fail("'" + piece + "' is negative");
    return value;
  };
  if (Trim(text).empty()) fail("the grid is empty");
  if (text.find(':') != std::string::npos) {
    const std::vector<std::string> parts = Split(text, ':');
    if (parts.size() != 3) fail("a:b:n takes exactly three parts");
    std::int64_t n = 0;
    const char* end = parts[2].data() + parts[2].size();
    const auto [stop, error] = std::from_chars(parts[2].data(), end, n);
    if (parts[2].empty() || error != std::errc() || stop != end || n < 1 || n > kMaxGridValues)
      fail("n must be an integer from 1 to " + std::to_string(kMaxGridValues) + ", got '" + parts[2] + "'");
    return Linspace(number(parts[0]), number(parts[1]), n);
  }
  std::vector<double> values;
  for (const std::string& piece : Split(text, ',')) values.push_back(number(piece));
  if (values.size() > static_cast<std::size_t>(kMaxGridValues)) fail("more than " + std::to_string(kMaxGridValues) + " values");
  return values;
}

// Shortest text that reads back as the same double.
inline std::string Number(double value) {
  char buffer[32];
  const auto [end, error] = std::to_chars(buffer, buffer + sizeof buffer, value);
  return error == std::errc() ? std::string(buffer, end) : "nan";
}

inline std::string Printf(const char* format, auto... args) {
  char buffer[512];
  std::snprintf(buffer, sizeof buffer, format, args...);
  return buffer;
}

// "0.99" or "0.95,0.99": each strictly inside (0, 1).
inline std::vector<double> ParseTargets(const std::string& text) {
  std::vector<double> targets;
  for (const std::string& piece : Split(text, ',')) {
    double value = std::numeric_limits<double>::quiet_NaN();
    const char* end = piece.data() + piece.size();
    const auto [stop, error] = std::from_chars(piece.data(), end, value);
    if (piece.empty() || error != std::errc() || stop != end || !(value > 0 && value < 1))
      throw InputError("--target '" + text + "': '" + piece +
                       "' is not a quality strictly between 0 and 1; expected e.g. 0.99 or 0.95,0.99");
    targets.push_back(value);
  }
  return targets;
}

// Decimals that tell a cell from the target: one more than the target has (0.99 → 3).
inline int DigitsFor(const std::vector<double>& targets) {
  int digits = 2;
  for (double t : targets) {
    int d = 1;
    while (d < 6 && std::abs(t * std::pow(10, d) - std::round(t * std::pow(10, d))) > 1e-9) ++d;
    digits = std::max(digits, d + 1);
  }
  return digits;
}

// The smallest samples per cell at which all successes give a Wilson 95% lower bound >= target:
// that bound is n / (n + z²), so n >= target·z² / (1 − target).
inline std::int64_t SamplesToResolve(double target) {
  return static_cast<std::int64_t>(std::ceil(target * kZ95 * kZ95 / (1 - target) - 1e-9));
}

}  // namespace pushgrasp
