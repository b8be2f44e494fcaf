#pragma once
// The ctxmap recording: a directory any robot's data can be converted into and every stage reads.
// Format: docs/recording-format.md (format_version 1).
//
//   recording.yaml       format version, sensors, calibration, rates, conventions
//   frames.csv           index,stamp_ns,odom_x,odom_y,odom_theta,image,scan_<laser>...
//   images/NNNNNN.jpg    RGB images (PNG or JPEG)
//   scans/<laser>/NNNNNN.scan   ranges, binary (see scan_file.hpp) or .csv
//   gt/                  optional ground truth (poses.csv, objects.yaml, masks/, beams/<laser>/,
//   scene.yaml)

#include <cstdint>
#include <filesystem>
#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "ctxmap/core/calibration.hpp"
#include "ctxmap/core/geometry.hpp"
#include "ctxmap/core/scan.hpp"
#include "ctxmap/core/semantics.hpp"

namespace ctxmap::io {

inline constexpr int kRecordingFormatVersion = 1;

struct RecordingInfo {
  int format_version = kRecordingFormatVersion;
  std::string name;
  std::string base_frame = "base_link";
  std::string odom_frame = "odom";
  core::Calibration calibration;
  double laser_rate_hz = 0.0;          // nominal, informational
  double camera_rate_hz = 0.0;         // nominal, informational
  std::string scan_format = "binary";  // binary | csv: how the writer stores scans
  std::string image_format = "jpg";    // jpg | png: how the writer stores images
  int jpeg_quality = 92;
};

struct FrameRecord {
  int index = 0;
  std::int64_t stamp_ns = 0;
  core::Pose2 odom;                // wheel odometry pose in the odom frame
  std::string image;               // path relative to the recording, empty = no image this frame
  std::vector<std::string> scans;  // one per laser (calibration order), empty = no scan
};

// Ground truth for one object instance (gt/objects.yaml).
struct GtObject {
  int id = 0;  // 1..65535, the value in masks and beam files
  std::string name;
  std::string class_name;
  core::Movability movability = core::Movability::kUnknown;
  std::vector<std::string> aliases;  // other class names that count as correct
  int carrier_id = 0;                // the object it stands on (pallet on a pallet jack), 0 = floor
  core::Pose2 pose;                  // object frame in the world
  // Oriented 3D box around the whole object, world frame.
  core::Vec3 box_center = core::Vec3::Zero();
  core::Vec3 box_size = core::Vec3::Zero();
  double box_yaw = 0.0;
  std::vector<core::Vec2> footprint;  // convex polygon (counter-clockwise), world frame
};

struct GroundTruth {
  std::vector<core::Pose2> poses;  // one per frame, world frame; empty if absent
  std::vector<GtObject> objects;
  bool has_masks = false;
  bool has_beams = false;
  const GtObject* find(int id) const;
};

// An opened, validated recording. open() checks everything that a stage would otherwise trip over
// later: the YAML schema, every CSV row, that each referenced file exists, scan beam counts, and
// image sizes (read from file headers, without decoding).
class Recording {
 public:
  static Recording open(const std::filesystem::path& dir);

  const std::filesystem::path& dir() const { return dir_; }
  const RecordingInfo& info() const { return info_; }
  const core::Calibration& calibration() const { return info_.calibration; }
  const std::vector<FrameRecord>& frames() const { return frames_; }
  const std::optional<GroundTruth>& ground_truth() const { return gt_; }

  core::Scan load_scan(std::size_t frame, std::size_t laser) const;  // empty ranges if none
  cv::Mat load_image(std::size_t frame) const;                       // BGR 8UC3; empty if none
  cv::Mat load_gt_mask(std::size_t frame) const;                     // 16UC1; empty if none
  std::vector<std::uint16_t> load_gt_beams(std::size_t frame, std::size_t laser) const;

 private:
  std::filesystem::path dir_;
  RecordingInfo info_;
  std::vector<FrameRecord> frames_;
  std::optional<GroundTruth> gt_;
};

// Data of one frame to write. Images/masks may be empty (no camera frame at this time).
struct FrameData {
  std::int64_t stamp_ns = 0;
  core::Pose2 odom;
  cv::Mat image;  // BGR 8UC3
  // Instead of image: a JPEG or PNG file's bytes (a bag's CompressedImage), stored as they are
  // under images/NNNNNN.<jpg|png> by their content; their header must give the camera's size.
  std::string encoded_image;
  std::vector<std::vector<float>> scans;  // one per laser, may be empty
  // Ground truth, written when the writer was created with ground truth enabled.
  std::optional<core::Pose2> gt_pose;
  cv::Mat gt_mask;                                   // 16UC1, same size as image
  std::vector<std::vector<std::uint16_t>> gt_beams;  // one per laser, same length as scans
};

// Writes a recording into a staging directory beside the target and renames it into place on
// commit(), so a crash or error never leaves a half-written recording. Frames may be written from
// several threads (write_frame is thread-safe; index decides the file names and the row order).
class RecordingWriter {
 public:
  // overwrite: replace an existing directory at commit; otherwise an existing target is an error.
  RecordingWriter(std::filesystem::path target, RecordingInfo info, bool with_ground_truth,
                  bool overwrite = false);
  ~RecordingWriter();  // removes the staging directory unless committed
  RecordingWriter(const RecordingWriter&) = delete;
  RecordingWriter& operator=(const RecordingWriter&) = delete;

  void write_frame(int index, const FrameData& frame);
  // Without ground truth enabled, set_objects and write_gt_file are no-ops (as FrameData's ground
  // truth). Objects are validated (ids 1..65535, unique, carriers exist) here.
  void set_objects(std::vector<GtObject> objects);
  // Extra file under gt/ (e.g. the scene the recording was simulated from). name is relative to
  // gt/ (subdirectories allowed) and may not be poses.csv, objects.yaml, masks/ or beams/.
  void write_gt_file(const std::string& name, const std::string& content);
  // Writes recording.yaml, frames.csv, gt/poses.csv, gt/objects.yaml and renames into place.
  void commit();

  const std::filesystem::path& staging_dir() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ctxmap::io
