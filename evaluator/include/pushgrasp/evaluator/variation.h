// Uncertainty beyond the pose (docs/uncertainty.md): the jaws' friction, the outline within a profile
// tolerance and the centre of mass, drawn per sample from the counter-based streams on dimensions of
// their own, so that sample i of every grasp sees the same part (common random numbers).
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "pushgrasp/evaluator/part.h"
#include "pushgrasp/evaluator/scenario.h"

namespace pushgrasp {

// Outlines drawn per sample until one is simple; past it the sample keeps the nominal outline
// (counted as rejected).
inline constexpr int kMaxShapeDraws = 100;

// What one sample changes beyond the pose. Default: nothing (the nominal part and friction).
struct PartVariation {
  double friction = std::numeric_limits<double>::quiet_NaN();  // the jaws' μ; NaN: the gripper's
  Vec2 com_offset{0, 0};  // drawn offset of the centre of mass from the outline's area centroid
  // The body, if the shape or the centre of mass varies (else `pieces` is empty): part frame.
  Polygon outline;              // the perturbed outline (counter-clockwise, simple); empty: nominal
  std::vector<Polygon> pieces;  // its convex pieces
  Polygon hull;
  Vec2 center_of_mass{0, 0};  // the area centroid (holes subtracted) plus com_offset
  double mean_radius = 0;     // ρ̄ about center_of_mass: the limit surface
  // Counts, for the reports (0 if the shape does not vary).
  int shape_draws = 0;            // outlines drawn, the last one kept (1: the first was simple)
  bool shape_rejected = false;    // kMaxShapeDraws outlines crossed themselves: nominal kept
  bool repartitioned = false;     // the nominal partition did not stay simple: decomposed anew
  bool VariesBody() const { return !pieces.empty(); }
  bool VariesFriction() const { return friction == friction; }
};

// What the shape draws cost, summed over samples (integers: merged in any order, bit-identical).
struct VariationCounts {
  std::int64_t shape_redraws = 0;   // outlines drawn beyond the first, for crossing themselves
  std::int64_t shape_rejected = 0;  // samples that kept the nominal outline
  std::int64_t repartitioned = 0;   // samples decomposed anew (the nominal partition was not kept)
  void Add(const PartVariation& v);
  void Merge(const VariationCounts& other);
};

// Draws the variations of one (seed, stream) for a part, a nominal μ and an uncertainty. Per-thread
// (it keeps the nominal partition as outline indices); any call order gives the same values.
class VariationSampler {
 public:
  VariationSampler(const Part& part, double nominal_friction, const Uncertainty& uncertainty,
                   std::uint64_t seed, std::uint64_t stream);
  // Changes the uncertainty, keeping the underlying uniforms (as PoseSampler::SetUncertainty).
  void SetUncertainty(const Uncertainty& uncertainty) { uncertainty_ = uncertainty; }
  // Sample `index`'s variation; the default (nothing varies) when the uncertainty is pose only.
  PartVariation Draw(std::uint64_t index) const;

 private:
  const Part& part_;
  double nominal_friction_;
  Uncertainty uncertainty_;
  std::uint64_t seed_, stream_;
  std::vector<std::vector<int>> partition_;  // the nominal pieces as indices into the outline
};

// Fills the body of `v` (pieces, hull, centre of mass, ρ̄) from its outline (empty: the nominal) and
// its com_offset, cutting the outline along `partition` (PartitionIndices) while it stays convex. How
// `simulate` replays a sample's body exactly as the Monte Carlo drew it.
void SetBody(const Part& part, const std::vector<std::vector<int>>& partition, PartVariation* v);

// The pieces of `nominal.pieces`, as indices into `nominal.outline` with the outline's collinear
// vertices (which the decomposition dropped) put back on their edges: the partition's diagonals.
std::vector<std::vector<int>> PartitionIndices(const Part& nominal);
// `outline` (a perturbation of the nominal, same vertex count) cut along the same diagonals, a piece
// that is no longer strictly convex (or has more than `max_vertices` vertices) decomposed on its own;
// empty if a piece is no longer simple (a vertex moved across a diagonal).
std::vector<Polygon> ReusePartition(const Polygon& outline, const std::vector<std::vector<int>>& partition,
                                    int max_vertices = 8);

// The thinnest feature of a simple outline: the least distance from a vertex to an edge it is not on
// (and so the shortest edge). A tolerance above half of it can fold the outline.
double ThinnestFeature(const Polygon& outline);

// Empty if the fields beyond the pose are valid (finite, >= 0, low <= high, one friction distribution,
// one shape distribution), else a message naming the field.
std::string ValidateVariation(const Uncertainty& uncertainty);
// Empty if the whole uncertainty is valid: every pose std finite and >= 0, then ValidateVariation;
// else a message naming the field. (Here, not in sampling.h: variation draws from sampling's
// streams, so sampling must not depend back on it.)
std::string ValidateUncertainty(const Uncertainty& uncertainty);

}  // namespace pushgrasp
