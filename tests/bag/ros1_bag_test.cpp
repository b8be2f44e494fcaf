// ROS 1 bags written by Debian's python3-rosbag (tests/bag/ros1/write_ros1_bag.py, an independent
// writer) from a simulated recording, read back with open_ros1_bag and ros1::decode.
#include "ctxmap/bag/ros1_bag.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>

#include "ctxmap/bag/conventions.hpp"
#include "ctxmap/bag/ros1_messages.hpp"
#include "ctxmap/bag/transform_tree.hpp"
#include "ctxmap/core/error.hpp"
#include "ctxmap/core/rng.hpp"
#include "ctxmap/io/atomic_write.hpp"
#include "ctxmap/io/recording.hpp"
#include "io/mutation.hpp"
#include "run_command.hpp"
#include "small_scene.hpp"
#include "temp_dir.hpp"

namespace ctxmap::bag {
namespace {

namespace fs = std::filesystem;
using testing::run_command;

const char* const kPython = "/usr/bin/python3";

template <class T>
T decode(std::span<const std::uint8_t> payload) {
  T out;
  ros1::decode(payload.data(), payload.size(), out);
  return out;
}

// One simulated recording and the bags the writer makes of it, shared by the suite.
class Ros1Bag : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (run_command(std::string(kPython) + " -c 'import rosbag, sensor_msgs.msg' 2>&1").code != 0)
      return;
    dir_ = new testing::TempDir("ros1bag");
    std::ofstream(*dir_ / "small.yaml") << testing::kSmallSceneYaml;
    const auto sim = run_command(std::string(CTXMAP_BINARY) + " simulate --scene " +
                                 (*dir_ / "small.yaml").string() + " --out " +
                                 (*dir_ / "rec").string() + " 2>&1");
    ASSERT_EQ(sim.code, 0) << sim.out;
    write("plain.bag", "");
    // Raw images need a decoder on the writer's side (python3-opencv); without it the bag holds
    // compressed images and the raw-image test skips.
    raw_images_ = run_command(std::string(kPython) + " -c 'import cv2, numpy' 2>&1").code == 0;
    write("raw_lz4.bag", raw_images_ ? "--images raw --compression lz4" : "--compression lz4");
    write("bz2.bag", "--compression bz2");
    available_ = true;
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }
  static void write(const std::string& name, const std::string& options) {
    const auto r = run_command(
        std::string(kPython) + " " CTXMAP_SOURCE_DIR "/tests/bag/ros1/write_ros1_bag.py " +
        (*dir_ / "rec").string() + " " + (*dir_ / name).string() + " " + options + " 2>&1");
    ASSERT_EQ(r.code, 0) << r.out;
  }
  void SetUp() override {
    if (!available_)
      GTEST_SKIP() << kPython << " cannot import rosbag (apt install python3-rosbag)";
  }
  static fs::path path(const std::string& name) { return *dir_ / name; }
  static io::Recording recording() { return io::Recording::open(*dir_ / "rec"); }

  static std::size_t topic(const BagReader& bag, std::string_view name) {
    const auto& topics = bag.summary().topics;
    for (std::size_t i = 0; i < topics.size(); ++i)
      if (topics[i].name == name) return i;
    ADD_FAILURE() << "no topic " << name;
    return 0;
  }
  // Every message of one topic, decoded.
  template <class T>
  static std::vector<T> messages(BagReader& bag, std::string_view name) {
    const std::size_t t = topic(bag, name);
    std::vector<T> out;
    bag.read({t}, [&](const MessageView& m) {
      EXPECT_EQ(m.topic, t);
      EXPECT_EQ(bag.summary().topics[t].encoding, Encoding::kRos1);
      out.push_back(decode<T>(m.data));
      return true;
    });
    return out;
  }

  static inline testing::TempDir* dir_ = nullptr;
  static inline bool available_ = false;
  static inline bool raw_images_ = false;
};

double yaw_of(const Quaternion& q) {
  return std::atan2(2 * (q.w * q.z + q.x * q.y), 1 - 2 * (q.y * q.y + q.z * q.z));
}

