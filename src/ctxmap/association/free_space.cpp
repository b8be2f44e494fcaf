#include "ctxmap/association/free_space.hpp"

#include <cmath>

#include "ctxmap/io/map_server.hpp"

namespace ctxmap::association {

bool FreeSpaceGrid::is_free(const core::Vec2& p) const {
  const core::Vec2 d = p - origin;
  const double c = std::cos(yaw), s = std::sin(yaw);
  const double gx = (c * d.x() + s * d.y()) / resolution,
               gy = (-s * d.x() + c * d.y()) / resolution;
  if (!(gx >= 0 && gy >= 0 && gx < width && gy < height)) return false;
  return free[static_cast<std::size_t>(static_cast<int>(gy)) * width + static_cast<int>(gx)] != 0;
}

FreeSpaceGrid free_space_of(const io::MapServerMap& map) {
  FreeSpaceGrid g;
  g.origin = map.origin.head<2>();
  g.yaw = map.origin.z();
  g.resolution = map.resolution;
  g.width = map.image.cols;
  g.height = map.image.rows;
  g.free.resize(static_cast<std::size_t>(g.width) * g.height);
  for (int r = 0; r < g.height; ++r) {
    const std::uint8_t* row = map.image.ptr<std::uint8_t>(g.height - 1 - r);  // image row 0 = top
    for (int c = 0; c < g.width; ++c) {
      // map_server's reading of a pixel: occupancy probability from the grey value.
      const double p = map.negate ? row[c] / 255.0 : (255.0 - row[c]) / 255.0;
      g.free[static_cast<std::size_t>(r) * g.width + c] = p < map.free_thresh;
    }
  }
  return g;
}

}  // namespace ctxmap::association
