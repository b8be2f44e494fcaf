#include "ctxmap/bag/export_messages.hpp"

#include <cmath>
#include <cstring>
#include <utility>

#include "ctxmap/bag/conventions.hpp"
#include "ctxmap/core/camera.hpp"
#include "ctxmap/core/error.hpp"

namespace ctxmap::bag::exported {
namespace {

Quaternion from_eigen(const Eigen::Quaterniond& q) {
  return {q.x(), q.y(), q.z(), q.w()};
}

Transform to_transform(const core::Iso3& t) {
  Transform out;
  out.translation = {t.translation().x(), t.translation().y(), t.translation().z()};
  out.rotation = to_quaternion(t.linear());
  return out;
}

TransformStamped stamped(std::int64_t stamp_ns, std::string_view parent, std::string child,
                         Transform transform) {
  TransformStamped t;
  t.header = {stamp_ns, std::string(parent)};
  t.child_frame_id = std::move(child);
  t.transform = transform;
  return t;
}

Transform xyz_rpy_transform(const core::XyzRpy& e) {
  Transform out;
  out.translation = {e.x, e.y, e.z};
  out.rotation = rpy_quaternion(e.roll, e.pitch, e.yaw);
  return out;
}

}  // namespace

Quaternion to_quaternion(const Eigen::Matrix3d& rotation) {
  Eigen::Quaterniond q(rotation);
  q.normalize();
  return from_eigen(q);
}

Quaternion rpy_quaternion(double roll, double pitch, double yaw) {
  // The quaternion product in the order of core::rotation_rpy's matrix product.
  const Eigen::Quaterniond q = Eigen::AngleAxisd(yaw, core::Vec3::UnitZ()) *
                               Eigen::AngleAxisd(pitch, core::Vec3::UnitY()) *
                               Eigen::AngleAxisd(roll, core::Vec3::UnitX());
  return from_eigen(q);
}

Quaternion yaw_quaternion(double yaw) {
  return {0.0, 0.0, std::sin(yaw / 2.0), std::cos(yaw / 2.0)};
}

TfMessage static_transforms(const core::Calibration& calibration, std::int64_t stamp_ns) {
  TfMessage tf;
  for (const core::LaserSpec& laser : calibration.lasers)
    tf.transforms.push_back(stamped(stamp_ns, conventions::kBaseFrame,
                                    conventions::laser_frame(laser.name),
                                    xyz_rpy_transform(laser.extrinsics)));
  tf.transforms.push_back(stamped(stamp_ns, conventions::kBaseFrame,
                                  std::string(conventions::kCameraFrame),
                                  xyz_rpy_transform(calibration.base_to_camera)));
  tf.transforms.push_back(stamped(stamp_ns, conventions::kCameraFrame,
                                  std::string(conventions::kCameraOpticalFrame),
                                  to_transform(core::body_from_optical())));
  return tf;
}

TfMessage odom_transform(const core::Pose2& odom, std::int64_t stamp_ns) {
  Transform t;
  t.translation = {odom.x, odom.y, 0.0};
  t.rotation = yaw_quaternion(odom.theta);
  TfMessage tf;
  tf.transforms.push_back(
      stamped(stamp_ns, conventions::kOdomFrame, std::string(conventions::kBaseFrame), t));
  return tf;
}

Odometry odometry(const core::Pose2& pose, const std::string& frame, const std::string& child,
                  std::int64_t stamp_ns) {
  Odometry odom;
  odom.header = {stamp_ns, frame};
  odom.child_frame_id = child;
  odom.pose.position = {pose.x, pose.y, 0.0};
  odom.pose.orientation = yaw_quaternion(pose.theta);
  return odom;
}

LaserScan laser_scan(const core::LaserSpec& spec, double laser_rate_hz, std::int64_t stamp_ns,
                     std::vector<float> ranges) {
  LaserScan scan;
  scan.header = {stamp_ns, conventions::laser_frame(spec.name)};
  scan.angle_min = static_cast<float>(spec.angle_min);
  scan.angle_max = static_cast<float>(spec.angle_max);
  scan.angle_increment = static_cast<float>(spec.angle_increment);
  scan.time_increment = 0.0f;
  scan.scan_time = laser_rate_hz > 0.0 ? static_cast<float>(1.0 / laser_rate_hz) : 0.0f;
  scan.range_min = static_cast<float>(spec.range_min);
  scan.range_max = static_cast<float>(spec.range_max);
  scan.ranges = std::move(ranges);
  return scan;
}

LaserScan beam_ids_scan(LaserScan scan, const std::vector<std::uint16_t>& ids) {
  scan.intensities.assign(ids.begin(), ids.end());
  return scan;
}

std::string image_format(std::span<const std::uint8_t> bytes, const std::string& file) {
  static constexpr std::uint8_t kPng[] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (bytes.size() >= sizeof kPng && std::memcmp(bytes.data(), kPng, sizeof kPng) == 0)
    return "png";
  if (bytes.size() >= 3 && bytes[0] == 0xff && bytes[1] == 0xd8 && bytes[2] == 0xff) return "jpeg";
  throw core::Error("neither a JPEG nor a PNG file (by its first bytes)", {file, 0, ""});
}

CompressedImage compressed_image(std::vector<std::uint8_t> file_bytes, const std::string& file,
                                 std::int64_t stamp_ns) {
  CompressedImage image;
  image.header = {stamp_ns, std::string(conventions::kCameraOpticalFrame)};
  image.format = image_format(file_bytes, file);
  image.data = std::move(file_bytes);
  return image;
}

Image bgr8_image(const cv::Mat& bgr, std::int64_t stamp_ns) {
  if (bgr.type() != CV_8UC3) throw core::Error("a camera image must be 8-bit BGR");
  Image image;
  image.header = {stamp_ns, std::string(conventions::kCameraOpticalFrame)};
  image.height = static_cast<std::uint32_t>(bgr.rows);
  image.width = static_cast<std::uint32_t>(bgr.cols);
  image.encoding = "bgr8";
  image.step = 3 * image.width;
  image.data.resize(static_cast<std::size_t>(image.step) * image.height);
  for (int r = 0; r < bgr.rows; ++r)
    std::memcpy(image.data.data() + static_cast<std::size_t>(r) * image.step, bgr.ptr(r),
                image.step);
  return image;
}

Image mono16_image(const cv::Mat& mask, std::int64_t stamp_ns) {
  if (mask.type() != CV_16UC1) throw core::Error("an instance mask must be 16-bit mono");
  Image image;
  image.header = {stamp_ns, std::string(conventions::kCameraOpticalFrame)};
  image.height = static_cast<std::uint32_t>(mask.rows);
  image.width = static_cast<std::uint32_t>(mask.cols);
  image.encoding = "mono16";
  image.is_bigendian = 0;
  image.step = 2 * image.width;
  image.data.reserve(static_cast<std::size_t>(image.step) * image.height);
  for (int r = 0; r < mask.rows; ++r) {
    const auto* row = mask.ptr<std::uint16_t>(r);
    for (int c = 0; c < mask.cols; ++c) {  // little-endian whatever the host's byte order
      image.data.push_back(static_cast<std::uint8_t>(row[c] & 0xff));
      image.data.push_back(static_cast<std::uint8_t>(row[c] >> 8));
    }
  }
  return image;
}

CameraInfo camera_info(const core::CameraModel& camera, std::int64_t stamp_ns) {
  CameraInfo info;
  info.header = {stamp_ns, std::string(conventions::kCameraOpticalFrame)};
  info.height = static_cast<std::uint32_t>(camera.height);
  info.width = static_cast<std::uint32_t>(camera.width);
  info.distortion_model = "plumb_bob";
  const core::Distortion& d = camera.distortion;
  info.d = {d.k1, d.k2, d.p1, d.p2, d.k3};
  info.k = {camera.fx, 0.0, camera.cx, 0.0, camera.fy, camera.cy, 0.0, 0.0, 1.0};
  info.r = {1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0};
  // Monocular: P = [K | 0], the images are not rectified.
  info.p = {camera.fx, 0.0, camera.cx, 0.0, 0.0, camera.fy, camera.cy, 0.0, 0.0, 0.0, 1.0, 0.0};
  return info;
}

}  // namespace ctxmap::bag::exported