TEST_F(Ros1Bag, SummaryReportsRos1TopicsWithTheirDefinitions) {
  const auto bag = open_ros1_bag(path("plain.bag"));
  const io::Recording rec = recording();
  const BagSummary& s = bag->summary();
  EXPECT_EQ(s.storage, Storage::kRos1);
  ASSERT_EQ(s.files.size(), 1u);
  EXPECT_EQ(s.start_ns, rec.frames().front().stamp_ns);
  EXPECT_EQ(s.end_ns, rec.frames().back().stamp_ns);
  const TopicInfo& scan = s.topics[topic(*bag, "/laser_front_left/scan")];
  EXPECT_EQ(scan.type, "sensor_msgs/LaserScan");
  EXPECT_EQ(scan.encoding, Encoding::kRos1);
  EXPECT_EQ(scan.message_encoding, "ros1");
  EXPECT_EQ(scan.schema_encoding, "ros1msg");
  EXPECT_NE(scan.schema.find("float32[] ranges"), std::string::npos);
  EXPECT_EQ(scan.message_count, rec.frames().size());
  EXPECT_GT(scan.bytes, scan.message_count * rec.calibration().lasers[0].beam_count() * 4);
  EXPECT_EQ(s.topics[topic(*bag, conventions::kTfStatic)].type, "tf2_msgs/TFMessage");
  std::uint64_t total = 0;
  for (const TopicInfo& t : s.topics) total += t.message_count;
  EXPECT_EQ(total, s.message_count);
}

TEST_F(Ros1Bag, ScansAreBitExactInEveryCompression) {
  const io::Recording rec = recording();
  for (const char* name : {"plain.bag", "raw_lz4.bag", "bz2.bag"}) {
    SCOPED_TRACE(name);
    const auto bag = open_ros1_bag(path(name));
    for (std::size_t k = 0; k < rec.calibration().lasers.size(); ++k) {
      const core::LaserSpec& laser = rec.calibration().lasers[k];
      const auto scans = messages<LaserScan>(*bag, conventions::laser_topic(laser.name));
      ASSERT_EQ(scans.size(), rec.frames().size());
      for (std::size_t f = 0; f < scans.size(); ++f) {
        const core::Scan expected = rec.load_scan(f, k);
        EXPECT_EQ(scans[f].header.stamp_ns, rec.frames()[f].stamp_ns);
        EXPECT_EQ(scans[f].header.frame_id, conventions::laser_frame(laser.name));
        EXPECT_EQ(scans[f].angle_increment, static_cast<float>(laser.angle_increment));
        ASSERT_EQ(scans[f].ranges.size(), expected.ranges.size());
        EXPECT_EQ(std::memcmp(scans[f].ranges.data(), expected.ranges.data(),
                              expected.ranges.size() * sizeof(float)),
                  0)
            << "frame " << f;
      }
    }
  }
}

TEST_F(Ros1Bag, OdometryAndTfMatchTheRecording) {
  const io::Recording rec = recording();
  const auto bag = open_ros1_bag(path("plain.bag"));
  const auto odom = messages<Odometry>(*bag, conventions::kOdom);
  const auto tf = messages<TfMessage>(*bag, conventions::kTf);
  ASSERT_EQ(odom.size(), rec.frames().size());
  ASSERT_EQ(tf.size(), rec.frames().size());
  TransformTree tree;
  for (std::size_t f = 0; f < odom.size(); ++f) {
    const core::Pose2& want = rec.frames()[f].odom;
    EXPECT_EQ(odom[f].header.frame_id, "odom");
    EXPECT_EQ(odom[f].child_frame_id, "base_link");
    EXPECT_NEAR(odom[f].pose.position.x, want.x, 1e-9);
    EXPECT_NEAR(odom[f].pose.position.y, want.y, 1e-9);
    EXPECT_NEAR(yaw_of(odom[f].pose.orientation), want.theta, 1e-9);
    ASSERT_EQ(tf[f].transforms.size(), 1u);
    std::string error;
    ASSERT_TRUE(tree.add(tf[f].transforms[0], false, &error)) << error;
  }
  for (std::size_t f = 0; f < odom.size(); ++f) {
    std::string error;
    const auto pose = tree.lookup("odom", "base_link", rec.frames()[f].stamp_ns, &error);
    ASSERT_TRUE(pose) << error;
    EXPECT_NEAR(pose->translation().x(), rec.frames()[f].odom.x, 1e-9);
    EXPECT_NEAR(pose->translation().y(), rec.frames()[f].odom.y, 1e-9);
  }
}

