#pragma once
// The stage contract of `ctxmap run`. A stage declares, in one place, everything it reads (files
// of the run directory and of the recording, files outside both such as prompt templates and the
// ontology, and the configuration sections it uses) and everything it writes. The runner hashes
// exactly that declaration, so a stage is skipped only when nothing it reads has changed and its
// outputs are as it wrote them: a resumed run is never stale.
//
// Bookkeeping: <run>/stages/<stage>.json after a stage completes (format_version 2):
//   {"format": "ctxmap-stage", "format_version": 2, "stage", "fingerprint", "upstream",
//    "config_sha256", "inputs": {"run:<file>" | "recording:<file>" | "resource:<abs path>":
//    sha256}, "outputs": {file: sha256}, "wall_s", "summary"}
// Recording files are named relative to the recording, so the same recording given by a relative
// or an absolute path is the same input. `fingerprint` hashes the config, the inputs and the
// `upstream` fingerprint (the stage before), so a stage whose inputs changed re-runs every stage
// after it; a stage re-run only because an output was damaged leaves the later ones alone when it
// writes the same files again. Content hashes are cached by size and mtime in
// <run>/stages/file_hashes.json (file_hashes.hpp).
//
// Adding a stage is one Stage value: its name, its StageInputs, its outputs and its function.

#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace ctxmap::pipeline {

struct StageInputs {
  std::string config;                                  // the sections the stage uses, as YAML
  std::vector<std::filesystem::path> run_files;        // relative to the run directory
  std::vector<std::string> run_dirs;                   // every file below them (run directory)
  std::vector<std::filesystem::path> recording_files;  // relative to the recording directory
  std::vector<std::filesystem::path> resources;        // absolute: prompts, ontology, model files
};

// What a stage's function returns. `incomplete`, when not empty, says why the outputs, though
// written, are not final (objects whose VLM query failed): the stage gets no manifest, so the
// next run does it again, and `ctxmap run` exits non-zero.
struct StageOutcome {
  StageOutcome(nlohmann::json summary_ = nlohmann::json::object(), std::string incomplete_ = {})
      : summary(std::move(summary_)), incomplete(std::move(incomplete_)) {}
  nlohmann::json summary;
  std::string incomplete;
};

struct Stage {
  std::string name;
  StageInputs inputs;
  std::vector<std::string> output_files;  // relative to the run directory
  std::vector<std::string> output_dirs;   // every file below them is an output too
  std::function<StageOutcome()> run;
};

struct StageReport {
  std::string name;
  bool skipped = false;
  double wall_s = 0.0;
  nlohmann::json summary;   // the stage's counts and metrics
  std::string incomplete;   // see StageOutcome
  std::string fingerprint;  // what the next stage chains to (StageRunOptions::upstream)
};

struct StageRunOptions {
  std::filesystem::path run_dir;
  std::filesystem::path recording_dir;
  bool quiet = false;  // no per-stage lines on stdout
  // A run in parts (`ctxmap run --bag`: the import, then the stages over the imported recording):
  // the fingerprint of the stage before the first one, and the numbering of the lines.
  std::string upstream;
  std::size_t first_number = 1;
  std::size_t total = 0;  // 0: stages.size()
};

// Runs (or skips) the stages in order. A stage that throws leaves no outputs behind (they would
// be half of a run) and the exception goes on to the caller.
std::vector<StageReport> run_stages(const std::vector<Stage>& stages,
                                    const StageRunOptions& options);

}  // namespace ctxmap::pipeline
