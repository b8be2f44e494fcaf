#include "ctxmap/io/true_trajectory.hpp"

namespace ctxmap::io {

core::Trajectory true_trajectory(const Recording& recording) {
  core::Trajectory poses;
  const auto& gt = recording.ground_truth();
  if (!gt || gt->poses.empty()) return poses;
  const auto& frames = recording.frames();
  poses.reserve(frames.size());
  for (std::size_t i = 0; i < frames.size(); ++i)
    poses.push_back({frames[i].index, frames[i].stamp_ns, gt->poses[i]});
  return poses;
}

}  // namespace ctxmap::io
