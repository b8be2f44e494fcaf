#include "ctxmap/association/free_space.hpp"

#include <cmath>

namespace ctxmap::association {

bool FreeSpaceGrid::is_free(const core::Vec2& p) const {
  const core::Vec2 d = p - origin;
  const double c = std::cos(yaw), s = std::sin(yaw);
  const double gx = (c * d.x() + s * d.y()) / resolution,
               gy = (-s * d.x() + c * d.y()) / resolution;
  if (!(gx >= 0 && gy >= 0 && gx < width && gy < height)) return false;
  return free[static_cast<std::size_t>(static_cast<int>(gy)) * width + static_cast<int>(gx)] != 0;
}

}  // namespace ctxmap::association
