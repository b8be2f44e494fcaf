#pragma once
// CARMEN log files (the format of the classic SLAM benchmark logs such as Intel and CSAIL):
// FLASER and ROBOTLASER1 laser records with their odometry. Other record types are skipped.
//
// FLASER n r_1..r_n x y theta odom_x odom_y odom_theta ipc_timestamp hostname logger_timestamp
//   n beams over 180 degrees starting at -90 degrees; x y theta is the laser pose.
// ROBOTLASER1 type start_angle fov resolution max_range accuracy remission_mode n r_1..r_n
//   m rem_1..rem_m laser_x laser_y laser_theta robot_x robot_y robot_theta tv rv
//   forward_safety side_safety turn_axis ipc_timestamp hostname logger_timestamp

#include <filesystem>
#include <string>
#include <vector>

#include "ctxmap/core/geometry.hpp"
#include "ctxmap/core/trajectory.hpp"

namespace ctxmap::io {

struct CarmenLaserRecord {
  int line = 0;          // 1-based line in the file
  double stamp_s = 0.0;  // the logger timestamp (last field), seconds
  double angle_min = 0.0;
  double angle_increment = 0.0;
  double range_max = 0.0;  // the record's own (ROBOTLASER1) or CarmenReadOptions::max_range
  std::vector<float> ranges;
  core::Pose2 laser_pose;  // laser in the odometry frame, as logged
  core::Pose2 odom;        // robot in the odometry frame
};

struct CarmenLog {
  std::vector<CarmenLaserRecord> lasers;  // in file order
  std::vector<std::string> warnings;      // e.g. timestamps going backwards, "file:line: ..."
};

struct CarmenReadOptions {
  // FLASER records carry no maximum range; readings at or beyond it are "no return".
  double max_range = 81.0;
  // Consecutive laser records further apart than this (time or odometry travel) get a warning: a
  // scan matcher's motion prior is unreliable across such gaps. Subsampled logs such as Intel
  // (~3 s between scans) exceed the time limit at most records, so consumers summarise.
  double max_gap_s = 2.0;
  double max_gap_m = 1.0;
};

// Throws core::Error naming file, line and field on a malformed laser record, and naming the file
// when it holds no laser record at all. '#' starts a comment; lines of other record types are
// skipped; lines that are no record at all (not starting with an upper-case type name) are skipped
// with one warning that counts them, first in `warnings`.
CarmenLog read_carmen(const std::filesystem::path& path, const CarmenReadOptions& options = {});
CarmenLog parse_carmen(const std::string& text, const std::string& name,
                       const CarmenReadOptions& options = {});

// The logged odometry as a trajectory (dead reckoning): index = laser record number from 0,
// stamp_ns = llround(stamp_s * 1e9), pose = odom.
core::Trajectory odometry_trajectory(const CarmenLog& log);

}  // namespace ctxmap::io
