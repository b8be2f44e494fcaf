#pragma once
// Map completeness of a run (eval/map_completeness.hpp) from the recording and the run directory,
// for the run's GM and for a GM built the SLAM stage's way from the true poses, so that SLAM error
// and map building can be told apart. What `ctxmap completeness` and the eval stage compute.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ctxmap/core/geometry.hpp"
#include "ctxmap/eval/map_completeness.hpp"
#include "ctxmap/eval/trajectory_metrics.hpp"
#include "ctxmap/io/recording.hpp"
#include "ctxmap/slam/occupancy_grid.hpp"

namespace ctxmap::pipeline {

struct CompletenessReport {
  eval::MapCompleteness run_map;
  eval::MapCompleteness true_pose_map;
  eval::AteMetrics ate;   // poses.csv against the true poses; its alignment places the run's GM
  std::size_t beams = 0;  // object beams counted
  std::size_t run_gm_points = 0, true_pose_gm_points = 0;
};

// Every valid beam of the recording with a ground-truth id, its endpoint placed with the true pose,
// one frame at a time. core::Error naming gt/beams (or gt/poses.csv) when the recording lacks them.
eval::ObjectCellCounter object_cells(const io::Recording& recording, double cell_m);

// The GM the SLAM stage would write with the oracle's poses: slam::build_occupancy_grid and
// slam::occupied_points over the recording's laser frames with `map`. World frame.
std::vector<core::Vec2> true_pose_gm(const io::Recording& recording,
                                     const slam::OccupancyGridConfig& map);

// Reads run/poses.csv and run/gm_points.csv (nothing else: a SLAM-only run is enough). map: the
// run's map config, for the true-pose map.
CompletenessReport map_completeness(const io::Recording& recording,
                                    const std::filesystem::path& run,
                                    const slam::OccupancyGridConfig& map,
                                    const eval::CompletenessOptions& options);

// metrics.json's "map_completeness": the run's map with objects, "true_pose_map" without.
nlohmann::json to_json(const CompletenessReport& report);
// For a terminal: both maps, each overall, per class and the 10 worst objects.
std::string to_text(const CompletenessReport& report);
// For metrics.md: overall of both maps, then one row per class with both.
std::string to_markdown(const CompletenessReport& report);

}  // namespace ctxmap::pipeline
