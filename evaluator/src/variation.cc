// Per-sample friction, outline and centre of mass on counter dimensions of their own, the perturbed
// outline cut along the nominal partition's diagonals while its pieces stay convex.
#include "pushgrasp/evaluator/variation.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <utility>

#include "pushgrasp/evaluator/decomposition.h"
#include "pushgrasp/evaluator/sampling.h"

namespace pushgrasp {
namespace {

// Counter dimensions, past the pose's (0..2), fixed so that turning one on keeps the others' draws.
constexpr std::uint64_t kFrictionDimension = 3;
constexpr std::uint64_t kComDimension = 4;  // and 5
// Draw k of the outline: vertex v's two coordinates at kShapeDimension + k·kShapeDrawStride + 2v (+1).
constexpr std::uint64_t kShapeDimension = 1ULL << 40;
constexpr std::uint64_t kShapeDrawStride = 1ULL << 32;

double StandardNormalCdf(double x) { return 0.5 * std::erfc(-x / std::numbers::sqrt2); }

bool IsSimpleCcw(const Polygon& polygon) {
  return SignedArea(polygon) > 0 && !FindDuplicateVertices(polygon) && !FindSelfIntersection(polygon);
}

}  // namespace

std::vector<std::vector<int>> PartitionIndices(const Part& nominal) {
  const Polygon& outline = nominal.outline;
  const int n = static_cast<int>(outline.size());
  std::map<std::pair<double, double>, int> index;
  for (int i = 0; i < n; ++i) index[{outline[i].x(), outline[i].y()}] = i;
  // The decomposition drops vertices where the outline goes straight on.
  std::vector<bool> dropped(n);
  for (int i = 0; i < n; ++i)
    dropped[i] = Cross(outline[i] - outline[(i + n - 1) % n], outline[(i + 1) % n] - outline[i]) == 0;
  std::vector<std::vector<int>> partition;
  for (const Polygon& piece : nominal.pieces) {
    std::vector<int> ids;
    for (const Vec2& p : piece) {
      const auto found = index.find({p.x(), p.y()});
      if (found == index.end()) return {};  // not the outline's vertices: nothing to reuse
      ids.push_back(found->second);
    }
    std::vector<int> full;
    for (std::size_t k = 0; k < ids.size(); ++k) {
      const int a = ids[k], b = ids[(k + 1) % ids.size()];
      full.push_back(a);
      // An edge over dropped vertices only is the outline's: they go back on it.
      bool along_outline = (a + 1) % n != b;
      for (int v = (a + 1) % n; along_outline && v != b; v = (v + 1) % n) along_outline = dropped[v];
      if (along_outline)
        for (int v = (a + 1) % n; v != b; v = (v + 1) % n) full.push_back(v);
    }
    partition.push_back(std::move(full));
  }
  return partition;
}

std::vector<Polygon> ReusePartition(const Polygon& outline, const std::vector<std::vector<int>>& partition,
                                    int max_vertices) {
  std::vector<Polygon> pieces;
  for (const std::vector<int>& ids : partition) {
    Polygon piece;
    for (int i : ids) piece.push_back(outline[i]);
    const std::size_t m = piece.size();
    bool convex = static_cast<int>(m) <= max_vertices;
    for (std::size_t k = 0; k < m && convex; ++k)
      convex = Cross(piece[k] - piece[(k + m - 1) % m], piece[(k + 1) % m] - piece[k]) > 0;
    if (convex) {
      pieces.push_back(std::move(piece));
      continue;
    }
    // Simple and counter-clockwise pieces still tile the outline (their winding numbers add up to
    // its own, each 0 or 1): only this one, a few vertices, needs decomposing.
    if (!IsSimpleCcw(piece)) return {};
    for (Polygon& part : ConvexDecomposition(piece, max_vertices)) pieces.push_back(std::move(part));
  }
  return pieces;
}

double ThinnestFeature(const Polygon& outline) {
  const std::size_t n = outline.size();
  double thinnest = std::numeric_limits<double>::infinity();
  for (std::size_t v = 0; v < n; ++v)
    for (std::size_t e = 0; e < n; ++e)
      if (e != v && (e + 1) % n != v)
        thinnest = std::min(thinnest, SegmentDistance(outline[v], outline[e], outline[(e + 1) % n]));
  return thinnest;
}

std::string ValidateVariation(const Uncertainty& u) {
  const auto bad = [](double v) { return !std::isfinite(v) || v < 0; };
  if (u.friction_uniform) {
    if (bad(u.friction_low) || bad(u.friction_high)) return "friction range must be finite numbers >= 0";
    if (u.friction_low > u.friction_high) return "friction range must be [low, high] with low <= high";
    if (u.friction_std != 0) return "friction: give a range or a std, not both";
  }
  if (bad(u.friction_std)) return "friction std must be a finite number >= 0";
  if (bad(u.shape_std)) return "shape_tolerance std must be a finite number >= 0";
  if (bad(u.shape_bound)) return "shape_tolerance bound must be a finite number >= 0";
  if (u.shape_std > 0 && u.shape_bound > 0) return "shape_tolerance: give a std or a bound, not both";
  if (bad(u.com_offset_std)) return "com_offset std must be a finite number >= 0";
  return {};
}

std::string ValidateUncertainty(const Uncertainty& u) {
  const auto bad = [](double v) { return !std::isfinite(v) || v < 0; };
  if (bad(u.position_std)) return "position_std must be a finite number >= 0";
  if (bad(u.orientation_std)) return "orientation_std must be a finite number >= 0";
  if (bad(u.along_axis_std)) return "along_axis_std must be a finite number >= 0";
  return ValidateVariation(u);
}

void VariationCounts::Add(const PartVariation& v) {
  shape_redraws += std::max(0, v.shape_draws - 1);
  shape_rejected += v.shape_rejected;
  repartitioned += v.repartitioned;
}

void VariationCounts::Merge(const VariationCounts& other) {
  shape_redraws += other.shape_redraws;
  shape_rejected += other.shape_rejected;
  repartitioned += other.repartitioned;
}

VariationSampler::VariationSampler(const Part& part, double nominal_friction, const Uncertainty& uncertainty,
                                   std::uint64_t seed, std::uint64_t stream)
    : part_(part), nominal_friction_(nominal_friction), uncertainty_(uncertainty), seed_(seed), stream_(stream),
      partition_(PartitionIndices(part)) {}

PartVariation VariationSampler::Draw(std::uint64_t index) const {
  const Uncertainty& u = uncertainty_;
  const auto uniform = [&](std::uint64_t dimension) { return CounterUniform(seed_, stream_, index, dimension); };
  PartVariation v;
  if (u.friction_uniform) {
    v.friction = u.friction_low + uniform(kFrictionDimension) * (u.friction_high - u.friction_low);
  } else if (u.friction_std > 0) {
    // Inverse CDF on the part of the normal above 0: one draw, no rejection.
    const double below = StandardNormalCdf(-nominal_friction_ / u.friction_std);
    const double z = NormalQuantile(below + uniform(kFrictionDimension) * (1 - below));
    v.friction = std::max(0.0, nominal_friction_ + u.friction_std * z);
  }
  if (!u.VariesBody()) return v;
  if (u.com_offset_std > 0)
    v.com_offset = u.com_offset_std * Vec2(NormalQuantile(uniform(kComDimension)), NormalQuantile(uniform(kComDimension + 1)));

  if (u.VariesShape()) {
    const std::size_t n = part_.outline.size();
    for (int draw = 0; draw < kMaxShapeDraws && v.outline.empty(); ++draw) {
      Polygon outline = part_.outline;
      for (std::size_t i = 0; i < n; ++i) {
        const std::uint64_t d = kShapeDimension + draw * kShapeDrawStride + 2 * i;
        const double u1 = uniform(d), u2 = uniform(d + 1);
        outline[i] += u.shape_std > 0 ? u.shape_std * Vec2(NormalQuantile(u1), NormalQuantile(u2))
                                      : u.shape_bound * std::sqrt(u1) * Direction(2 * std::numbers::pi * u2);
      }
      v.shape_draws = draw + 1;
      if (IsSimpleCcw(outline)) v.outline = std::move(outline);
    }
    v.shape_rejected = v.outline.empty();
  }
  SetBody(part_, partition_, &v);
  return v;
}

void SetBody(const Part& part, const std::vector<std::vector<int>>& partition, PartVariation* v) {
  const Polygon& outline = v->outline.empty() ? part.outline : v->outline;
  if (v->outline.empty()) {
    v->pieces = part.pieces;
    v->hull = part.hull;
  } else {
    v->pieces = ReusePartition(outline, partition);
    v->repartitioned = v->pieces.empty();
    if (v->repartitioned) v->pieces = ConvexDecomposition(outline);
    v->hull = ConvexHull(outline);
  }
  const Vec2 centroid = v->outline.empty() ? part.centroid : CentroidWithHoles(outline, part.holes);
  v->center_of_mass = centroid + v->com_offset;
  v->mean_radius = MeanRadiusWithHoles(outline, part.holes, v->center_of_mass);
}

}  // namespace pushgrasp
