// The /ground_truth/* topics: present exactly when the recording has that ground truth, and equal
// to it.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <set>

#include "ctxmap/bag/export.hpp"
#include "ctxmap/io/atomic_write.hpp"
#include "ctxmap/io/recording.hpp"
#include "export_support.hpp"

namespace ctxmap::bag {
namespace {

namespace fs = std::filesystem;
using testing::CapturingWriter;

CapturingWriter export_to_memory(const io::Recording& rec) {
  CapturingWriter w;
  export_bag(rec, w, ExportOptions{});
  return w;
}

const io::Recording& small() {
  static const io::Recording rec = io::Recording::open(testing::small_recording());
  return rec;
}

TEST(ExportGroundTruth, OdomIsTheTruePoseOfEveryFrame) {
  const auto& rec = small();
  const auto gt = export_to_memory(rec).decoded<Odometry>("/ground_truth/odom");
  const auto& poses = rec.ground_truth()->poses;
  ASSERT_EQ(gt.size(), rec.frames().size());
  ASSERT_EQ(poses.size(), rec.frames().size());
  for (std::size_t i = 0; i < gt.size(); ++i) {
    EXPECT_EQ(gt[i].header.stamp_ns, rec.frames()[i].stamp_ns);
    EXPECT_EQ(gt[i].header.frame_id, "ground_truth");
    EXPECT_EQ(gt[i].child_frame_id, "base_link");
    EXPECT_EQ(gt[i].pose.position.x, poses[i].x);
    EXPECT_EQ(gt[i].pose.position.y, poses[i].y);
    EXPECT_EQ(gt[i].pose.orientation.z, std::sin(poses[i].theta / 2));
    EXPECT_EQ(gt[i].pose.orientation.w, std::cos(poses[i].theta / 2));
  }
}

TEST(ExportGroundTruth, ObjectsAndSceneAreTheFilesBytes) {
  const auto& rec = small();
  const CapturingWriter w = export_to_memory(rec);
  const auto objects = w.decoded<StringMessage>("/ground_truth/objects");
  const auto scene = w.decoded<StringMessage>("/ground_truth/scene");
  ASSERT_EQ(objects.size(), 1u);
  ASSERT_EQ(scene.size(), 1u);
  EXPECT_EQ(objects[0].data, io::read_file(rec.dir() / "gt/objects.yaml"));
  EXPECT_EQ(scene[0].data, io::read_file(rec.dir() / "gt/scene.yaml"));
  EXPECT_EQ(scene[0].data, testing::kSmallSceneYaml);
}

TEST(ExportGroundTruth, InstanceMasksAreLittleEndianMono16OfEachImage) {
  const auto& rec = small();
  const auto masks = export_to_memory(rec).decoded<Image>("/ground_truth/instance_mask");
  std::size_t n = 0;
  bool any_object = false;
  for (std::size_t i = 0; i < rec.frames().size(); ++i) {
    if (rec.frames()[i].image.empty()) continue;
    ASSERT_LT(n, masks.size());
    const Image& m = masks[n++];
    const cv::Mat expected = rec.load_gt_mask(i);
    EXPECT_EQ(m.header.stamp_ns, rec.frames()[i].stamp_ns);
    EXPECT_EQ(m.header.frame_id, "camera_optical_frame");
    EXPECT_EQ(m.encoding, "mono16");
    EXPECT_EQ(m.is_bigendian, 0);
    ASSERT_EQ(m.width, static_cast<std::uint32_t>(expected.cols));
    ASSERT_EQ(m.height, static_cast<std::uint32_t>(expected.rows));
    EXPECT_EQ(m.step, 2 * m.width);
    ASSERT_EQ(m.data.size(), std::size_t{m.step} * m.height);
    for (int r = 0; r < expected.rows; ++r)
      for (int c = 0; c < expected.cols; ++c) {
        const std::size_t at = std::size_t{m.step} * r + 2 * c;
        const int id = m.data[at] | (m.data[at + 1] << 8);
        ASSERT_EQ(id, expected.at<std::uint16_t>(r, c)) << "frame " << i << " at " << c << "," << r;
        any_object |= id != 0;
      }
  }
  EXPECT_EQ(n, masks.size());
  EXPECT_TRUE(any_object) << "the pallet should be in view";
}

TEST(ExportGroundTruth, BeamIdsAreTheScanWithIdsAsIntensities) {
  const auto& rec = small();
  const CapturingWriter w = export_to_memory(rec);
  bool any_object = false;
  for (std::size_t k = 0; k < rec.calibration().lasers.size(); ++k) {
    const std::string& name = rec.calibration().lasers[k].name;
    const auto scans = w.decoded<LaserScan>("/" + name + "/scan");
    const auto beams = w.decoded<LaserScan>("/ground_truth/" + name + "/beam_ids");
    ASSERT_EQ(beams.size(), scans.size());
    std::size_t n = 0;
    for (std::size_t i = 0; i < rec.frames().size(); ++i) {
      if (rec.frames()[i].scans[k].empty()) continue;
      const LaserScan& b = beams[n];
      const LaserScan& s = scans[n++];
      EXPECT_EQ(b.header.stamp_ns, s.header.stamp_ns);
      EXPECT_EQ(b.header.frame_id, s.header.frame_id);
      EXPECT_EQ(b.angle_min, s.angle_min);
      EXPECT_EQ(b.angle_increment, s.angle_increment);
      EXPECT_EQ(b.range_max, s.range_max);
      ASSERT_EQ(b.ranges.size(), s.ranges.size());
      EXPECT_EQ(std::memcmp(b.ranges.data(), s.ranges.data(), s.ranges.size() * 4), 0);
      const std::vector<std::uint16_t> ids = rec.load_gt_beams(i, k);
      ASSERT_EQ(b.intensities.size(), ids.size());
      for (std::size_t j = 0; j < ids.size(); ++j) {
        ASSERT_EQ(b.intensities[j], static_cast<float>(ids[j]));
        any_object |= ids[j] != 0;
      }
    }
  }
  EXPECT_TRUE(any_object) << "some beam should hit the pallet";
}

std::set<std::string> gt_topics(const CapturingWriter& w) {
  std::set<std::string> out;
  for (const auto& t : w.topics)
    if (t.name.rfind("/ground_truth", 0) == 0) out.insert(t.name);
  return out;
}

fs::path copy_of_small(const testing::TempDir& dir) {
  const fs::path copy = dir / "rec";
  fs::copy(testing::small_recording(), copy, fs::copy_options::recursive);
  return copy;
}

TEST(ExportGroundTruth, NoGroundTruthTopicsWithoutGroundTruth) {
  testing::TempDir dir("export-gt");
  const fs::path copy = copy_of_small(dir);
  fs::remove_all(copy / "gt");
  const io::Recording rec = io::Recording::open(copy);
  ASSERT_FALSE(rec.ground_truth().has_value());
  const CapturingWriter w = export_to_memory(rec);
  EXPECT_TRUE(gt_topics(w).empty());
  EXPECT_EQ(w.counts().at("/odom"), rec.frames().size());
}

TEST(ExportGroundTruth, OnlyThePartsTheRecordingHas) {
  testing::TempDir dir("export-gt");
  const fs::path copy = copy_of_small(dir);
  fs::remove_all(copy / "gt/masks");
  fs::remove_all(copy / "gt/beams");
  fs::remove(copy / "gt/scene.yaml");
  const CapturingWriter w = export_to_memory(io::Recording::open(copy));
  EXPECT_EQ(gt_topics(w), (std::set<std::string>{"/ground_truth/odom", "/ground_truth/objects"}));
}

}  // namespace
}  // namespace ctxmap::bag
