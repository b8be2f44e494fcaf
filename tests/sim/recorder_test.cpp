#include "ctxmap/sim/recorder.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "ctxmap/core/config_fields.hpp"
#include "ctxmap/core/error.hpp"
#include "ctxmap/io/recording.hpp"
#include "sim_test_util.hpp"
#include "temp_dir.hpp"

namespace ctxmap::sim {
namespace {

namespace fs = std::filesystem;

std::map<std::string, std::string> read_tree(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    std::ifstream in(e.path(), std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    files[fs::relative(e.path(), dir).string()] = ss.str();
  }
  return files;
}

SimulateSummary run(const Scene& scene, const fs::path& out, std::uint64_t seed) {
  SimulateOptions o;
  o.out = out;
  o.seed = seed;
  o.config.threads = 2;
  o.scene_text = testing::simple_scene_yaml();
  return simulate(scene, o);
}

TEST(Recorder, SameSeedSameBytesOtherSeedOtherNoise) {
  const Scene scene = parse_scene(testing::simple_scene_yaml(), "simple.yaml");
  ctxmap::testing::TempDir tmp("rec");
  const fs::path a = tmp / "a", b = tmp / "b", c = tmp / "c";
  const SimulateSummary s = run(scene, a, 5);
  run(scene, b, 5);
  run(scene, c, 6);
  const auto fa = read_tree(a), fb = read_tree(b), fc = read_tree(c);
  ASSERT_GT(fa.size(), 10u);
  EXPECT_EQ(fa, fb);
  EXPECT_NE(fa.at("frames.csv"), fc.at("frames.csv"));      // odometry noise differs
  EXPECT_EQ(fa.at("gt/poses.csv"), fc.at("gt/poses.csv"));  // the true motion does not
  // 1.5 m at 0.5 m/s = 3 s at 10 Hz: 31 frames, images at 5 Hz: 16.
  EXPECT_EQ(s.frames, 31);
  EXPECT_EQ(s.images, 16);
  EXPECT_TRUE(fa.count("gt/scene.yaml"));
}

TEST(Recorder, RecordingOpensWithFullGroundTruth) {
  const Scene scene = parse_scene(testing::simple_scene_yaml(), "simple.yaml");
  ctxmap::testing::TempDir tmp("rec-open");
  run(scene, tmp / "rec", 1);
  const io::Recording rec = io::Recording::open(tmp / "rec");
  ASSERT_TRUE(rec.ground_truth().has_value());
  const auto& gt = *rec.ground_truth();
  EXPECT_EQ(gt.poses.size(), rec.frames().size());
  ASSERT_EQ(gt.objects.size(), 2u);
  EXPECT_EQ(gt.objects[0].class_name, "box");
  EXPECT_EQ(gt.objects[0].movability, core::Movability::kMovable);
  // The footprint of the 1 x 2 m box centred at (5, 2) is that rectangle.
  double min_x = 1e9, max_x = -1e9, min_y = 1e9, max_y = -1e9;
  for (const auto& p : gt.objects[0].footprint) {
    min_x = std::min(min_x, p.x()), max_x = std::max(max_x, p.x());
    min_y = std::min(min_y, p.y()), max_y = std::max(max_y, p.y());
  }
  EXPECT_NEAR(min_x, 4.5, 1e-9);
  EXPECT_NEAR(max_x, 5.5, 1e-9);
  EXPECT_NEAR(min_y, 1.0, 1e-9);
  EXPECT_NEAR(max_y, 3.0, 1e-9);
  EXPECT_TRUE(gt.has_masks);
  EXPECT_TRUE(gt.has_beams);
  // The odometry starts at the origin of its own frame, as a robot's wheel odometry does.
  EXPECT_EQ(rec.frames()[0].odom, core::Pose2{});
}

TEST(Recorder, MotionBlurChangesTheImageButNotTheMask) {
  Scene scene = parse_scene(testing::simple_scene_yaml(), "simple.yaml");
  ctxmap::testing::TempDir tmp("rec-blur");
  const fs::path sharp = tmp / "sharp", blurred = tmp / "blurred";
  run(scene, sharp, 2);
  scene.robot.camera.motion_blur_samples = 4;
  scene.robot.camera.exposure_s = 0.2;
  run(scene, blurred, 2);
  const io::Recording a = io::Recording::open(sharp), b = io::Recording::open(blurred);
  // Frame 6 has an image and is mid-drive: the camera moves 10 cm during the exposure.
  const cv::Mat ia = a.load_image(6), ib = b.load_image(6);
  ASSERT_FALSE(ia.empty());
  EXPECT_GT(cv::norm(ia, ib, cv::NORM_L1) / ia.total(), 1.0);
  EXPECT_EQ(cv::norm(a.load_gt_mask(6), b.load_gt_mask(6), cv::NORM_L1), 0.0);
}

TEST(Recorder, ExistingOutputIsRefusedAndLeftUntouched) {
  const Scene scene = parse_scene(testing::simple_scene_yaml(), "simple.yaml");
  ctxmap::testing::TempDir tmp("rec-exists");
  const fs::path dir = tmp / "rec";
  fs::create_directories(dir);
  std::ofstream(dir / "keep.txt") << "mine";
  EXPECT_THROW(run(scene, dir, 1), core::Error);
  EXPECT_TRUE(fs::exists(dir / "keep.txt"));
  // No staging directory is left beside it.
  for (const auto& e : fs::directory_iterator(tmp.path()))
    EXPECT_EQ(e.path().filename().string().find("rec.tmp"), std::string::npos);
}

TEST(Recorder, ConfigBoundsAreCheckedWhenReadAndWhenBuiltInCode) {
  RecorderConfig c;
  try {
    core::read_yaml(YAML::Load("image_format: jpg\njpeg_quality: 101\n"), c, "c.yaml");
    ADD_FAILURE() << "no error";
  } catch (const core::Error& e) {
    EXPECT_EQ(e.location().line, 2);
    EXPECT_EQ(e.location().field, "jpeg_quality");
    EXPECT_NE(std::string(e.what()).find("[1, 100]"), std::string::npos) << e.what();
  }
  EXPECT_THROW(core::read_yaml(YAML::Load("threads: -1\n"), c, "c.yaml"), core::Error);
  // simulate() validates before it creates anything.
  const Scene scene = parse_scene(testing::simple_scene_yaml(), "simple.yaml");
  ctxmap::testing::TempDir tmp("rec-config");
  SimulateOptions o;
  o.out = tmp / "rec";
  o.config.jpeg_quality = 0;
  try {
    simulate(scene, o);
    ADD_FAILURE() << "no error";
  } catch (const core::Error& e) {
    EXPECT_EQ(e.location().field, "simulate.jpeg_quality") << e.what();
  }
  EXPECT_FALSE(fs::exists(tmp / "rec"));
}

}  // namespace
}  // namespace ctxmap::sim
