#pragma once
// Laser points of one frame in 3D, in base_link, with where they came from: the input of the
// point-to-pixel projection.

#include <cstdint>
#include <vector>

#include "ctxmap/core/geometry.hpp"

namespace ctxmap::perception {

struct LaserPoint {
  int laser = 0;
  int beam = 0;
  core::Vec3 p_base;  // 3D endpoint in base_link (the scan plane's height is kept)
  int gt_instance = -1;  // ground-truth instance of the beam (0 = structure), -1 = unknown
};

}  // namespace ctxmap::perception
