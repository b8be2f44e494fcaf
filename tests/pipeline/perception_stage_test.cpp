// Segment and cluster stages on the demo hall with the oracles for poses and masks: artifacts on
// disk, and what the clustering keeps right even when its grouping is incomplete.
#include "ctxmap/pipeline/perception_stage.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "ctxmap/perception/mask_io.hpp"
#include "ctxmap/pipeline/ground_truth.hpp"
#include "ctxmap/pipeline/slam_stage.hpp"
#include "ctxmap/slam/input.hpp"
#include "demo_recording.hpp"
#include "true_trajectory.hpp"

namespace ctxmap::pipeline {
namespace {

namespace fs = std::filesystem;

TEST(PerceptionStage, OracleMasksAndPosesGivePureClusters) {
  const io::Recording rec = io::Recording::open(ctxmap::testing::demo_recording());
  const core::Trajectory poses = ctxmap::testing::true_trajectory(rec);
  PerceptionConfig pc;
  pc.segmentation.backend = "oracle";
  std::random_device rd;
  const fs::path run = fs::temp_directory_path() / ("ctxmap-perception-" + std::to_string(rd()));
  const SegmentStageSummary s = run_segment_stage(rec, poses, pc, run);
  EXPECT_GE(s.keyframes, 60);
  EXPECT_LE(s.keyframes, 100);
  ASSERT_TRUE(s.mask_quality.has_value());
  EXPECT_DOUBLE_EQ(*s.mask_quality, 1.0);
  EXPECT_GE(*s.correspondence_after, *s.correspondence_before);
  for (const char* f : {"keyframes.csv", "observations.json", "perception_metrics.json"})
    EXPECT_TRUE(fs::exists(run / f)) << f;
  const auto observations = read_observations(run / "observations.json");
  EXPECT_EQ(static_cast<int>(observations.size()), s.observations);
  const auto first_masks = perception::read_frame_masks(run / "masks" / "000000.json");
  EXPECT_FALSE(first_masks.masks.empty());

  // The occupancy grid from the same poses, for the free-space step, as `ctxmap slam --oracle`
  // leaves it in a run.
  SlamStageOptions so;
  so.source = PoseSource::kOracle;
  so.ground_truth = poses;
  run_slam_stage(slam::frames_from_recording(rec), so, run);
  AssociationConfig ac;
  const ClusterStageSummary c = run_cluster_stage(ac, run);
  ASSERT_TRUE(c.metrics.has_value());
  EXPECT_GE(c.metrics->purity, 0.98);
  // The pallet jack is the exception: its laser-height parts sit under and behind its load, so the
  // overlap filter leaves it a point or two.
  EXPECT_GE(c.metrics->instances_recovered, c.metrics->true_instances - 1);
  // The bar: 95 % of the instances seen twice are exactly one cluster. Measured 19 of 20:
  // the conveyor stays in two, its two side frames seen from opposite sides 0.76 m apart with
  // the floor between them seen free through its open ends.
  EXPECT_GE(c.metrics->instances_exactly_one_cluster * 100, c.metrics->instances_seen_twice * 95);
  EXPECT_TRUE(fs::exists(run / "clusters.json"));
  // The oracle clustering is exact by construction: one cluster per instance.
  ac.backend = "oracle";
  const ClusterStageSummary o = run_cluster_stage(ac, run);
  EXPECT_EQ(o.clusters, o.metrics->instances_recovered);
  EXPECT_EQ(o.metrics->instances_exactly_one_cluster, o.metrics->instances_seen_twice);
  EXPECT_DOUBLE_EQ(o.metrics->purity, 1.0);
  fs::remove_all(run);
}

// The SLAM map's points, projected into every keyframe, label what a keyframe's own scan missed
// (sides and backs the laser saw while the camera looked elsewhere) without making the clusters
// less pure.
TEST(PerceptionStage, MapPointsAddObservationsKeepClustersPure) {
  const io::Recording rec = io::Recording::open(ctxmap::testing::demo_recording());
  const core::Trajectory poses = ctxmap::testing::true_trajectory(rec);
  std::random_device rd;
  const fs::path run = fs::temp_directory_path() / ("ctxmap-mappoints-" + std::to_string(rd()));
  SlamStageOptions so;
  so.source = PoseSource::kOracle;
  so.ground_truth = poses;
  run_slam_stage(slam::frames_from_recording(rec), so, run);
  auto points_and_metrics = [&](bool map_points) {
    PerceptionConfig pc;
    pc.segmentation.backend = "oracle";
    pc.map_points = map_points;
    run_segment_stage(rec, poses, pc, run);
    std::size_t n = 0;
    for (const auto& o : read_observations(run / "observations.json")) n += o.points.size();
    return std::pair(n, *run_cluster_stage(AssociationConfig{}, run).metrics);
  };
  const auto [scan_only, scan_metrics] = points_and_metrics(false);
  const auto [with_map, map_metrics] = points_and_metrics(true);
  EXPECT_GT(with_map, scan_only + scan_only / 4);
  EXPECT_GE(map_metrics.purity, 0.98);
  // Measured 20 of 21 against 21: more points per mask let one small instance's observations join
  // its neighbour's; more than one would be a regression.
  EXPECT_GE(map_metrics.instances_recovered, scan_metrics.instances_recovered - 1);
  fs::remove_all(run);
}

// Masks that bleed past an object's edge cover the wall behind it, and the map's wall points
// would join the object; the mask's reach down the image shows the object standing in front of
// them. Built-in segmenter, true poses; measured 2026-12-15: wall points 1973 -> 1596, object
// points 21609 -> 21309.
TEST(PerceptionStage, PointsBehindAMasksObjectDoNotJoinIt) {
  const io::Recording rec = io::Recording::open(ctxmap::testing::demo_recording());
  const core::Trajectory poses = ctxmap::testing::true_trajectory(rec);
  std::random_device rd;
  const fs::path run = fs::temp_directory_path() / ("ctxmap-reach-" + std::to_string(rd()));
  SlamStageOptions so;
  so.source = PoseSource::kOracle;
  so.ground_truth = poses;
  run_slam_stage(slam::frames_from_recording(rec), so, run);
  auto void_and_object_points = [&](double margin) {
    PerceptionConfig pc;
    pc.behind_object_margin = margin;
    run_segment_stage(rec, poses, pc, run);
    std::vector<core::Vec2> points;
    for (const auto& o : read_observations(run / "observations.json"))
      points.insert(points.end(), o.points.begin(), o.points.end());
    std::size_t walls = 0;
    for (const auto& l : label_map_points(rec, poses, points)) walls += l.void_point ? 1 : 0;
    return std::pair(walls, points.size() - walls);
  };
  const auto [walls_before, objects_before] = void_and_object_points(0.0);
  const auto [walls_after, objects_after] =
      void_and_object_points(PerceptionConfig{}.behind_object_margin);
  EXPECT_LT(walls_after, walls_before * 17 / 20);
  EXPECT_GT(objects_after, objects_before * 97 / 100);
  fs::remove_all(run);
}

TEST(PerceptionStage, MalformedObservationsNameTheFile) {
  std::random_device rd;
  const fs::path run = fs::temp_directory_path() / ("ctxmap-obs-" + std::to_string(rd()));
  fs::create_directories(run);
  std::ofstream(run / "observations.json")
      << "{\"format\": \"ctxmap-observations\", \"format_version\": 1, "
         "\"observations\": [{\"id\": 0}]}";
  try {
    read_observations(run / "observations.json");
    ADD_FAILURE() << "no error";
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("observations.json"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("observations[0]"), std::string::npos) << e.what();
  }
  fs::remove_all(run);
}

}  // namespace
}  // namespace ctxmap::pipeline
