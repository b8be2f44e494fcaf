#pragma once
// A top-down picture of a recording: ground-truth objects (coloured by movability, labelled by
// class), laser points placed with the best poses available, the trajectory, and camera positions.

#include <opencv2/core.hpp>

#include "ctxmap/io/recording.hpp"

namespace ctxmap::viz {

struct OverviewOptions {
  double pixels_per_metre = 40.0;
  double margin_m = 1.0;
  int scan_stride = 5;  // draw every n-th frame's scans, enough to show the walls
};

cv::Mat render_overview(const io::Recording& recording, const OverviewOptions& options = {});

}  // namespace ctxmap::viz
