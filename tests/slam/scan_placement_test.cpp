// Placement of the scans between integrated ones: the odometry guess, and matching against the map
// of the integrated scans on a simulated hall, checked against the true poses.
#include "ctxmap/slam/scan_placement.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "ctxmap/eval/trajectory_metrics.hpp"
#include "ctxmap/io/recording.hpp"
#include "ctxmap/sim/recorder.hpp"
#include "ctxmap/slam/input.hpp"
#include "ctxmap/slam/particle_filter.hpp"
#include "ctxmap/slam/slam_config.hpp"
#include "temp_dir.hpp"

namespace ctxmap::slam {
namespace {

TEST(ScanPlacement, GuessSpreadsTheOdometryDriftOverTheGap) {
  LaserFrame a, mid, b;
  a.stamp_ns = 0;
  mid.stamp_ns = 250;
  b.stamp_ns = 1000;
  a.odom = {0, 0, 0};
  mid.odom = {0.25, 0, 0};
  b.odom = {1.0, 0, 0};
  // The filter corrected b by 8 cm sideways and 0.04 rad: a quarter of the way, a quarter of it.
  const core::Pose2 pa{0, 0, 0}, pb{1.0, 0.08, 0.04};
  const core::Pose2 g = interpolated_guess(mid, a, pa, &b, &pb);
  const core::Pose2 backward = pb * core::relative(b.odom, mid.odom);
  EXPECT_NEAR(g.x, 0.75 * 0.25 + 0.25 * backward.x, 1e-12);
  EXPECT_NEAR(g.y, 0.25 * backward.y, 1e-12);
  EXPECT_NEAR(g.theta, 0.01, 1e-12);
  // No integrated scan after it: the odometry from a.
  const core::Pose2 f = interpolated_guess(mid, a, pa, nullptr, nullptr);
  EXPECT_NEAR(f.x, 0.25, 1e-12);
  EXPECT_NEAR(f.y, 0.0, 1e-12);
}

struct Errors {
  double position = 0, heading = 0;  // RMS over the scans between integrated ones
};

// Errors of the non-integrated frames against the truth, in the frame of the integrated poses'
// best rigid alignment to the truth (the same for both trajectories compared).
Errors in_between_errors(const core::Trajectory& est, const std::vector<core::Pose2>& truth,
                         const std::vector<bool>& integrated, const core::Pose2& align) {
  Errors e;
  int n = 0;
  for (std::size_t i = 0; i < est.size(); ++i) {
    if (integrated[i]) continue;
    const core::Pose2 p = align * est[i].pose;
    e.position += (p.translation() - truth[i].translation()).squaredNorm();
    e.heading += std::pow(core::normalize_angle(p.theta - truth[i].theta), 2);
    ++n;
  }
  return {std::sqrt(e.position / n), std::sqrt(e.heading / n)};
}

TEST(ScanPlacement, MatchingBeatsComposedOdometryOnASimulatedHall) {
  const std::string yaml = R"(name: placement
seed: 3
hall: {size_x: 10, size_y: 7, height: 3}
objects:
  - {id: 1, class: shelf, movability: immovable, prefab: shelf, pose: {x: 3.0, y: 6.2}}
  - {id: 2, class: pallet, movability: movable, prefab: euro_pallet, pose: {x: 7.5, y: 1.2, yaw: 0.3}}
  - {id: 3, class: box, movability: movable, prefab: box, pose: {x: 5.0, y: 3.5}}
robot:
  camera_rate_hz: 0.2
  camera: {width: 64, height: 48}
  odometry: {scale_error_std: 0.02, heading_bias: 0.02, heading_drift_noise: 0.02, rotation_noise: 0.04}
route:
  speed: 0.6
  turn_rate: 0.6
  waypoints: [{x: 1.5, y: 1.5}, {x: 8.5, y: 2.0}, {x: 8.0, y: 5.0}, {x: 2.0, y: 4.5}, {x: 1.5, y: 1.5}]
)";
  const ctxmap::testing::TempDir tmp("placement");
  sim::SimulateOptions o;
  o.out = tmp / "rec";
  sim::simulate(sim::parse_scene(yaml, "placement.yaml"), o);
  const io::Recording rec = io::Recording::open(tmp / "rec");
  const auto frames = frames_from_recording(rec);
  const auto& truth = rec.ground_truth()->poses;
  ASSERT_EQ(frames.size(), truth.size());

  SlamConfig config;
  config.particles = 10;
  ParticleFilter filter(config);
  std::vector<bool> integrated;
  for (const auto& f : frames) integrated.push_back(filter.add_frame(f));
  const core::Trajectory composed = filter.trajectory();
  PlacementStats stats;
  const core::Trajectory placed = place_scans(frames, composed, integrated, config, &stats);

  std::vector<core::Vec2> e, r;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    if (!integrated[i]) continue;
    EXPECT_EQ(placed[i].pose, composed[i].pose);  // integrated scans keep their pose
    e.push_back(composed[i].pose.translation());
    r.push_back(truth[i].translation());
  }
  const core::Pose2 align = eval::align_rigid_2d(e, r);
  const Errors before = in_between_errors(composed, truth, integrated, align);
  const Errors after = in_between_errors(placed, truth, integrated, align);
  std::printf(
      "in-between scans (%d, %d matched): composed %.4f m %.5f rad, placed %.4f m %.5f rad\n",
      stats.placed, stats.matched, before.position, before.heading, after.position, after.heading);
  EXPECT_GT(stats.placed, 5 * static_cast<int>(e.size()));
  EXPECT_GE(stats.matched, 0.9 * stats.placed);
  EXPECT_LT(after.heading, 0.5 * before.heading);
  EXPECT_LT(after.position, before.position);
}

}  // namespace
}  // namespace ctxmap::slam
