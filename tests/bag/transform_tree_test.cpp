#include "ctxmap/bag/transform_tree.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace ctxmap::bag {
namespace {

constexpr std::int64_t kSecond = 1000000000LL;

TransformStamped make(const std::string& parent, const std::string& child, std::int64_t stamp_ns,
                      Vector3 translation, double yaw = 0.0) {
  TransformStamped t;
  t.header.frame_id = parent;
  t.header.stamp_ns = stamp_ns;
  t.child_frame_id = child;
  t.transform.translation = translation;
  t.transform.rotation = {0.0, 0.0, std::sin(yaw / 2), std::cos(yaw / 2)};
  return t;
}

TEST(TransformTree, ChainsStaticTransformsThroughIntermediateFrames) {
  TransformTree tree;
  std::string error;
  ASSERT_TRUE(tree.add(make("base_link", "mount", 0, {1.0, 0.0, 0.5}, M_PI / 2), true, &error))
      << error;
  ASSERT_TRUE(tree.add(make("mount", "laser", 0, {0.2, 0.0, 0.0}), true, &error)) << error;
  EXPECT_TRUE(tree.has_frame("mount"));
  EXPECT_FALSE(tree.has_frame("camera_link"));

  const auto pose = tree.lookup("base_link", "laser", 0, &error);
  ASSERT_TRUE(pose) << error;
  // The mount is turned 90 degrees, so the laser's 0.2 m along the mount's x is along base y.
  EXPECT_NEAR(pose->translation().x(), 1.0, 1e-12);
  EXPECT_NEAR(pose->translation().y(), 0.2, 1e-12);
  EXPECT_NEAR(pose->translation().z(), 0.5, 1e-12);
  const Eigen::Vector3d x_axis = pose->linear() * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(x_axis.y(), 1.0, 1e-12);
  // Static transforms hold at any stamp.
  ASSERT_TRUE(tree.lookup("base_link", "laser", 123 * kSecond, &error)) << error;
  const auto inverse = tree.lookup("laser", "base_link", 0, &error);
  ASSERT_TRUE(inverse) << error;
  EXPECT_TRUE((*inverse * *pose).isApprox(Eigen::Isometry3d::Identity(), 1e-12));
}

TEST(TransformTree, InterpolatesBetweenTwoStamps) {
  TransformTree tree;
  std::string error;
  ASSERT_TRUE(
      tree.add(make("odom", "base_link", 10 * kSecond, {0.0, 0.0, 0.0}, 0.0), false, &error));
  ASSERT_TRUE(
      tree.add(make("odom", "base_link", 12 * kSecond, {2.0, 4.0, 0.0}, 1.0), false, &error));
  const auto mid = tree.lookup("odom", "base_link", 11 * kSecond, &error);
  ASSERT_TRUE(mid) << error;
  EXPECT_NEAR(mid->translation().x(), 1.0, 1e-9);
  EXPECT_NEAR(mid->translation().y(), 2.0, 1e-9);
  const Eigen::AngleAxisd rotation(mid->linear());
  EXPECT_NEAR(rotation.angle(), 0.5, 1e-9);  // slerp halfway
  EXPECT_NEAR(rotation.axis().z(), 1.0, 1e-9);
  const auto latest = tree.lookup("odom", "base_link", 0, &error);
  ASSERT_TRUE(latest) << error;
  EXPECT_NEAR(latest->translation().x(), 2.0, 1e-12);
}

TEST(TransformTree, ExtrapolationIsAnError) {
  TransformTree tree;
  std::string error;
  ASSERT_TRUE(tree.add(make("odom", "base_link", 10 * kSecond, {0.0, 0.0, 0.0}), false));
  ASSERT_TRUE(tree.add(make("odom", "base_link", 12 * kSecond, {1.0, 0.0, 0.0}), false));
  EXPECT_FALSE(tree.lookup("odom", "base_link", 13 * kSecond, &error));
  EXPECT_NE(error.find("extrapolation"), std::string::npos) << error;
  error.clear();
  EXPECT_FALSE(tree.lookup("odom", "base_link", 9 * kSecond, &error));
  EXPECT_NE(error.find("past"), std::string::npos) << error;
}

TEST(TransformTree, DisconnectedAndUnknownFramesAreErrors) {
  TransformTree tree;
  std::string error;
  ASSERT_TRUE(tree.add(make("base_link", "laser", 0, {0.1, 0.0, 0.0}), true));
  ASSERT_TRUE(tree.add(make("map", "marker", 0, {0.1, 0.0, 0.0}), true));
  EXPECT_FALSE(tree.lookup("base_link", "marker", 0, &error));
  EXPECT_NE(error.find("not part of the same tree"), std::string::npos) << error;
  EXPECT_NE(error.find("marker"), std::string::npos) << error;
  error.clear();
  EXPECT_FALSE(tree.lookup("base_link", "camera_link", 0, &error));
  EXPECT_NE(error.find("camera_link"), std::string::npos) << error;
}

TEST(TransformTree, LoopIsAnErrorNotAHang) {
  TransformTree tree;
  std::string error;
  ASSERT_TRUE(tree.add(make("a", "b", 0, {1.0, 0.0, 0.0}), true, &error)) << error;
  // tf2 accepts the second edge (each frame keeps one parent) and finds the loop on lookup.
  tree.add(make("b", "a", 0, {1.0, 0.0, 0.0}), true, &error);
  ASSERT_TRUE(tree.add(make("x", "c", 0, {1.0, 0.0, 0.0}), true, &error)) << error;
  error.clear();
  EXPECT_FALSE(tree.lookup("c", "a", 0, &error));
  EXPECT_NE(error.find("loop"), std::string::npos) << error;
}

TEST(TransformTree, RefusedTransformsSayWhy) {
  TransformTree tree;
  std::string error;
  TransformStamped nan = make("base_link", "laser", 0, {0.0, 0.0, 0.0});
  nan.transform.rotation.x = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(tree.add(nan, true, &error));
  EXPECT_NE(error.find("nan"), std::string::npos) << error;
  EXPECT_NE(error.find("laser"), std::string::npos) << error;
  error.clear();
  EXPECT_FALSE(tree.add(make("base_link", "base_link", 0, {0.0, 0.0, 0.0}), true, &error));
  EXPECT_NE(error.find("base_link"), std::string::npos) << error;
  EXPECT_FALSE(error.empty());
  error.clear();
  EXPECT_FALSE(tree.add(make("base_link", "laser", -5, {0.0, 0.0, 0.0}), false, &error));
  EXPECT_NE(error.find("outside ROS 1 time"), std::string::npos) << error;
  EXPECT_FALSE(tree.has_frame("laser"));
}

}  // namespace
}  // namespace ctxmap::bag
