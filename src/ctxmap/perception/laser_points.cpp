#include "ctxmap/perception/laser_points.hpp"

#include <cmath>

namespace ctxmap::perception {

std::vector<LaserPoint> laser_points(const io::Recording& recording, std::size_t frame) {
  const auto& lasers = recording.calibration().lasers;
  const bool has_beams = recording.ground_truth() && recording.ground_truth()->has_beams;
  std::vector<LaserPoint> points;
  for (std::size_t l = 0; l < lasers.size(); ++l) {
    const core::LaserSpec& spec = lasers[l];
    const core::Scan scan = recording.load_scan(frame, l);
    if (scan.ranges.empty()) continue;
    std::vector<std::uint16_t> ids;
    if (has_beams) ids = recording.load_gt_beams(frame, l);
    // A frame without a gt beam file (or a short one) gives unknown instances, not a misaligned
    // one.
    const bool ids_match = ids.size() == scan.ranges.size();
    const core::Iso3 base_from_laser = spec.extrinsics.to_iso3();
    for (std::size_t b = 0; b < scan.ranges.size(); ++b) {
      const float r = scan.ranges[b];
      if (!spec.is_valid(r)) continue;
      const double a = spec.beam_angle(static_cast<int>(b));
      LaserPoint p;
      p.laser = static_cast<int>(l);
      p.beam = static_cast<int>(b);
      p.p_base = base_from_laser * core::Vec3(r * std::cos(a), r * std::sin(a), 0.0);
      p.gt_instance = ids_match ? static_cast<int>(ids[b]) : -1;
      points.push_back(p);
    }
  }
  return points;
}

}  // namespace ctxmap::perception
