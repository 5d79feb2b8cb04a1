// String helpers of CandidateSource and the degree-to-radian view of a candidate.
#include "pushgrasp/candidates/candidate.h"

#include <array>
#include <numbers>
#include <utility>

namespace pushgrasp {
namespace {
constexpr std::array<std::pair<CandidateSource, std::string_view>, 4> kNames = {{
    {CandidateSource::kHullEdge, "hull_edge"},
    {CandidateSource::kDiameterMin, "diameter_min"},
    {CandidateSource::kGrid, "grid"},
    {CandidateSource::kUser, "user"},
}};
}  // namespace

std::string_view ToString(CandidateSource source) {
  for (const auto& [s, name] : kNames)
    if (s == source) return name;
  return "unknown";
}

std::optional<CandidateSource> CandidateSourceFromString(std::string_view name) {
  for (const auto& [s, n] : kNames)
    if (n == name) return s;
  return std::nullopt;
}

Grasp Candidate::ToGrasp() const { return {center, angle_deg * std::numbers::pi / 180, opening}; }

}  // namespace pushgrasp
