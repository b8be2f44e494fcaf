#include "ctxmap/core/calibration.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace ctxmap::core {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

Calibration make_calibration(double pitch) {
  Calibration cal;
  cal.camera = CameraModel::from_fov(640, 480, 90 * kDeg);  // fx = fy = 320, c = (319.5, 239.5)
  cal.base_to_camera = XyzRpy{0.3, 0.0, 1.0, 0.0, pitch, 0.0};
  return cal;
}

Vec2 project_base(const Calibration& cal, const Vec3& p_base) {
  const auto px = cal.camera.project(cal.optical_from_base() * p_base);
  EXPECT_TRUE(px.has_value()) << p_base.transpose();
  return px.value_or(Vec2(-1e9, -1e9));
}

TEST(Calibration, PointAheadAtCameraHeightHitsThePrincipalPoint) {
  const Calibration cal = make_calibration(0.0);
  const Vec2 px = project_base(cal, Vec3(1.3, 0.0, 1.0));
  EXPECT_NEAR(px.x(), cal.camera.cx, 1e-9);
  EXPECT_NEAR(px.y(), cal.camera.cy, 1e-9);
  // The camera sits at its mounting point: its origin maps to the optical origin.
  EXPECT_NEAR((cal.optical_from_base() * Vec3(0.3, 0, 1.0)).norm(), 0.0, 1e-15);
  // 1 m ahead is depth 1 in the optical frame.
  EXPECT_NEAR((cal.optical_from_base() * Vec3(1.3, 0, 1.0)).z(), 1.0, 1e-15);
}

TEST(Calibration, LeftRightUpDown) {
  const Calibration cal = make_calibration(0.0);
  // +y (robot's left) appears in the left half of the image: u = cx - fx * 0.5 / 1.
  const Vec2 left = project_base(cal, Vec3(1.3, 0.5, 1.0));
  EXPECT_LT(left.x(), cal.camera.cx);
  EXPECT_NEAR(left.x(), cal.camera.cx - 160.0, 1e-9);
  EXPECT_NEAR(left.y(), cal.camera.cy, 1e-9);
  const Vec2 right = project_base(cal, Vec3(1.3, -0.5, 1.0));
  EXPECT_GT(right.x(), cal.camera.cx);
  // Above the camera appears in the upper half (v < cy), below in the lower half.
  const Vec2 up = project_base(cal, Vec3(1.3, 0.0, 1.25));
  EXPECT_NEAR(up.y(), cal.camera.cy - 80.0, 1e-9);
  EXPECT_NEAR(up.x(), cal.camera.cx, 1e-9);
  const Vec2 down = project_base(cal, Vec3(1.3, 0.0, 0.75));
  EXPECT_NEAR(down.y(), cal.camera.cy + 80.0, 1e-9);
  // Behind the robot does not project.
  EXPECT_FALSE(cal.camera.project(cal.optical_from_base() * Vec3(-1.0, 0, 1.0)));
}

TEST(Calibration, PitchedDownCameraSeesTheFloorBelowTheCentre) {
  const Calibration cal = make_calibration(10 * kDeg);  // positive pitch: looking down
  // The optical axis meets the floor at x = 0.3 + 1 / tan(10 deg).
  const double hit = 0.3 + 1.0 / std::tan(10 * kDeg);
  const Vec2 axis = project_base(cal, Vec3(hit, 0.0, 0.0));
  EXPECT_NEAR(axis.x(), cal.camera.cx, 1e-9);
  EXPECT_NEAR(axis.y(), cal.camera.cy, 1e-9);
  // A floor point closer than that is seen below the centre: it is atan(1 / 2.7) below the
  // horizon, i.e. atan(1 / 2.7) - 10 deg below the optical axis.
  const Vec2 near_floor = project_base(cal, Vec3(3.0, 0.0, 0.0));
  EXPECT_GT(near_floor.y(), cal.camera.cy);
  EXPECT_NEAR(near_floor.x(), cal.camera.cx, 1e-9);
  const double below = std::atan(1.0 / 2.7) - 10 * kDeg;
  EXPECT_NEAR(near_floor.y(), cal.camera.cy + 320.0 * std::tan(below), 1e-9);
  // A point at camera height far ahead is above the centre when looking down.
  const Vec2 horizon = project_base(cal, Vec3(20.0, 0.0, 1.0));
  EXPECT_LT(horizon.y(), cal.camera.cy);
  EXPECT_NEAR(horizon.y(), cal.camera.cy - 320.0 * std::tan(10 * kDeg), 1e-9);
}

TEST(Calibration, YawedCameraLooksLeft) {
  Calibration cal = make_calibration(0.0);
  cal.base_to_camera.yaw = 90 * kDeg;
  const Vec2 px = project_base(cal, Vec3(0.3, 2.0, 1.0));
  EXPECT_NEAR(px.x(), cal.camera.cx, 1e-9);
  EXPECT_NEAR(px.y(), cal.camera.cy, 1e-9);
  // What is ahead of the robot is now on the camera's right.
  const Vec2 ahead = project_base(cal, Vec3(1.3, 2.0, 1.0));
  EXPECT_GT(ahead.x(), cal.camera.cx);
}

TEST(Calibration, FindLaser) {
  Calibration cal;
  LaserSpec front;
  front.name = "front";
  LaserSpec rear;
  rear.name = "rear";
  rear.range_max = 10.0;
  cal.lasers = {front, rear};
  ASSERT_NE(cal.find_laser("rear"), nullptr);
  EXPECT_EQ(cal.find_laser("rear")->range_max, 10.0);
  EXPECT_EQ(cal.find_laser("front"), &cal.lasers[0]);
  EXPECT_EQ(cal.find_laser("side"), nullptr);
  EXPECT_EQ(cal.find_laser(""), nullptr);
}

}  // namespace
}  // namespace ctxmap::core
