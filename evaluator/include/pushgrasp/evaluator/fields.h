// One declaration per scenario key: what a key is (its name, kind, unit, valid range, one line of
// doc), given by the struct that holds the field, as Drake's field visitors do. Each options struct's
// header has `VisitConfigKeys(options, visit)`, which calls visit(spec, field) for every key of its
// section in one fixed order; the YAML reader and `--set`, the range checks of Validate(), the
// effective scenario's JSON, ScenarioKeys() and configs/README.md's tables all come from it.
#pragma once

#include <algorithm>
#include <cmath>
#include <concepts>
#include <cstdint>
#include <limits>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "pushgrasp/evaluator/error.h"

namespace pushgrasp {

// [low, high]: a range of values (uniform friction, the refiner's absolute bounds).
struct Range {
  double low = 0, high = 0;
  double width() const { return high - low; }
  bool Contains(double x) const { return low <= x && x <= high; }
};

enum class FieldKind {
  kNumber,    // a finite number (double)
  kInteger,   // an integer (int, int64, uint64)
  kBool,      // true or false
  kChoice,    // one of `choices` (an enum, a name, or a bool whose true is choices[0])
  kText,      // UTF-8 text
  kRange,     // [low, high] with low <= high
  kPoint,     // [x, y]
  kPolygon,   // a list of [x, y]
  kPolygons,  // a list of such lists
};

// How a key takes part in a record (the effective scenario's JSON).
enum class FieldRecord {
  kRead,       // read and recorded: the record gives it back
  kDerived,    // recorded only, computed from other keys (part.centroid): a record's copy is ignored
  kInputOnly,  // read only: its effect is recorded by other keys (part.file: by part.vertices)
};

// `O` is `Struct` or a const one: VisitConfigKeys serves readers (which set fields) and writers.
template <typename O, typename Struct>
concept ConfigOf = std::same_as<std::remove_const_t<O>, Struct>;

inline constexpr double kUnbounded = std::numeric_limits<double>::infinity();

struct FieldSpec {
  std::string_view key = {};  // within its section, e.g. "friction" or "friction.range"
  FieldKind kind = FieldKind::kNumber;
  std::string_view unit = {};  // "length" (the scenario's unit), "deg", "s", "diameters", "samples", ""
  // Valid values of a number or integer (of a range's low end), each end open or closed; an integer's
  // unbounded max is its type's largest.
  double min = -kUnbounded, max = kUnbounded;
  bool min_open = false, max_open = false;
  std::string_view doc = {};  // one line; the default and range are stated apart (ScenarioKeyTable)
  std::vector<std::string> (*choices)() = nullptr;  // kChoice: the allowed names
  FieldRecord record = FieldRecord::kRead;
};

// The names of an enum's values 0 .. n-1, by its ToString: an enum's allowed names, declared once.
template <typename Enum, int n>
std::vector<std::string> EnumNames() {
  std::vector<std::string> names;
  for (int i = 0; i < n; ++i) names.emplace_back(ToString(static_cast<Enum>(i)));
  return names;
}

// A key that is no one field: how it is read into and written from its struct (e.g. degrees of a
// field kept in radians). `set` is generic so that a const struct's accessor still compiles.
template <typename Value, typename Get, typename Set>
struct Accessor {
  using value_type = Value;
  Get get;
  Set set;
};
template <typename Value, typename Get, typename Set>
Accessor<Value, Get, Set> MakeAccessor(Get get, Set set) {
  return {std::move(get), std::move(set)};
}
template <typename T>
inline constexpr bool kIsAccessor = false;
template <typename Value, typename Get, typename Set>
inline constexpr bool kIsAccessor<Accessor<Value, Get, Set>> = true;

// The value type of a field, or of an accessor.
template <typename T>
struct FieldValue {
  using type = T;
};
template <typename Value, typename Get, typename Set>
struct FieldValue<Accessor<Value, Get, Set>> {
  using type = Value;
};

inline constexpr double kDegreeInRadians = std::numbers::pi / 180;
// The degrees d of `radians` such that d · π/180 gives `radians` back bit for bit (a record read back
// must give the same field); the plain quotient when it does, as it mostly does.
inline double DegreesOf(double radians) {
  double degrees = radians / kDegreeInRadians;
  if (!std::isfinite(degrees) || degrees * kDegreeInRadians == radians) return degrees;
  for (double candidate = degrees, down = degrees, step = 0; step < 4; ++step) {
    candidate = std::nextafter(candidate, kUnbounded);
    down = std::nextafter(down, -kUnbounded);
    if (candidate * kDegreeInRadians == radians) return candidate;
    if (down * kDegreeInRadians == radians) return down;
  }
  return degrees;
}

inline std::string FieldNumberText(double v) {
  std::ostringstream text;
  text << v;
  return text.str();
}

// What a number's or an integer's declaration allows, as messages say it after "must be ":
// "a finite number > 0", "a finite number in (0, 1)", "an integer from 1 to 1000000000000".
template <typename T>
std::string AllowedText(const FieldSpec& spec) {
  if constexpr (std::is_integral_v<T>) {
    const auto bound = [](double b, T fallback) {
      return std::isfinite(b) ? std::to_string(static_cast<T>(b)) : std::to_string(fallback);
    };
    return "an integer from " + bound(spec.min, std::numeric_limits<T>::min()) + " to " +
           bound(spec.max, std::numeric_limits<T>::max());
  } else {
    const bool low = std::isfinite(spec.min), high = std::isfinite(spec.max);
    if (low && high)
      return std::string("a finite number in ") + (spec.min_open ? "(" : "[") + FieldNumberText(spec.min) + ", " +
             FieldNumberText(spec.max) + (spec.max_open ? ")" : "]");
    if (low) return std::string("a finite number ") + (spec.min_open ? "> " : ">= ") + FieldNumberText(spec.min);
    if (high) return std::string("a finite number ") + (spec.max_open ? "< " : "<= ") + FieldNumberText(spec.max);
    return "a finite number";
  }
}

// A choice's allowed names as messages say them after "must be ": "a or b", "a, b or c" (up to four),
// else "one of a, b, c, ...".
inline std::string ChoicesText(const FieldSpec& spec) {
  const std::vector<std::string> names = spec.choices();
  std::string text = names.size() > 4 ? "one of " : "";
  for (std::size_t i = 0; i < names.size(); ++i)
    text += (i == 0 ? "" : names.size() <= 4 && i + 1 == names.size() ? " or " : ", ") + names[i];
  return text;
}

// "must be [low, high] with low <= high" (with a declared min: "with MIN <= low <= high").
inline std::string RangeRuleText(const FieldSpec& spec) {
  return "must be [low, high] with " + (std::isfinite(spec.min) ? FieldNumberText(spec.min) + " <= " : std::string()) +
         "low <= high";
}

// Whether `v` is within the declared range (and finite).
template <typename T>
bool InDeclaredRange(const FieldSpec& spec, T v) {
  if constexpr (std::is_integral_v<T>) {
    const long double x = static_cast<long double>(v);
    return (!std::isfinite(spec.min) || x >= spec.min) && (!std::isfinite(spec.max) || x <= spec.max);
  } else {
    if (!std::isfinite(v)) return false;
    const bool above = spec.min_open ? v > spec.min : v >= spec.min;
    const bool below = spec.max_open ? v < spec.max : v <= spec.max;
    return above && below;
  }
}

// The first field of `options` outside its declared range, as Validate() reports it ("must be
// in (0, 1), got 2"); empty if every field is in range. Cross-field rules stay with each Validate().
template <typename Options>
FieldError CheckDeclaredRanges(const Options& options) {
  FieldError error;
  VisitConfigKeys(options, [&error](const FieldSpec& spec, const auto& field) {
    using T = std::remove_cvref_t<decltype(field)>;
    if (error) return;
    const auto check = [&](auto v) {
      using V = decltype(v);
      if (!InDeclaredRange(spec, v)) {
        std::ostringstream got;
        got << v;
        error = FieldError(std::string(spec.key), "must be " + AllowedText<V>(spec) + ", got " + got.str());
      }
    };
    const auto check_range = [&](const std::optional<Range>& r) {
      if (r && !(std::isfinite(r->low) && std::isfinite(r->high) && r->low <= r->high && r->low >= spec.min))
        error = FieldError(std::string(spec.key), RangeRuleText(spec));
    };
    if constexpr (std::is_same_v<T, double> || (std::is_integral_v<T> && !std::is_same_v<T, bool>)) check(field);
    else if constexpr (std::is_same_v<T, std::optional<double>>) {
      if (field) check(*field);
    } else if constexpr (std::is_same_v<T, std::optional<Range>>) {
      check_range(field);
    } else if constexpr (std::is_enum_v<T> || std::is_same_v<T, std::string>) {
      if (spec.choices == nullptr) return;
      std::string name;
      if constexpr (std::is_enum_v<T>) name = std::string(ToString(field));
      else name = field;
      const std::vector<std::string> names = spec.choices();
      if (std::find(names.begin(), names.end(), name) == names.end())
        error = FieldError(std::string(spec.key), "must be " + ChoicesText(spec) + ", got " + name);
    } else if constexpr (kIsAccessor<T>) {
      using V = typename T::value_type;
      if constexpr (std::is_same_v<V, double>) check(field.get());
      if constexpr (std::is_same_v<V, std::optional<Range>>) check_range(field.get());
    }
  });
  return error;
}

}  // namespace pushgrasp
