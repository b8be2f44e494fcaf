#pragma once
// observations.json: the segment stage's per-mask observations, read by clustering, reasoning and
// fusion. One writer and one reader, so the format and its version live in one place.
//
// Format (kObservationsFormatVersion = 3):
//   {"format": "ctxmap-observations", "format_version": 3, "observations": [
//     {"id", "frame", "mask", "gt_instance", "viewpoint": [x, y] (when known),
//      "columns": [first, last] (pieces of a mask only), "points": [[x, y], ...]}, ...]}
// Versions 1 (no viewpoints) and 2 (no pieces) are still read.

#include <filesystem>
#include <vector>

#include "ctxmap/association/observation.hpp"

namespace ctxmap::association {

inline constexpr int kObservationsFormatVersion = 3;

// Atomic (temp file, then rename).
void write_observations(const std::filesystem::path& path,
                        const std::vector<Observation>& observations);
// Errors (core::Error) name the file and the entry (observations[i]).
std::vector<Observation> read_observations(const std::filesystem::path& path);

}  // namespace ctxmap::association
