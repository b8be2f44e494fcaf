#include "ctxmap/slam/input.hpp"

#include <cmath>

namespace ctxmap::slam {

std::vector<LaserFrame> frames_from_recording(const io::Recording& rec) {
  const auto& lasers = rec.calibration().lasers;
  std::vector<core::Iso3> base_from_laser;
  for (const auto& l : lasers) base_from_laser.push_back(l.extrinsics.to_iso3());
  std::vector<LaserFrame> frames;
  for (std::size_t f = 0; f < rec.frames().size(); ++f) {
    const io::FrameRecord& row = rec.frames()[f];
    LaserFrame frame;
    frame.index = row.index;
    frame.stamp_ns = row.stamp_ns;
    frame.odom = row.odom;
    bool any = false;
    for (std::size_t l = 0; l < lasers.size(); ++l) {
      if (l >= row.scans.size() || row.scans[l].empty()) continue;
      any = true;
      const core::LaserSpec& spec = lasers[l];
      const core::Scan scan = rec.load_scan(f, l);
      const core::Vec3 o3 = base_from_laser[l].translation();
      const core::Vec2 origin(o3.x(), o3.y());
      for (std::size_t b = 0; b < scan.ranges.size(); ++b) {
        const float r = scan.ranges[b];
        const double a = spec.beam_angle(static_cast<int>(b));
        const core::Vec3 dir =
            base_from_laser[l].linear() * core::Vec3(std::cos(a), std::sin(a), 0);
        if (spec.is_valid(r)) {
          const core::Vec3 p = base_from_laser[l] * core::Vec3(r * std::cos(a), r * std::sin(a), 0);
          frame.endpoints.push_back(
              {core::Vec2(p.x(), p.y()), origin, static_cast<int>(l), static_cast<int>(b)});
        } else if (std::isinf(r) && r > 0) {
          frame.no_return.emplace_back(core::Vec2(dir.x(), dir.y()).normalized(), origin);
        }
      }
    }
    if (any) frames.push_back(std::move(frame));
  }
  return frames;
}

std::vector<LaserFrame> frames_from_carmen(const io::CarmenLog& log) {
  std::vector<LaserFrame> frames;
  frames.reserve(log.lasers.size());
  for (std::size_t i = 0; i < log.lasers.size(); ++i) {
    const io::CarmenLaserRecord& rec = log.lasers[i];
    LaserFrame frame;
    frame.index = static_cast<int>(i);
    frame.stamp_ns = std::llround(rec.stamp_s * 1e9);
    frame.odom = rec.odom;
    const core::Pose2 mount = core::relative(rec.odom, rec.laser_pose);
    for (std::size_t b = 0; b < rec.ranges.size(); ++b) {
      const float r = rec.ranges[b];
      const double a = rec.angle_min + b * rec.angle_increment + mount.theta;
      const core::Vec2 dir(std::cos(a), std::sin(a));
      if (std::isfinite(r) && r > 0.0f && r < rec.range_max) {
        frame.endpoints.push_back(
            {mount.translation() + double(r) * dir, mount.translation(), 0, static_cast<int>(b)});
      } else if (r >= rec.range_max) {
        frame.no_return.emplace_back(dir, mount.translation());
      }
    }
    frames.push_back(std::move(frame));
  }
  return frames;
}

}  // namespace ctxmap::slam
