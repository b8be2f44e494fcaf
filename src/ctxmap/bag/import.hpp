#pragma once
// A bag (any BagReader) to a ctxmap recording (docs/recording-format.md), in two passes:
//  1. /tf_static, /tf, CameraInfo, odometry, the ground-truth strings and the lasers' header
//     stamps: the robot model (latched topics wherever they sit in the bag) and the odometry
//     track;
//  2. streaming over scans and images: each frame is written as soon as it is complete
//     (bag/frame_sync.hpp), so memory does not grow with the bag's length.
// Header stamps are the clock (the log time where a header stamp is 0, counted in the report).
// A frame whose stamp lies beyond the odometry by more than import.odom_extrapolation_s, or whose
// primary scan's stamp does not increase, is dropped and counted. The RecordingWriter stages and
// renames, so an error never leaves a half-written recording.
#include <filesystem>

#include "ctxmap/bag/bag.hpp"
#include "ctxmap/bag/import_config.hpp"
#include "ctxmap/bag/import_report.hpp"

namespace ctxmap::bag {

// Throws core::Error (one line) when the bag cannot give a recording: no laser, an ambiguous or
// missing topic, an unusable robot model, no frame left.
ImportReport import_bag(BagReader& bag, const std::filesystem::path& recording_out,
                        const ImportConfig& config, bool overwrite);

// Where `ctxmap import` writes the report: beside the recording, "<recording>.import_report.json".
std::filesystem::path import_report_path(const std::filesystem::path& recording_out);

}  // namespace ctxmap::bag
