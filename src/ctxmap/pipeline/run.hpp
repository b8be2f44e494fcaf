#pragma once
// `ctxmap run`: every stage in order over one recording, each skipped when its inputs and its
// configuration are what they were when it last completed (resume after an interruption), each
// redone when one of its artifacts is missing or has changed since (a corrupt file is not
// trusted).
//
// Bookkeeping: <out>/stages/<stage>.json after a stage completes:
//   {"format": "ctxmap-stage", "format_version": 1, "stage", "config_sha256",
//    "inputs": {file: sha256}, "outputs": {file: sha256}, "wall_s", "summary"}
// A stage is skipped when this file exists and the config hash and every input and output hash
// still match. Hashes are SHA-256 of file contents; the recording counts by recording.yaml and
// frames.csv (its scans and images are named there). Stage order: slam, segment, cluster,
// reason, fuse, eval (eval only with ground truth).

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "ctxmap/pipeline/config.hpp"

namespace ctxmap::pipeline {

struct StageReport {
  std::string name;
  bool skipped = false;
  double wall_s = 0.0;
  nlohmann::json summary;  // the stage's counts and metrics
};

struct RunOptions {
  bool oracle_poses = false;   // ground-truth poses instead of SLAM (a study row)
  bool oracle_fusion = false;  // ground-truth instance assignment of map points (a study row)
  bool quiet = false;          // no per-stage lines on stdout
};

// Runs the stages into `out`, writes <out>/run_summary.json and returns the reports.
std::vector<StageReport> run_pipeline(const std::filesystem::path& recording,
                                      const std::filesystem::path& out,
                                      const PipelineConfig& config, const RunOptions& options = {});

}  // namespace ctxmap::pipeline
