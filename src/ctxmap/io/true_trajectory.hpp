#pragma once
// The one "true trajectory of a recording": what the oracle pose source, the figures and the stage
// tests compare with.

#include "ctxmap/core/trajectory.hpp"
#include "ctxmap/io/recording.hpp"

namespace ctxmap::io {

// The recording's ground-truth poses as a trajectory: one entry per frame with the frame's index
// and stamp. Empty when the recording has no gt/poses.csv.
core::Trajectory true_trajectory(const Recording& recording);

}  // namespace ctxmap::io
