#pragma once
// `ctxmap study`: the paper's component analysis (Table II) — the full pipeline, then with one
// module replaced by its ground truth at a time, then all of them — and its VLM study (Table I:
// backends x prompt strategies), as Markdown and CSV.

#include <filesystem>
#include <string>
#include <vector>

#include "ctxmap/pipeline/config.hpp"

namespace ctxmap::pipeline {

struct StudyRow {
  std::string name;
  double miou = 0, macc = 0, pq = 0;  // percent
  // Map completeness of the run's map, percent; negative when the recording has no beam ids.
  double completeness = -1;
};

struct StudyResult {
  std::vector<StudyRow> component;  // Table II
  std::vector<StudyRow> vlm;        // Table I: "<backend> / <prompt>"
  std::string markdown;
};

// Each row runs the pipeline into <out>/<row>/ (resumable like `ctxmap run`); writes
// <out>/study.md, <out>/table2.csv and <out>/table1.csv.
StudyResult run_study(const std::filesystem::path& recording, const std::filesystem::path& out,
                      const PipelineConfig& config, const std::vector<std::string>& vlm_backends);

}  // namespace ctxmap::pipeline
