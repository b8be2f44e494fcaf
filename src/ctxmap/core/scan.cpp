#include "ctxmap/core/scan.hpp"

namespace ctxmap::core {

int LaserSpec::beam_count() const {
  if (!(angle_increment > 0.0) || angle_max < angle_min) return 0;
  // The small epsilon keeps 270 deg / 0.5 deg at 541 beams despite rounding in the inputs.
  return static_cast<int>(std::floor((angle_max - angle_min) / angle_increment + 1e-6)) + 1;
}

std::vector<Vec3> scan_points_laser(const LaserSpec& spec, const std::vector<float>& ranges) {
  std::vector<Vec3> points;
  points.reserve(ranges.size());
  for (std::size_t i = 0; i < ranges.size(); ++i) {
    if (!spec.is_valid(ranges[i])) continue;
    const double a = spec.beam_angle(static_cast<int>(i));
    points.emplace_back(ranges[i] * std::cos(a), ranges[i] * std::sin(a), 0.0);
  }
  return points;
}

}  // namespace ctxmap::core
