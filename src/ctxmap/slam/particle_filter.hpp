#pragma once
// Rao-Blackwellized particle filter SLAM in the GMapping family: each particle carries a pose, a
// trajectory and its own map; a scan is integrated after a minimum motion by sampling the odometry
// motion model, refining each sample by scan matching against that particle's map (the improved
// proposal), weighting by the scan's likelihood, resampling when the effective sample size drops,
// and inserting the scan into the particle's map. Maps and trajectories share structure across
// resampled copies (copy on write), so resampling costs pointer copies.

#include <memory>
#include <vector>

#include "ctxmap/core/rng.hpp"
#include "ctxmap/core/trajectory.hpp"
#include "ctxmap/slam/laser_frames.hpp"
#include "ctxmap/slam/likelihood_field.hpp"
#include "ctxmap/slam/slam_config.hpp"

namespace ctxmap::slam {

struct SlamStats {
  int frames = 0;
  int processed = 0;  // scans integrated (the rest get odometry-composed poses)
  int resamplings = 0;
  int rejected_matches = 0;  // particle updates where the match was rejected (odometry kept)
  double last_neff = 0.0;
};

class ParticleFilter {
 public:
  explicit ParticleFilter(const SlamConfig& config);

  // Feeds frames in order; returns true when this frame was integrated.
  bool add_frame(const LaserFrame& frame);
  // The best particle's trajectory: a pose for every frame fed so far (frames between integrated
  // scans are placed by composing the odometry since the last integrated one).
  core::Trajectory trajectory() const;
  const SlamStats& stats() const { return stats_; }
  const LikelihoodField& best_map() const;
  int best_particle() const;
  double effective_sample_size() const;

 private:
  struct Node {  // one integrated scan of a particle's history; parents are shared
    core::Pose2 pose;
    int frame = 0;  // position in the sequence of frames fed
    std::shared_ptr<const Node> parent;
  };
  struct Particle {
    core::Pose2 pose;
    double log_weight = 0.0;
    LikelihoodField fine, coarse;
    std::shared_ptr<const Node> history;
  };

  void integrate(const LaserFrame& frame, const core::Pose2& odom_delta, bool first);
  core::Pose2 sample_motion(const core::Pose2& pose, const core::Pose2& delta,
                            core::Rng& rng) const;
  void resample_if_needed();

  SlamConfig config_;
  std::vector<Particle> particles_;
  std::vector<core::StampedPose> fed_;  // every frame fed: index, stamp, odometry (as pose)
  int last_integrated_ = -1;            // position in fed_
  core::Pose2 last_odom_;
  SlamStats stats_;
};

// Points of a frame thinned to one per voxel (a near wall otherwise dominates matching and costs
// most of the insertion time), with endpoints beyond max_range or within min_range dropped.
std::vector<core::Vec2> thin_points(const LaserFrame& frame, double voxel, double min_range,
                                    double max_range);

}  // namespace ctxmap::slam
