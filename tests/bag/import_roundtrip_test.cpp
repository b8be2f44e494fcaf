// A simulated recording turned into a bag (the topics and frames of ctxmap export-bag, written by
// an independent helper) and imported back: every frame, range, image, pose and oracle equal.
#include <gtest/gtest.h>

#include <cstring>
#include <opencv2/core.hpp>

#include "bag/support/recording_bag.hpp"
#include "ctxmap/bag/import.hpp"
#include "ctxmap/sim/recorder.hpp"
#include "ctxmap/sim/scene.hpp"
#include "small_scene.hpp"
#include "temp_dir.hpp"

namespace ctxmap {
namespace {

using testing::FakeBag;

io::Recording small_recording(const testing::TempDir& dir) {
  sim::SimulateOptions o;
  o.out = dir / "rec";
  o.scene_text = testing::kSmallSceneYaml;
  sim::simulate(sim::parse_scene(testing::kSmallSceneYaml, "small.yaml"), o);
  return io::Recording::open(o.out);
}

bool same_bits(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

void expect_same_calibration(const core::Calibration& a, const core::Calibration& b) {
  ASSERT_EQ(a.lasers.size(), b.lasers.size());
  for (std::size_t k = 0; k < a.lasers.size(); ++k) {
    const auto& la = a.lasers[k];
    const auto& lb = b.lasers[k];
    EXPECT_EQ(la.name, lb.name);
    EXPECT_EQ(la.beam_count(), lb.beam_count());
    EXPECT_NEAR(la.angle_min, lb.angle_min, 1e-6);  // LaserScan carries float32 angles
    EXPECT_NEAR(la.angle_increment, lb.angle_increment, 1e-7);
    EXPECT_TRUE(la.extrinsics.to_iso3().isApprox(lb.extrinsics.to_iso3(), 1e-9));
  }
  EXPECT_EQ(a.camera, b.camera);
  EXPECT_TRUE(a.base_to_camera.to_iso3().isApprox(b.base_to_camera.to_iso3(), 1e-9));
}

TEST(ImportRoundTrip, SimulatedRecordingComesBackEqual) {
  testing::TempDir dir("import-rt");
  const io::Recording rec = small_recording(dir);
  FakeBag bag;
  testing::recording_to_bag(rec, bag);
  const bag::ImportReport report = bag::import_bag(bag, dir / "out", {}, false);
  EXPECT_EQ(bag.reads, 2);  // two passes, whatever the bag's length
  const io::Recording out = io::Recording::open(dir / "out");
  ASSERT_EQ(out.frames().size(), rec.frames().size()) << report.text();
  EXPECT_EQ(report.frames, rec.frames().size());
  expect_same_calibration(out.calibration(), rec.calibration());
  ASSERT_TRUE(out.ground_truth());
  const auto& gt = *out.ground_truth();
  const auto& gt0 = *rec.ground_truth();
  EXPECT_EQ(gt.objects.size(), gt0.objects.size());
  EXPECT_EQ(gt.has_masks, gt0.has_masks);
  EXPECT_EQ(gt.has_beams, gt0.has_beams);
  EXPECT_TRUE(std::filesystem::exists(dir / "out/gt/scene.yaml"));
  for (std::size_t i = 0; i < rec.frames().size(); ++i) {
    const auto& a = out.frames()[i];
    const auto& b = rec.frames()[i];
    ASSERT_EQ(a.stamp_ns, b.stamp_ns);
    EXPECT_NEAR(a.odom.x, b.odom.x, 1e-9);
    EXPECT_NEAR(a.odom.y, b.odom.y, 1e-9);
    EXPECT_NEAR(core::normalize_angle(a.odom.theta - b.odom.theta), 0.0, 1e-9);
    EXPECT_NEAR(gt.poses[i].x, gt0.poses[i].x, 1e-9);
    EXPECT_NEAR(core::normalize_angle(gt.poses[i].theta - gt0.poses[i].theta), 0.0, 1e-9);
    for (std::size_t k = 0; k < rec.calibration().lasers.size(); ++k) {
      EXPECT_TRUE(same_bits(out.load_scan(i, k).ranges, rec.load_scan(i, k).ranges)) << i;
      EXPECT_EQ(out.load_gt_beams(i, k), rec.load_gt_beams(i, k));
    }
    ASSERT_EQ(a.image.empty(), b.image.empty()) << i;
    if (b.image.empty()) continue;
    EXPECT_EQ(cv::norm(out.load_image(i), rec.load_image(i), cv::NORM_INF), 0.0) << i;
    EXPECT_EQ(cv::norm(out.load_gt_mask(i), rec.load_gt_mask(i), cv::NORM_INF), 0.0) << i;
  }
}

TEST(ImportRoundTrip, ExistingOutputRefusedUnlessOverwrite) {
  testing::TempDir dir("import-rt");
  const io::Recording rec = small_recording(dir);
  FakeBag bag;
  testing::recording_to_bag(rec, bag);
  bag::import_bag(bag, dir / "out", {}, false);
  EXPECT_THROW(bag::import_bag(bag, dir / "out", {}, false), core::Error);
  EXPECT_NO_THROW(bag::import_bag(bag, dir / "out", {}, true));
}

}  // namespace
}  // namespace ctxmap
