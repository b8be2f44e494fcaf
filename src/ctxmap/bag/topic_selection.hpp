#pragma once
// Which bag topic plays which role in the import: lasers (one primary, the frame clock), the
// camera image and its CameraInfo, odometry, /tf, /tf_static and the ground-truth topics of
// ctxmap export-bag. Topics are detected by type; the import config picks between candidates.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "ctxmap/bag/bag.hpp"
#include "ctxmap/bag/import_config.hpp"

namespace ctxmap::bag {

struct SelectedLaser {
  std::size_t topic = 0;
  std::string name;  // the recording's laser name (scans/<name>/)
};

struct TopicSelection {
  std::vector<SelectedLaser> lasers;  // in bag order
  std::size_t primary = 0;            // index into lasers: the laser whose scans make the frames
  std::optional<std::size_t> image;
  bool image_compressed = false;
  std::optional<std::size_t> camera_info;
  std::optional<std::size_t> odom;  // nav_msgs/Odometry; empty with odom_from_tf: from /tf
  bool odom_from_tf = false;
  std::optional<std::size_t> tf, tf_static;
  std::optional<std::size_t> gt_odom, gt_objects, gt_scene, gt_mask;
  std::vector<std::optional<std::size_t>> gt_beams;  // one per laser
  // "role: topic (why)" for the report and `bag info`.
  std::vector<std::string> notes;
  // Topics of other types, or not chosen, with the reason (skipped, never parsed).
  std::vector<std::string> skipped;
  // One line each: what stops an import (ambiguous or missing roles, a wrong configured type).
  std::vector<std::string> errors;
};

// Never throws: problems go to errors, so `bag info` can show them beside what was found.
TopicSelection select_topics(const BagSummary& bag, const ImportConfig& config);

// "/front/scan" -> "front", "/scan" -> "scan", "/robot/laser_1/scan" -> "robot_laser_1".
std::string laser_name_from_topic(const std::string& topic);

}  // namespace ctxmap::bag
