#pragma once
// Simulates a 2D laser scanner against the world: ranges with noise and dropouts, plus the
// instance each beam hit (the ground truth of the point-to-object assignment).

#include <cstdint>
#include <vector>

#include "ctxmap/core/rng.hpp"
#include "ctxmap/core/scan.hpp"
#include "ctxmap/sim/world.hpp"

namespace ctxmap::sim {

struct SimulatedScan {
  std::vector<float> ranges;       // NaN = dropout, +inf = no return within range_max
  std::vector<float> true_ranges;  // noise-free distance, +inf = nothing hit
  std::vector<std::uint16_t> ids;  // instance hit, 0 = structure or nothing
};

class LaserSimulator {
 public:
  LaserSimulator(const World& world, const LaserSimSpec& spec);

  // noise = false gives exact ranges and no dropouts (for tests and ground truth).
  SimulatedScan scan(const core::Iso3& world_from_laser, core::Rng& rng, bool noise = true) const;
  const core::LaserSpec& spec() const { return spec_; }

 private:
  const World& world_;
  LaserSimSpec sim_;
  core::LaserSpec spec_;
};

// The recording-side description of a simulated laser.
core::LaserSpec to_laser_spec(const LaserSimSpec& s);

}  // namespace ctxmap::sim
