// The filter against ground truth from the simulator: a corridor loop (the case where dead
// reckoning fails and loop consistency matters) and the demo hall, and against the real Intel log.
#include "ctxmap/slam/particle_filter.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "ctxmap/eval/trajectory_metrics.hpp"
#include "ctxmap/io/carmen.hpp"
#include "ctxmap/io/poses_csv.hpp"
#include "ctxmap/io/recording.hpp"
#include "ctxmap/sim/recorder.hpp"
#include "ctxmap/slam/input.hpp"
#include "ctxmap/slam/run_slam.hpp"
#include "demo_recording.hpp"
#include "temp_dir.hpp"

namespace ctxmap::slam {
namespace {

namespace fs = std::filesystem;

// Root-mean-square position error after the best rigid 2D alignment (independent of the
// evaluation module, so the two check each other).
double ate_rmse(const core::Trajectory& est, const std::vector<core::Pose2>& truth) {
  const std::size_t n = est.size();
  core::Vec2 me = core::Vec2::Zero(), mt = core::Vec2::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    me += est[i].pose.translation();
    mt += truth[i].translation();
  }
  me /= n, mt /= n;
  double sxx = 0, sxy = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const core::Vec2 a = est[i].pose.translation() - me, b = truth[i].translation() - mt;
    sxx += a.dot(b);
    sxy += a.x() * b.y() - a.y() * b.x();
  }
  const double th = std::atan2(sxy, sxx), c = std::cos(th), s = std::sin(th);
  double sum = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const core::Vec2 a = est[i].pose.translation() - me;
    const core::Vec2 aligned(c * a.x() - s * a.y() + mt.x(), s * a.x() + c * a.y() + mt.y());
    sum += (aligned - truth[i].translation()).squaredNorm();
  }
  return std::sqrt(sum / n);
}

core::Trajectory odometry_of(const std::vector<LaserFrame>& frames) {
  core::Trajectory t;
  for (const auto& f : frames) t.push_back({f.index, f.stamp_ns, f.odom});
  return t;
}

TEST(ParticleFilter, CorridorLoopBeatsDeadReckoningByAWideMargin) {
  // A ring corridor around a block of offices, driven once round and a bit further, with strong
  // odometry drift.
  const std::string yaml = R"(name: corridor_loop
seed: 11
hall:
  size_x: 14.0
  size_y: 10.0
  height: 3.0
  walls:
    - {from: [2.5, 2.5], to: [11.5, 2.5], thickness: 0.2}
    - {from: [11.5, 2.5], to: [11.5, 7.5], thickness: 0.2}
    - {from: [11.5, 7.5], to: [2.5, 7.5], thickness: 0.2}
    - {from: [2.5, 7.5], to: [2.5, 2.5], thickness: 0.2}
    - {from: [6.0, 0.0], to: [6.0, 0.6], thickness: 0.3}
    - {from: [9.0, 10.0], to: [9.0, 9.3], thickness: 0.3}
objects:
  - {id: 1, class: box, movability: movable, prefab: box, pose: {x: 4.0, y: 0.5}}
  - {id: 2, class: shelf, movability: immovable, prefab: shelf, pose: {x: 7.5, y: 9.4}}
  - {id: 3, class: container, movability: movable, prefab: container, pose: {x: 13.3, y: 5.0, yaw: 1.57}}
robot:
  camera_rate_hz: 0.2
  camera: {width: 64, height: 48}
  odometry: {scale_error_std: 0.02, heading_bias: 0.02, heading_drift_noise: 0.02, rotation_noise: 0.04}
route:
  speed: 0.6
  turn_rate: 0.6
  waypoints: [{x: 1.2, y: 1.2}, {x: 12.8, y: 1.2}, {x: 12.8, y: 8.8}, {x: 1.2, y: 8.8}, {x: 1.2, y: 1.2}, {x: 8.0, y: 1.2}]
)";
  const ctxmap::testing::TempDir tmp("corridor");
  const fs::path dir = tmp / "rec";
  sim::SimulateOptions o;
  o.out = dir;
  sim::simulate(sim::parse_scene(yaml, "corridor.yaml"), o);
  const io::Recording rec = io::Recording::open(dir);
  const auto frames = frames_from_recording(rec);
  const SlamResult r = run_slam(frames, SlamConfig{});
  const auto& truth = rec.ground_truth()->poses;
  const double slam_ate = ate_rmse(r.trajectory, truth);
  const double odom_ate = ate_rmse(odometry_of(frames), truth);
  std::printf("corridor loop: SLAM ATE %.3f m, dead reckoning %.3f m\n", slam_ate, odom_ate);
  EXPECT_LT(slam_ate, 0.1);
  EXPECT_LT(slam_ate * 5, odom_ate);
  EXPECT_GT(r.stats.processed, 20);
}

TEST(ParticleFilter, DemoHallTrajectoryWithinFiveCentimetres) {
  const io::Recording rec = io::Recording::open(ctxmap::testing::demo_recording());
  const SlamResult r = run_slam(frames_from_recording(rec), SlamConfig{});
  ASSERT_EQ(r.trajectory.size(), rec.frames().size());
  const double ate = ate_rmse(r.trajectory, rec.ground_truth()->poses);
  std::printf("demo hall: SLAM ATE %.4f m\n", ate);
  EXPECT_LT(ate, 0.05);
}

TEST(ParticleFilter, SameSeedSameTrajectory) {
  const io::Recording rec = io::Recording::open(ctxmap::testing::demo_recording());
  auto frames = frames_from_recording(rec);
  frames.resize(200);
  SlamConfig c;
  c.particles = 8;
  c.threads = 1;
  const auto a = run_slam(frames, c).trajectory;
  c.threads = 2;
  const auto b = run_slam(frames, c).trajectory;
  EXPECT_EQ(a, b);  // threads change the schedule, never the result
}

TEST(ParticleFilter, IntelRelationErrorMatchesTheReference) {
  const fs::path dir = fs::path(CTXMAP_SHARED_DATA_DIR) / "slam" / "intel";
  if (!fs::exists(dir / "intel-noisy-odom.log")) GTEST_SKIP() << "no shared Intel data at " << dir;
  const auto frames = frames_from_carmen(io::read_carmen(dir / "intel-noisy-odom.log"));
  const SlamResult r = run_slam(frames, SlamConfig{});
  const auto relations = eval::read_relations(dir / "intel.relations", 976052857.3977);
  const auto ours = eval::evaluate_relations(eval::TimedTrajectory(r.trajectory), relations);
  const auto ref = eval::evaluate_relations(
      eval::TimedTrajectory(io::read_trajectory(dir / "intel-reference.poses")), relations);
  std::printf("intel: ours %.4f m %.3f deg, reference %.4f m %.3f deg (%zu relations)\n",
              ours.trans_mean, ours.rot_mean * 180 / M_PI, ref.trans_mean,
              ref.rot_mean * 180 / M_PI, ours.used);
  EXPECT_EQ(ours.used, ref.used);
  EXPECT_LE(ours.trans_mean, 1.05 * ref.trans_mean);
  EXPECT_LE(ours.rot_mean, 1.05 * ref.rot_mean);
}

}  // namespace
}  // namespace ctxmap::slam
