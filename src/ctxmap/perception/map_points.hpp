#pragma once
// The SLAM point map as extra laser points of a keyframe: the laser sees an object's sides and back
// while the forward camera looks elsewhere, and the map remembers them, so the image can label
// what the keyframe's own scan missed.

#include <vector>

#include "ctxmap/core/calibration.hpp"
#include "ctxmap/core/geometry.hpp"
#include "ctxmap/perception/laser_points.hpp"

namespace ctxmap::perception {

// A point of the SLAM map, with its ground-truth instance when the recording has one (-1 if not).
struct MapPoint {
  core::Vec2 p;   // map frame
  int laser = 0;  // the laser that hit it (its height in the calibration)
  int gt_instance = -1;
};

// Appends the map points within `range` of the camera, into base_link at their laser's height, as
// points with laser = -1 and beam = their index in `map`.
void append_map_points(const std::vector<MapPoint>& map, const core::Pose2& pose,
                       const core::Calibration& calib, double range,
                       std::vector<LaserPoint>& points);

}  // namespace ctxmap::perception
