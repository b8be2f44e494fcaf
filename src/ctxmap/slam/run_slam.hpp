#pragma once
// Runs the particle filter over a sequence of frames with progress on a terminal.

#include <vector>

#include "ctxmap/core/trajectory.hpp"
#include "ctxmap/slam/laser_frames.hpp"
#include "ctxmap/slam/particle_filter.hpp"
#include "ctxmap/slam/scan_placement.hpp"
#include "ctxmap/slam/slam_config.hpp"

namespace ctxmap::slam {

struct SlamResult {
  core::Trajectory trajectory;  // one pose per input frame, map frame
  SlamStats stats;
  PlacementStats placement;
  double wall_s = 0.0;
};

// The filter over all frames, then the scans between integrated ones placed against the final map
// (slam/scan_placement.hpp).
SlamResult run_slam(const std::vector<LaserFrame>& frames, const SlamConfig& config);

}  // namespace ctxmap::slam
