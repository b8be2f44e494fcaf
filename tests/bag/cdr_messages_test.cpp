// The typed CDR codecs: every struct survives encode -> decode, the bytes of small messages are
// the ones XCDR1 prescribes (alignment counted from after the encapsulation header), big-endian
// payloads decode, and malformed payloads throw core::Error.
#include "ctxmap/bag/cdr_messages.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "ctxmap/bag/cdr_writer.hpp"
#include "ctxmap/core/error.hpp"

namespace ctxmap::bag {
namespace {

using Bytes = std::vector<std::uint8_t>;

template <class T>
T decoded(const Bytes& payload) {
  T out;
  cdr::decode(payload, out);
  return out;
}

void expect_header(const Header& a, const Header& b) {
  EXPECT_EQ(a.stamp_ns, b.stamp_ns);
  EXPECT_EQ(a.frame_id, b.frame_id);
}

void expect_vec(const Vector3& a, const Vector3& b) {
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.y, b.y);
  EXPECT_EQ(a.z, b.z);
}

void expect_quat(const Quaternion& a, const Quaternion& b) {
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.y, b.y);
  EXPECT_EQ(a.z, b.z);
  EXPECT_EQ(a.w, b.w);
}

}  // namespace

// Shared with the fuzz test: one message of each type with every field set to a distinct value.
LaserScan sample_scan() {
  LaserScan m;
  m.header = {1'700'000'000'123'456'789, "laser_front"};
  m.angle_min = -2.1f;
  m.angle_max = 2.2f;
  m.angle_increment = 0.01f;
  m.time_increment = 1e-5f;
  m.scan_time = 0.1f;
  m.range_min = 0.05f;
  m.range_max = 30.0f;
  for (int i = 0; i < 13; ++i) m.ranges.push_back(0.5f * static_cast<float>(i) + 0.25f);
  m.ranges[3] = std::numeric_limits<float>::infinity();
  m.intensities = {1.0f, 2.0f, 3.0f};
  return m;
}

Image sample_image() {
  Image m;
  m.header = {42, "camera_optical"};
  m.height = 2;
  m.width = 3;
  m.encoding = "rgb8";
  m.is_bigendian = 0;
  m.step = 9;
  for (int i = 0; i < 18; ++i) m.data.push_back(static_cast<std::uint8_t>(i * 13));
  return m;
}

CompressedImage sample_compressed() {
  CompressedImage m;
  m.header = {-5, "cam"};
  m.format = "rgb8; jpeg compressed bgr8";
  m.data = {0xff, 0xd8, 0xff, 0xe0, 1, 2, 3};
  return m;
}

