#include "ctxmap/slam/likelihood_field.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace ctxmap::slam {
namespace {

TEST(LikelihoodField, PeaksAtInsertedPointsAndFallsOffAsAGaussian) {
  LikelihoodField f(0.05, 0.05);
  f.insert({core::Vec2(1.025, 2.025)});  // a cell centre
  EXPECT_NEAR(f.value(core::Vec2(1.025, 2.025)), 1.0, 1e-6);
  // One cell (5 cm = one sigma) away along x: exp(-0.5).
  EXPECT_NEAR(f.value(core::Vec2(1.075, 2.025)), std::exp(-0.5), 0.01);
  EXPECT_NEAR(f.value(core::Vec2(5.0, 5.0)), 0.0, 1e-12);  // never mapped
}

TEST(LikelihoodField, GradientPointsTowardsTheEndpoint) {
  LikelihoodField f(0.05, 0.05);
  f.insert({core::Vec2(0.025, 0.025)});
  core::Vec2 g;
  f.value_and_gradient(core::Vec2(0.07, 0.06), g);  // up and to the right of the peak
  EXPECT_LT(g.x(), 0.0);
  EXPECT_LT(g.y(), 0.0);
  f.value_and_gradient(core::Vec2(-0.03, -0.02), g);  // down and to the left
  EXPECT_GT(g.x(), 0.0);
  EXPECT_GT(g.y(), 0.0);
}

TEST(LikelihoodField, CopiesSharePatchesUntilOneWrites) {
  LikelihoodField a(0.05, 0.05);
  std::vector<core::Vec2> wall;
  for (double x = 0; x < 6.0; x += 0.05) wall.emplace_back(x, 0.0);
  a.insert(wall);
  const std::size_t patches = a.patch_count();
  ASSERT_GT(patches, 3u);
  LikelihoodField b = a;  // a resampled particle: pointer copies only
  EXPECT_EQ(a.shared_patch_count(), patches);
  EXPECT_EQ(b.shared_patch_count(), patches);
  // b maps a point near x = 0: only the patch(es) around it are cloned, the rest stay shared.
  b.insert({core::Vec2(0.5, 0.5)});
  EXPECT_GE(b.shared_patch_count(), patches - 2);
  EXPECT_LT(b.shared_patch_count(), patches);
  // (0.5, 0.5) is a cell corner: half a cell from four centres, exp(-0.25) after interpolation.
  EXPECT_NEAR(b.value(core::Vec2(0.5, 0.5)), std::exp(-0.25), 0.02);
  EXPECT_NEAR(a.value(core::Vec2(0.5, 0.5)), 0.0, 1e-9);  // the original is unchanged
  // Re-inserting what is already there clones nothing.
  LikelihoodField c = a;
  c.insert(wall);
  EXPECT_EQ(c.shared_patch_count(), patches);
}

TEST(LikelihoodField, GrowsInEveryDirection) {
  LikelihoodField f(0.05, 0.05);
  f.insert({core::Vec2(0, 0), core::Vec2(-30, -20), core::Vec2(40, 25)});
  EXPECT_NEAR(f.value(core::Vec2(-30, -20) + core::Vec2(0.025, 0.025)),
              f.value(core::Vec2(0.025, 0.025)), 0.2);
  EXPECT_GT(f.value(core::Vec2(40.0, 25.0)), 0.3);
}

}  // namespace
}  // namespace ctxmap::slam
