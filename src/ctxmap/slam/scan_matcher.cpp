#include "ctxmap/slam/scan_matcher.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <limits>

namespace ctxmap::slam {
namespace {

// The Gauss-Newton normal equations of sum_i (1 - M(T(pose) p_i))^2 at a pose.
struct NormalEquations {
  Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
  Eigen::Vector3d g = Eigen::Vector3d::Zero();
  double cost = 0.0;    // over all points
  double sum_r2 = 0.0;  // over the points inside the mapped area
  int informative = 0;  // points inside the mapped area
};

NormalEquations normal_equations(const LikelihoodField& field,
                                 const std::vector<core::Vec2>& points, const core::Pose2& pose) {
  NormalEquations n;
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  for (const core::Vec2& p : points) {
    const core::Vec2 w(pose.x + c * p.x() - s * p.y(), pose.y + s * p.x() + c * p.y());
    core::Vec2 grad;
    const double m = field.value_and_gradient(w, grad);
    const double r = 1.0 - m;
    n.cost += r * r;
    if (grad.squaredNorm() == 0.0) continue;  // outside the mapped area: no information
    const double dth = grad.x() * (-s * p.x() - c * p.y()) + grad.y() * (c * p.x() - s * p.y());
    const Eigen::Vector3d j(grad.x(), grad.y(), dth);
    n.h += j * j.transpose();
    n.g += j * r;
    n.sum_r2 += r * r;
    ++n.informative;
  }
  return n;
}

// Gauss-Newton on sum_i (1 - M(T(pose) p_i))^2, as Hector SLAM does on its occupancy maps, made
// monotonic: a step that raises the cost is taken back and retried at half length, so more
// iterations can never walk away from a good solution.
core::Pose2 refine(const LikelihoodField& field, const std::vector<core::Vec2>& points,
                   core::Pose2 pose, int iterations) {
  core::Pose2 best = pose;
  double best_cost = std::numeric_limits<double>::infinity();
  Eigen::Vector3d best_delta = Eigen::Vector3d::Zero();
  double shrink = 1.0;
  for (int it = 0; it <= iterations; ++it) {
    const NormalEquations n = normal_equations(field, points, pose);
    const double cost = n.cost;
    const Eigen::Matrix3d& h = n.h;
    const Eigen::Vector3d& g = n.g;
    Eigen::Vector3d delta;
    if (cost < best_cost) {
      best_cost = cost;
      best = pose;
      shrink = 1.0;
      if (it == iterations || h.determinant() < 1e-9) break;
      delta = h.ldlt().solve(g);
      best_delta = delta;
    } else {
      shrink *= 0.5;  // the last step overshot: retry from the best pose with a shorter one
      if (shrink < 1.0 / 16) break;
      delta = best_delta * shrink;
    }
    // Large steps mean the linearisation is off; cap them so one bad step cannot jump away.
    const double step = std::hypot(delta.x(), delta.y());
    const double scale = step > 0.2 ? 0.2 / step : 1.0;
    pose = {best.x + scale * delta.x(), best.y + scale * delta.y(),
            core::normalize_angle(best.theta + std::clamp(scale * delta.z(), -0.2, 0.2))};
    if (step * scale < 1e-4 && std::abs(delta.z()) < 1e-5) break;
  }
  return best;
}

double mean_value(const LikelihoodField& field, const std::vector<core::Vec2>& points,
                  const core::Pose2& pose) {
  if (points.empty()) return 0.0;
  double sum = 0;
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  for (const core::Vec2& p : points)
    sum += field.value(core::Vec2(pose.x + c * p.x() - s * p.y(), pose.y + s * p.x() + c * p.y()));
  return sum / points.size();
}

// Gaussian approximation of the match's uncertainty: residual variance times the inverse of the
// Gauss-Newton Hessian (the improved proposal of Grisetti et al. samples from it).
Eigen::Matrix3d covariance(const LikelihoodField& field, const std::vector<core::Vec2>& points,
                           const core::Pose2& pose) {
  const NormalEquations n = normal_equations(field, points, pose);
  if (n.informative < 4 || n.h.determinant() < 1e-12) return Eigen::Matrix3d::Identity() * 1e-4;
  return n.h.inverse() * (n.sum_r2 / (n.informative - 3));
}

}  // namespace

MatchResult match_scan(const LikelihoodField& coarse, const LikelihoodField& fine,
                       const std::vector<core::Vec2>& points,
                       const std::vector<core::Pose2>& initial, const MatchOptions& options) {
  MatchResult best;
  best.pose = initial.front();
  best.score = mean_value(fine, points, best.pose);
  // Heading errors move far points by metres, beyond any local optimiser's reach: try a fan of
  // headings around every initial guess on the coarse level first (one lookup per point and
  // heading), then refine only the most promising seed.
  core::Pose2 seed = initial.front();
  double seed_score = -1.0;
  for (const core::Pose2& start : initial) {
    for (double d = 0.0; d <= options.search_angle + 1e-9; d += options.search_step)
      for (double sign : {-1.0, 1.0}) {
        if (d == 0.0 && sign < 0) continue;
        const core::Pose2 candidate{start.x, start.y,
                                    core::normalize_angle(start.theta + sign * d)};
        const double sc = mean_value(coarse, points, candidate);
        if (sc > seed_score) seed_score = sc, seed = candidate;
      }
  }
  core::Pose2 pose = refine(coarse, points, seed, options.iterations);
  pose = refine(fine, points, pose, options.iterations);
  const double score = mean_value(fine, points, pose);
  if (score > best.score) {
    best.score = score;
    best.pose = pose;
  }
  best.accepted = best.score >= options.min_score;
  if (!best.accepted) {
    best.pose = initial.front();
    best.score = mean_value(fine, points, best.pose);
  }
  best.covariance = covariance(fine, points, best.pose);
  return best;
}

double log_likelihood(const LikelihoodField& fine, double field_sigma, double likelihood_sigma,
                      const std::vector<core::Vec2>& points, const core::Pose2& pose) {
  // The field holds exp(-d^2 / 2 s^2), so ln(M) * s^2 / sigma_l^2 = -d^2 / (2 sigma_l^2). Values
  // below the kernel's reach count as the reach: a point far from the map is unlikely, not
  // impossible.
  constexpr double kFloor = 0.04;  // exp(-d^2/2s^2) at d ~ 2.5 s
  const double scale = (field_sigma * field_sigma) / (likelihood_sigma * likelihood_sigma);
  double l = 0;
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  for (const core::Vec2& p : points) {
    const core::Vec2 w(pose.x + c * p.x() - s * p.y(), pose.y + s * p.x() + c * p.y());
    l += std::log(std::max(kFloor, fine.value(w))) * scale;
  }
  return l;
}

}  // namespace ctxmap::slam
