// Candidate generation: the angle rules, the lateral offsets, the filters and the id order
// (generator.h describes them).
#include "pushgrasp/candidates/generator.h"

#include "angle_rules.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <sstream>
#include <tuple>
#include <unordered_map>

#include "pushgrasp/candidates/symmetry.h"
#include "pushgrasp/evaluator/error.h"
#include "pushgrasp/evaluator/pregrasp.h"

namespace pushgrasp {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDegree = kPi / 180;
constexpr double kMinStepDeg = 0.01;  // at most 36,000 grid angles
constexpr int kMaxOffsets = 10000;
// Grid angles × offsets: each proposal is screened and a kept one printed (about 6 µs in all), so
// the finest step with the most offsets (360 million) would take over half an hour and tens of GB; a
// million take about 6 s.
constexpr int kMaxGridProposals = 1000000;

// Into [0, 360).
double NormalizeDeg(double deg) {
  double a = std::fmod(deg, 360.0);
  if (a < 0) a += 360;
  return a >= 360 ? a - 360 : a;
}

// Rounds a computed angle to 1e-9° so that axis-aligned edges give exact multiples of 90°.
double RoundDeg(double deg) { return NormalizeDeg(std::round(deg * 1e9) / 1e9); }

// |a − b| on the circle [deg].
double AngleDistanceDeg(double a, double b) {
  const double d = std::abs(NormalizeDeg(a - b));
  return std::min(d, 360 - d);
}

// Sorted, each angle once (within `tolerance_deg`, across 0° too).
std::vector<double> UniqueAngles(std::vector<double> angles, double tolerance_deg) {
  std::sort(angles.begin(), angles.end());
  std::vector<double> unique;
  for (double a : angles)
    if (unique.empty() || AngleDistanceDeg(a, unique.back()) > tolerance_deg) unique.push_back(a);
  if (unique.size() > 1 && AngleDistanceDeg(unique.front(), unique.back()) <= tolerance_deg) unique.pop_back();
  return unique;
}

// Outward normal angles of the hull's edges [rad].
std::vector<double> HullNormals(const Polygon& hull) {
  std::vector<double> normals;
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Vec2 e = hull[(i + 1) % hull.size()] - hull[i];
    normals.push_back(std::atan2(-e.x(), e.y()));  // (e.y, −e.x) points out of a counter-clockwise hull
  }
  return normals;
}

constexpr double kAngleDedupDeg = 1e-7;  // one rule's angles closer than this are one angle

// One proposed grasp with what the ordering needs.
struct Proposal {
  Candidate candidate;
  double lateral = 0;  // s: offset of the center from the centroid along v
};

}  // namespace

FieldError CandidateOptions::Validate() const {
  const auto finite_at_least = [](double v, double lo) { return std::isfinite(v) && v >= lo; };
  std::ostringstream out;
  const char* field = nullptr;
  const auto invalid = [&](const char* name) -> std::ostream& {
    field = name;
    return out;
  };
  static_assert(kMinStepDeg == 0.01 && kMaxOffsets == 10000, "the ranges VisitConfigKeys(CandidateOptions) declares");
  if (const FieldError error = CheckDeclaredRanges(*this)) return error;
  if (const auto angles = static_cast<int>(GridAnglesDeg(angle_step_deg).size());
           static_cast<std::int64_t>(angles) * offsets > kMaxGridProposals)
    invalid("offsets") << "with angle_step_deg " << angle_step_deg << " (" << angles << " grid angles) must be at most "
                       << kMaxGridProposals / angles << ": the grid proposes angles x offsets grasps, at most "
                       << kMaxGridProposals << "; got " << offsets << " (" << static_cast<std::int64_t>(angles) * offsets
                       << " grasps); raise angle_step_deg or lower offsets";
  else if (!finite_at_least(clearance_diameters, 0))
    invalid("clearance_diameters") << "must be a finite number >= 0, got " << clearance_diameters;
  else if (!finite_at_least(angle_tolerance_deg, 0))
    invalid("angle_tolerance_deg") << "must be a finite number >= 0, got " << angle_tolerance_deg;
  else if (!finite_at_least(position_tolerance, 0))
    invalid("position_tolerance") << "must be a finite number >= 0, got " << position_tolerance;
  else if (!finite_at_least(symmetry_tolerance, 0))
    invalid("symmetry_tolerance") << "must be a finite number >= 0, got " << symmetry_tolerance;
  return field == nullptr ? FieldError{} : FieldError{field, out.str()};
}

