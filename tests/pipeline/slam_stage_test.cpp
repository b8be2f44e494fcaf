// The geometric-mapping stage end to end on the demo hall: SLAM poses, the written artifacts, and
// a map whose occupied cells agree with the hall's true occupancy.
#include "ctxmap/pipeline/slam_stage.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "ctxmap/core/error.hpp"
#include "ctxmap/io/atomic_write.hpp"
#include "ctxmap/io/map_server.hpp"
#include "ctxmap/io/poses_csv.hpp"
#include "ctxmap/io/recording.hpp"
#include "ctxmap/sim/occupancy_truth.hpp"
#include "ctxmap/sim/world.hpp"
#include "ctxmap/slam/input.hpp"
#include "ctxmap/slam/map_export.hpp"
#include "demo_recording.hpp"
#include "temp_dir.hpp"
#include "true_trajectory.hpp"

namespace ctxmap::pipeline {
namespace {

namespace fs = std::filesystem;

using ctxmap::testing::TempDir;

TEST(SlamStage, DemoHallMapAgreesWithTheTrueOccupancy) {
  const io::Recording rec = io::Recording::open(ctxmap::testing::demo_recording());
  const auto frames = slam::frames_from_recording(rec);
  SlamStageOptions options;
  options.ground_truth = ctxmap::testing::true_trajectory(rec);
  TempDir out;
  const SlamStageSummary s = run_slam_stage(frames, options, out.path());
  EXPECT_EQ(s.source, "slam");
  for (const char* f :
       {"poses.csv", "gm_points.csv", "map.yaml", "map.pgm", "map.png", "slam_summary.json"})
    EXPECT_TRUE(fs::exists(out.path() / f)) << f;
  const core::Trajectory est = io::read_trajectory(out.path() / "poses.csv");
  ASSERT_EQ(est.size(), rec.frames().size());
  const io::MapServerMap map = io::read_map_server(out.path() / "map.yaml");
  EXPECT_DOUBLE_EQ(map.resolution, 0.05);

  // The map frame is the first pose's; bring the estimate into the world frame by that anchor and
  // rebuild the grid there, so its cells line up with the simulator's truth.
  const core::Pose2 world_from_map =
      options.ground_truth->front().pose * est.front().pose.inverse();
  core::Trajectory in_world = est;
  for (auto& p : in_world) p.pose = world_from_map * p.pose;
  const slam::OccupancyGrid g = slam::build_occupancy_grid(frames, in_world, options.grid);
  const sim::World world(sim::load_scene(ctxmap::testing::demo_scene_path()));
  const double z = rec.calibration().lasers.front().extrinsics.z;
  const cv::Mat truth = sim::true_occupancy(world, z, z, g.origin_x(), g.origin_y(), g.resolution(),
                                            g.width(), g.height());
  long occupied = 0, near_truth = 0;
  for (int cy = 0; cy < g.height(); ++cy)
    for (int cx = 0; cx < g.width(); ++cx) {
      if (g.state(cx, cy) != slam::CellState::kOccupied) continue;
      ++occupied;
      bool ok = false;
      for (int dy = -1; dy <= 1 && !ok; ++dy)
        for (int dx = -1; dx <= 1 && !ok; ++dx)
          ok = g.contains(cx + dx, cy + dy) && truth.at<std::uint8_t>(cy + dy, cx + dx);
      near_truth += ok;
    }
  ASSERT_GT(occupied, 1000);
  const double agreement = double(near_truth) / occupied;
  std::printf("SLAM map: %ld occupied cells, %.4f within one cell of true occupancy\n", occupied,
              agreement);
  EXPECT_GE(agreement, 0.95);
}

TEST(SlamStage, OracleAndPoseFileSkipTheFilter) {
  const io::Recording rec = io::Recording::open(ctxmap::testing::demo_recording());
  const auto frames = slam::frames_from_recording(rec);
  SlamStageOptions options;
  options.ground_truth = ctxmap::testing::true_trajectory(rec);
  options.source = PoseSource::kOracle;
  TempDir a, b;
  EXPECT_EQ(run_slam_stage(frames, options, a.path()).source, "oracle");
  const core::Trajectory oracle = io::read_trajectory(a.path() / "poses.csv");
  EXPECT_EQ(oracle.front().pose, rec.ground_truth()->poses.front());
  // The oracle's poses fed back as a file give the same poses.
  options.source = PoseSource::kFile;
  options.poses_file = a.path() / "poses.csv";
  run_slam_stage(frames, options, b.path());
  EXPECT_EQ(io::read_trajectory(b.path() / "poses.csv"), oracle);
}

TEST(SlamStage, PosesByTimeWhenIndicesDoNotMatch) {
  std::vector<slam::LaserFrame> frames(3);
  for (int i = 0; i < 3; ++i) {
    frames[i].index = 10 + i;
    frames[i].stamp_ns = 1'000'000'000LL * (i + 1);
  }
  const core::Trajectory given = {{0, 500'000'000, {0, 0, 0}}, {1, 4'000'000'000, {3.5, 0, 0}}};
  const core::Trajectory p = poses_for_frames(frames, given, "given.csv");
  ASSERT_EQ(p.size(), 3u);
  EXPECT_NEAR(p[0].pose.x, 0.5, 1e-9);  // 1 s: 0.5 s into a 3.5 s span of 3.5 m
  EXPECT_NEAR(p[2].pose.x, 2.5, 1e-9);
  EXPECT_EQ(p[1].index, 11);
  const core::Trajectory short_span = {{0, 0, {0, 0, 0}}, {1, 1'500'000'000, {1, 0, 0}}};
  EXPECT_THROW(poses_for_frames(frames, short_span, "short.csv"), core::Error);
}

// Three frames of one wall 2 m ahead, with their true poses as the oracle.
std::vector<slam::LaserFrame> wall_frames(SlamStageOptions& options) {
  std::vector<slam::LaserFrame> frames(3);
  core::Trajectory truth;
  for (int i = 0; i < 3; ++i) {
    frames[i].index = i;
    frames[i].stamp_ns = 100'000'000LL * i;
    frames[i].odom = {0.1 * i, 0, 0};
    for (int b = -10; b <= 10; ++b)
      frames[i].add_endpoint({core::Vec2(2.0, 0.1 * b), core::Vec2::Zero(), 0, b + 10});
    truth.push_back({i, frames[i].stamp_ns, frames[i].odom});
  }
  options.source = PoseSource::kOracle;
  options.ground_truth = truth;
  return frames;
}

TEST(SlamStage, AFailureLeavesNoOutputBehind) {
  SlamStageOptions options;
  auto frames = wall_frames(options);
  TempDir out;
  ASSERT_NO_THROW(run_slam_stage(frames, options, out.path()));
  ASSERT_TRUE(fs::exists(out.path() / "poses.csv"));
  // A pose far outside any plausible map: the grid cannot be built, after the poses are known.
  (*options.ground_truth)[2].pose.x = 1e300;
  TempDir fresh;
  EXPECT_THROW(run_slam_stage(frames, options, fresh.path() / "run"), core::Error);
  EXPECT_FALSE(fs::exists(fresh.path() / "run" / "poses.csv"));
  EXPECT_FALSE(fs::exists(fresh.path() / "run"));
  try {
    run_slam_stage(frames, options, fresh.path() / "run");
  } catch (const core::Error& e) {
    EXPECT_LT(std::string(e.what()).size(), 200u) << e.what();  // no 301-digit numbers
  }
}

TEST(SlamStage, AnUnwritableOutputFailsInOneLineAndLeavesNothing) {
  SlamStageOptions options;
  const auto frames = wall_frames(options);
  TempDir tmp;
  // Root ignores permissions; a directory below a regular file fails for everyone.
  io::write_file(tmp.path() / "file", "x");
  try {
    run_slam_stage(frames, options, tmp.path() / "file" / "run");
    ADD_FAILURE() << "no error";
  } catch (const core::Error& e) {
    EXPECT_EQ(e.location().file, (tmp.path() / "file" / "run").string());
  }
  // A write that fails half-way (here: map.png's name is taken by a directory) removes the
  // outputs already written.
  fs::create_directories(tmp.path() / "run" / "map.png" / "x");
  EXPECT_THROW(run_slam_stage(frames, options, tmp.path() / "run"), core::Error);
  for (const char* f : {"poses.csv", "gm_points.csv", "map.yaml", "map.pgm", "slam_summary.json"})
    EXPECT_FALSE(fs::exists(tmp.path() / "run" / f)) << f;
}

TEST(SlamStage, ConfigBuiltInCodeIsValidatedFirst) {
  SlamStageOptions options;
  const auto frames = wall_frames(options);
  TempDir out;
  options.grid.resolution = 0.0;
  try {
    run_slam_stage(frames, options, out.path() / "run");
    ADD_FAILURE() << "no error";
  } catch (const core::Error& e) {
    EXPECT_EQ(e.location().field, "map.resolution") << e.what();
  }
  options.grid = {};
  options.slam.particles = 0;
  try {
    run_slam_stage(frames, options, out.path() / "run");
    ADD_FAILURE() << "no error";
  } catch (const core::Error& e) {
    EXPECT_EQ(e.location().field, "slam.particles") << e.what();
  }
  EXPECT_FALSE(fs::exists(out.path() / "run"));
}

}  // namespace
}  // namespace ctxmap::pipeline
