#pragma once
// Turns a recording (any number of lasers, each with its extrinsics) or a CARMEN log into the
// LaserFrames SLAM consumes. Invalid ranges (NaN, inf, <= range_min, >= range_max) are dropped.

#include <string>
#include <vector>

#include "ctxmap/io/carmen.hpp"
#include "ctxmap/io/recording.hpp"
#include "ctxmap/slam/laser_frames.hpp"

namespace ctxmap::slam {

// Frames of the recording that have at least one scan, in recording order.
std::vector<LaserFrame> frames_from_recording(const io::Recording& recording);
// One frame per laser record; the laser's mounting offset is the logged laser pose relative to the
// logged robot pose (zero for FLASER logs such as Intel).
std::vector<LaserFrame> frames_from_carmen(const io::CarmenLog& log);

}  // namespace ctxmap::slam
