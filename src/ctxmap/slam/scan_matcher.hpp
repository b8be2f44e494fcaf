#pragma once
// Scan-to-map matching by Gauss-Newton on a particle's likelihood fields (coarse level for capture
// range, fine level for accuracy), and the observation likelihood that weights the particle.

#include <vector>

#include "ctxmap/core/geometry.hpp"
#include "ctxmap/slam/likelihood_field.hpp"

namespace ctxmap::slam {

struct MatchResult {
  core::Pose2 pose;
  double score = 0.0;  // mean field value of the points at the result, 0..1
  bool accepted = false;
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  // of the fine-level optimum (x, y, theta)
};

struct MatchOptions {
  int iterations = 8;          // Gauss-Newton iterations per level
  double min_score = 0.25;     // below: rejected
  double search_angle = 0.15;  // [rad] half width of the heading pre-search on the coarse level
  double search_step = 0.025;  // [rad]
};

// points: scan points in base_link. Starts from each initial guess (e.g. the sampled motion and
// the plain odometry prediction), searches the heading on the coarse level, refines by Gauss-Newton
// on the coarse then the fine level, and keeps the best-scoring result.
MatchResult match_scan(const LikelihoodField& coarse, const LikelihoodField& fine,
                       const std::vector<core::Vec2>& points,
                       const std::vector<core::Pose2>& initial, const MatchOptions& options);

// Sum over points of log p(point | map, pose), each point's term -d^2 / (2 sigma_l^2) with d the
// distance to the nearest mapped endpoint implied by the fine field (capped at the field's reach).
double log_likelihood(const LikelihoodField& fine, double field_sigma, double likelihood_sigma,
                      const std::vector<core::Vec2>& points, const core::Pose2& pose);

}  // namespace ctxmap::slam
