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

namespace ctxmap::pipeline {

struct EvalStageConfig {
  double tolerance_m = 0.10;
};

template <class V>
void visit_fields(V& v, EvalStageConfig& c) {
  v.field("tolerance_m", c.tolerance_m,
          "a map point up to this far outside a ground-truth footprint belongs to that object [m] "
          "(laser points lie on the surface; SLAM and range noise put them a few cm either side); "
          "the one truth tolerance: the segment stage's map-point labels and oracle fusion use it "
          "too",
          core::at_least(0.0));
}

struct EvalStageSummary {
  nlohmann::json metrics;  // eval::to_json
};

// Reads semantic_map.csv, poses.csv and map.yaml from `run`; the ground truth is brought into the
// map frame by aligning poses.csv to the true trajectory.
EvalStageSummary run_eval_stage(const io::Recording& recording, const EvalStageConfig& config,
                                const std::filesystem::path& run);

}  // namespace ctxmap::pipeline
