#include "ctxmap/pipeline/import_stage.hpp"

#include <algorithm>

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

std::vector<fs::path> bag_files(const fs::path& bag) {
  std::error_code ec;
  if (!fs::is_directory(bag, ec)) {
    if (!fs::is_regular_file(bag, ec))
      throw core::Error("no such bag (expected a file or a rosbag2 directory)",
                        {bag.string(), 0, ""});
    return {fs::absolute(bag)};
  }
  std::vector<fs::path> files;
  for (const auto& entry : fs::recursive_directory_iterator(bag))
    if (entry.is_regular_file()) files.push_back(fs::absolute(entry.path()));
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace ctxmap::pipeline
