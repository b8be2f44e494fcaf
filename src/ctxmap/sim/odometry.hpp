#pragma once
// Wheel odometry with realistic drift: a systematic scale error and heading bias, plus random walks
// whose variance grows with distance driven and angle turned (independent of the frame rate).

#include "ctxmap/core/geometry.hpp"
#include "ctxmap/core/rng.hpp"
#include "ctxmap/sim/scene.hpp"

namespace ctxmap::sim {

class OdometrySimulator {
 public:
  // The odometry frame starts at the first true pose's origin: odom(0) = identity.
  OdometrySimulator(const OdometryNoiseSpec& spec, std::uint64_t seed);

  // Advances by the true motion between two consecutive poses; returns the new odometry pose.
  core::Pose2 step(const core::Pose2& true_from, const core::Pose2& true_to);
  const core::Pose2& pose() const { return pose_; }
  double scale_error() const { return scale_error_; }

 private:
  OdometryNoiseSpec spec_;
  core::Rng rng_;
  double scale_error_;
  core::Pose2 pose_;
};

}  // namespace ctxmap::sim