TEST_F(Ros1Bag, TfStaticGivesTheCalibratedExtrinsics) {
  const io::Recording rec = recording();
  const auto bag = open_ros1_bag(path("plain.bag"));
  EXPECT_TRUE(bag->summary().topics[topic(*bag, conventions::kTfStatic)].message_count == 1);
  const auto statics = messages<TfMessage>(*bag, conventions::kTfStatic);
  ASSERT_EQ(statics.size(), 1u);
  TransformTree tree;
  for (const TransformStamped& t : statics[0].transforms) {
    std::string error;
    ASSERT_TRUE(tree.add(t, true, &error)) << error;
  }
  std::string error;
  for (const core::LaserSpec& laser : rec.calibration().lasers) {
    const auto pose = tree.lookup("base_link", conventions::laser_frame(laser.name), 0, &error);
    ASSERT_TRUE(pose) << error;
    EXPECT_TRUE(pose->isApprox(laser.extrinsics.to_iso3(), 1e-9)) << laser.name;
  }
  const auto optical = tree.lookup("base_link", "camera_optical_frame", 0, &error);
  ASSERT_TRUE(optical) << error;
  EXPECT_TRUE(optical->isApprox(rec.calibration().optical_from_base().inverse(), 1e-9));
}

TEST_F(Ros1Bag, CompressedImagesKeepTheirBytesAndCameraInfoTheCalibration) {
  const io::Recording rec = recording();
  const auto bag = open_ros1_bag(path("plain.bag"));
  const auto images = messages<CompressedImage>(*bag, conventions::kCameraCompressed);
  const auto infos = messages<CameraInfo>(*bag, conventions::kCameraInfo);
  std::vector<std::size_t> with_image;
  for (std::size_t f = 0; f < rec.frames().size(); ++f)
    if (!rec.frames()[f].image.empty()) with_image.push_back(f);
  ASSERT_EQ(images.size(), with_image.size());
  ASSERT_EQ(infos.size(), with_image.size());
  const core::CameraModel& cam = rec.calibration().camera;
  for (std::size_t i = 0; i < images.size(); ++i) {
    const auto& frame = rec.frames()[with_image[i]];
    const std::string bytes = io::read_file(rec.dir() / frame.image);
    EXPECT_EQ(images[i].format, "jpeg");
    EXPECT_EQ(images[i].header.stamp_ns, frame.stamp_ns);
    EXPECT_EQ(images[i].header.frame_id, conventions::kCameraOpticalFrame);
    ASSERT_EQ(images[i].data.size(), bytes.size());
    EXPECT_EQ(std::memcmp(images[i].data.data(), bytes.data(), bytes.size()), 0);
    const CameraInfo& info = infos[i];
    EXPECT_EQ(info.header.stamp_ns, frame.stamp_ns);
    EXPECT_EQ(info.distortion_model, "plumb_bob");
    EXPECT_EQ(info.width, static_cast<std::uint32_t>(cam.width));
    EXPECT_EQ(info.height, static_cast<std::uint32_t>(cam.height));
    EXPECT_EQ(info.k[0], cam.fx);
    EXPECT_EQ(info.k[2], cam.cx);
    EXPECT_EQ(info.k[4], cam.fy);
    EXPECT_EQ(info.k[5], cam.cy);
    EXPECT_EQ(info.p[0], cam.fx);
    EXPECT_EQ(info.p[10], 1.0);
    ASSERT_EQ(info.d.size(), 5u);
    EXPECT_EQ(info.d[0], cam.distortion.k1);
    EXPECT_EQ(info.d[4], cam.distortion.k3);
  }
}

TEST_F(Ros1Bag, RawImagesArePixelEqualToTheRecording) {
  if (!raw_images_)
    GTEST_SKIP() << kPython << " has no cv2 (apt install python3-opencv), needed for raw images";
  const io::Recording rec = recording();
  const auto bag = open_ros1_bag(path("raw_lz4.bag"));
  const auto images = messages<Image>(*bag, conventions::kCameraImage);
  std::size_t i = 0;
  for (std::size_t f = 0; f < rec.frames().size(); ++f) {
    if (rec.frames()[f].image.empty()) continue;
    ASSERT_LT(i, images.size());
    const cv::Mat want = rec.load_image(f);
    const Image& got = images[i++];
    EXPECT_EQ(got.encoding, "bgr8");
    ASSERT_EQ(got.width, static_cast<std::uint32_t>(want.cols));
    ASSERT_EQ(got.height, static_cast<std::uint32_t>(want.rows));
    ASSERT_EQ(got.step, got.width * 3);
    ASSERT_TRUE(want.isContinuous());
    ASSERT_EQ(got.data.size(), want.total() * want.elemSize());
    EXPECT_EQ(std::memcmp(got.data.data(), want.data, got.data.size()), 0) << "frame " << f;
  }
  EXPECT_EQ(i, images.size());
}

