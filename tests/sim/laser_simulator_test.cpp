#include "ctxmap/sim/laser_simulator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "sim_test_util.hpp"

namespace ctxmap::sim {
namespace {

class LaserSimulatorTest : public ::testing::Test {
 protected:
  Scene scene = parse_scene(testing::simple_scene_yaml(), "simple.yaml");
  World world{scene};
  LaserSimSpec spec = [] {
    LaserSimSpec s;
    s.name = "l";
    s.fov_deg = 360.0;
    s.resolution_deg = 1.0;
    s.range_max = 30.0;
    return s;
  }();
  core::Rng rng{1};
};

TEST_F(LaserSimulatorTest, RangesEqualAnalyticDistancesToWallsBoxAndCylinder) {
  const LaserSimulator laser(world, spec);
  // Laser at (5, 4) at height 0.3: the box face y = 3 lies 1 m in -y, the cylinder (r 0.3 at
  // y = 6) 1.7 m in +y, the walls x = 0 and x = 10 lie 5 m away.
  core::Iso3 pose = core::Iso3::Identity();
  pose.translation() = core::Vec3(5.0, 4.0, 0.3);
  const SimulatedScan s = laser.scan(pose, rng, /*noise=*/false);
  const auto& ls = laser.spec();
  auto beam = [&](double deg) {
    return static_cast<int>(
        std::lround((deg * std::numbers::pi / 180.0 - ls.angle_min) / ls.angle_increment));
  };
  EXPECT_NEAR(s.ranges[beam(0)], 5.0, 1e-5);    // east wall x = 10
  EXPECT_NEAR(s.ranges[beam(180)], 5.0, 1e-5);  // west wall x = 0
  EXPECT_NEAR(s.ranges[beam(-90)], 1.0, 1e-5);  // box face y = 3
  EXPECT_NEAR(s.ranges[beam(90)], 1.7, 1e-5);   // cylinder front at y = 5.7
  EXPECT_EQ(s.ids[beam(-90)], 1);
  EXPECT_EQ(s.ids[beam(90)], 2);
  EXPECT_EQ(s.ids[beam(0)], 0);
  // Oblique beams onto the east wall: range = 5 / cos(angle).
  for (double deg : {10.0, 20.0, 30.0, -25.0}) {
    EXPECT_NEAR(s.ranges[beam(deg)], 5.0 / std::cos(deg * std::numbers::pi / 180.0), 1e-5) << deg;
  }
  // The box edge: a beam at -45 deg from (5, 4) reaches y = 3 at x = 6, beyond the box (x <= 5.5),
  // so it passes the box and hits the south wall y = 0 at distance 4 * sqrt(2).
  EXPECT_NEAR(s.ranges[beam(-45)], 4.0 * std::sqrt(2.0), 1e-5);
  // -30 deg hits the box face y = 3 at x = 5 + 1 / tan(30 deg) = 6.73 > 5.5: also misses the box.
  // -70 deg: x = 5 + 1/tan(70) = 5.364 <= 5.5, on the box face: range 1 / sin(70 deg).
  EXPECT_NEAR(s.ranges[beam(-70)], 1.0 / std::sin(70 * std::numbers::pi / 180.0), 1e-5);
  EXPECT_EQ(s.ids[beam(-70)], 1);
}

TEST_F(LaserSimulatorTest, CylinderRangeMatchesCircleIntersection) {
  const LaserSimulator laser(world, spec);
  core::Iso3 pose = core::Iso3::Identity();
  pose.translation() = core::Vec3(5.0, 4.0, 0.3);
  const SimulatedScan s = laser.scan(pose, rng, false);
  const auto& ls = laser.spec();
  // Beam at angle a from (5, 4) towards the circle centred (5, 6), r = 0.3: solve |o + t d - c| =
  // r.
  for (double deg : {85.0, 88.0, 92.0, 95.0}) {
    const double a = deg * std::numbers::pi / 180.0;
    const double dx = std::cos(a), dy = std::sin(a);
    const double ox = 0.0, oy = -2.0;  // origin relative to the centre
    const double b = ox * dx + oy * dy, c = ox * ox + oy * oy - 0.09;
    const double t = -b - std::sqrt(b * b - c);
    const int i = static_cast<int>(std::lround((a - ls.angle_min) / ls.angle_increment));
    EXPECT_NEAR(s.ranges[i], t, 1e-5) << deg;
  }
}

TEST_F(LaserSimulatorTest, BeamsAboveAnObjectPassOverIt) {
  const LaserSimulator laser(world, spec);
  core::Iso3 pose = core::Iso3::Identity();
  pose.translation() = core::Vec3(5.0, 4.0, 1.5);  // above the 1 m box, below the 2 m pillar
  const SimulatedScan s = laser.scan(pose, rng, false);
  const auto& ls = laser.spec();
  const int south =
      static_cast<int>(std::lround((-std::numbers::pi / 2 - ls.angle_min) / ls.angle_increment));
  EXPECT_NEAR(s.ranges[south], 4.0, 1e-5);
  EXPECT_EQ(s.ids[south], 0);
}

TEST_F(LaserSimulatorTest, NoiseHasConfiguredSpreadAndOutOfRangeIsInfinite) {
  spec.noise_std = 0.02;
  spec.dropout_prob = 0.0;
  spec.range_max = 4.0;
  const LaserSimulator laser(world, spec);
  core::Iso3 pose = core::Iso3::Identity();
  pose.translation() = core::Vec3(5.0, 4.0, 0.3);
  const auto& ls = laser.spec();
  const int south =
      static_cast<int>(std::lround((-std::numbers::pi / 2 - ls.angle_min) / ls.angle_increment));
  const int east = static_cast<int>(std::lround(-ls.angle_min / ls.angle_increment));
  double sum = 0, sum2 = 0;
  const int n = 2000;
  for (int k = 0; k < n; ++k) {
    const SimulatedScan s = laser.scan(pose, rng);
    const double e = s.ranges[south] - 1.0;
    sum += e;
    sum2 += e * e;
    EXPECT_TRUE(std::isinf(s.ranges[east]));  // the east wall is 5 m away, beyond range_max
  }
  EXPECT_NEAR(sum / n, 0.0, 0.002);
  EXPECT_NEAR(std::sqrt(sum2 / n), 0.02, 0.002);
}

TEST(LaserSpecConversion, FovAndResolutionGiveSymmetricBeams) {
  LaserSimSpec s;
  s.fov_deg = 270.0;
  s.resolution_deg = 0.5;
  const core::LaserSpec l = to_laser_spec(s);
  EXPECT_EQ(l.beam_count(), 541);
  EXPECT_NEAR(l.angle_min, -135.0 * std::numbers::pi / 180.0, 1e-12);
  EXPECT_NEAR(l.angle_max, 135.0 * std::numbers::pi / 180.0, 1e-12);
}

}  // namespace
}  // namespace ctxmap::sim
