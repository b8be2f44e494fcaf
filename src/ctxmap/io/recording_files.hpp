#pragma once
// The files of a recording that a reader of one part of it depends on, relative to the recording
// directory: what a stage declares as its recording inputs (pipeline/stage.hpp).

#include <filesystem>
#include <vector>

#include "ctxmap/io/recording.hpp"

namespace ctxmap::io {

struct RecordingParts {
  bool scans = false;         // the scan files frames.csv names
  bool images = false;        // the image files frames.csv names
  bool ground_truth = false;  // every file under gt/
};

// recording.yaml and frames.csv (always: they say what every other file is), then the parts asked
// for, sorted within each part.
std::vector<std::filesystem::path> recording_files(const Recording& recording,
                                                   const RecordingParts& parts);

// Every regular file below base/dir, relative to base, sorted; none when dir is not a directory.
std::vector<std::filesystem::path> files_below(const std::filesystem::path& base,
                                               const std::filesystem::path& dir);

}  // namespace ctxmap::io
