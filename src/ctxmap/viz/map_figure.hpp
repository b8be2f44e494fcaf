#pragma once
// A figure of an occupancy grid: map_server grey levels (occupied black, free white, unknown grey),
// one or two trajectories on top (e.g. the SLAM estimate and ground truth or odometry), a scale bar
// and a legend in a column of its own.

#include <filesystem>
#include <opencv2/core.hpp>
#include <string>

#include "ctxmap/core/trajectory.hpp"
#include "ctxmap/slam/occupancy_grid.hpp"

namespace ctxmap::viz {

struct MapFigureOptions {
  double pixels_per_metre = 40.0;
  std::string title;                          // drawn above the legend when not empty
  std::string path_label = "trajectory";      // legend entry of the first trajectory
  std::string second_label = "ground truth";  // legend entry of the second one
};

// BGR 8UC3. `second` may be null.
cv::Mat render_map_figure(const slam::OccupancyGrid& grid, const core::Trajectory& path,
                          const MapFigureOptions& options = {},
                          const core::Trajectory* second = nullptr);

// Encodes a figure as PNG and writes it atomically; throws core::Error naming the file.
void write_png(const std::filesystem::path& path, const cv::Mat& image);

}  // namespace ctxmap::viz
