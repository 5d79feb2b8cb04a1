// The graded measures of a quality result as JSON, the same in `evaluate`, `rank` and `plan`.
#pragma once

#include <nlohmann/json.hpp>

#include <cmath>
#include <string>

#include "pushgrasp/evaluator/quality.h"

namespace pushgrasp {

// Per measure over the successful samples: mean, q05, median, q95 (null if NaN); measures with no
// value left out.
inline nlohmann::ordered_json MeasuresJson(const QualityResult& q) {
  nlohmann::ordered_json json = nlohmann::ordered_json::object();
  const auto number = [](double v) { return std::isnan(v) ? nlohmann::ordered_json() : nlohmann::ordered_json(v); };
  for (Measure m : kAllMeasures) {
    const MeasureSummary& s = q.measure(m);
    if (s.count > 0)
      json[std::string(ToString(m))] = {{"mean", number(s.mean)}, {"q05", number(s.q05)},
                                        {"median", number(s.median)}, {"q95", number(s.q95)}};
  }
  return json;
}

}  // namespace pushgrasp
