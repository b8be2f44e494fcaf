// Segment and cluster stages on the demo hall with the oracles for poses and masks: artifacts on
// disk, and what the clustering keeps right even when its grouping is incomplete.
#include "ctxmap/pipeline/perception_stage.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <numbers>
#include <set>

#include "ctxmap/association/observation_io.hpp"
#include "ctxmap/perception/mask_io.hpp"
#include "ctxmap/pipeline/eval_stage.hpp"
#include "ctxmap/pipeline/ground_truth.hpp"
#include "ctxmap/pipeline/slam_stage.hpp"
#include "ctxmap/slam/input.hpp"
#include "demo_recording.hpp"
#include "temp_dir.hpp"
#include "true_trajectory.hpp"

namespace ctxmap::pipeline {
namespace {

namespace fs = std::filesystem;
using ctxmap::testing::TempDir;

constexpr double kTolerance = EvalStageConfig{}.tolerance_m;

// A fresh run directory in `tmp` holding the SLAM stage's artifacts made from the true poses, as
// `ctxmap slam --oracle` leaves them (map points, occupancy grid).
fs::path oracle_slam_run(const io::Recording& rec, const core::Trajectory& poses,
                         const TempDir& tmp) {
  const fs::path run = tmp / "run";
  SlamStageOptions so;
  so.source = PoseSource::kOracle;
  so.ground_truth = poses;
  run_slam_stage(slam::frames_from_recording(rec), so, run);
  return run;
}

// What the keyframe rule allows along the recorded route (frames with an image): every keyframe
// after the first moved min_translation or turned min_rotation_deg since the one before, so there
// are at most 1 + route / min_translation + turning / min_rotation_deg; and the frame before each
// keyframe had moved less than min_translation, so consecutive keyframes lie less than
// min_translation plus one frame step apart and reaching the frame farthest from the first takes
// at least reach / (min_translation + step) of them.
std::pair<double, double> keyframe_bounds(const io::Recording& rec, const core::Trajectory& poses,
                                          const perception::KeyframeConfig& kc) {
  double route = 0.0, turned_deg = 0.0, step = 0.0, reach = 0.0;
  const core::Pose2* first = nullptr;
  const core::Pose2* prev = nullptr;
  for (std::size_t f = 0; f < rec.frames().size(); ++f) {
    if (rec.frames()[f].image.empty()) continue;
    const core::Pose2& pose = poses[f].pose;
    if (prev) {
      const double d = (pose.translation() - prev->translation()).norm();
      route += d;
      step = std::max(step, d);
      turned_deg +=
          std::abs(core::normalize_angle(pose.theta - prev->theta)) * 180.0 / std::numbers::pi;
      reach = std::max(reach, (pose.translation() - first->translation()).norm());
    } else {
      first = &pose;
    }
    prev = &pose;
  }
  constexpr double kSlack = 1e-6;  // select_keyframes counts a frame on the threshold
  return {reach / (kc.min_translation + step), 1.0 + route / (kc.min_translation - kSlack) +
                                                   turned_deg / (kc.min_rotation_deg - kSlack)};
}

TEST(PerceptionStage, OracleMasksAndPosesGivePureClusters) {
  const io::Recording rec = io::Recording::open(ctxmap::testing::demo_recording());
  const core::Trajectory poses = ctxmap::testing::true_trajectory(rec);
  PerceptionConfig pc;
  pc.segmentation.backend = "oracle";
  const TempDir tmp("perception");
  const fs::path run = tmp / "run";
  const SegmentStageSummary s = run_segment_stage(rec, poses, pc, run, kTolerance);
  const auto [fewest, most] = keyframe_bounds(rec, poses, pc.keyframes);
  EXPECT_GE(s.keyframes, fewest);
  EXPECT_LE(s.keyframes, most);
  ASSERT_TRUE(s.mask_quality.has_value());
  EXPECT_DOUBLE_EQ(*s.mask_quality, 1.0);
  EXPECT_GE(*s.correspondence_after, *s.correspondence_before);
  for (const char* f : {"keyframes.csv", "observations.json", "perception_metrics.json"})
    EXPECT_TRUE(fs::exists(run / f)) << f;
  const auto observations = association::read_observations(run / "observations.json");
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
  std::cout << "oracle masks and poses: " << s.keyframes << " keyframes (rule: " << fewest << ".."
            << most << "), purity " << c.metrics->purity << "\n";
  // Regression bound; measured 1.0 (2026-12-16). Keyframes: 94 within the rule's 25..160.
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
}

// The SLAM map's points, projected into every keyframe, label what a keyframe's own scan missed
// (sides and backs the laser saw while the camera looked elsewhere) without making the clusters
// less pure.
TEST(PerceptionStage, MapPointsAddObservationsKeepClustersPure) {
  const io::Recording rec = io::Recording::open(ctxmap::testing::demo_recording());
  const core::Trajectory poses = ctxmap::testing::true_trajectory(rec);
  const TempDir tmp("mappoints");
  const fs::path run = oracle_slam_run(rec, poses, tmp);
  auto points_and_metrics = [&](bool map_points) {
    PerceptionConfig pc;
    pc.segmentation.backend = "oracle";
    pc.map_points = map_points;
    run_segment_stage(rec, poses, pc, run, kTolerance);
    std::size_t n = 0;
    for (const auto& o : association::read_observations(run / "observations.json"))
      n += o.points.size();
    return std::pair(n, *run_cluster_stage(AssociationConfig{}, run).metrics);
  };
  const auto [scan_only, scan_metrics] = points_and_metrics(false);
  const auto [with_map, map_metrics] = points_and_metrics(true);
  std::cout << "map points: " << scan_only << " -> " << with_map << " observation points, purity "
            << scan_metrics.purity << " -> " << map_metrics.purity << "\n";
  // Regression bounds; measured 2026-12-16: 9198 -> 22398 points, purity 1.0 -> 1.0.
  EXPECT_GT(with_map, scan_only + scan_only / 4);
  EXPECT_GE(map_metrics.purity, 0.98);
  // Measured 20 of 21 against 21: more points per mask let one small instance's observations join
  // its neighbour's; more than one would be a regression.
  EXPECT_GE(map_metrics.instances_recovered, scan_metrics.instances_recovered - 1);
}

// Masks that bleed past an object's edge cover the wall behind it, and the map's wall points
// would join the object; the mask's reach down the image shows the object standing in front of
// them. Built-in segmenter, true poses; measured 2026-12-15: wall points 1973 -> 1596, object
// points 21609 -> 21309.
TEST(PerceptionStage, PointsBehindAMasksObjectDoNotJoinIt) {
  const io::Recording rec = io::Recording::open(ctxmap::testing::demo_recording());
  const core::Trajectory poses = ctxmap::testing::true_trajectory(rec);
  const TempDir tmp("reach");
  const fs::path run = oracle_slam_run(rec, poses, tmp);
  auto void_and_object_points = [&](double margin) {
    PerceptionConfig pc;
    pc.behind_object_margin = margin;
    pc.split_masks = "off";  // pieces would put the wall points into observations of their own
    run_segment_stage(rec, poses, pc, run, kTolerance);
    std::vector<core::Vec2> points;
    for (const auto& o : association::read_observations(run / "observations.json"))
      points.insert(points.end(), o.points.begin(), o.points.end());
    std::size_t walls = 0;
    for (const auto& l : label_map_points(rec, poses, points, kTolerance))
      walls += l.void_point ? 1 : 0;
    return std::pair(walls, points.size() - walls);
  };
  const auto [walls_before, objects_before] = void_and_object_points(0.0);
  const auto [walls_after, objects_after] =
      void_and_object_points(PerceptionConfig{}.behind_object_margin);
  // Regression bounds against the measured values above.
  EXPECT_LT(walls_after, walls_before * 17 / 20);
  EXPECT_GT(objects_after, objects_before * 97 / 100);
}

// A mask whose points fall apart in the map becomes pieces: observations of the same mask, each
// a group no step of split_gap links to the others, each naming the columns its points land in;
// with pieces, fewer observations mix ground-truth instances.
TEST(PerceptionStage, MasksWhosePointsFallApartArePieces) {
  const io::Recording rec = io::Recording::open(ctxmap::testing::demo_recording());
  const core::Trajectory poses = ctxmap::testing::true_trajectory(rec);
  const TempDir tmp("pieces");
  const fs::path run = oracle_slam_run(rec, poses, tmp);
  // Observations mixing two instances (by the ground truth of their points).
  auto mixed_observations = [&](bool split) {
    PerceptionConfig pc;
    pc.split_masks = split ? "on" : "off";
    run_segment_stage(rec, poses, pc, run, kTolerance);
    const auto obs = association::read_observations(run / "observations.json");
    std::vector<core::Vec2> points;  // all at once: labelling reads every scan's beam ids
    for (const auto& o : obs) points.insert(points.end(), o.points.begin(), o.points.end());
    const auto labels = label_map_points(rec, poses, points, kTolerance);
    int mixed = 0;
    std::size_t next = 0;
    for (const auto& o : obs) {
      std::set<int> instances;
      for (std::size_t i = 0; i < o.points.size(); ++i, ++next)
        if (!labels[next].void_point) instances.insert(labels[next].instance);
      mixed += instances.size() > 1 ? 1 : 0;
    }
    return std::pair(mixed, obs);
  };
  const auto [mixed_whole, whole] = mixed_observations(false);
  const double gap = PerceptionConfig{}.split_gap;
  const auto [mixed_pieces, pieces] = mixed_observations(true);
  EXPECT_TRUE(splits_masks(PerceptionConfig{}));  // the built-in segmenter
  PerceptionConfig oracle_masks;
  oracle_masks.segmentation.backend = "oracle";
  EXPECT_FALSE(splits_masks(oracle_masks));
  EXPECT_LT(mixed_pieces, mixed_whole);
  for (const auto& o : whole) EXPECT_EQ(o.columns[0], -1);
  std::map<std::pair<int, int>, std::vector<const association::Observation*>> by_mask;
  for (const auto& o : pieces) by_mask[{o.frame, o.mask}].push_back(&o);
  int split_masks = 0;
  for (const auto& [key, list] : by_mask) {
    if (list.size() < 2) {
      EXPECT_EQ(list.front()->columns[0], -1);
      continue;
    }
    ++split_masks;
    for (const auto* a : list) {
      EXPECT_GE(a->columns[0], 0);
      EXPECT_LE(a->columns[0], a->columns[1]);
      EXPECT_LT(a->columns[1], rec.calibration().camera.width);
      for (const auto* b : list) {
        if (a == b) continue;
        for (const auto& p : a->points)
          for (const auto& q : b->points) ASSERT_GT((p - q).norm(), gap);
      }
    }
  }
  std::cout << "pieces: " << split_masks << " masks split, observations mixing instances "
            << mixed_whole << " -> " << mixed_pieces << "\n";
  // Regression bound; measured 2026-12-16: 180 masks split, mixing observations 83 -> 64.
  EXPECT_GT(split_masks, 10);
}

// Both stages check their config before reading anything: a struct built in code fails as a file
// would, naming the key.
TEST(PerceptionStage, StagesValidateTheirConfigFirst) {
  const fs::path nowhere = "/nonexistent/ctxmap-run";
  AssociationConfig ac;
  ac.clustering.resolution = 0.0;
  try {
    run_cluster_stage(ac, nowhere);
    ADD_FAILURE() << "no error";
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("association.resolution"), std::string::npos) << e.what();
  }
  const io::Recording rec = io::Recording::open(ctxmap::testing::demo_recording());
  PerceptionConfig pc;
  pc.split_keep = 1.5;
  try {
    run_segment_stage(rec, ctxmap::testing::true_trajectory(rec), pc, nowhere, kTolerance);
    ADD_FAILURE() << "no error";
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("perception.split_keep"), std::string::npos) << e.what();
  }
  try {
    core::read_yaml(YAML::Load("map_points: true\nsegmentation:\n  graph_scale: 3\n"), pc,
                    "cfg.yaml");
    ADD_FAILURE() << "no error";
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("cfg.yaml:3: segmentation.graph_scale:"),
              std::string::npos)
        << e.what();
  }
}

TEST(PerceptionStage, SeesOverBareMasksOnlyWithWholeObjectMasksUnlessTold) {
  PerceptionConfig c;
  EXPECT_FALSE(sees_over_bare_masks(c));  // the built-in segmenter
  c.segmentation.backend = "oracle";
  EXPECT_TRUE(sees_over_bare_masks(c));
  c.see_over_bare_masks = "off";
  EXPECT_FALSE(sees_over_bare_masks(c));
  c.segmentation.backend = "graph";
  c.see_over_bare_masks = "on";
  EXPECT_TRUE(sees_over_bare_masks(c));
}

}  // namespace
}  // namespace ctxmap::pipeline
