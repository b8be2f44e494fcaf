#include "ctxmap/slam/laser_frames.hpp"

#include <limits>

namespace ctxmap::slam {

void BeamGeometry::add_beam(int id, const core::Vec2& unit, const core::Vec2& direction) {
  auto table = beams_.use_count() == 1 ? std::const_pointer_cast<BeamTable>(beams_)
                                       : std::make_shared<BeamTable>(*beams_);
  table->push_back({unit, direction, id});
  beams_ = std::move(table);
}

bool BeamGeometry::same_as(const BeamGeometry& o) const {
  return laser_ == o.laser_ && origin_ == o.origin_ && linear_ == o.linear_ &&
         translation_ == o.translation_ && height_ == o.height_ && (beams_ == o.beams_ || *beams_ == *o.beams_);
}

std::size_t LaserFrame::beam_count() const {
  std::size_t n = 0;
  for (const LaserScanRanges& s : scans) n += s.ranges.size();
  return n;
}

LaserScanRanges& LaserFrame::appendable_scan(int laser, const core::Vec2& origin) {
  if (scans.empty() || !scans.back().appendable || scans.back().geometry->laser() != laser ||
      scans.back().geometry->origin() != origin) {
    // Identity mapping: a beam's unit vector is its endpoint itself, read at range 1.
    scans.push_back({std::make_shared<const BeamGeometry>(
                         laser, origin, Eigen::Matrix2d::Identity(), core::Vec2::Zero()),
                     {},
                     true});
  } else if (scans.back().geometry.use_count() > 1) {
    // Shared with a copy of this frame: extend a copy of our own.
    scans.back().geometry = std::make_shared<const BeamGeometry>(*scans.back().geometry);
  }
  return scans.back();
}

void LaserFrame::add_endpoint(const BeamEndpoint& e) {
  LaserScanRanges& s = appendable_scan(e.laser, e.origin);
  // Owned by this frame alone (appendable_scan made sure): the const is the sharing's, not ours.
  std::const_pointer_cast<BeamGeometry>(s.geometry)->add_beam(e.beam, e.point, core::Vec2::Zero());
  s.ranges.push_back(1.0f);
}

void LaserFrame::add_no_return(const core::Vec2& direction, const core::Vec2& origin) {
  LaserScanRanges& s = appendable_scan(0, origin);
  std::const_pointer_cast<BeamGeometry>(s.geometry)
      ->add_beam(static_cast<int>(s.ranges.size()), core::Vec2::Zero(), direction);
  s.ranges.push_back(std::numeric_limits<float>::infinity());
}

}  // namespace ctxmap::slam
