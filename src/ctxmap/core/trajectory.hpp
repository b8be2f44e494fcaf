#pragma once
// A planar trajectory: one pose per frame, as SLAM writes it to poses.csv and the evaluation reads.

#include <cstdint>
#include <vector>

#include "ctxmap/core/geometry.hpp"

namespace ctxmap::core {

struct StampedPose {
  int index = 0;              // frame index in the source recording or log
  std::int64_t stamp_ns = 0;  // time of the frame
  Pose2 pose;                 // base_link in the map frame
  bool operator==(const StampedPose&) const = default;
};
using Trajectory = std::vector<StampedPose>;

}  // namespace ctxmap::core
