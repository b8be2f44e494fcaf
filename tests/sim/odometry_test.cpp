#include "ctxmap/sim/odometry.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace ctxmap::sim {
namespace {

struct Stats {
  double mean = 0, stddev = 0;
};
template <class F>
Stats sample(int n, F f) {
  double s = 0, s2 = 0;
  for (int i = 0; i < n; ++i) {
    const double v = f(i);
    s += v;
    s2 += v * v;
  }
  const double mean = s / n;
  return {mean, std::sqrt(std::max(0.0, s2 / n - mean * mean))};
}

// Drives 10 m straight in 4 cm steps (a 10 Hz frame rate at 0.4 m/s).
core::Pose2 drive_straight(OdometrySimulator& odo, double length, double step) {
  core::Pose2 prev;
  for (double x = step; x <= length + 1e-9; x += step) {
    const core::Pose2 cur{x, 0, 0};
    odo.step(prev, cur);
    prev = cur;
  }
  return odo.pose();
}

TEST(Odometry, HeadingDriftHasConfiguredBiasAndRandomWalk) {
  OdometryNoiseSpec spec;
  spec.scale_error_std = 0;
  spec.translation_noise = 0;
  spec.rotation_noise = 0;
  spec.heading_drift_noise = 0.01;  // rad / sqrt(m)
  spec.heading_bias = 0.005;        // rad / m
  const Stats st = sample(3000, [&](int i) {
    OdometrySimulator odo(spec, 1000 + i);
    return drive_straight(odo, 10.0, 0.04).theta;
  });
  EXPECT_NEAR(st.mean, 0.05, 0.002);                       // bias * 10 m
  EXPECT_NEAR(st.stddev, 0.01 * std::sqrt(10.0), 0.0025);  // sigma * sqrt(10 m)
}

TEST(Odometry, DriftStatisticsDoNotDependOnTheFrameRate) {
  OdometryNoiseSpec spec;
  spec.scale_error_std = 0;
  spec.rotation_noise = 0;
  spec.heading_bias = 0;
  const Stats coarse = sample(2000, [&](int i) {
    OdometrySimulator odo(spec, 77 + i);
    return drive_straight(odo, 8.0, 0.2).theta;
  });
  const Stats fine = sample(2000, [&](int i) {
    OdometrySimulator odo(spec, 9000 + i);
    return drive_straight(odo, 8.0, 0.02).theta;
  });
  EXPECT_NEAR(coarse.stddev, fine.stddev, 0.1 * fine.stddev + 0.002);
}

TEST(Odometry, TranslationErrorCombinesScaleErrorAndRandomWalk) {
  OdometryNoiseSpec spec;
  spec.scale_error_std = 0.02;
  spec.translation_noise = 0.01;
  spec.rotation_noise = 0;
  spec.heading_drift_noise = 0;
  spec.heading_bias = 0;
  const Stats st = sample(3000, [&](int i) {
    OdometrySimulator odo(spec, 500 + i);
    return drive_straight(odo, 10.0, 0.04).x - 10.0;
  });
  // Var = (0.02 * 10)^2 + 0.01^2 * 10.
  EXPECT_NEAR(st.mean, 0.0, 0.012);
  EXPECT_NEAR(st.stddev, std::sqrt(0.04 + 0.001), 0.015);
}

TEST(Odometry, TurningInPlaceAccumulatesRotationNoise) {
  OdometryNoiseSpec spec;
  spec.scale_error_std = 0;
  spec.translation_noise = 0;
  spec.rotation_noise = 0.02;  // rad / sqrt(rad)
  spec.heading_drift_noise = 0;
  spec.heading_bias = 0;
  const double total = 2 * std::numbers::pi;
  const Stats st = sample(3000, [&](int i) {
    OdometrySimulator odo(spec, 42 + i);
    core::Pose2 prev;
    double turned = 0;
    for (int k = 1; k <= 100; ++k) {
      const core::Pose2 cur{0, 0, core::normalize_angle(k * total / 100)};
      odo.step(prev, cur);
      prev = cur;
      turned = core::normalize_angle(odo.pose().theta - cur.theta);
    }
    return turned;
  });
  EXPECT_NEAR(st.mean, 0.0, 0.003);
  EXPECT_NEAR(st.stddev, 0.02 * std::sqrt(total), 0.005);
}

TEST(Odometry, NoiseFreeOdometryReproducesTheTrueMotion) {
  OdometryNoiseSpec spec{0, 0, 0, 0, 0};
  OdometrySimulator odo(spec, 1);
  const core::Pose2 a{2, 1, 0.3}, b{2.5, 1.2, 0.6}, c{2.7, 1.9, 1.4};
  odo.step(a, b);
  odo.step(b, c);
  const core::Pose2 expected = core::relative(a, c);
  EXPECT_NEAR(odo.pose().x, expected.x, 1e-12);
  EXPECT_NEAR(odo.pose().y, expected.y, 1e-12);
  EXPECT_NEAR(odo.pose().theta, expected.theta, 1e-12);
}

}  // namespace
}  // namespace ctxmap::sim
