#pragma once
// A recording's ground-truth poses as a trajectory (one entry per frame, the frames' indices and
// stamps): what the oracle pose source and the stage tests feed the later stages.

#include "ctxmap/core/trajectory.hpp"
#include "ctxmap/io/recording.hpp"

namespace ctxmap::testing {

inline core::Trajectory true_trajectory(const io::Recording& rec) {
  core::Trajectory poses;
  for (std::size_t i = 0; i < rec.frames().size(); ++i)
    poses.push_back(
        {rec.frames()[i].index, rec.frames()[i].stamp_ns, rec.ground_truth()->poses[i]});
  return poses;
}

}  // namespace ctxmap::testing
