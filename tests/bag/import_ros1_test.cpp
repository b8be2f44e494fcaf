// A simulated recording written as a ROS 1 bag by Debian's python3-rosbag (an independent writer,
// tests/bag/ros1/write_ros1_bag.py), read by the ROS 1 reader and imported: the same frames,
// ranges bit for bit, the JPEG files byte for byte, poses within 1e-9.
#include <gtest/gtest.h>

#include <cstring>

#include "bag/support/recording_bag.hpp"
#include "ctxmap/bag/import.hpp"
#include "ctxmap/bag/ros1_bag.hpp"
#include "ctxmap/sim/recorder.hpp"
#include "ctxmap/sim/scene.hpp"
#include "run_command.hpp"
#include "small_scene.hpp"
#include "temp_dir.hpp"

namespace ctxmap {
namespace {

TEST(ImportRos1, PythonRosbagRecordingImportsEqual) {
  testing::TempDir dir("import-ros1");
  sim::SimulateOptions o;
  o.out = dir / "rec";
  o.scene_text = testing::kSmallSceneYaml;
  sim::simulate(sim::parse_scene(testing::kSmallSceneYaml, "small.yaml"), o);
  const auto r = testing::run_command(
      "/usr/bin/python3 " CTXMAP_SOURCE_DIR "/tests/bag/ros1/write_ros1_bag.py " +
      (dir / "rec").string() + " " + (dir / "b.bag").string() + " 2>&1");
  if (r.code != 0 && r.out.find("No module named") != std::string::npos)
    GTEST_SKIP() << "python3-rosbag is not installed: " << r.out;
  ASSERT_EQ(r.code, 0) << r.out;
  auto bag = bag::open_ros1_bag(dir / "b.bag");
  const bag::ImportReport report = bag::import_bag(*bag, dir / "out", {}, false);
  const io::Recording rec = io::Recording::open(dir / "rec");
  const io::Recording out = io::Recording::open(dir / "out");
  ASSERT_EQ(out.frames().size(), rec.frames().size()) << report.text();
  EXPECT_EQ(out.calibration().camera, rec.calibration().camera);
  EXPECT_EQ(out.calibration().camera_name, "camera");
  ASSERT_EQ(out.calibration().lasers.size(), rec.calibration().lasers.size());
  EXPECT_EQ(out.calibration().lasers[0].range_min, rec.calibration().lasers[0].range_min);
  for (std::size_t i = 0; i < rec.frames().size(); ++i) {
    const auto& a = out.frames()[i];
    const auto& b = rec.frames()[i];
    ASSERT_EQ(a.stamp_ns, b.stamp_ns);
    EXPECT_NEAR(a.odom.x, b.odom.x, 1e-9);
    EXPECT_NEAR(core::normalize_angle(a.odom.theta - b.odom.theta), 0.0, 1e-9);
    EXPECT_NEAR(out.ground_truth()->poses[i].y, rec.ground_truth()->poses[i].y, 1e-9);
    for (std::size_t k = 0; k < rec.calibration().lasers.size(); ++k) {
      const auto x = out.load_scan(i, k).ranges;
      const auto y = rec.load_scan(i, k).ranges;
      ASSERT_EQ(x.size(), y.size());
      EXPECT_EQ(std::memcmp(x.data(), y.data(), x.size() * sizeof(float)), 0) << i;
    }
    ASSERT_EQ(a.image.empty(), b.image.empty());
    if (!b.image.empty()) {
      EXPECT_EQ(testing::read_text(out.dir() / a.image), testing::read_text(rec.dir() / b.image));
    }
  }
}

}  // namespace
}  // namespace ctxmap
