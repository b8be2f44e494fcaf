#pragma once
// One mask of one keyframe turned into geometry: the kept laser points inside it, in the map frame,
// and their footprint (occupied cells at map resolution).

#include <array>
#include <cstdint>
#include <limits>
#include <vector>

#include "ctxmap/core/geometry.hpp"

namespace ctxmap::association {

// Cells of the map grid, as keys (see cell_key); sorted and unique.
using Footprint = std::vector<std::int64_t>;

inline std::int64_t cell_key(int cx, int cy) {
  return (static_cast<std::int64_t>(cx) << 32) | static_cast<std::uint32_t>(cy);
}
inline int cell_x(std::int64_t key) {
  return static_cast<int>(key >> 32);
}
inline int cell_y(std::int64_t key) {
  return static_cast<int>(static_cast<std::uint32_t>(key & 0xffffffff));
}

struct Observation {
  int id = 0;                      // position in the observation list
  int frame = 0;                   // frame index (recording)
  int mask = 0;                    // mask index within that frame
  std::vector<core::Vec2> points;  // kept laser points inside the mask, map frame
  // Where the camera stood (map frame), for the cells hidden behind the points; NaN when unknown.
  core::Vec2 viewpoint{std::numeric_limits<double>::quiet_NaN(),
                       std::numeric_limits<double>::quiet_NaN()};
  Footprint footprint;  // the cells the points lie in (dilated)
  // footprint plus the cells right behind it as seen from the viewpoint: where the rest of the
  // object may be, which the camera could not see. Association compares regions.
  Footprint region;
  int gt_instance = -1;  // majority ground-truth instance of its points (-1 unknown, 0 structure)
  // For one piece of a mask whose points fall apart in the map (several observations share frame
  // and mask): the image columns, first and last, its points land in; {-1, -1} for a whole mask.
  std::array<int, 2> columns{-1, -1};
};

struct Cluster {
  int id = 0;
  std::vector<int> observations;  // ids into the observation list
  Footprint footprint;            // union of the members' footprints (not their regions)
  int gt_instance = -1;           // majority ground-truth instance over the members' points
};

}  // namespace ctxmap::association
