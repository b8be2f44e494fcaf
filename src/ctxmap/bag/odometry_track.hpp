#pragma once
// Odometry samples (base_link in odom, planar) from nav_msgs/Odometry or /tf, interpolated to a
// frame's stamp: linear in x, y and shortest-arc in yaw. Samples are small (a few doubles), so
// the whole track is kept; images and scans are not.
#include <cstdint>
#include <optional>
#include <vector>

#include "ctxmap/core/geometry.hpp"

namespace ctxmap::bag {

class OdometryTrack {
 public:
  // Samples may come in any order; equal stamps keep the last one given.
  void add(std::int64_t stamp_ns, const core::Pose2& pose);
  std::size_t size() const { return samples_.size(); }
  bool empty() const { return samples_.empty(); }
  std::int64_t first_ns() const;
  std::int64_t last_ns() const;
  // The pose at stamp_ns; empty when stamp_ns lies before the first or after the last sample by
  // more than tolerance_ns (inside the tolerance: the end sample is held).
  std::optional<core::Pose2> at(std::int64_t stamp_ns, std::int64_t tolerance_ns) const;

 private:
  void sort() const;
  struct Sample {
    std::int64_t stamp_ns;
    core::Pose2 pose;
  };
  mutable std::vector<Sample> samples_;
  mutable bool sorted_ = true;
};

}  // namespace ctxmap::bag
