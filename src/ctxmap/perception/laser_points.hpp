#pragma once
// Laser points of one frame in 3D, in base_link, with where they came from: the input of the
// point-to-pixel projection.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "ctxmap/core/geometry.hpp"
#include "ctxmap/io/recording.hpp"

namespace ctxmap::perception {

struct LaserPoint {
  int laser = 0;
  int beam = 0;
  core::Vec3 p_base;     // 3D endpoint in base_link (the scan plane's height is kept)
  int gt_instance = -1;  // ground-truth instance of the beam (0 = structure), -1 = unknown
};

// Every valid beam (LaserSpec::is_valid) of every laser in frame `frame`, through the laser's
// extrinsics into base_link. gt_instance comes from the recording's gt beams when it has them.
std::vector<LaserPoint> laser_points(const io::Recording& recording, std::size_t frame);

}  // namespace ctxmap::perception
