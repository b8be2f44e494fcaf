// Map completeness on a simulated hall: the map built from the true poses holds what the laser saw,
// a run frame rotated and shifted against the world gives the same figure, and a map that lost an
// object's surface says so.
#include "ctxmap/pipeline/completeness.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <memory>

#include "ctxmap/core/error.hpp"
#include "ctxmap/io/poses_csv.hpp"
#include "ctxmap/io/true_trajectory.hpp"
#include "ctxmap/pipeline/slam_stage.hpp"
#include "ctxmap/sim/recorder.hpp"
#include "ctxmap/sim/scene.hpp"
#include "ctxmap/slam/input.hpp"
#include "ctxmap/slam/map_export.hpp"
#include "small_scene.hpp"
#include "temp_dir.hpp"

namespace ctxmap::pipeline {
namespace {

namespace fs = std::filesystem;

class Completeness : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = std::make_unique<ctxmap::testing::TempDir>("completeness");
    sim::SimulateOptions o;
    o.out = *dir_ / "rec";
    o.scene_text = ctxmap::testing::kSmallSceneYaml;
    sim::simulate(sim::parse_scene(ctxmap::testing::kSmallSceneYaml, "small.yaml"), o);
    const io::Recording rec = io::Recording::open(o.out);
    SlamStageOptions s;
    s.source = PoseSource::kOracle;
    s.ground_truth = io::true_trajectory(rec);
    run_slam_stage(slam::frames_from_recording(rec), s, *dir_ / "oracle_run");
  }
  static void TearDownTestSuite() { dir_.reset(); }

  static fs::path rec_dir() { return *dir_ / "rec"; }
  static fs::path oracle_run() { return *dir_ / "oracle_run"; }
  static CompletenessReport measure(const fs::path& run) {
    return map_completeness(io::Recording::open(rec_dir()), run, {}, {});
  }

  static std::unique_ptr<ctxmap::testing::TempDir> dir_;
};

std::unique_ptr<ctxmap::testing::TempDir> Completeness::dir_;

TEST_F(Completeness, TheMapFromTheTruePosesHoldsWhatTheLaserSaw) {
  const CompletenessReport r = measure(oracle_run());
  EXPECT_GE(r.true_pose_map.overall, 0.98);
  EXPECT_GT(r.true_pose_map.cells, 20);
  ASSERT_EQ(r.true_pose_map.classes.size(), 1u);
  EXPECT_EQ(r.true_pose_map.classes[0].name, "pallet");
  // The oracle run's GM is the true-pose map.
  EXPECT_EQ(r.run_map.cells, r.true_pose_map.cells);
  EXPECT_EQ(r.run_map.covered, r.true_pose_map.covered);
  EXPECT_EQ(r.run_gm_points, r.true_pose_gm_points);
  EXPECT_LT(r.ate.rmse, 1e-9);
}

TEST_F(Completeness, ARotatedAndShiftedRunFrameGivesTheSameFigure) {
  const core::Pose2 map_from_world{3.0, -2.0, 0.8};
  auto poses = io::read_trajectory(oracle_run() / "poses.csv");
  for (auto& p : poses) p.pose = map_from_world * p.pose;
  auto gm = slam::read_gm_points(oracle_run() / "gm_points.csv");
  for (auto& p : gm) p.p = map_from_world.apply(p.p);
  ctxmap::testing::TempDir run("completeness_moved");
  io::write_poses_csv(run / "poses.csv", poses);
  slam::write_gm_points(run / "gm_points.csv", gm);
  const CompletenessReport moved = measure(run.path());
  const CompletenessReport truth = measure(oracle_run());
  EXPECT_NEAR(moved.ate.rmse, 0.0, 1e-9);
  EXPECT_EQ(moved.run_map.cells, truth.run_map.cells);
  EXPECT_EQ(moved.run_map.covered, truth.run_map.covered);
}

// The pallet's map points on one side of its centre line gone (the robot sees its west face, which
// the line halves): its completeness falls to what is left, and an empty map covers nothing.
TEST_F(Completeness, AMapMissingASurfaceSaysSo) {
  const io::Recording rec = io::Recording::open(rec_dir());
  const core::Pose2 pallet = rec.ground_truth()->objects.at(0).pose;
  auto gm = slam::read_gm_points(oracle_run() / "gm_points.csv");
  std::erase_if(gm, [&](const slam::GmPoint& p) {
    return std::abs(p.p.x() - pallet.x) < 1.0 && p.p.y() > pallet.y;
  });
  ctxmap::testing::TempDir run("completeness_cut");
  fs::copy_file(oracle_run() / "poses.csv", run / "poses.csv");
  slam::write_gm_points(run / "gm_points.csv", gm);
  const CompletenessReport cut = measure(run.path());
  EXPECT_LT(cut.run_map.overall, 0.8);
  EXPECT_GT(cut.run_map.overall, 0.2);
  EXPECT_GE(cut.true_pose_map.overall, 0.98);

  slam::write_gm_points(run / "gm_points.csv", {});
  EXPECT_EQ(measure(run.path()).run_map.covered, 0);
}

TEST_F(Completeness, MissingBeamIdsOrRunFilesAreClearErrors) {
  ctxmap::testing::TempDir copy("completeness_nobeams");
  fs::copy(rec_dir(), copy / "rec", fs::copy_options::recursive);
  fs::remove_all(copy / "rec" / "gt" / "beams");
  const io::Recording rec = io::Recording::open(copy / "rec");
  try {
    map_completeness(rec, oracle_run(), {}, {});
    ADD_FAILURE() << "no error";
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("gt/beams"), std::string::npos) << e.what();
  }
  try {
    map_completeness(io::Recording::open(rec_dir()), copy.path(), {}, {});
    ADD_FAILURE() << "no error";
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("poses.csv"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ctxmap::pipeline
