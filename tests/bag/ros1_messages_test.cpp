// ros1::decode on payloads serialized here by hand from the ROS 1 wire format (little-endian
// fields in definition order, uint32 length before strings and variable arrays), so the checks do
// not depend on the library that decodes.
#include "ctxmap/bag/ros1_messages.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#include "ctxmap/core/error.hpp"
#include "ctxmap/core/rng.hpp"
#include "io/mutation.hpp"

namespace ctxmap::bag {
namespace {

class Writer {
 public:
  template <class T>
  Writer& put(T value) {
    const auto* p = reinterpret_cast<const std::uint8_t*>(&value);
    bytes.insert(bytes.end(), p, p + sizeof(T));
    return *this;
  }
  Writer& str(const std::string& s) {
    put<std::uint32_t>(static_cast<std::uint32_t>(s.size()));
    bytes.insert(bytes.end(), s.begin(), s.end());
    return *this;
  }
  Writer& header(std::uint32_t sec, std::uint32_t nsec, const std::string& frame) {
    return put<std::uint32_t>(7).put(sec).put(nsec).str(frame);  // seq, stamp, frame_id
  }
  std::vector<std::uint8_t> bytes;
};

std::vector<std::uint8_t> laser_scan_payload() {
  Writer w;
  w.header(1700000000, 250000000, "front_laser");
  for (const float f : {-1.5f, 1.5f, 0.75f, 0.001f, 0.1f, 0.05f, 30.0f}) w.put(f);
  const float ranges[] = {1.0f, std::numeric_limits<float>::infinity(),
                          std::numeric_limits<float>::quiet_NaN(), 2.5f, 0.0f};
  w.put<std::uint32_t>(5);
  for (const float r : ranges) w.put(r);
  w.put<std::uint32_t>(0);  // no intensities
  return w.bytes;
}

std::vector<std::uint8_t> tf_payload() {
  Writer w;
  w.put<std::uint32_t>(2);
  for (int i = 0; i < 2; ++i) {
    w.header(10, static_cast<std::uint32_t>(i), "base_link").str(i ? "camera_link" : "laser");
    for (const double v : {1.0 + i, 2.0, 3.0, 0.0, 0.0, 0.0, 1.0}) w.put(v);
  }
  return w.bytes;
}

std::vector<std::uint8_t> string_payload() {
  return Writer().str("objects: []\n").bytes;
}

TEST(Ros1Messages, DecodesLaserScanFieldsAndRangesBitExact) {
  const auto payload = laser_scan_payload();
  LaserScan scan;
  ros1::decode(payload.data(), payload.size(), scan);
  EXPECT_EQ(scan.header.stamp_ns, 1700000000250000000LL);
  EXPECT_EQ(scan.header.frame_id, "front_laser");
  EXPECT_EQ(scan.angle_min, -1.5f);
  EXPECT_EQ(scan.angle_increment, 0.75f);
  EXPECT_EQ(scan.range_max, 30.0f);
  ASSERT_EQ(scan.ranges.size(), 5u);
  EXPECT_EQ(std::memcmp(scan.ranges.data(), payload.data() + payload.size() - 4 - 20, 20), 0);
  EXPECT_TRUE(std::isnan(scan.ranges[2]));
  EXPECT_TRUE(scan.intensities.empty());
}

TEST(Ros1Messages, DecodesTfMessageAndString) {
  const auto payload = tf_payload();
  TfMessage tf;
  ros1::decode(payload.data(), payload.size(), tf);
  ASSERT_EQ(tf.transforms.size(), 2u);
  EXPECT_EQ(tf.transforms[1].child_frame_id, "camera_link");
  EXPECT_EQ(tf.transforms[1].header.stamp_ns, 10000000001LL);
  EXPECT_EQ(tf.transforms[1].transform.translation.x, 2.0);
  EXPECT_EQ(tf.transforms[0].transform.rotation.w, 1.0);
  const auto text = string_payload();
  StringMessage s;
  ros1::decode(text.data(), text.size(), s);
  EXPECT_EQ(s.data, "objects: []\n");
}

TEST(Ros1Messages, EveryShortenedPayloadIsAnError) {
  const auto payload = laser_scan_payload();
  for (std::size_t n = 0; n < payload.size(); ++n) {
    LaserScan scan;
    try {
      ros1::decode(payload.data(), n, scan);
      ADD_FAILURE() << "a LaserScan cut to " << n << " bytes decoded";
    } catch (const core::Error& e) {
      EXPECT_NE(std::string(e.what()).find("sensor_msgs/LaserScan"), std::string::npos);
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
    }
  }
}

TEST(Ros1Messages, TrailingBytesAreAnError) {
  auto payload = string_payload();
  payload.push_back(0);
  StringMessage s;
  EXPECT_THROW(ros1::decode(payload.data(), payload.size(), s), core::Error);
}

TEST(Ros1Messages, HugeArrayLengthIsRefusedBeforeAllocating) {
  // A TFMessage claiming 2^32 - 1 transforms: resizing to that would need hundreds of GB.
  const std::vector<std::uint8_t> payload = Writer().put<std::uint32_t>(0xFFFFFFFFu).bytes;
  TfMessage tf;
  try {
    ros1::decode(payload.data(), payload.size(), tf);
    FAIL() << "decoded";
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("4294967295 elements"), std::string::npos) << e.what();
  }
  auto scan = laser_scan_payload();
  const std::size_t ranges_length_at = scan.size() - 4 - 20 - 4;
  const std::uint32_t huge = 0x40000000u;
  std::memcpy(scan.data() + ranges_length_at, &huge, 4);
  LaserScan s;
  EXPECT_THROW(ros1::decode(scan.data(), scan.size(), s), core::Error);
}

// Bounded fuzz: mutated payloads of every hand-built type; only core::Error may escape.
TEST(Ros1MessagesFuzz, MutatedPayloadsGiveErrorsNotCrashes) {
  core::Rng rng(13, 1);
  const std::vector<std::vector<std::uint8_t>> seeds = {laser_scan_payload(), tf_payload(),
                                                        string_payload()};
  int errors = 0;
  for (int i = 0; i < 3000; ++i) {
    const auto& seed = seeds[i % seeds.size()];
    const std::string mutated = io::test::mutate(std::string(seed.begin(), seed.end()), rng);
    const auto* data = reinterpret_cast<const std::uint8_t*>(mutated.data());
    try {
      LaserScan scan;
      ros1::decode(data, mutated.size(), scan);
    } catch (const core::Error&) {
      ++errors;
    }
    try {
      TfMessage tf;
      ros1::decode(data, mutated.size(), tf);
    } catch (const core::Error&) {
      ++errors;
    }
    try {
      Odometry odom;
      ros1::decode(data, mutated.size(), odom);
    } catch (const core::Error&) {
      ++errors;
    }
    try {
      CameraInfo info;
      ros1::decode(data, mutated.size(), info);
    } catch (const core::Error&) {
      ++errors;
    }
    try {
      Image image;
      ros1::decode(data, mutated.size(), image);
    } catch (const core::Error&) {
      ++errors;
    }
  }
  EXPECT_GT(errors, 3000);  // the mutations do reach the error paths
}

}  // namespace
}  // namespace ctxmap::bag
