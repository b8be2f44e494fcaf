#pragma once
// Where the laser has seen the floor free: the evidence that two fragments are separate objects.

#include <cstdint>
#include <vector>

#include "ctxmap/core/geometry.hpp"

namespace ctxmap::io {
struct MapServerMap;
}

namespace ctxmap::association {

// A grid over the map frame (the occupancy grid's free cells). Row 0 is the lowest y.
struct FreeSpaceGrid {
  core::Vec2 origin = core::Vec2::Zero();  // map-frame position of cell (0, 0)'s lower-left corner
  double yaw = 0.0;                        // of the grid's axes in the map frame [rad]
  double resolution = 0.05;                // [m]
  int width = 0, height = 0;
  std::vector<std::uint8_t> free;  // width * height, 1 = observed free

  // Unknown and out-of-grid positions are not free.
  bool is_free(const core::Vec2& p) const;
};

// The free cells of an occupancy grid as map_server reads it (free_thresh, negate); the image's top
// row is the grid's highest y.
FreeSpaceGrid free_space_of(const io::MapServerMap& map);

}  // namespace ctxmap::association
