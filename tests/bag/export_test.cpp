#include "ctxmap/bag/export.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <set>

#include "ctxmap/bag/conventions.hpp"
#include "ctxmap/bag/message_types.hpp"
#include "ctxmap/core/error.hpp"
#include "ctxmap/io/atomic_write.hpp"
#include "ctxmap/io/recording.hpp"
#include "export_support.hpp"

namespace ctxmap::bag {
namespace {

namespace c = conventions;
using testing::CapturingWriter;

CapturingWriter export_to_memory(const io::Recording& rec, bool jpeg_images = true) {
  CapturingWriter w;
  ExportOptions options;
  options.jpeg_images = jpeg_images;
  export_bag(rec, w, options);
  return w;
}

const io::Recording& small() {
  static const io::Recording rec = io::Recording::open(testing::small_recording());
  return rec;
}

const CapturingWriter& small_bag() {
  static const CapturingWriter w = export_to_memory(small());
  return w;
}

std::size_t images_in(const io::Recording& rec) {
  std::size_t n = 0;
  for (const auto& f : rec.frames()) n += !f.image.empty();
  return n;
}

bool same_bits(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

TEST(ExportBag, WritesTheDocumentedTopicsWithTheirTypesSchemasAndQos) {
  const CapturingWriter& w = small_bag();
  const auto& rec = small();
  ASSERT_TRUE(rec.ground_truth().has_value());
  ASSERT_EQ(rec.calibration().lasers.size(), 2u);
  std::set<std::string> expected = {"/tf_static",
                                    "/tf",
                                    "/odom",
                                    "/camera/image_raw/compressed",
                                    "/camera/camera_info",
                                    "/ground_truth/odom",
                                    "/ground_truth/objects",
                                    "/ground_truth/scene",
                                    "/ground_truth/instance_mask"};
  for (const auto& l : rec.calibration().lasers) {
    expected.insert("/" + l.name + "/scan");
    expected.insert("/ground_truth/" + l.name + "/beam_ids");
  }
  std::set<std::string> names;
  for (const auto& t : w.topics) names.insert(t.name);
  EXPECT_EQ(names, expected);
  EXPECT_EQ(names.size(), w.topics.size()) << "a topic was added twice";
  const auto expect_type = [&](const std::string& name, std::string_view type,
                               const std::string& schema, std::string_view qos) {
    const auto* t = w.find(name);
    ASSERT_NE(t, nullptr) << name;
    EXPECT_EQ(t->type, type) << name;
    EXPECT_EQ(t->schema, schema) << name;
    EXPECT_EQ(t->qos, qos) << name;
  };
  expect_type("/tf_static", MessageType<TfMessage>::ros2_name, MessageType<TfMessage>::definition(),
              c::kTransientLocalQos);
  expect_type("/tf", MessageType<TfMessage>::ros2_name, MessageType<TfMessage>::definition(), "");
  expect_type("/odom", MessageType<Odometry>::ros2_name, MessageType<Odometry>::definition(), "");
  expect_type(c::laser_topic(rec.calibration().lasers[0].name), MessageType<LaserScan>::ros2_name,
              MessageType<LaserScan>::definition(), "");
  expect_type("/camera/image_raw/compressed", MessageType<CompressedImage>::ros2_name,
              MessageType<CompressedImage>::definition(), "");
  expect_type("/camera/camera_info", MessageType<CameraInfo>::ros2_name,
              MessageType<CameraInfo>::definition(), "");
  expect_type("/ground_truth/objects", MessageType<StringMessage>::ros2_name,
              MessageType<StringMessage>::definition(), c::kTransientLocalQos);
  expect_type("/ground_truth/scene", MessageType<StringMessage>::ros2_name,
              MessageType<StringMessage>::definition(), c::kTransientLocalQos);
  expect_type("/ground_truth/instance_mask", MessageType<Image>::ros2_name,
              MessageType<Image>::definition(), "");
  EXPECT_FALSE(w.closed) << "export_bag(writer) leaves closing to its caller";
}

TEST(ExportBag, CountsOneMessagePerFrameScanAndImage) {
  const auto& rec = small();
  const auto counts = small_bag().counts();
  const std::size_t frames = rec.frames().size();
  const std::size_t images = images_in(rec);
  ASSERT_GT(images, 0u);
  ASSERT_LT(images, frames) << "the small scene should have frames without an image";
  EXPECT_EQ(counts.at("/tf_static"), 1u);
  EXPECT_EQ(counts.at("/ground_truth/objects"), 1u);
  EXPECT_EQ(counts.at("/ground_truth/scene"), 1u);
  EXPECT_EQ(counts.at("/tf"), frames);
  EXPECT_EQ(counts.at("/odom"), frames);
  EXPECT_EQ(counts.at("/ground_truth/odom"), frames);
  EXPECT_EQ(counts.at("/camera/image_raw/compressed"), images);
  EXPECT_EQ(counts.at("/camera/camera_info"), images);
  EXPECT_EQ(counts.at("/ground_truth/instance_mask"), images);
  for (std::size_t k = 0; k < rec.calibration().lasers.size(); ++k) {
    std::size_t scans = 0;
    for (const auto& f : rec.frames()) scans += !f.scans[k].empty();
    const std::string& name = rec.calibration().lasers[k].name;
    EXPECT_EQ(counts.at("/" + name + "/scan"), scans);
    EXPECT_EQ(counts.at("/ground_truth/" + name + "/beam_ids"), scans);
  }
}

TEST(ExportBag, LogTimesAreHeaderStampsInOrderWithLatchedTopicsFirst) {
  const CapturingWriter& w = small_bag();
  const auto& frames = small().frames();
  const std::int64_t first = frames.front().stamp_ns;
  ASSERT_GE(w.messages.size(), 3u);
  std::set<std::string> latched;
  for (std::size_t i = 0; i < 3; ++i) {
    latched.insert(w.topics[w.messages[i].topic].name);
    EXPECT_EQ(w.messages[i].log_time_ns, first);
  }
  EXPECT_EQ(latched,
            (std::set<std::string>{"/tf_static", "/ground_truth/objects", "/ground_truth/scene"}));
  for (std::size_t i = 1; i < w.messages.size(); ++i)
    ASSERT_LE(w.messages[i - 1].log_time_ns, w.messages[i].log_time_ns) << "message " << i;
  // Header stamps = log times, topic by topic.
  const auto odom = w.decoded<Odometry>("/odom");
  const std::string laser_topic = c::laser_topic(small().calibration().lasers[0].name);
  const auto scans = w.decoded<LaserScan>(laser_topic);
  const auto info = w.decoded<CameraInfo>("/camera/camera_info");
  std::vector<std::int64_t> log_odom, log_scan, log_info;
  for (const auto& m : w.messages) {
    const std::string& name = w.topics[m.topic].name;
    if (name == "/odom") log_odom.push_back(m.log_time_ns);
    if (name == laser_topic) log_scan.push_back(m.log_time_ns);
    if (name == "/camera/camera_info") log_info.push_back(m.log_time_ns);
  }
  for (std::size_t i = 0; i < odom.size(); ++i) EXPECT_EQ(odom[i].header.stamp_ns, log_odom[i]);
  for (std::size_t i = 0; i < scans.size(); ++i) EXPECT_EQ(scans[i].header.stamp_ns, log_scan[i]);
  for (std::size_t i = 0; i < info.size(); ++i) EXPECT_EQ(info[i].header.stamp_ns, log_info[i]);
  const auto tf_static = w.decoded<TfMessage>("/tf_static");
  for (const auto& t : tf_static.at(0).transforms) EXPECT_EQ(t.header.stamp_ns, first);
}

TEST(ExportBag, ScansAreTheRecordingsRangesBitForBit) {
  const auto& rec = small();
  const CapturingWriter& w = small_bag();
  for (std::size_t k = 0; k < rec.calibration().lasers.size(); ++k) {
    const core::LaserSpec& spec = rec.calibration().lasers[k];
    const auto scans = w.decoded<LaserScan>("/" + spec.name + "/scan");
    std::size_t n = 0;
    bool any_non_finite = false;
    for (std::size_t i = 0; i < rec.frames().size(); ++i) {
      if (rec.frames()[i].scans[k].empty()) continue;
      ASSERT_LT(n, scans.size());
      const LaserScan& s = scans[n++];
      const std::vector<float> ranges = rec.load_scan(i, k).ranges;
      EXPECT_TRUE(same_bits(s.ranges, ranges)) << spec.name << " frame " << i;
      for (float r : ranges) any_non_finite |= !std::isfinite(r);
      EXPECT_EQ(s.header.stamp_ns, rec.frames()[i].stamp_ns);
      EXPECT_EQ(s.header.frame_id, spec.name + "_laser");
      EXPECT_EQ(s.angle_min, static_cast<float>(spec.angle_min));
      EXPECT_EQ(s.angle_max, static_cast<float>(spec.angle_max));
      EXPECT_EQ(s.angle_increment, static_cast<float>(spec.angle_increment));
      EXPECT_EQ(s.range_min, static_cast<float>(spec.range_min));
      EXPECT_EQ(s.range_max, static_cast<float>(spec.range_max));
      EXPECT_EQ(s.scan_time, static_cast<float>(1.0 / rec.info().laser_rate_hz));
      EXPECT_EQ(s.time_increment, 0.0f);
      EXPECT_TRUE(s.intensities.empty());
    }
    EXPECT_EQ(n, scans.size());
    EXPECT_TRUE(any_non_finite) << spec.name << ": the test should see inf/NaN ranges kept";
  }
}

void expect_yaw_pose(const Pose& p, const core::Pose2& expected) {
  EXPECT_EQ(p.position.x, expected.x);
  EXPECT_EQ(p.position.y, expected.y);
  EXPECT_EQ(p.position.z, 0.0);
  EXPECT_EQ(p.orientation.x, 0.0);
  EXPECT_EQ(p.orientation.y, 0.0);
  EXPECT_EQ(p.orientation.z, std::sin(expected.theta / 2));
  EXPECT_EQ(p.orientation.w, std::cos(expected.theta / 2));
  EXPECT_NEAR(2 * std::atan2(p.orientation.z, p.orientation.w), expected.theta, 1e-15);
}

TEST(ExportBag, OdometryAndTfAreTheRecordingsOdometry) {
  const auto& rec = small();
  const CapturingWriter& w = small_bag();
  const auto odom = w.decoded<Odometry>("/odom");
  const auto tf = w.decoded<TfMessage>("/tf");
  ASSERT_EQ(odom.size(), rec.frames().size());
  ASSERT_EQ(tf.size(), rec.frames().size());
  bool turned = false;
  for (std::size_t i = 0; i < odom.size(); ++i) {
    const io::FrameRecord& f = rec.frames()[i];
    turned |= f.odom.theta != 0.0;
    EXPECT_EQ(odom[i].header.stamp_ns, f.stamp_ns);
    EXPECT_EQ(odom[i].header.frame_id, "odom");
    EXPECT_EQ(odom[i].child_frame_id, "base_link");
    expect_yaw_pose(odom[i].pose, f.odom);
    ASSERT_EQ(tf[i].transforms.size(), 1u);
    const TransformStamped& t = tf[i].transforms[0];
    EXPECT_EQ(t.header.stamp_ns, f.stamp_ns);
    EXPECT_EQ(t.header.frame_id, "odom");
    EXPECT_EQ(t.child_frame_id, "base_link");
    expect_yaw_pose({t.transform.translation, t.transform.rotation}, f.odom);
  }
  EXPECT_TRUE(turned) << "the simulated odometry should drift in heading";
}

// A recording whose stamps go backwards once and whose ranges hold every special value.
std::filesystem::path crafted_recording(const testing::TempDir& dir) {
  const io::RecordingInfo info = small().info();
  const auto& lasers = info.calibration.lasers;
  io::RecordingWriter writer(dir / "crafted", info, false);
  const std::int64_t stamps[] = {1000, 3000, 2000, 4000};
  for (int i = 0; i < 4; ++i) {
    io::FrameData f;
    f.stamp_ns = stamps[i];
    f.odom = {0.1 * i, -0.2 * i, 0.3 * i};
    for (std::size_t k = 0; k < lasers.size(); ++k) {
      std::vector<float> r(lasers[k].beam_count(), 2.5f + i);
      r[0] = std::numeric_limits<float>::quiet_NaN();
      r[1] = std::numeric_limits<float>::infinity();
      r[2] = -std::numeric_limits<float>::infinity();
      r[3] = 0.0f;
      r[4] = 1e-30f;
      f.scans.push_back(k == 1 && i == 1 ? std::vector<float>{} : r);
    }
    if (i == 2)
      f.image = cv::Mat(info.calibration.camera.height, info.calibration.camera.width, CV_8UC3,
                        cv::Scalar(10, 20, 30));
    writer.write_frame(i, f);
  }
  writer.commit();
  return dir / "crafted";
}

TEST(ExportBag, FramesGoOutInStampOrderWithEverySpecialRangeKept) {
  testing::TempDir dir("export-crafted");
  const io::Recording rec = io::Recording::open(crafted_recording(dir));
  ASSERT_FALSE(rec.ground_truth().has_value());
  const CapturingWriter w = export_to_memory(rec);
  for (const auto& t : w.topics) EXPECT_NE(t.name.rfind("/ground_truth", 0), 0u) << t.name;
  for (std::size_t i = 1; i < w.messages.size(); ++i)
    ASSERT_LE(w.messages[i - 1].log_time_ns, w.messages[i].log_time_ns) << "message " << i;
  EXPECT_EQ(w.messages.front().log_time_ns, 1000) << "latched at the first stamp";
  const auto odom = w.decoded<Odometry>("/odom");
  ASSERT_EQ(odom.size(), 4u);
  const int order[] = {0, 2, 1, 3};  // rows by stamp
  for (int n = 0; n < 4; ++n) {
    EXPECT_EQ(odom[n].header.stamp_ns, rec.frames()[order[n]].stamp_ns);
    EXPECT_EQ(odom[n].pose.position.x, rec.frames()[order[n]].odom.x);
  }
  const auto& lasers = rec.calibration().lasers;
  const auto front = w.decoded<LaserScan>(c::laser_topic(lasers[0].name));
  const auto rear = w.decoded<LaserScan>(c::laser_topic(lasers[1].name));
  ASSERT_EQ(front.size(), 4u);
  ASSERT_EQ(rear.size(), 3u) << "the second laser has no scan in row 1";
  for (int n = 0; n < 4; ++n)
    EXPECT_TRUE(same_bits(front[n].ranges, rec.load_scan(order[n], 0).ranges)) << n;
  EXPECT_TRUE(std::isnan(front[0].ranges[0]));
  EXPECT_EQ(front[0].ranges[1], std::numeric_limits<float>::infinity());
  EXPECT_EQ(front[0].ranges[2], -std::numeric_limits<float>::infinity());
  EXPECT_EQ(rear[0].header.stamp_ns, 1000);
  EXPECT_EQ(rear[1].header.stamp_ns, 2000);
  EXPECT_EQ(rear[2].header.stamp_ns, 4000);
  const auto info = w.decoded<CameraInfo>("/camera/camera_info");
  ASSERT_EQ(info.size(), 1u);
  EXPECT_EQ(info[0].header.stamp_ns, 2000);
}

TEST(ExportBag, ARecordingFileThatCannotBeReadIsAnErrorNamingIt) {
  testing::TempDir dir("export-crafted");
  const io::Recording rec = io::Recording::open(crafted_recording(dir));
  const std::filesystem::path image = rec.dir() / rec.frames()[2].image;
  const std::string bytes = io::read_file(image);
  io::write_file(image, bytes.substr(0, bytes.size() / 2));
  for (const bool jpeg : {true, false}) {
    CapturingWriter w;
    ExportOptions options;
    options.jpeg_images = jpeg;
    try {
      export_bag(rec, w, options);
      FAIL() << "a truncated image was exported";
    } catch (const core::Error& e) {
      EXPECT_NE(std::string(e.what()).find(rec.frames()[2].image), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace ctxmap::bag
