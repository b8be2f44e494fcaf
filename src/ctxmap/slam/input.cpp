#include "ctxmap/slam/input.hpp"

#include <cmath>
#include <limits>

namespace ctxmap::slam {
namespace {

constexpr float kNoBeam = std::numeric_limits<float>::quiet_NaN();
constexpr float kNoReturn = std::numeric_limits<float>::infinity();

// The planar geometry of a recording's laser: beam b's point is the planar part of
// base_from_laser * (r cos a_b, r sin a_b, 0).
std::shared_ptr<const BeamGeometry> laser_geometry(int laser, const core::LaserSpec& spec,
                                                   const core::Iso3& base_from_laser,
                                                   std::size_t beams) {
  const core::Vec3 o3 = base_from_laser.translation();
  const core::Vec2 origin(o3.x(), o3.y());
  auto g = std::make_shared<BeamGeometry>(laser, origin,
                                          base_from_laser.linear().topLeftCorner<2, 2>(), origin);
  g->set_height(o3.z());
  for (std::size_t b = 0; b < beams; ++b) {
    const double a = spec.beam_angle(static_cast<int>(b));
    const core::Vec3 dir = base_from_laser.linear() * core::Vec3(std::cos(a), std::sin(a), 0);
    g->add_beam(static_cast<int>(b), core::Vec2(std::cos(a), std::sin(a)),
                core::Vec2(dir.x(), dir.y()).normalized());
  }
  return g;
}

}  // namespace

std::vector<LaserFrame> frames_from_recording(const io::Recording& rec) {
  const auto& lasers = rec.calibration().lasers;
  std::vector<core::Iso3> base_from_laser;
  std::vector<std::shared_ptr<const BeamGeometry>> geometry(lasers.size());
  for (const auto& l : lasers) base_from_laser.push_back(l.extrinsics.to_iso3());
  std::vector<LaserFrame> frames;
  for (std::size_t f = 0; f < rec.frames().size(); ++f) {
    const io::FrameRecord& row = rec.frames()[f];
    LaserFrame frame;
    frame.index = row.index;
    frame.stamp_ns = row.stamp_ns;
    frame.odom = row.odom;
    for (std::size_t l = 0; l < lasers.size(); ++l) {
      if (l >= row.scans.size() || row.scans[l].empty()) continue;
      const core::LaserSpec& spec = lasers[l];
      core::Scan scan = rec.load_scan(f, l);
      if (!geometry[l] || geometry[l]->size() < scan.ranges.size())
        geometry[l] = laser_geometry(static_cast<int>(l), spec, base_from_laser[l],
                                     std::max<std::size_t>(scan.ranges.size(), spec.beam_count()));
      for (float& r : scan.ranges) {
        if (spec.is_valid(r)) continue;
        r = std::isinf(r) && r > 0 ? kNoReturn : kNoBeam;
      }
      scan.ranges.shrink_to_fit();
      frame.scans.push_back({geometry[l], std::move(scan.ranges)});
    }
    if (!frame.scans.empty()) frames.push_back(std::move(frame));
  }
  return frames;
}

std::vector<LaserFrame> frames_from_carmen(const io::CarmenLog& log) {
  std::vector<LaserFrame> frames;
  frames.reserve(log.lasers.size());
  std::shared_ptr<const BeamGeometry> last;
  for (std::size_t i = 0; i < log.lasers.size(); ++i) {
    const io::CarmenLaserRecord& rec = log.lasers[i];
    LaserFrame frame;
    frame.index = static_cast<int>(i);
    frame.stamp_ns = std::llround(rec.stamp_s * 1e9);
    frame.odom = rec.odom;
    // A log's laser may sit differently on every record (if only by rounding): a new geometry
    // then, but the beam table is shared while the beams' angles stay the same.
    const core::Pose2 mount = core::relative(rec.odom, rec.laser_pose);
    auto beams = std::make_shared<BeamGeometry::BeamTable>();
    beams->reserve(rec.ranges.size());
    std::vector<float> ranges(rec.ranges.size());
    for (std::size_t b = 0; b < rec.ranges.size(); ++b) {
      const float r = rec.ranges[b];
      const double a = rec.angle_min + b * rec.angle_increment + mount.theta;
      const core::Vec2 dir(std::cos(a), std::sin(a));
      beams->push_back({dir, dir, static_cast<int>(b)});
      if (std::isfinite(r) && r > 0.0f && r < rec.range_max)
        ranges[b] = r;
      else
        ranges[b] = r >= rec.range_max ? kNoReturn : kNoBeam;
    }
    std::shared_ptr<const BeamGeometry::BeamTable> table = std::move(beams);
    if (last && *last->beams() == *table) table = last->beams();
    auto g = std::make_shared<const BeamGeometry>(
        0, mount.translation(), Eigen::Matrix2d::Identity(), mount.translation(), std::move(table));
    if (!last || !last->same_as(*g)) last = std::move(g);
    frame.scans.push_back({last, std::move(ranges)});
    frames.push_back(std::move(frame));
  }
  return frames;
}

}  // namespace ctxmap::slam
