// Tests of a sweep's uncertainties (sweep_grid.h): the variants beyond the pose and the grid's order,
// the one sweep.csv documents (row k: positions[k / (m·a)], orientations[(k / a) % m], variants[k % a]).
#include <gtest/gtest.h>

#include <numbers>
#include <vector>

#include "pushgrasp/evaluator/sweep_grid.h"

namespace pushgrasp {
namespace {

Uncertainty Base() {
  Uncertainty u;
  u.along_axis_std = 0.3;
  u.friction_std = 0.05;
  u.com_offset_std = 0.2;
  return u;
}

TEST(SweepGrid, NoAxisBeyondThePoseIsOneVariantEqualToTheBase) {
  const std::vector<Uncertainty> v = SweepVariants(Base(), {});
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].along_axis_std, 0.3);
  EXPECT_EQ(v[0].friction_std, 0.05);
  EXPECT_FALSE(v[0].friction_uniform);
  EXPECT_EQ(v[0].shape_std, 0);
  EXPECT_EQ(v[0].com_offset_std, 0.2);
}

TEST(SweepGrid, VariantsAlongSlowestFrictionFastest) {
  SweepAxes axes;
  axes.along_axis_stds = {1, 2};
  axes.shape_tolerances = {0.01, 0.02, 0.03};
  axes.friction_ranges = {{0.4, 0.5}, {0.3, 0.6}};
  const std::vector<Uncertainty> v = SweepVariants(Base(), axes);
  ASSERT_EQ(v.size(), 12u);
  for (std::size_t k = 0; k < v.size(); ++k) {
    EXPECT_EQ(v[k].along_axis_std, axes.along_axis_stds[k / 6]) << k;
    EXPECT_EQ(v[k].shape_std, axes.shape_tolerances[(k / 2) % 3]) << k;  // the base gives no bound: a std
    EXPECT_EQ(v[k].shape_bound, 0) << k;
    EXPECT_TRUE(v[k].friction_uniform) << k;
    EXPECT_EQ(v[k].friction_std, 0) << k;  // a range replaces the std
    EXPECT_EQ(v[k].friction_low, axes.friction_ranges[k % 2].first) << k;
    EXPECT_EQ(v[k].friction_high, axes.friction_ranges[k % 2].second) << k;
    EXPECT_EQ(v[k].com_offset_std, 0.2) << k;  // what no axis sweeps stays
  }
}

TEST(SweepGrid, AShapeToleranceIsABoundWhenTheBaseGivesOne) {
  Uncertainty base = Base();
  base.shape_bound = 0.05;
  SweepAxes axes;
  axes.shape_tolerances = {0.01};
  const std::vector<Uncertainty> v = SweepVariants(base, axes);
  ASSERT_EQ(v.size(), 1u);
  EXPECT_EQ(v[0].shape_bound, 0.01);
  EXPECT_EQ(v[0].shape_std, 0);
}

TEST(SweepGrid, CellsArePositionMajorVariantsFastest) {
  const std::vector<double> positions = {0.5, 1.5}, orientations = {10, 20, 30};
  std::vector<Uncertainty> variants(2, Base());
  variants[1].along_axis_std = 0.9;
  const std::vector<Uncertainty> cells = SweepUncertainties(positions, orientations, variants);
  const std::size_t m = orientations.size(), a = variants.size();
  ASSERT_EQ(cells.size(), positions.size() * m * a);
  for (std::size_t k = 0; k < cells.size(); ++k) {
    EXPECT_EQ(cells[k].position_std, positions[k / (m * a)]) << k;
    EXPECT_EQ(cells[k].orientation_std, orientations[(k / a) % m] * (std::numbers::pi / 180)) << k;
    EXPECT_EQ(cells[k].along_axis_std, variants[k % a].along_axis_std) << k;
    EXPECT_EQ(cells[k].friction_std, 0.05) << k;
  }
}

}  // namespace
}  // namespace pushgrasp
