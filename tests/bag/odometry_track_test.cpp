#include "ctxmap/bag/odometry_track.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace ctxmap::bag {
namespace {

TEST(OdometryTrack, InterpolatesLinearlyAndByTheShortArc) {
  OdometryTrack t;
  t.add(2000, {2.0, 4.0, -3.0});  // out of order on purpose
  t.add(1000, {1.0, 2.0, 3.0});
  const auto mid = t.at(1500, 0);
  ASSERT_TRUE(mid);
  EXPECT_DOUBLE_EQ(mid->x, 1.5);
  EXPECT_DOUBLE_EQ(mid->y, 3.0);
  // 3 rad to -3 rad the short way passes through pi, not through 0.
  EXPECT_NEAR(std::abs(core::normalize_angle(mid->theta)), M_PI, 1e-9);
  EXPECT_EQ(t.at(1000, 0)->x, 1.0);
}

TEST(OdometryTrack, BeyondTheEndsOnlyWithinTheTolerance) {
  OdometryTrack t;
  t.add(1000, {1.0, 0.0, 0.0});
  t.add(2000, {2.0, 0.0, 0.0});
  EXPECT_FALSE(t.at(900, 50));
  EXPECT_EQ(t.at(960, 50)->x, 1.0);
  EXPECT_EQ(t.at(2040, 50)->x, 2.0);
  EXPECT_FALSE(t.at(2100, 50));
  EXPECT_FALSE(OdometryTrack().at(0, 1000));
}

TEST(OdometryTrack, RepeatedStampKeepsTheLastSample) {
  OdometryTrack t;
  t.add(1000, {1.0, 0.0, 0.0});
  t.add(1000, {5.0, 0.0, 0.0});
  t.add(500, {0.0, 0.0, 0.0});
  EXPECT_EQ(t.size(), 3u);
  EXPECT_EQ(t.at(1000, 0)->x, 5.0);
  EXPECT_EQ(t.first_ns(), 500);
}

}  // namespace
}  // namespace ctxmap::bag
