#pragma once
// Stage 1 of the pipeline, geometric mapping: laser frames in, poses and the geometric map out.
// Poses come from the particle filter, from a file (users with their own localization), or from a
// simulated recording's ground truth (the oracle). Writes into the run directory:
//   poses.csv      every frame: index, stamp_ns, x, y, theta (map frame)
//   gm_points.csv  the point map GM: one point per occupied cell, with frame and laser
//   map.yaml + map.pgm   ROS map_server / nav2 occupancy map
//   map.png        the map with the trajectory (and ground truth or odometry for comparison)
//   slam_summary.json    source, counts, timings

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "ctxmap/core/trajectory.hpp"
#include "ctxmap/io/recording.hpp"
#include "ctxmap/slam/laser_frames.hpp"
#include "ctxmap/slam/occupancy_grid.hpp"
#include "ctxmap/slam/slam_config.hpp"

namespace ctxmap::pipeline {

enum class PoseSource { kSlam, kFile, kOracle };

struct SlamStageOptions {
  PoseSource source = PoseSource::kSlam;
  std::filesystem::path poses_file;              // kFile
  std::optional<core::Trajectory> ground_truth;  // the oracle's poses, and drawn for comparison
  slam::SlamConfig slam;
  slam::OccupancyGridConfig grid;
};

struct SlamStageSummary {
  std::string source;
  int frames = 0;
  int integrated = 0;
  int resamplings = 0;
  int rejected_matches = 0;
  std::size_t gm_points = 0;
  double slam_wall_s = 0.0;
  double map_wall_s = 0.0;
};

// Validates options.slam and options.grid (core::validate, sections "slam" and "map"), computes
// poses, grid, point map and figure, and only then writes the outputs, each atomically; when a
// write fails, all of them are removed, so a failed run leaves none of its outputs behind.
SlamStageSummary run_slam_stage(const std::vector<slam::LaserFrame>& frames,
                                const SlamStageOptions& options, const std::filesystem::path& out);

// Poses for the frames from a trajectory file: by frame index when the file is a poses.csv with the
// same indices, otherwise by interpolating its time stamps at the frames' stamps.
// The same for every frame of a recording from a trajectory file (a run's poses.csv): what the
// stages after SLAM read. Errors name the file.
core::Trajectory recording_poses(const io::Recording& recording,
                                 const std::filesystem::path& poses_file);
core::Trajectory poses_for_frames(const std::vector<slam::LaserFrame>& frames,
                                  const core::Trajectory& given, const std::string& name);

}  // namespace ctxmap::pipeline
