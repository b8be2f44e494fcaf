#pragma once
// Evaluation of a run's semantic map against the recording's ground truth (paper, section VI):
// mIoU, mAcc, PQ (SQ, RQ) with per-class tables, and the figures side by side with the truth.
//
// Run-directory artifacts: metrics.json, metrics.md, semantic_map_vs_gt.png,
// movability_map_vs_gt.png.

#include <filesystem>
#include <nlohmann/json.hpp>

#include "ctxmap/core/config_fields.hpp"
#include "ctxmap/io/recording.hpp"
#include "ctxmap/slam/occupancy_grid.hpp"

namespace ctxmap::pipeline {

struct EvalStageConfig {
  double tolerance_m = 0.10;
  // Map completeness (eval/map_completeness.hpp, docs/map-completeness.md).
  double completeness_cell = 0.05;
  int completeness_min_hits = 3;
  // Instances merged and split (eval/instance_counts.hpp).
  double instance_min_share = 0.2;
};

template <class V>
void visit_fields(V& v, EvalStageConfig& c) {
  v.field("tolerance_m", c.tolerance_m,
          "a map point up to this far outside a ground-truth footprint belongs to that object [m] "
          "(laser points lie on the surface; SLAM and range noise put them a few cm either side); "
          "the one truth tolerance: the segment stage's map-point labels and oracle fusion use it "
          "too",
          core::at_least(0.0));
  v.field("completeness_cell", c.completeness_cell,
          "map completeness: world cell size [m]; a cell is covered by a GM point in it or in "
          "one of its 8 neighbours",
          core::above(0.0));
  v.field("completeness_min_hits", c.completeness_min_hits,
          "map completeness: an object's cell counts when at least this many of its beams end in "
          "it (true poses), so that a single grazing or noisy beam does not ask for a map point",
          core::at_least(1));
  v.field("instance_min_share", c.instance_min_share,
          "instances merged/split: a predicted segment is a significant part of a true instance "
          "when it holds at least this share of the instance's map points",
          core::Bounds{.lo = 0.0, .hi = 1.0, .lo_open = true});
}

struct EvalStageSummary {
  nlohmann::json metrics;  // eval::to_json
};

// Reads semantic_map.csv, poses.csv, gm_points.csv and map.yaml from `run`; the ground truth is
// brought into the map frame by aligning poses.csv to the true trajectory. map: the run's map
// config, with which the true-pose map of the completeness metric is built (the recording's scans
// and gt/beams are read for it). metrics.json adds to eval::to_json "map_completeness"
// (pipeline/completeness.hpp), "instances" {gt, predicted, merged, split} and "trajectory"
// {ate_rmse, ate_max}.
EvalStageSummary run_eval_stage(const io::Recording& recording, const EvalStageConfig& config,
                                const slam::OccupancyGridConfig& map,
                                const std::filesystem::path& run);

}  // namespace ctxmap::pipeline
