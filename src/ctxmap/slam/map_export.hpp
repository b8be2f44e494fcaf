#pragma once
// Exports of the occupancy grid: the map_server / nav2 map (what ROS navigation loads) and the
// geometric map GM as CSV.

#include <filesystem>
#include <string>
#include <vector>

#include "ctxmap/io/map_server.hpp"
#include "ctxmap/slam/occupancy_grid.hpp"

namespace ctxmap::slam {

// The map_server image of a grid, trinary: occupied 0 (black), free 254, unknown 205, row 0 = the
// highest y; origin = the grid's lower-left corner, yaw 0. The thresholds written are map_saver's
// (0.65 / 0.196): the image is already trinary, they only have to separate 0, 205 and 254 (205
// reads as occupancy (255 - 205) / 255 = 0.19608, which must not fall below free_thresh).
io::MapServerMap to_map_server(const OccupancyGrid& grid,
                               const std::string& image_file = "map.pgm");

// Writes `yaml_path` and the image beside it (same stem, .pgm).
void write_occupancy_map(const std::filesystem::path& yaml_path, const OccupancyGrid& grid);

// The GM as CSV, header `x,y,frame,laser,hits`: one occupied cell per row, x/y the mean endpoint
// position in the map frame [m], frame the LaserFrame::index of the first frame that hit it, laser
// that endpoint's laser (calibration order), hits the number of endpoints in the cell. Atomic.
void write_gm_points(const std::filesystem::path& path, const std::vector<GmPoint>& points);
// Reads that CSV back; errors name file, line and column.
std::vector<GmPoint> read_gm_points(const std::filesystem::path& path);

}  // namespace ctxmap::slam