double CandidateOptions::ClearanceFor(const Part& part) const {
  return clearance ? *clearance : clearance_diameters * part.diameter;
}

std::string_view ToString(FilterReason reason) {
  switch (reason) {
    case FilterReason::kTooWide: return "too_wide";
    case FilterReason::kJawLandsOnPart: return "jaw_lands_on_part";
    case FilterReason::kMissed: return "missed";
    case FilterReason::kDuplicate: return "duplicate";
  }
  return "unknown";
}

std::vector<double> GridAnglesDeg(double step_deg) {
  std::vector<double> angles;
  // i·step rather than a running sum: exact multiples, no drift.
  for (int i = 0; i * step_deg < 360 - 1e-9; ++i) angles.push_back(i * step_deg);
  return angles;
}

std::vector<double> HullEdgeAnglesDeg(const Part& part) {
  std::vector<double> angles;
  for (double normal : HullNormals(part.hull)) angles.push_back(RoundDeg((normal + kPi) / kDegree));
  return UniqueAngles(angles, kAngleDedupDeg);
}

std::vector<double> DiameterMinAnglesDeg(const Part& part) {
  // The width is concave between the hull's edge normals, so its local minima lie at those normals.
  const auto width = [&](double psi) { return Width(part.hull, Direction(psi)); };
  constexpr double kProbe = 1e-6;  // [rad]
  std::vector<double> angles;
  for (double normal : HullNormals(part.hull)) {
    const double w = width(normal);
    if (width(normal - kProbe) > w && width(normal + kProbe) > w) {
      angles.push_back(RoundDeg(normal / kDegree));
      angles.push_back(RoundDeg(normal / kDegree + 180));
    }
  }
  return UniqueAngles(angles, kAngleDedupDeg);
}

std::optional<FilterReason> ScreenGrasp(const Part& part, const Gripper& gripper, const Grasp& grasp) {
  if (Width(part.hull, Direction(grasp.angle)) > gripper.max_opening) return FilterReason::kTooWide;
  switch (PreGraspOutcome(part, gripper, grasp).value_or(Outcome::kForceClosure)) {
    case Outcome::kJawLandsOnPart: return FilterReason::kJawLandsOnPart;
    case Outcome::kMissed: return FilterReason::kMissed;
    default: return std::nullopt;
  }
}

