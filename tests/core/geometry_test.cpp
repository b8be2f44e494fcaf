#include "ctxmap/core/geometry.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

namespace ctxmap::core {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDeg = kPi / 180.0;

// The signed difference of two angles, wrapped, so that pi and -pi compare as equal.
double angle_diff(double a, double b) {
  return std::remainder(a - b, 2.0 * kPi);
}

void expect_pose_near(const Pose2& actual, const Pose2& expected, double tol = 1e-12) {
  EXPECT_NEAR(actual.x, expected.x, tol);
  EXPECT_NEAR(actual.y, expected.y, tol);
  EXPECT_NEAR(angle_diff(actual.theta, expected.theta), 0.0, tol)
      << "theta " << actual.theta << " vs " << expected.theta;
}

void expect_iso_near(const Iso3& actual, const Iso3& expected, double tol) {
  EXPECT_TRUE(actual.matrix().isApprox(expected.matrix(), tol)) << "actual\n"
                                                                << actual.matrix() << "\nexpected\n"
                                                                << expected.matrix();
  EXPECT_LT((actual.matrix() - expected.matrix()).cwiseAbs().maxCoeff(), tol);
}

TEST(NormalizeAngle, EdgeCases) {
  EXPECT_DOUBLE_EQ(normalize_angle(0.0), 0.0);
  EXPECT_DOUBLE_EQ(normalize_angle(kPi), kPi);   // the range is (-pi, pi]: pi stays
  EXPECT_DOUBLE_EQ(normalize_angle(-kPi), kPi);  // -pi is outside and maps to pi
  EXPECT_DOUBLE_EQ(normalize_angle(3 * kPi), kPi);
  EXPECT_DOUBLE_EQ(normalize_angle(-3 * kPi), kPi);
  EXPECT_NEAR(normalize_angle(2 * kPi), 0.0, 1e-15);
  EXPECT_NEAR(normalize_angle(-2 * kPi), 0.0, 1e-15);
  EXPECT_NEAR(normalize_angle(1.5 * kPi), -0.5 * kPi, 1e-15);
  EXPECT_NEAR(normalize_angle(-1.5 * kPi), 0.5 * kPi, 1e-15);
  EXPECT_NEAR(normalize_angle(kPi + 1e-9), -kPi + 1e-9, 1e-15);
  EXPECT_NEAR(normalize_angle(-kPi - 1e-9), kPi - 1e-9, 1e-15);
  EXPECT_NEAR(normalize_angle(100.0), 100.0 - 32 * kPi, 1e-12);
}

TEST(NormalizeAngle, StaysInHalfOpenRangeAndKeepsTheDirection) {
  for (double a = -50.0; a <= 50.0; a += 0.0137) {
    const double n = normalize_angle(a);
    EXPECT_GT(n, -kPi) << a;
    EXPECT_LE(n, kPi) << a;
    EXPECT_NEAR(std::cos(n), std::cos(a), 1e-12) << a;
    EXPECT_NEAR(std::sin(n), std::sin(a), 1e-12) << a;
  }
}

TEST(Pose2, ComposeByHand) {
  // a: at (1, 2) facing +y. b in a's frame: 1 m forward, 0.5 m left, turned a further 90 deg.
  const Pose2 a{1.0, 2.0, kPi / 2};
  const Pose2 b{1.0, 0.5, kPi / 2};
  // Forward of a is +y, left of a is -x: (1 - 0.5, 2 + 1) = (0.5, 3), heading 180 deg.
  expect_pose_near(a * b, Pose2{0.5, 3.0, kPi});
  // apply maps child points to the parent frame the same way.
  const Vec2 p = a.apply(Vec2(1.0, 0.5));
  EXPECT_NEAR(p.x(), 0.5, 1e-12);
  EXPECT_NEAR(p.y(), 3.0, 1e-12);
  // Heading wraps into (-pi, pi].
  const Pose2 c = Pose2{0, 0, 3 * kPi / 4} * Pose2{0, 0, kPi / 2};
  EXPECT_NEAR(c.theta, -3 * kPi / 4, 1e-12);
}

TEST(Pose2, InverseAndRelativeRoundTrip) {
  const std::vector<Pose2> poses = {
      {0, 0, 0}, {1.0, -2.0, 0.3}, {-3.5, 0.25, -2.9}, {10.0, 4.0, kPi}, {0.1, 0.2, -kPi / 2}};
  for (const Pose2& a : poses) {
    expect_pose_near(a * a.inverse(), Pose2{});
    expect_pose_near(a.inverse() * a, Pose2{});
    expect_pose_near(a.inverse().inverse(), a);
    for (const Pose2& b : poses) {
      // a * relative(a, b) == b, and relative is a^-1 * b.
      const Pose2 r = relative(a, b);
      expect_pose_near(a * r, b, 1e-11);
      expect_pose_near(r, a.inverse() * b);
      // The inverse maps parent points back into the child frame.
      const Vec2 q(0.7, -1.3);
      const Vec2 back = a.inverse().apply(a.apply(q));
      EXPECT_NEAR(back.x(), q.x(), 1e-12);
      EXPECT_NEAR(back.y(), q.y(), 1e-12);
    }
  }
  // Hand-computed: a robot at (2, 0) facing +y moved to (2, 1) facing -x: 1 m forward, turned left.
  expect_pose_near(relative(Pose2{2, 0, kPi / 2}, Pose2{2, 1, kPi}), Pose2{1, 0, kPi / 2});
}

TEST(Pose2, MatchesIso3) {
  const Pose2 a{1.5, -0.5, 2.0};
  const Pose2 b{-0.3, 0.8, -1.2};
  const Iso3 ab = a.to_iso3() * b.to_iso3();
  expect_pose_near(to_pose2(ab), a * b);
  expect_pose_near(to_pose2(a.to_iso3()), a);
  EXPECT_NEAR(a.to_iso3().translation().z(), 0.0, 0.0);
  const Vec3 p = a.to_iso3() * Vec3(0.4, 0.9, 0.0);
  const Vec2 q = a.apply(Vec2(0.4, 0.9));
  EXPECT_NEAR(p.x(), q.x(), 1e-12);
  EXPECT_NEAR(p.y(), q.y(), 1e-12);
  // to_pose2 drops roll and pitch but keeps the heading of the x axis.
  const XyzRpy tilted{1, 2, 3, 0.2, -0.3, 0.7};
  expect_pose_near(to_pose2(tilted.to_iso3()), Pose2{1, 2, 0.7});
}

TEST(Interpolate, LinearAndShortestArc) {
  const Pose2 a{0, 0, 0.2};
  const Pose2 b{2, -4, 0.6};
  expect_pose_near(interpolate(a, b, 0.0), a);
  expect_pose_near(interpolate(a, b, 1.0), b);
  expect_pose_near(interpolate(a, b, 0.25), Pose2{0.5, -1.0, 0.3});
}

TEST(Interpolate, AcrossThePiWrap) {
  // 170 deg -> -170 deg is a 20 deg turn through 180, not a 340 deg turn through 0.
  const Pose2 a{0, 0, 170 * kDeg};
  const Pose2 b{1, 0, -170 * kDeg};
  expect_pose_near(interpolate(a, b, 0.25), Pose2{0.25, 0, 175 * kDeg});
  expect_pose_near(interpolate(a, b, 0.5), Pose2{0.5, 0, kPi});
  expect_pose_near(interpolate(a, b, 0.75), Pose2{0.75, 0, -175 * kDeg});
  const double mid = interpolate(a, b, 0.5).theta;
  EXPECT_GT(mid, -kPi);
  EXPECT_LE(mid, kPi);
  // And the other way round.
  expect_pose_near(interpolate(b, a, 0.25), Pose2{0.75, 0, -175 * kDeg});
}

TEST(RotationRpy, FollowsRep103) {
  const double a = 0.3;
  // Positive pitch tilts the x axis down.
  const Vec3 x_pitched = rotation_rpy(0, a, 0) * Vec3::UnitX();
  EXPECT_LT(x_pitched.z(), 0.0);
  EXPECT_NEAR(x_pitched.x(), std::cos(a), 1e-15);
  EXPECT_NEAR(x_pitched.z(), -std::sin(a), 1e-15);
  // Positive yaw turns x towards +y (left).
  const Vec3 x_yawed = rotation_rpy(0, 0, a) * Vec3::UnitX();
  EXPECT_NEAR(x_yawed.y(), std::sin(a), 1e-15);
  // Positive roll lifts the y axis (left) up.
  const Vec3 y_rolled = rotation_rpy(a, 0, 0) * Vec3::UnitY();
  EXPECT_NEAR(y_rolled.z(), std::sin(a), 1e-15);
  // Order: R = Rz(yaw) * Ry(pitch) * Rx(roll).
  const Eigen::Matrix3d r = rotation_rpy(0.1, 0.2, 0.3);
  const Eigen::Matrix3d expected =
      rotation_rpy(0, 0, 0.3) * rotation_rpy(0, 0.2, 0) * rotation_rpy(0.1, 0, 0);
  EXPECT_TRUE(r.isApprox(expected, 1e-15));
  // Yaw 90 then pitch 90: the x axis points straight down.
  const Vec3 down = rotation_rpy(0, kPi / 2, kPi / 2) * Vec3::UnitX();
  EXPECT_NEAR(down.z(), -1.0, 1e-15);
}

TEST(XyzRpy, RoundTripThroughIso3) {
  const std::vector<XyzRpy> cases = {
      {0, 0, 0, 0, 0, 0},
      {0.3, -0.1, 1.0, 0.0, 10 * kDeg, 0.0},
      {1, 2, 3, 0.4, -0.7, 2.5},
      {-1, 0.5, 0, -3.0, 1.2, -3.1},
      {0, 0, 0, 0.1, 89.9 * kDeg, 0.2},
      {0, 0, 0, 0.1, -89.9 * kDeg, 0.2},
  };
  for (const XyzRpy& p : cases) {
    const XyzRpy q = XyzRpy::from_iso3(p.to_iso3());
    EXPECT_NEAR(q.x, p.x, 1e-15);
    EXPECT_NEAR(q.y, p.y, 1e-15);
    EXPECT_NEAR(q.z, p.z, 1e-15);
    EXPECT_NEAR(angle_diff(q.roll, p.roll), 0.0, 1e-9);
    EXPECT_NEAR(q.pitch, p.pitch, 1e-9);
    EXPECT_NEAR(angle_diff(q.yaw, p.yaw), 0.0, 1e-9);
    expect_iso_near(q.to_iso3(), p.to_iso3(), 1e-12);
  }
}

TEST(XyzRpy, NearAndAtGimbalLockReproducesTheRotation) {
  // At pitch = +-90 deg roll and yaw are not separable; the angles may differ but the transform
  // they describe must be the same one.
  for (double sign : {1.0, -1.0}) {
    for (double off : {0.0, 1e-15, 1e-12, 1e-10, 1e-9, 1e-8, 1e-7, 1e-5}) {
      for (double roll : {0.0, 0.3, -2.0}) {
        for (double yaw : {0.0, 0.5, 3.0}) {
          const XyzRpy p{0.1, 0.2, 0.3, roll, sign * (kPi / 2 - off), yaw};
          const XyzRpy q = XyzRpy::from_iso3(p.to_iso3());
          EXPECT_TRUE(std::isfinite(q.roll) && std::isfinite(q.pitch) && std::isfinite(q.yaw));
          EXPECT_NEAR(q.pitch, p.pitch, 1e-7);
          SCOPED_TRACE(testing::Message()
                       << "pitch " << p.pitch << " roll " << roll << " yaw " << yaw << " -> "
                       << q.roll << " " << q.pitch << " " << q.yaw);
          expect_iso_near(q.to_iso3(), p.to_iso3(), 1e-12);
        }
      }
    }
  }
}

}  // namespace
}  // namespace ctxmap::core
