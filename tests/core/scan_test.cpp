#include "ctxmap/core/scan.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

namespace ctxmap::core {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

LaserSpec spec(double min_deg, double max_deg, double inc_deg) {
  LaserSpec s;
  s.name = "front";
  s.angle_min = min_deg * kDeg;
  s.angle_max = max_deg * kDeg;
  s.angle_increment = inc_deg * kDeg;
  s.range_min = 0.5;
  s.range_max = 30.0;
  return s;
}

TEST(LaserSpec, BeamCount) {
  EXPECT_EQ(spec(-135, 135, 0.5).beam_count(), 541);
  EXPECT_EQ(spec(-135, 135, 0.25).beam_count(), 1081);
  EXPECT_EQ(spec(-90, 90, 1).beam_count(), 181);
  EXPECT_EQ(spec(0, 359, 1).beam_count(), 360);
  EXPECT_EQ(spec(-120, 120, 0.36).beam_count(), 667);  // 240 / 0.36 = 666.67 -> 666 + 1
  EXPECT_EQ(spec(10, 10, 1).beam_count(), 1);
  EXPECT_EQ(spec(10, 5, 1).beam_count(), 0);
  EXPECT_EQ(spec(-90, 90, 0).beam_count(), 0);
  EXPECT_EQ(spec(-90, 90, -1).beam_count(), 0);
  LaserSpec nan_inc = spec(-90, 90, 1);
  nan_inc.angle_increment = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(nan_inc.beam_count(), 0);
  // The last beam is at angle_max.
  const LaserSpec s = spec(-135, 135, 0.5);
  EXPECT_NEAR(s.beam_angle(0), -135 * kDeg, 1e-12);
  EXPECT_NEAR(s.beam_angle(270), 0.0, 1e-12);
  EXPECT_NEAR(s.beam_angle(s.beam_count() - 1), 135 * kDeg, 1e-12);
}

TEST(LaserSpec, IsValid) {
  const LaserSpec s = spec(-90, 90, 1);  // range (0.5, 30)
  EXPECT_TRUE(s.is_valid(1.0f));
  EXPECT_TRUE(s.is_valid(0.5001f));
  EXPECT_TRUE(s.is_valid(29.99f));
  EXPECT_FALSE(s.is_valid(0.5f));
  EXPECT_FALSE(s.is_valid(0.25f));
  EXPECT_FALSE(s.is_valid(0.0f));
  EXPECT_FALSE(s.is_valid(-1.0f));
  EXPECT_FALSE(s.is_valid(30.0f));
  EXPECT_FALSE(s.is_valid(31.0f));
  EXPECT_FALSE(s.is_valid(std::numeric_limits<float>::quiet_NaN()));
  EXPECT_FALSE(s.is_valid(std::numeric_limits<float>::infinity()));
  EXPECT_FALSE(s.is_valid(-std::numeric_limits<float>::infinity()));
}

TEST(ScanPoints, HandChecked) {
  // Beams at -90, 0, 90, 180 deg.
  LaserSpec s = spec(-90, 180, 90);
  ASSERT_EQ(s.beam_count(), 4);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const auto pts = scan_points_laser(s, {2.0f, nan, 3.0f, 1.5f});
  ASSERT_EQ(pts.size(), 3u);
  // Beam 0: 2 m at -90 deg -> (0, -2). Beam 1 dropped. Beam 2: 3 m at 90 deg -> (0, 3).
  // Beam 3: 1.5 m at 180 deg -> (-1.5, 0).
  EXPECT_NEAR(pts[0].x(), 0.0, 1e-12);
  EXPECT_NEAR(pts[0].y(), -2.0, 1e-12);
  EXPECT_NEAR(pts[1].x(), 0.0, 1e-12);
  EXPECT_NEAR(pts[1].y(), 3.0, 1e-12);
  EXPECT_NEAR(pts[2].x(), -1.5, 1e-12);
  EXPECT_NEAR(pts[2].y(), 0.0, 1e-12);
  for (const Vec3& p : pts) EXPECT_EQ(p.z(), 0.0);
}

TEST(ScanPoints, AngleAndRangeFiltering) {
  const LaserSpec s = spec(-135, 135, 0.5);
  std::vector<float> ranges(s.beam_count(), std::numeric_limits<float>::infinity());
  ranges[0] = 4.0f;     // -135 deg: (4 cos(-135), 4 sin(-135)) = (-2.828, -2.828)
  ranges[270] = 5.0f;   // 0 deg: (5, 0)
  ranges[360] = 2.0f;   // 45 deg: (1.414, 1.414)
  ranges[361] = 0.4f;   // below range_min
  ranges[362] = 30.0f;  // at range_max
  const auto pts = scan_points_laser(s, ranges);
  ASSERT_EQ(pts.size(), 3u);
  EXPECT_NEAR(pts[0].x(), -2.0 * std::sqrt(2.0), 1e-6);
  EXPECT_NEAR(pts[0].y(), -2.0 * std::sqrt(2.0), 1e-6);
  EXPECT_NEAR(pts[1].x(), 5.0, 1e-12);
  EXPECT_NEAR(pts[1].y(), 0.0, 1e-12);
  EXPECT_NEAR(pts[2].x(), std::sqrt(2.0), 1e-6);
  EXPECT_NEAR(pts[2].y(), std::sqrt(2.0), 1e-6);
  EXPECT_TRUE(scan_points_laser(s, {}).empty());
}

}  // namespace
}  // namespace ctxmap::core
