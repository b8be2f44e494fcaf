#include "ctxmap/sim/odometry.hpp"

#include <cmath>

namespace ctxmap::sim {

OdometrySimulator::OdometrySimulator(const OdometryNoiseSpec& spec, std::uint64_t seed)
    : spec_(spec), rng_(seed, 0x0d0), scale_error_(spec.scale_error_std * rng_.normal()) {}

core::Pose2 OdometrySimulator::step(const core::Pose2& true_from, const core::Pose2& true_to) {
  const core::Pose2 inc = core::relative(true_from, true_to);
  const double dist = std::hypot(inc.x, inc.y);
  const double turn = std::abs(inc.theta);
  core::Pose2 noisy = inc;
  if (dist > 0) {
    // Error along the direction of travel: scale error plus a random walk in sqrt(distance).
    const double along =
        dist * scale_error_ + spec_.translation_noise * std::sqrt(dist) * rng_.normal();
    noisy.x += along * inc.x / dist;
    noisy.y += along * inc.y / dist;
  }
  noisy.theta += spec_.heading_bias * dist +
                 spec_.heading_drift_noise * std::sqrt(dist) * rng_.normal() +
                 spec_.rotation_noise * std::sqrt(turn) * rng_.normal();
  pose_ = pose_ * noisy;
  return pose_;
}

}  // namespace ctxmap::sim
