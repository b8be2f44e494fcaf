#pragma once
// Laser points onto the image: which pixel each point lands on, and whether the camera can actually
// see it there.

#include <array>
#include <vector>

#include "ctxmap/core/calibration.hpp"
#include "ctxmap/core/config_fields.hpp"
#include "ctxmap/core/geometry.hpp"
#include "ctxmap/perception/laser_points.hpp"

namespace ctxmap::perception {

struct ProjectionConfig {
  double min_depth = 0.05;
  double neighbourhood_px = 4.0;
  double depth_margin = 0.25;
  double occluder_height = 2.0;
  double surface_gap = 0.2;
  double bridge_width = 1.0;
};

// The overlap filter: laser and camera sit apart, so the laser sees surfaces behind a nearer object
// that the camera does not see, and those points project onto the nearer object. Two tests, each
// of which can drop a point (kept = false):
// - image neighbourhood (the paper's): among points that land within neighbourhood_px of each
//   other in the image, points more than depth_margin deeper than the nearest one;
// - surface: the scan, joined into surfaces between neighbouring beams and extruded from the floor
//   to occluder_height, is a 2.5D model of what stands in the hall; a point whose camera ray
//   crosses a surface more than depth_margin before reaching it is hidden. This is exact geometry
//   (lens distortion and any camera placement included) and covers the vertical parallax the image
//   test cannot: with the camera above the laser a hidden point appears well above its occluder's
//   laser points. Objects lower than occluder_height cost the points the camera would see over
//   them; they are dropped, never wrongly kept.
template <class V>
void visit_fields(V& v, ProjectionConfig& c) {
  v.field("min_depth", c.min_depth,
          "[m] points this close to the camera plane or behind it are not projected",
          core::above(0.0));
  v.field("neighbourhood_px", c.neighbourhood_px,
          "[px] overlap filter: points landing within this distance of each other in the image are "
          "compared; the laser, sitting apart from the camera, sees surfaces behind nearer objects "
          "that the camera cannot, and those points project onto the nearer object; <= 0 disables "
          "the filter");
  v.field("depth_margin", c.depth_margin,
          "[m] overlap filter: a point more than this much deeper than the nearest point in its "
          "neighbourhood is dropped as hidden from the camera",
          core::at_least(0.0));
  v.field(
      "occluder_height", c.occluder_height,
      "[m above base_link z = 0, the floor] surface test: the scan's surfaces are taken to stand "
      "on the floor and rise to this height; a point whose camera ray passes through such a "
      "surface more than depth_margin before it is dropped; this catches what the image "
      "neighbourhood misses when the camera sits above the laser (a hidden point shows up "
      "above its occluder's own laser points); <= 0 disables the test");
  v.field(
      "surface_gap", c.surface_gap,
      "[m] surface test: endpoints of neighbouring beams of one laser closer than this belong to "
      "one surface",
      core::at_least(0.0));
  v.field("bridge_width", c.bridge_width,
          "[m] surface test: an opening in the scan up to this wide, through which the laser sees "
          "deeper, is taken as spanned by the object around it (a vehicle's body between its "
          "wheels, a rack's beams between its uprights, a pallet's deck between its blocks: parts "
          "above or below the scan plane that the camera sees); 0 disables bridging",
          core::at_least(0.0));
}

struct ProjectedPoint {
  LaserPoint point;
  core::Vec2 pixel;               // (u, v), as CameraModel::project
  double depth = 0.0;             // z in the optical frame [m]
  bool kept = true;               // false: dropped by the overlap filter as hidden from the camera
  bool behind_neighbour = false;  // the image-neighbourhood test dropped it
  bool behind_surface = false;    // the surface test dropped it
  // For behind_surface: the hiding surface's two scan endpoints, as indices into the returned
  // vector (-1 where an endpoint is outside the image), so a caller that knows what the image
  // shows there can tell a tall occluder from a low one the camera sees over.
  std::array<int, 2> occluder{-1, -1};
};

// Points in front of the camera (z > min_depth) whose pixel lies in the image, in input order, with
// the overlap filter applied (dropped points are returned with kept = false). Points with
// laser < 0 are not beams of this scan (map points, say): they are projected and tested like the
// others but are not joined into surfaces. Linear in the number
// of points for realistic scans: image buckets of neighbourhood size, each point compared with the
// points of the 3x3 buckets around it.
std::vector<ProjectedPoint> project_points(const std::vector<LaserPoint>& points,
                                           const core::Calibration& calibration,
                                           const ProjectionConfig& config);

}  // namespace ctxmap::perception
