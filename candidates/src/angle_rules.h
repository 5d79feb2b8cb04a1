// The candidate generator's angle rules, apart from the public API (generator.h) so that the tests
// can check each rule on its own.
#pragma once

#include <vector>

#include "pushgrasp/evaluator/part.h"

namespace pushgrasp {

// The rules' angles for `part` [deg, in [0, 360)], sorted, each listed once.
std::vector<double> HullEdgeAnglesDeg(const Part& part);
std::vector<double> DiameterMinAnglesDeg(const Part& part);
std::vector<double> GridAnglesDeg(double step_deg);

}  // namespace pushgrasp
