#pragma once
// Ground-truth occupancy of a simulated world at the height of the scan planes, the reference an
// occupancy grid built from the simulated lasers is compared with.

#include <opencv2/core.hpp>

#include "ctxmap/sim/world.hpp"

namespace ctxmap::sim {

// 8UC1, `height` rows x `width` columns, indexed like slam::OccupancyGrid: at(cy, cx) is the cell
// [origin_x + cx * res, origin_x + (cx + 1) * res) x [origin_y + cy * res, ...), so row 0 is the
// LOWEST y (not flipped like a map_server image). 255 where the solid of any box, cylinder or
// sphere (walls and objects; floor and ceiling excluded) overlaps the cell's column between z_min
// and z_max (z_min == z_max: one scan plane), 0 elsewhere. Boxes, spheres and upright cylinders are
// intersected exactly (touching a cell's border does not count); tilted cylinders are sampled at
// 8 x 8 points per cell and three heights.
cv::Mat true_occupancy(const World& world, double z_min, double z_max, double origin_x,
                       double origin_y, double resolution, int width, int height);

}  // namespace ctxmap::sim
