#include "ctxmap/io/recording_check.hpp"

namespace ctxmap::io {

RecordingCheckSummary verify_recording_data(
    const Recording& recording,
    const std::function<void(std::size_t done, std::size_t total)>& progress) {
  RecordingCheckSummary s;
  const auto& frames = recording.frames();
  const std::size_t lasers = recording.calibration().lasers.size();
  const auto& gt = recording.ground_truth();
  for (std::size_t i = 0; i < frames.size(); ++i) {
    for (std::size_t k = 0; k < lasers; ++k) {
      if (frames[i].scans[k].empty()) continue;
      recording.load_scan(i, k);
      ++s.scans;
      if (gt && gt->has_beams) {
        recording.load_gt_beams(i, k);
        ++s.beam_files;
      }
    }
    if (!frames[i].image.empty()) {
      recording.load_image(i);
      ++s.images;
      if (gt && gt->has_masks) {
        recording.load_gt_mask(i);
        ++s.masks;
      }
    }
    if (progress) progress(i + 1, frames.size());
  }
  return s;
}

}  // namespace ctxmap::io
