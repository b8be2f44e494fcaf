#include "ctxmap/pipeline/import_stage.hpp"

#include "ctxmap/bag/bag.hpp"
#include "ctxmap/bag/import.hpp"
#include "ctxmap/core/error.hpp"
#include "ctxmap/io/atomic_write.hpp"

namespace ctxmap::pipeline {

namespace fs = std::filesystem;

ImportStageSummary run_import_stage(const fs::path& bag_path, const bag::ImportConfig& config,
                                    const fs::path& run) {
  const auto reader = bag::open_bag(bag_path);
  const auto report = bag::import_bag(*reader, run / kImportedRecordingDir, config,
                                      /*overwrite=*/true);
  ImportStageSummary summary{report.json()};
  io::write_file_atomic(run / kImportReportFile, summary.report.dump(2) + "\n");
  return summary;
}

}  // namespace ctxmap::pipeline
