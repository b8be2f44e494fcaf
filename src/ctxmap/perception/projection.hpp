#pragma once
// Laser points onto the image: which pixel each point lands on, and whether the camera can actually
// see it there.

#include <vector>

#include "ctxmap/core/calibration.hpp"
#include "ctxmap/core/geometry.hpp"
#include "ctxmap/perception/laser_points.hpp"

namespace ctxmap::perception {

struct ProjectionConfig {
  double min_depth = 0.05;
  double neighbourhood_px = 4.0;
  double depth_margin = 0.25;
};

// The overlap filter: laser and camera sit apart, so the laser sees surfaces behind a nearer object
// that the camera does not see, and those points project onto the nearer object. Among points that
// land within neighbourhood_px of each other in the image, points more than depth_margin metres
// deeper than the nearest one are therefore dropped (marked kept = false).
template <class V>
void visit_fields(V& v, ProjectionConfig& c) {
  v.field("min_depth", c.min_depth,
          "[m] points this close to the camera plane or behind it are not projected");
  v.field("neighbourhood_px", c.neighbourhood_px,
          "[px] overlap filter: points landing within this distance of each other in the image are "
          "compared; the laser, sitting apart from the camera, sees surfaces behind nearer objects "
          "that the camera cannot, and those points project onto the nearer object; <= 0 disables "
          "the filter");
  v.field("depth_margin", c.depth_margin,
          "[m] overlap filter: a point more than this much deeper than the nearest point in its "
          "neighbourhood is dropped as hidden from the camera");
}

struct ProjectedPoint {
  LaserPoint point;
  core::Vec2 pixel;    // (u, v), as CameraModel::project
  double depth = 0.0;  // z in the optical frame [m]
  bool kept = true;    // false: dropped by the overlap filter as hidden from the camera
};

// Points in front of the camera (z > min_depth) whose pixel lies in the image, in input order, with
// the overlap filter applied (dropped points are returned with kept = false). Linear in the number
// of points for realistic scans: image buckets of neighbourhood size, each point compared with the
// points of the 3x3 buckets around it.
std::vector<ProjectedPoint> project_points(const std::vector<LaserPoint>& points,
                                           const core::Calibration& calibration,
                                           const ProjectionConfig& config);

}  // namespace ctxmap::perception
