#pragma once
// 2D laser scanners: their geometry and one stamped scan.

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "ctxmap/core/geometry.hpp"

namespace ctxmap::core {

struct LaserSpec {
  std::string name;
  XyzRpy extrinsics;  // laser frame in base_link
  double angle_min = 0.0;
  double angle_max = 0.0;
  double angle_increment = 0.0;
  double range_min = 0.0;
  double range_max = 0.0;

  // Beams from angle_min to angle_max inclusive, as sensor_msgs/LaserScan.
  int beam_count() const;
  double beam_angle(int i) const { return angle_min + i * angle_increment; }
  // NaN (dropout), inf (no return), and ranges outside (range_min, range_max) carry no point.
  bool is_valid(float range) const {
    return std::isfinite(range) && range > range_min && range < range_max;
  }
  bool operator==(const LaserSpec&) const = default;
};

struct Scan {
  std::int64_t stamp_ns = 0;
  std::vector<float> ranges;
};

// Valid beam endpoints in the laser frame (z = 0 in that frame).
std::vector<Vec3> scan_points_laser(const LaserSpec& spec, const std::vector<float>& ranges);

}  // namespace ctxmap::core
