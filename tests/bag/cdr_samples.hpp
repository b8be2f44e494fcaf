#pragma once
// One message of each typed-codec struct with every field set to a distinct value, for the CDR
// round-trip, dynamic-decoder and fuzz tests.
#include <limits>

#include "ctxmap/bag/ros_messages.hpp"

namespace ctxmap::bag::test {

inline LaserScan sample_scan() {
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

inline Image sample_image() {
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

inline CompressedImage sample_compressed() {
  CompressedImage m;
  m.header = {-5, "cam"};
  m.format = "rgb8; jpeg compressed bgr8";
  m.data = {0xff, 0xd8, 0xff, 0xe0, 1, 2, 3};
  return m;
}

inline CameraInfo sample_camera_info() {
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

inline Odometry sample_odometry() {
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

inline TfMessage sample_tf() {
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

inline StringMessage sample_string() {
  return {"Hello, world! 7"};
}

}  // namespace ctxmap::bag::test