TEST_F(Ros1Bag, ReadsInTimeOrderAndStopsWhenAsked) {
  const auto bag = open_ros1_bag(path("bz2.bag"));
  std::int64_t last = 0;
  std::uint64_t count = 0;
  bag->read({}, [&](const MessageView& m) {
    EXPECT_GE(m.log_time_ns, last);
    last = m.log_time_ns;
    ++count;
    return true;
  });
  EXPECT_EQ(count, bag->summary().message_count);
  count = 0;
  bag->read({topic(*bag, conventions::kOdom), topic(*bag, conventions::kTf)},
            [&](const MessageView&) { return ++count < 3; });
  EXPECT_EQ(count, 3u);
}

// Each damaged bag must give one core::Error line naming the file, at open or while reading.
void expect_one_line_error(const fs::path& file) {
  try {
    const auto bag = open_ros1_bag(file);
    bag->read({}, [&](const MessageView& m) {
      const TopicInfo& t = bag->summary().topics[m.topic];
      if (t.type == "sensor_msgs/LaserScan") decode<LaserScan>(m.data);
      return true;
    });
    ADD_FAILURE() << file << " read without an error";
  } catch (const core::Error& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    EXPECT_NE(what.find(file.string()), std::string::npos) << what;
  }
}

TEST_F(Ros1Bag, TruncatedOrForeignFilesAreOneLineErrors) {
  const std::string bytes = io::read_file(path("plain.bag"));
  for (const double keep : {0.0, 0.001, 0.1, 0.5, 0.9, 0.999}) {
    const fs::path cut = path("cut.bag");
    std::ofstream(cut, std::ios::binary)
        .write(bytes.data(), static_cast<std::streamsize>(bytes.size() * keep));
    SCOPED_TRACE(keep);
    expect_one_line_error(cut);
  }
  std::ofstream(path("text.bag")) << "#ROSBAG V1.2\nnot a bag\n";
  expect_one_line_error(path("text.bag"));
  expect_one_line_error(path("missing.bag"));
  expect_one_line_error(dir_->path());
}

// Bounded fuzz of the whole reader (librosbag, then ros1::decode of every message): mutated bags
// give core::Error or read, never a crash or another exception.
TEST_F(Ros1Bag, MutatedBagsGiveErrorsNotCrashes) {
  const std::string bytes = io::read_file(path("plain.bag"));
  core::Rng rng(13, 2);
  int errors = 0;
  for (int i = 0; i < 100; ++i) {
    const std::string mutated = io::test::mutate(bytes, rng);
    std::ofstream(path("mutated.bag"), std::ios::binary)
        .write(mutated.data(), static_cast<std::streamsize>(mutated.size()));
    try {
      const auto bag = open_ros1_bag(path("mutated.bag"));
      bag->read({}, [&](const MessageView& m) {
        const std::string& type = bag->summary().topics[m.topic].type;
        if (type == "sensor_msgs/LaserScan") decode<LaserScan>(m.data);
        if (type == "nav_msgs/Odometry") decode<Odometry>(m.data);
        if (type == "tf2_msgs/TFMessage") decode<TfMessage>(m.data);
        if (type == "sensor_msgs/CameraInfo") decode<CameraInfo>(m.data);
        if (type == "sensor_msgs/CompressedImage") decode<CompressedImage>(m.data);
        if (type == "std_msgs/String") decode<StringMessage>(m.data);
        return true;
      });
    } catch (const core::Error& e) {
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
      ++errors;
    }
  }
  EXPECT_GT(errors, 50);  // most mutations (truncations above all) are damage the reader sees
}

TEST_F(Ros1Bag, UnindexedBagSaysRosbagReindexFixesIt) {
  write("crashed.bag", "--no-index");
  try {
    open_ros1_bag(path("crashed.bag"));
    FAIL() << "opened";
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("rosbag reindex"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("crashed.bag"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ctxmap::bag