CameraInfo sample_camera_info() {
  CameraInfo m;
  m.header = {7'000'000'001, "camera_optical"};
  m.height = 480;
  m.width = 640;
  m.distortion_model = "rational_polynomial";
  m.d = {0.1, -0.2, 0.001, 0.002, 0.03, 0.4, 0.5, 0.6};
  for (int i = 0; i < 9; ++i) m.k[i] = 100.0 + i;
  for (int i = 0; i < 9; ++i) m.r[i] = i % 4 == 0 ? 1.0 : 0.0;
  for (int i = 0; i < 12; ++i) m.p[i] = 200.0 + i;
  m.binning_x = 1;
  m.binning_y = 2;
  m.roi = {10, 20, 30, 40, true};
  return m;
}

Odometry sample_odometry() {
  Odometry m;
  m.header = {123, "odom"};
  m.child_frame_id = "base_link";
  m.pose.position = {1.5, -2.5, 0.125};
  m.pose.orientation = {0.0, 0.0, 0.38268343236508978, 0.92387953251128674};
  for (int i = 0; i < 36; ++i) m.pose_covariance[i] = 0.01 * i;
  m.twist.linear = {0.3, 0.0, 0.0};
  m.twist.angular = {0.0, 0.0, -0.2};
  for (int i = 0; i < 36; ++i) m.twist_covariance[i] = -0.02 * i;
  return m;
}

TfMessage sample_tf() {
  TfMessage m;
  TransformStamped a;
  a.header = {99, "base_link"};
  a.child_frame_id = "laser_front";
  a.transform = {{0.2, 0.0, 0.3}, {0.0, 0.0, 1.0, 0.0}};
  TransformStamped b = a;
  b.header.frame_id = "map";
  b.child_frame_id = "odom";
  b.transform.translation = {-1.0, 2.0, 0.0};
  m.transforms = {a, b};
  return m;
}

StringMessage sample_string() {
  return {"Hello, world! 7"};
}

namespace {

TEST(CdrMessages, LaserScanRoundTrip) {
  const LaserScan m = sample_scan();
  const LaserScan d = decoded<LaserScan>(cdr::encode(m));
  expect_header(d.header, m.header);
  EXPECT_EQ(d.angle_min, m.angle_min);
  EXPECT_EQ(d.angle_max, m.angle_max);
  EXPECT_EQ(d.angle_increment, m.angle_increment);
  EXPECT_EQ(d.time_increment, m.time_increment);
  EXPECT_EQ(d.scan_time, m.scan_time);
  EXPECT_EQ(d.range_min, m.range_min);
  EXPECT_EQ(d.range_max, m.range_max);
  EXPECT_EQ(d.ranges, m.ranges);
  EXPECT_EQ(d.intensities, m.intensities);
}

TEST(CdrMessages, ImageRoundTrip) {
  const Image m = sample_image();
  const Image d = decoded<Image>(cdr::encode(m));
  expect_header(d.header, m.header);
  EXPECT_EQ(d.height, m.height);
  EXPECT_EQ(d.width, m.width);
  EXPECT_EQ(d.encoding, m.encoding);
  EXPECT_EQ(d.is_bigendian, m.is_bigendian);
  EXPECT_EQ(d.step, m.step);
  EXPECT_EQ(d.data, m.data);
}

TEST(CdrMessages, CompressedImageRoundTrip) {
  const CompressedImage m = sample_compressed();
  const CompressedImage d = decoded<CompressedImage>(cdr::encode(m));
  expect_header(d.header, m.header);
  EXPECT_EQ(d.format, m.format);
  EXPECT_EQ(d.data, m.data);
}

TEST(CdrMessages, CameraInfoRoundTrip) {
  const CameraInfo m = sample_camera_info();
  const CameraInfo d = decoded<CameraInfo>(cdr::encode(m));
  expect_header(d.header, m.header);
  EXPECT_EQ(d.height, m.height);
  EXPECT_EQ(d.width, m.width);
  EXPECT_EQ(d.distortion_model, m.distortion_model);
  EXPECT_EQ(d.d, m.d);
  EXPECT_EQ(d.k, m.k);
  EXPECT_EQ(d.r, m.r);
  EXPECT_EQ(d.p, m.p);
  EXPECT_EQ(d.binning_x, m.binning_x);
  EXPECT_EQ(d.binning_y, m.binning_y);
  EXPECT_EQ(d.roi.x_offset, m.roi.x_offset);
  EXPECT_EQ(d.roi.y_offset, m.roi.y_offset);
  EXPECT_EQ(d.roi.height, m.roi.height);
  EXPECT_EQ(d.roi.width, m.roi.width);
  EXPECT_EQ(d.roi.do_rectify, m.roi.do_rectify);
}

TEST(CdrMessages, OdometryRoundTrip) {
  const Odometry m = sample_odometry();
  const Odometry d = decoded<Odometry>(cdr::encode(m));
  expect_header(d.header, m.header);
  EXPECT_EQ(d.child_frame_id, m.child_frame_id);
  expect_vec(d.pose.position, m.pose.position);
  expect_quat(d.pose.orientation, m.pose.orientation);
  EXPECT_EQ(d.pose_covariance, m.pose_covariance);
  expect_vec(d.twist.linear, m.twist.linear);
  expect_vec(d.twist.angular, m.twist.angular);
  EXPECT_EQ(d.twist_covariance, m.twist_covariance);
}

TEST(CdrMessages, TfMessageRoundTrip) {
  const TfMessage m = sample_tf();
  const TfMessage d = decoded<TfMessage>(cdr::encode(m));
  ASSERT_EQ(d.transforms.size(), m.transforms.size());
  for (std::size_t i = 0; i < m.transforms.size(); ++i) {
    expect_header(d.transforms[i].header, m.transforms[i].header);
    EXPECT_EQ(d.transforms[i].child_frame_id, m.transforms[i].child_frame_id);
    expect_vec(d.transforms[i].transform.translation, m.transforms[i].transform.translation);
    expect_quat(d.transforms[i].transform.rotation, m.transforms[i].transform.rotation);
  }
  EXPECT_TRUE(decoded<TfMessage>(cdr::encode(TfMessage{})).transforms.empty());
}

TEST(CdrMessages, StringRoundTrip) {
  EXPECT_EQ(decoded<StringMessage>(cdr::encode(sample_string())).data, "Hello, world! 7");
  EXPECT_EQ(decoded<StringMessage>(cdr::encode(StringMessage{})).data, "");
}

TEST(CdrMessages, StringBytesByHand) {
  EXPECT_EQ(cdr::encode(StringMessage{"hi"}),
            (Bytes{0x00, 0x01, 0x00, 0x00, 3, 0, 0, 0, 'h', 'i', 0}));
  // rclcpp writes an empty string as length 1 and a NUL; some writers write length 0.
  EXPECT_EQ(cdr::encode(StringMessage{}), (Bytes{0x00, 0x01, 0x00, 0x00, 1, 0, 0, 0, 0}));
  EXPECT_EQ(decoded<StringMessage>({0x00, 0x01, 0x00, 0x00, 0, 0, 0, 0}).data, "");
}

TEST(CdrMessages, CompressedImageBytesByHand) {
  CompressedImage m;
  m.header = {1'000'000'002, "ab"};
  m.format = "png";
  m.data = {7};
  const Bytes expected = {0x00, 0x01, 0x00, 0x00,                    // CDR_LE, options 0
                          1,    0,    0,    0,                       // stamp.sec = 1
                          2,    0,    0,    0,                       // stamp.nanosec = 2
                          3,    0,    0,    0,    'a', 'b', 0,       // frame_id "ab"
                          0,                                         // pad to 4
                          4,    0,    0,    0,    'p', 'n', 'g', 0,  // format
                          1,    0,    0,    0,    7};                // data = {7}
  EXPECT_EQ(cdr::encode(m), expected);
  const CompressedImage d = decoded<CompressedImage>(expected);
  EXPECT_EQ(d.header.stamp_ns, 1'000'000'002);
  EXPECT_EQ(d.header.frame_id, "ab");
  EXPECT_EQ(d.format, "png");
  EXPECT_EQ(d.data, Bytes{7});
}

// The float64 fields start at body offset 24 (payload offset 28): 8-byte alignment counts from
// after the 4-byte header, so a writer aligning from the payload start (offset 32) is caught.
TEST(CdrMessages, OdometryAlignmentByHand) {
  Odometry m;
  m.header = {0, "ab"};
  m.child_frame_id = "c";
  m.pose.position = {1.0, 0.0, 0.0};
  const Bytes b = cdr::encode(m);
  ASSERT_EQ(b.size(), 4u + 24 + 7 * 8 + 36 * 8 + 6 * 8 + 36 * 8);
  const Bytes head = {0x00, 0x01, 0x00, 0x00, 0,   0,   0,    0,   0, 0, 0, 0,  // stamp
                      3,    0,    0,    0,    'a', 'b', 0,    0,                // "ab" + pad
                      2,    0,    0,    0,    'c', 0,   0,    0,                // "c" + pad to 8
                      0,    0,    0,    0,    0,   0,   0xf0, 0x3f};            // position.x = 1.0
  ASSERT_GE(b.size(), head.size());
  EXPECT_EQ(Bytes(b.begin(), b.begin() + static_cast<std::ptrdiff_t>(head.size())), head);
  EXPECT_EQ(decoded<Odometry>(b).pose.position.x, 1.0);
  EXPECT_EQ(decoded<Odometry>(b).pose.orientation.w, 1.0);
}

TEST(CdrMessages, BigEndianByHand) {
  const Bytes be = {0x00, 0x00, 0x00, 0x00,  // CDR_BE
                    0,    0,    0,    1,    0, 0,   0,   2,   0, 0, 0, 3, 'a', 'b', 0,
                    0,    0,    0,    0,    4, 'p', 'n', 'g', 0, 0, 0, 0, 2,   7,   8};
  const CompressedImage d = decoded<CompressedImage>(be);
  EXPECT_EQ(d.header.stamp_ns, 1'000'000'002);
  EXPECT_EQ(d.header.frame_id, "ab");
  EXPECT_EQ(d.format, "png");
  EXPECT_EQ(d.data, (Bytes{7, 8}));
}

TEST(CdrMessages, BigEndianLaserScan) {
  const LaserScan m = sample_scan();
  cdr::Writer w(cdr::ByteOrder::kBig);
  w.i32(static_cast<std::int32_t>(m.header.stamp_ns / 1'000'000'000));
  w.u32(static_cast<std::uint32_t>(m.header.stamp_ns % 1'000'000'000));
  w.string(m.header.frame_id);
  for (float f : {m.angle_min, m.angle_max, m.angle_increment, m.time_increment, m.scan_time,
                  m.range_min, m.range_max})
    w.f32(f);
  w.write_sequence(m.ranges);
  w.write_sequence(m.intensities);
  const Bytes be = w.take();
  ASSERT_EQ(be[1], 0x00);
  // 0.25f is 0x3e800000: its most significant byte comes first in big endian.
  const std::size_t first_range = 4 + 8 + 4 + m.header.frame_id.size() + 1 + 28 + 4;
  EXPECT_EQ(be[first_range], 0x3e);
  const LaserScan d = decoded<LaserScan>(be);
  expect_header(d.header, m.header);
  EXPECT_EQ(d.angle_increment, m.angle_increment);
  EXPECT_EQ(d.ranges, m.ranges);
  EXPECT_EQ(d.intensities, m.intensities);
}

TEST(CdrMessages, StampsBeforeEpochAndLarge) {
  CompressedImage m;
  for (std::int64_t stamp : {std::int64_t{-1}, std::int64_t{-1'500'000'000},
                             std::int64_t{2'147'483'647} * 1'000'000'000 + 999'999'999,
                             std::int64_t{-2'147'483'648} * 1'000'000'000}) {
    m.header.stamp_ns = stamp;
    EXPECT_EQ(decoded<CompressedImage>(cdr::encode(m)).header.stamp_ns, stamp);
  }
  m.header.stamp_ns = -1;
  const Bytes b = cdr::encode(m);
  EXPECT_EQ(Bytes(b.begin() + 4, b.begin() + 12),
            (Bytes{0xff, 0xff, 0xff, 0xff, 0xff, 0xc9, 0x9a, 0x3b}));  // sec -1, 999999999 ns
  m.header.stamp_ns = std::int64_t{2'147'483'648} * 1'000'000'000;
  EXPECT_THROW(cdr::encode(m), core::Error);
  // A nanosec field beyond 1e9 (not normalised by its writer) still adds up.
  const Bytes odd = {0x00, 0x01, 0, 0, 1, 0, 0, 0, 0x00, 0xca, 0x9a, 0x3b,  // 1 s + 1e9 ns
                     1,    0,    0, 0, 0, 0, 0, 0,                          // frame_id ""
                     1,    0,    0, 0, 0, 0, 0, 0,                          // format ""
                     0,    0,    0, 0};                                     // no data
  EXPECT_EQ(decoded<CompressedImage>(odd).header.stamp_ns, 2'000'000'000);
}

}  // namespace
}  // namespace ctxmap::bag
