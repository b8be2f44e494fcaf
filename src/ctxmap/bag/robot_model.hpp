#pragma once
// The recording's calibration from a bag: each laser's geometry from its first scan and its
// extrinsic from /tf_static (bag::TransformTree, chained through intermediate frames), the camera
// from CameraInfo and the extrinsic of its optical frame, converted to our camera body frame.
// What the bag lacks comes from the import config, and an error names the key that supplies it.
//
// Lasers are brought to our convention (positive angle_increment, z up): a laser mounted upside
// down (its z axis pointing down in base_link) gets the upright extrinsic (rotated by pi about its
// x axis) and its beams mirrored, a negative angle_increment gets the beams reversed. Ranges keep
// their REP 117 meanings, which are those of the recording: NaN dropout, +inf no return within
// range_max, -inf (too close) and other values outside (range_min, range_max) carry no point.
#include <optional>
#include <string>
#include <vector>

#include "ctxmap/bag/import_config.hpp"
#include "ctxmap/bag/ros_messages.hpp"
#include "ctxmap/bag/transform_tree.hpp"
#include "ctxmap/core/calibration.hpp"
#include "ctxmap/core/error.hpp"

namespace ctxmap::bag {

// How one laser's scans become recording scans.
struct LaserConversion {
  std::size_t beams = 0;  // every scan must have this many ranges
  bool reverse = false;   // beam order reversed
  bool flipped = false;   // mounted upside down (extrinsic turned upright)
  bool negative_increment = false;
  // The ranges (or per-beam values such as ground-truth ids) in recording order; throws
  // core::Error when the scan's beam count differs from the first scan's.
  template <class T>
  std::vector<T> apply(const std::vector<T>& values) const;
};

struct LaserInput {
  std::string topic;
  std::string name;  // recording laser name
  LaserScan first;   // the laser's first scan (geometry and frame_id)
};

struct CameraInput {
  std::string image_topic;  // "" when the bag has no images
  std::string info_topic;   // "" when the bag has no CameraInfo
  std::optional<CameraInfo> info;
  std::string image_frame;  // frame_id of the first image, when there was one
};

struct RobotModel {
  core::Calibration calibration;
  std::vector<LaserConversion> lasers;  // calibration.lasers order
  bool has_camera = false;              // false: a placeholder camera (the recording needs one)
  std::vector<std::string> notes;       // where each part came from
};

// Throws core::Error (one line naming the topic, frame and the config key) for what is missing
// or unusable.
RobotModel build_robot_model(const std::vector<LaserInput>& lasers, const CameraInput& camera,
                             const TransformTree& tree, const ImportConfig& config);

// The laser spec and conversion of a first scan, the extrinsic given (laser frame in base_link).
void laser_geometry(const LaserScan& first, const std::string& topic,
                    const Eigen::Isometry3d& base_from_laser, core::LaserSpec& spec,
                    LaserConversion& conversion);

// Intrinsics from CameraInfo; throws naming the topic (zero focal length or size, unsupported
// distortion model).
core::CameraModel camera_from_info(const CameraInfo& info, const std::string& topic);

template <class T>
std::vector<T> LaserConversion::apply(const std::vector<T>& values) const {
  if (values.size() != beams)
    throw core::Error(std::to_string(values.size()) + " beams, the laser's first scan had " +
                      std::to_string(beams));
  if (!reverse) return values;
  return std::vector<T>(values.rbegin(), values.rend());
}

}  // namespace ctxmap::bag
