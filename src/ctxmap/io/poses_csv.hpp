#pragma once
// poses.csv: a trajectory on disk. Header `index,stamp_ns,x,y,theta`, one row per frame, map frame.
// Also reads plain `t x y theta` text (seconds, whitespace separated, '#' comments), the format of
// reference trajectories such as ../shared/data/slam/*/…-reference.poses.

#include <filesystem>

#include "ctxmap/core/trajectory.hpp"

namespace ctxmap::io {

void write_poses_csv(const std::filesystem::path& path,
                     const core::Trajectory& trajectory);  // atomic
// Chooses the format from the content (a header line starting with "index," means poses.csv).
core::Trajectory read_trajectory(const std::filesystem::path& path);

}  // namespace ctxmap::io
