#pragma once
// `ctxmap run`: every stage in order over one recording, each skipped when nothing it reads has
// changed since it last completed and its outputs are as it wrote them (resume after an
// interruption), each redone otherwise. The stages and what each reads and writes are declared in
// run.cpp under the stage contract of stage.hpp. Stage order: slam, segment, cluster, reason,
// fuse, eval (eval only with ground truth; without, it is reported as skipped and why). From a bag
// (`ctxmap run --bag`), an import stage comes first and the stages read the imported recording.

#include <filesystem>
#include <string>
#include <vector>

#include "ctxmap/pipeline/config.hpp"
#include "ctxmap/pipeline/stage.hpp"

namespace ctxmap::pipeline {

struct RunOptions {
  bool oracle_poses = false;   // ground-truth poses instead of SLAM (a study row)
  bool oracle_fusion = false;  // ground-truth instance assignment of map points (a study row)
  bool quiet = false;          // no per-stage lines on stdout
};

// Runs the stages into `out`, writes <out>/run_summary.json and returns the reports. A report
// with `incomplete` set (objects whose VLM query failed) has no manifest, so the next run retries
// it; the run itself goes on, so the map is there with those objects unknown.
std::vector<StageReport> run_pipeline(const std::filesystem::path& recording,
                                      const std::filesystem::path& out,
                                      const PipelineConfig& config, const RunOptions& options = {});

// `ctxmap run --bag`: the import stage (the bag into <out>/recording and <out>/import_report.json,
// pipeline/import_stage.hpp), then every stage over that recording, as run_pipeline.
std::vector<StageReport> run_pipeline_on_bag(const std::filesystem::path& bag,
                                             const std::filesystem::path& out,
                                             const PipelineConfig& config,
                                             const RunOptions& options = {});

// The stages of a run with their declarations, in order, for `ctxmap run` and tests.
std::vector<Stage> pipeline_stages(const io::Recording& recording, const std::filesystem::path& out,
                                   const PipelineConfig& config, const RunOptions& options);

}  // namespace ctxmap::pipeline
