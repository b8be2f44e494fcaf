#pragma once
// The ROS messages of an exported bag, built from recording data (export.hpp writes them).
// Conversions are exact where the data allow: ranges are the recording's float32 bit for bit,
// image files travel unchanged, rotations follow core::XyzRpy::to_iso3 (R = Rz Ry Rx).
#include <cstdint>
#include <opencv2/core.hpp>
#include <span>
#include <string>
#include <vector>

#include "ctxmap/bag/ros_messages.hpp"
#include "ctxmap/core/calibration.hpp"
#include "ctxmap/core/geometry.hpp"

namespace ctxmap::bag::exported {

Quaternion to_quaternion(const Eigen::Matrix3d& rotation);
Quaternion rpy_quaternion(double roll, double pitch, double yaw);  // Rz(yaw) Ry(pitch) Rx(roll)
Quaternion yaw_quaternion(double yaw);

// /tf_static: base_link -> <laser>_laser for every laser, base_link -> camera_link,
// camera_link -> camera_optical_frame, all stamped stamp_ns.
TfMessage static_transforms(const core::Calibration& calibration, std::int64_t stamp_ns);
// /tf: odom -> base_link.
TfMessage odom_transform(const core::Pose2& odom, std::int64_t stamp_ns);
// The planar pose of child in frame, twist and covariances zero (the recording has neither).
Odometry odometry(const core::Pose2& pose, const std::string& frame, const std::string& child,
                  std::int64_t stamp_ns);

// scan_time = 1 / laser_rate_hz (0 when unknown); time_increment = 0, because a recording's
// scan is instantaneous: every beam is taken at the frame's stamp.
LaserScan laser_scan(const core::LaserSpec& spec, double laser_rate_hz, std::int64_t stamp_ns,
                     std::vector<float> ranges);
// The scan with intensities = the beams' instance ids (ground truth).
LaserScan beam_ids_scan(LaserScan scan, const std::vector<std::uint16_t>& ids);

// "jpeg" or "png" from the file's magic bytes; throws core::Error naming file otherwise.
std::string image_format(std::span<const std::uint8_t> bytes, const std::string& file);
CompressedImage compressed_image(std::vector<std::uint8_t> file_bytes, const std::string& file,
                                 std::int64_t stamp_ns);
Image bgr8_image(const cv::Mat& bgr, std::int64_t stamp_ns);     // 8UC3
Image mono16_image(const cv::Mat& mask, std::int64_t stamp_ns);  // 16UC1, little-endian
CameraInfo camera_info(const core::CameraModel& camera, std::int64_t stamp_ns);  // plumb_bob

}  // namespace ctxmap::bag::exported
