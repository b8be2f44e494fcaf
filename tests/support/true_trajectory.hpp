#pragma once
// A recording's ground-truth poses as a trajectory (one entry per frame, the frames' indices and
// stamps): what the oracle pose source and the stage tests feed the later stages.

#include "ctxmap/core/trajectory.hpp"
#include "ctxmap/io/recording.hpp"
#include "ctxmap/io/true_trajectory.hpp"

namespace ctxmap::testing {

inline core::Trajectory true_trajectory(const io::Recording& rec) {
  return io::true_trajectory(rec);
}

}  // namespace ctxmap::testing
