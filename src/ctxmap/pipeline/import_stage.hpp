#pragma once
// The import stage of `ctxmap run --bag`: the bag becomes the run's recording, <run>/recording/
// (docs/recording-format.md), with the import report beside it, <run>/import_report.json
// (docs/ros2.md). Every later stage reads that recording as it would any other.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <vector>

#include "ctxmap/bag/import_config.hpp"

namespace ctxmap::pipeline {

inline constexpr const char* kImportedRecordingDir = "recording";
inline constexpr const char* kImportReportFile = "import_report.json";

struct ImportStageSummary {
  nlohmann::json report;  // ImportReport::json()
};

// Imports `bag` (any storage bag::open_bag reads) into <run>/recording, replacing a previous one.
ImportStageSummary run_import_stage(const std::filesystem::path& bag,
                                    const bag::ImportConfig& config,
                                    const std::filesystem::path& run);

}  // namespace ctxmap::pipeline