CandidateSet GenerateCandidates(const Part& part, const Gripper& gripper, const CandidateOptions& options) {
  if (const FieldError error = options.Validate()) throw InputError(error.In("candidates"));
  CandidateSet set;
  set.clearance = options.ClearanceFor(part);
  const double position_tolerance = options.position_tolerance * part.diameter;
  const std::vector<Symmetry> symmetries =
      options.dedup_symmetry ? FindSymmetries(part.outline, part.centroid, options.symmetry_tolerance * part.diameter)
                             : std::vector<Symmetry>{Symmetry{}};
  set.symmetries = static_cast<int>(symmetries.size());

  // Does `g` repeat a kept grasp, directly or through a symmetry of the part? Kept grasps are hashed
  // by cells of (center, angle) as wide as the tolerances, so a grasp is compared only with those in
  // its own and the neighbouring cells: near-linear in the number of proposals, same verdicts as
  // comparing with all.
  std::vector<Proposal> kept;
  const double center_cell = position_tolerance > 0 ? position_tolerance : 1e-9 * part.diameter;
  const double angle_cell = std::clamp(options.angle_tolerance_deg, 1e-9, 360.0);
  const auto angle_cells = static_cast<std::int64_t>(std::ceil(360 / angle_cell));
  using CellKey = std::tuple<std::int64_t, std::int64_t, std::int64_t>;
  const auto cell_of = [&](const Grasp& g) {
    double a = std::fmod(g.angle / kDegree, 360.0);
    if (a < 0) a += 360;
    const auto index = [](double v) { return static_cast<std::int64_t>(std::clamp(std::floor(v), -1e18, 1e18)); };
    return CellKey{index(g.center.x() / center_cell), index(g.center.y() / center_cell),
                   index(a / angle_cell) % angle_cells};
  };
  struct CellHash {
    std::size_t operator()(const CellKey& k) const {
      const auto [x, y, a] = k;
      const auto u = [](std::int64_t v) { return static_cast<std::uint64_t>(v); };
      return std::hash<std::uint64_t>()(u(x) * 73856093u ^ u(y) * 19349663u ^ u(a) * 83492791u);
    }
  };
  std::unordered_map<CellKey, std::vector<std::size_t>, CellHash> cells;
  const auto is_duplicate = [&](const Grasp& g) {
    for (const Symmetry& symmetry : symmetries) {
      const Grasp mapped = symmetry.ApplyToGrasp(g, part.centroid);
      const auto [cx, cy, ca] = cell_of(mapped);
      for (std::int64_t dx = -1; dx <= 1; ++dx)
        for (std::int64_t dy = -1; dy <= 1; ++dy)
          for (std::int64_t da = -1; da <= 1; ++da) {
            const auto found = cells.find({cx + dx, cy + dy, ((ca + da) % angle_cells + angle_cells) % angle_cells});
            if (found == cells.end()) continue;
            for (std::size_t index : found->second) {
              const Grasp other = kept[index].candidate.ToGrasp();
              if (AngleDistanceDeg(mapped.angle / kDegree, other.angle / kDegree) <= options.angle_tolerance_deg &&
                  (mapped.center - other.center).norm() <= position_tolerance &&
                  std::abs(mapped.opening - other.opening) <= position_tolerance)
                return true;
            }
          }
    }
    return false;
  };

  const std::pair<CandidateSource, std::vector<double>> rules[] = {
      {CandidateSource::kHullEdge, HullEdgeAnglesDeg(part)},
      {CandidateSource::kDiameterMin, DiameterMinAnglesDeg(part)},
      {CandidateSource::kGrid, GridAnglesDeg(options.angle_step_deg)},
  };
  for (const auto& [source, angles] : rules) {
    for (double angle_deg : angles) {
      const double angle = angle_deg * kDegree;
      const Vec2 u = Direction(angle), v(-u.y(), u.x());
      // Extent along v, relative to the centroid.
      const double lo = -Support(part.hull, -v) - part.centroid.dot(v) - options.lateral_margin;
      const double hi = Support(part.hull, v) - part.centroid.dot(v) + options.lateral_margin;
      for (int k = 0; k < options.offsets; ++k) {
        ++set.generated;
        Proposal p;
        p.lateral = options.offsets == 1 ? 0.0 : lo + (hi - lo) * k / (options.offsets - 1);
        p.candidate = PlaceGrasp(part, gripper, {angle_deg, p.lateral, set.clearance});
        p.candidate.source = source;
        const Grasp grasp = p.candidate.ToGrasp();
        std::optional<FilterReason> reason = ScreenGrasp(part, gripper, grasp);
        if (!reason && is_duplicate(grasp)) reason = FilterReason::kDuplicate;
        if (reason)
          ++set.filtered[static_cast<int>(*reason)];
        else {
          cells[cell_of(grasp)].push_back(kept.size());
          kept.push_back(p);
        }
      }
    }
  }

  std::stable_sort(kept.begin(), kept.end(), [](const Proposal& a, const Proposal& b) {
    return std::tie(a.candidate.angle_deg, a.lateral) < std::tie(b.candidate.angle_deg, b.lateral);
  });
  const std::size_t digits = std::max<std::size_t>(3, std::to_string(kept.empty() ? 0 : kept.size() - 1).size());
  for (std::size_t i = 0; i < kept.size(); ++i) {
    const std::string number = std::to_string(i);
    std::string& id = kept[i].candidate.id;
    id.assign(1, 'c').append(digits - number.size(), '0').append(number);
    set.candidates.push_back(kept[i].candidate);
  }
  return set;
}

Candidate PlaceGrasp(const Part& part, const Gripper& gripper, const GraspPlacement& placement) {
  const Vec2 u = Direction(placement.angle_deg * kDegree), v(-u.y(), u.x());
  const double mid_u = 0.5 * (Support(part.hull, u) - Support(part.hull, -u)) - part.centroid.dot(u);
  Candidate c;
  c.center = part.centroid + mid_u * u + placement.lateral * v;
  c.angle_deg = placement.angle_deg;
  c.opening = std::min(gripper.max_opening, Width(part.hull, u) + placement.clearance);
  return c;
}

GraspPlacement PlacementOf(const Part& part, const Candidate& candidate) {
  const Vec2 u = Direction(candidate.angle_deg * kDegree), v(-u.y(), u.x());
  return {candidate.angle_deg, (candidate.center - part.centroid).dot(v), candidate.opening - Width(part.hull, u)};
}

}  // namespace pushgrasp
