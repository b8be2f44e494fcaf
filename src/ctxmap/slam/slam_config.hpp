#pragma once
// Parameters of the particle-filter SLAM, with GMapping-like defaults (30 particles, 5 cm cells,
// odometry noise srr/srt/str/stt, adaptive resampling at Neff < N/2).

#include <cstdint>
#include <string>

#include "ctxmap/core/config_fields.hpp"
#include "ctxmap/slam/scan_placement.hpp"

namespace ctxmap::slam {

struct SlamConfig {
  int particles = 30;
  double resolution = 0.05;      // [m] fine likelihood-field cell
  int coarse_factor = 4;         // coarse level cell = resolution * coarse_factor
  double sigma = 0.05;           // [m] endpoint spread of the fine likelihood field
  double coarse_sigma = 0.15;    // [m] of the coarse level (the scan matcher's capture range)
  double max_range = 30.0;       // [m] beams longer than this are not used for matching/mapping
  double min_range = 0.1;        // [m]
  double linear_update = 0.5;    // [m] process a scan after this much translation...
  double angular_update = 0.25;  // [rad] ...or this much rotation since the last processed one
  double match_voxel = 0.1;  // [m] scan points thinned to one per cell of this size for matching
  double map_voxel = 0.05;   // [m] and for map insertion
  int iterations = 5;        // Gauss-Newton iterations per level
  double min_score = 0.25;   // mean field value below which a match is rejected (odometry kept)
  double srr = 0.1;          // translation noise from translation
  double srt = 0.2;          // rotation noise from translation [rad/m]
  double str = 0.1;          // translation noise from rotation [m/rad]
  double stt = 0.2;          // rotation noise from rotation
  double likelihood_sigma = 0.075;  // [m] endpoint distance scale of the observation likelihood
  double likelihood_gain = 3.0;  // weights = exp(l / (gain * particles)): GMapping's obsSigmaGain
  double resample_threshold = 0.5;  // resample when Neff < threshold * particles
  std::uint64_t seed = 1;
  int threads = 0;                // 0 = all hardware threads
  ScanPlacementConfig placement;  // the scans between integrated ones
};

template <class V>
void visit_fields(V& v, SlamConfig& c) {
  using core::above;
  using core::at_least;
  using core::in_range;
  v.field("particles", c.particles, "number of particles", at_least(1));
  v.field("resolution", c.resolution, "fine likelihood-field cell [m]", above(0.0));
  v.field("coarse_factor", c.coarse_factor, "coarse level cell = resolution * coarse_factor",
          at_least(1));
  v.field("sigma", c.sigma, "endpoint spread of the fine likelihood field [m]", above(0.0));
  v.field("coarse_sigma", c.coarse_sigma, "endpoint spread of the coarse level [m] (capture range)",
          above(0.0));
  v.field("max_range", c.max_range, "beams longer than this are not used [m]", above(0.0));
  v.field("min_range", c.min_range, "beams shorter than this are not used [m]", at_least(0.0));
  v.rule("max_range", c.max_range > c.min_range, "must be > min_range");
  v.field("linear_update", c.linear_update, "process a scan after this translation [m]",
          at_least(0.0));
  v.field("angular_update", c.angular_update, "... or this rotation [rad]", at_least(0.0));
  v.field("match_voxel", c.match_voxel, "one scan point per cell of this size for matching [m]",
          above(0.0));
  v.field("map_voxel", c.map_voxel, "one scan point per cell of this size for map insertion [m]",
          above(0.0));
  v.field("iterations", c.iterations, "Gauss-Newton iterations per level", at_least(1));
  // Field values are normalised to [0, 1].
  v.field("min_score", c.min_score, "mean field value below which a match is rejected",
          in_range(0.0, 1.0));
  v.field("srr", c.srr, "odometry noise: translation from translation", at_least(0.0));
  v.field("srt", c.srt, "odometry noise: rotation from translation [rad/m]", at_least(0.0));
  v.field("str", c.str, "odometry noise: translation from rotation [m/rad]", at_least(0.0));
  v.field("stt", c.stt, "odometry noise: rotation from rotation", at_least(0.0));
  v.field("likelihood_sigma", c.likelihood_sigma, "endpoint distance scale of the likelihood [m]",
          above(0.0));
  v.field("likelihood_gain", c.likelihood_gain, "weight smoothing (GMapping obsSigmaGain)",
          above(0.0));
  v.field("resample_threshold", c.resample_threshold, "resample when Neff < this * particles",
          in_range(0.0, 1.0));
  v.field("seed", c.seed, "random seed of the motion sampling");
  v.field("threads", c.threads, "worker threads; 0 = all hardware threads", at_least(0));
  v.section("placement", c.placement, "placement of the scans between integrated ones");
}

}  // namespace ctxmap::slam
