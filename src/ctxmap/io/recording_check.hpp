#pragma once
// The deep check behind `ctxmap check`: Recording::open validates every table and every file's
// header; this reads every file a stage will read, so a recording that passes `check` does not fail
// half-way through `ctxmap run` on a truncated image, mask or scan.

#include <cstddef>
#include <functional>

#include "ctxmap/io/recording.hpp"

namespace ctxmap::io {

struct RecordingCheckSummary {
  std::size_t scans = 0;
  std::size_t images = 0;
  std::size_t masks = 0;
  std::size_t beam_files = 0;
};

// Loads every scan (length as the calibration says), decodes every image and ground-truth mask
// (complete files, as Recording::load_image), and reads every ground-truth beam-id file. Throws the
// first core::Error, which names the file. progress(done, total) is called once per frame.
RecordingCheckSummary verify_recording_data(
    const Recording& recording,
    const std::function<void(std::size_t done, std::size_t total)>& progress = {});

}  // namespace ctxmap::io
