#pragma once
// What SLAM consumes, independent of where it came from (a ctxmap recording with any number of
// lasers, or a CARMEN log): per scan time, the odometry pose and every valid beam endpoint in the
// robot frame together with the position of the laser that measured it.

#include <cstdint>
#include <string>
#include <vector>

#include "ctxmap/core/geometry.hpp"

namespace ctxmap::slam {

struct BeamEndpoint {
  core::Vec2 point;   // endpoint in base_link (projected onto the plane)
  core::Vec2 origin;  // the laser's position in base_link: where the beam starts
  int laser = 0;
  int beam = 0;
};

struct LaserFrame {
  int index = 0;  // frame index in the source (row of frames.csv, or laser record in a log)
  std::int64_t stamp_ns = 0;
  core::Pose2 odom;
  std::vector<BeamEndpoint> endpoints;  // valid returns only (NaN, inf, out-of-range dropped)
  // Beams with no return within range (+inf): free space up to max range along these directions,
  // in base_link (unit direction, origin). Used for the occupancy grid's free cells.
  std::vector<std::pair<core::Vec2, core::Vec2>> no_return;
};

}  // namespace ctxmap::slam
