// The geometric-mapping stage end to end on the demo hall: SLAM poses, the written artifacts, and
// a map whose occupied cells agree with the hall's true occupancy.
#include "ctxmap/pipeline/slam_stage.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <random>

#include "ctxmap/io/map_server.hpp"
#include "ctxmap/io/poses_csv.hpp"
#include "ctxmap/io/recording.hpp"
#include "ctxmap/sim/occupancy_truth.hpp"
#include "ctxmap/sim/world.hpp"
#include "ctxmap/slam/input.hpp"
#include "ctxmap/slam/map_export.hpp"
#include "demo_recording.hpp"
#include "true_trajectory.hpp"

namespace ctxmap::pipeline {
namespace {

namespace fs = std::filesystem;

struct TempDir {
  TempDir() {
    std::random_device rd;
    path = fs::temp_directory_path() /
           ("ctxmap-slamstage-" + std::to_string(rd()) + std::to_string(rd()));
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  fs::path path;
};

TEST(SlamStage, DemoHallMapAgreesWithTheTrueOccupancy) {
  const io::Recording rec = io::Recording::open(ctxmap::testing::demo_recording());
  const auto frames = slam::frames_from_recording(rec);
  SlamStageOptions options;
  options.ground_truth = ctxmap::testing::true_trajectory(rec);
  TempDir out;
  const SlamStageSummary s = run_slam_stage(frames, options, out.path);
  EXPECT_EQ(s.source, "slam");
  for (const char* f :
       {"poses.csv", "gm_points.csv", "map.yaml", "map.pgm", "map.png", "slam_summary.json"})
    EXPECT_TRUE(fs::exists(out.path / f)) << f;
  const core::Trajectory est = io::read_trajectory(out.path / "poses.csv");
  ASSERT_EQ(est.size(), rec.frames().size());
  const io::MapServerMap map = io::read_map_server(out.path / "map.yaml");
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
  EXPECT_EQ(run_slam_stage(frames, options, a.path).source, "oracle");
  const core::Trajectory oracle = io::read_trajectory(a.path / "poses.csv");
  EXPECT_EQ(oracle.front().pose, rec.ground_truth()->poses.front());
  // The oracle's poses fed back as a file give the same poses.
  options.source = PoseSource::kFile;
  options.poses_file = a.path / "poses.csv";
  run_slam_stage(frames, options, b.path);
  EXPECT_EQ(io::read_trajectory(b.path / "poses.csv"), oracle);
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

}  // namespace
}  // namespace ctxmap::pipeline
