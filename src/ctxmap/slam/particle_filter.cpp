#include "ctxmap/slam/particle_filter.hpp"

#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <thread>
#include <unordered_set>

#include "ctxmap/slam/scan_matcher.hpp"

namespace ctxmap::slam {

std::vector<core::Vec2> thin_points(const LaserFrame& frame, double voxel, double min_range,
                                    double max_range) {
  std::vector<core::Vec2> out;
  std::unordered_set<std::uint64_t> seen;
  out.reserve(frame.beam_count());
  const double inv = 1.0 / voxel;
  for (const BeamEndpoint& e : frame.endpoints()) {
    const double r = (e.point - e.origin).norm();
    if (r < min_range || r > max_range) continue;
    const auto ix = static_cast<std::int64_t>(std::floor(e.point.x() * inv));
    const auto iy = static_cast<std::int64_t>(std::floor(e.point.y() * inv));
    const std::uint64_t key =
        (static_cast<std::uint64_t>(ix) << 32) ^ static_cast<std::uint32_t>(iy);
    if (seen.insert(key).second) out.push_back(e.point);
  }
  return out;
}

ParticleFilter::ParticleFilter(const SlamConfig& config) : config_(config) {
  const LikelihoodField fine(config.resolution, config.sigma);
  const LikelihoodField coarse(config.resolution * config.coarse_factor, config.coarse_sigma);
  particles_.assign(std::max(1, config.particles), Particle{{}, 0.0, fine, coarse, nullptr});
}

core::Pose2 ParticleFilter::sample_motion(const core::Pose2& pose, const core::Pose2& d,
                                          core::Rng& rng) const {
  // GMapping-style odometry model: each component's noise grows with the motion that causes it.
  const double trans = std::hypot(d.x, d.y), rot = std::abs(d.theta);
  core::Pose2 noisy = d;
  noisy.x += rng.normal() *
             (config_.srr * std::abs(d.x) + config_.str * rot + 0.3 * config_.srr * std::abs(d.y));
  noisy.y += rng.normal() *
             (config_.srr * std::abs(d.y) + config_.str * rot + 0.3 * config_.srr * std::abs(d.x));
  noisy.theta += rng.normal() * (config_.stt * rot + config_.srt * trans);
  return pose * noisy;
}

bool ParticleFilter::add_frame(const LaserFrame& frame) {
  fed_.push_back({frame.index, frame.stamp_ns, frame.odom});
  ++stats_.frames;
  if (last_integrated_ < 0) {
    integrate(frame, {}, true);
    last_integrated_ = static_cast<int>(fed_.size()) - 1;
    last_odom_ = frame.odom;
    return true;
  }
  const core::Pose2 delta = core::relative(last_odom_, frame.odom);
  if (std::hypot(delta.x, delta.y) < config_.linear_update &&
      std::abs(delta.theta) < config_.angular_update)
    return false;
  integrate(frame, delta, false);
  last_integrated_ = static_cast<int>(fed_.size()) - 1;
  last_odom_ = frame.odom;
  return true;
}

void ParticleFilter::integrate(const LaserFrame& frame, const core::Pose2& delta, bool first) {
  const std::vector<core::Vec2> match_points =
      thin_points(frame, config_.match_voxel, config_.min_range, config_.max_range);
  const std::vector<core::Vec2> map_points =
      thin_points(frame, config_.map_voxel, config_.min_range, config_.max_range);
  const int position = static_cast<int>(fed_.size()) - 1;
  const std::uint64_t step = static_cast<std::uint64_t>(stats_.processed);
  std::vector<int> rejected(particles_.size(), 0);

  const int threads = config_.threads > 0
                          ? config_.threads
                          : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
  // Proposal and weight: independent per particle, each with its own random stream.
  if (!first) {
    tbb::parallel_for(std::size_t{0}, particles_.size(), [&](std::size_t i) {
      Particle& p = particles_[i];
      core::Rng rng(config_.seed, step * 1000003ULL + i);
      const core::Pose2 predicted = sample_motion(p.pose, delta, rng);
      MatchOptions options;
      options.iterations = config_.iterations;
      options.min_score = config_.min_score;
      const MatchResult m =
          match_scan(p.coarse, p.fine, match_points, {predicted, p.pose * delta}, options);
      rejected[i] = !m.accepted;
      p.pose = m.pose;
      if (m.accepted) {
        // Improved proposal: draw around the match's optimum with its own uncertainty, which keeps
        // the particles diverse where the scan leaves the pose ambiguous (corridors).
        const Eigen::LLT<Eigen::Matrix3d> llt(m.covariance);
        if (llt.info() == Eigen::Success) {
          Eigen::Vector3d z(rng.normal(), rng.normal(), rng.normal());
          Eigen::Vector3d d = llt.matrixL() * z;
          d.x() = std::clamp(d.x(), -0.05, 0.05);
          d.y() = std::clamp(d.y(), -0.05, 0.05);
          d.z() = std::clamp(d.z(), -0.02, 0.02);
          p.pose = {p.pose.x + d.x(), p.pose.y + d.y(),
                    core::normalize_angle(p.pose.theta + d.z())};
        }
      }
      p.log_weight +=
          log_likelihood(p.fine, config_.sigma, config_.likelihood_sigma, match_points, p.pose);
    });
    for (int r : rejected) stats_.rejected_matches += r;
    resample_if_needed();
  }
  // Insertion after resampling: copies share their parent's patches until they write here.
  tbb::parallel_for(std::size_t{0}, particles_.size(), [&](std::size_t i) {
    Particle& p = particles_[i];
    std::vector<core::Vec2> world;
    world.reserve(map_points.size());
    for (const core::Vec2& q : map_points) world.push_back(p.pose.apply(q));
    p.fine.insert(world);
    p.coarse.insert(world);
    auto node = std::make_shared<Node>();
    node->pose = p.pose;
    node->frame = position;
    node->parent = p.history;
    p.history = std::move(node);
  });
  ++stats_.processed;
}

double ParticleFilter::effective_sample_size() const {
  const double lmax = std::max_element(particles_.begin(), particles_.end(),
                                       [](const Particle& a, const Particle& b) {
                                         return a.log_weight < b.log_weight;
                                       })
                          ->log_weight;
  const double gain = 1.0 / (config_.likelihood_gain * particles_.size());
  double sum = 0, sum2 = 0;
  for (const Particle& p : particles_) sum += std::exp(gain * (p.log_weight - lmax));
  for (const Particle& p : particles_) {
    const double w = std::exp(gain * (p.log_weight - lmax)) / sum;
    sum2 += w * w;
  }
  return 1.0 / sum2;
}

void ParticleFilter::resample_if_needed() {
  const std::size_t n = particles_.size();
  const double neff = effective_sample_size();
  stats_.last_neff = neff;
  if (neff >= config_.resample_threshold * n) return;
  const double lmax = std::max_element(particles_.begin(), particles_.end(),
                                       [](const Particle& a, const Particle& b) {
                                         return a.log_weight < b.log_weight;
                                       })
                          ->log_weight;
  const double gain = 1.0 / (config_.likelihood_gain * n);
  std::vector<double> cumulative(n);
  double sum = 0;
  for (std::size_t i = 0; i < n; ++i) {
    sum += std::exp(gain * (particles_[i].log_weight - lmax));
    cumulative[i] = sum;
  }
  // Low-variance (systematic) resampling: one random offset, n evenly spaced pointers.
  core::Rng rng(config_.seed, 0xabcdef00ULL + static_cast<std::uint64_t>(stats_.resamplings));
  const double step = sum / n;
  double u = rng.uniform() * step;
  std::vector<Particle> next;
  next.reserve(n);
  std::size_t j = 0;
  for (std::size_t i = 0; i < n; ++i, u += step) {
    while (j + 1 < n && cumulative[j] < u) ++j;
    next.push_back(particles_[j]);
    next.back().log_weight = 0.0;
  }
  particles_ = std::move(next);
  ++stats_.resamplings;
}

int ParticleFilter::best_particle() const {
  int best = 0;
  for (std::size_t i = 1; i < particles_.size(); ++i)
    if (particles_[i].log_weight > particles_[best].log_weight) best = static_cast<int>(i);
  return best;
}

const LikelihoodField& ParticleFilter::best_map() const {
  return particles_[best_particle()].fine;
}

core::Trajectory ParticleFilter::trajectory() const {
  core::Trajectory out(fed_.size());
  std::vector<core::Pose2> integrated(fed_.size());
  std::vector<bool> has(fed_.size(), false);
  for (const Node* n = particles_[best_particle()].history.get(); n; n = n->parent.get()) {
    integrated[n->frame] = n->pose;
    has[n->frame] = true;
  }
  int anchor = -1;
  for (std::size_t i = 0; i < fed_.size(); ++i) {
    out[i].index = fed_[i].index;
    out[i].stamp_ns = fed_[i].stamp_ns;
    if (has[i]) {
      anchor = static_cast<int>(i);
      out[i].pose = integrated[i];
    } else if (anchor >= 0) {
      out[i].pose = integrated[anchor] * core::relative(fed_[anchor].pose, fed_[i].pose);
    }
  }
  return out;
}

}  // namespace ctxmap::slam
