#include "ctxmap/slam/scan_placement.hpp"

#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <thread>

#include "ctxmap/core/error.hpp"
#include "ctxmap/slam/likelihood_field.hpp"
#include "ctxmap/slam/particle_filter.hpp"
#include "ctxmap/slam/scan_matcher.hpp"
#include "ctxmap/slam/slam_config.hpp"

namespace ctxmap::slam {

core::Pose2 interpolated_guess(const LaserFrame& frame, const LaserFrame& a, const core::Pose2& pa,
                               const LaserFrame* b, const core::Pose2* pb) {
  const core::Pose2 forward = pa * core::relative(a.odom, frame.odom);
  if (!b || !pb || b->stamp_ns <= a.stamp_ns) return forward;
  const core::Pose2 backward = *pb * core::relative(b->odom, frame.odom);
  const double t = std::clamp(static_cast<double>(frame.stamp_ns - a.stamp_ns) /
                                  static_cast<double>(b->stamp_ns - a.stamp_ns),
                              0.0, 1.0);
  return core::interpolate(forward, backward, t);
}

namespace {

struct Fields {
  LikelihoodField fine, coarse;
};

// The best particle's map, rebuilt from the integrated scans at their final poses the way the
// filter inserts them (same voxel, same kernels).
Fields integrated_map(const std::vector<LaserFrame>& frames, const core::Trajectory& poses,
                      const std::vector<bool>& integrated, const SlamConfig& c) {
  Fields f{LikelihoodField(c.resolution, c.sigma),
           LikelihoodField(c.resolution * c.coarse_factor, c.coarse_sigma)};
  for (std::size_t i = 0; i < frames.size(); ++i) {
    if (!integrated[i]) continue;
    std::vector<core::Vec2> world = thin_points(frames[i], c.map_voxel, c.min_range, c.max_range);
    for (core::Vec2& p : world) p = poses[i].pose.apply(p);
    f.fine.insert(world);
    f.coarse.insert(world);
  }
  return f;
}

}  // namespace

core::Trajectory place_scans(const std::vector<LaserFrame>& frames, const core::Trajectory& poses,
                             const std::vector<bool>& integrated, const SlamConfig& config,
                             PlacementStats* stats) {
  if (frames.size() != poses.size() || frames.size() != integrated.size())
    throw core::Error("scan placement: frames, poses and integration flags differ in number");
  // For each frame, the integrated frames before and after it.
  const int n = static_cast<int>(frames.size());
  std::vector<int> prev(n, -1), next(n, -1);
  for (int i = 0, last = -1; i < n; ++i) prev[i] = last = integrated[i] ? i : last;
  for (int i = n - 1, last = -1; i >= 0; --i) next[i] = last = integrated[i] ? i : last;

  const ScanPlacementConfig& pc = config.placement;
  std::optional<Fields> map;
  if (pc.match) map = integrated_map(frames, poses, integrated, config);
  core::Trajectory out = poses;
  std::vector<int> outcome(n, 0);  // 0 untouched, 1 matched, 2 rejected, 3 guess only
  MatchOptions options;
  options.iterations = config.iterations;
  options.min_score = config.min_score;
  options.search_angle = 0.0;  // the guess is within millimetres and milliradians: refine only

  const int threads = config.threads > 0
                          ? config.threads
                          : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
  tbb::parallel_for(0, n, [&](int i) {
    if (integrated[i] || prev[i] < 0) return;
    const int a = prev[i], b = next[i];
    const core::Pose2 guess =
        interpolated_guess(frames[i], frames[a], poses[a].pose, b >= 0 ? &frames[b] : nullptr,
                           b >= 0 ? &poses[b].pose : nullptr);
    out[i].pose = guess;
    outcome[i] = 3;
    if (!pc.match) return;
    const std::vector<core::Vec2> points =
        thin_points(frames[i], config.match_voxel, config.min_range, config.max_range);
    const MatchResult m = match_scan(map->coarse, map->fine, points, {guess}, options);
    const core::Pose2 d = core::relative(guess, m.pose);
    if (!m.accepted || std::hypot(d.x, d.y) > pc.max_shift || std::abs(d.theta) > pc.max_turn) {
      outcome[i] = 2;
      return;
    }
    out[i].pose = m.pose;
    outcome[i] = 1;
  });
  if (stats) {
    *stats = {};
    for (int o : outcome) {
      stats->placed += o != 0;
      stats->matched += o == 1;
      stats->rejected += o == 2;
    }
  }
  return out;
}

}  // namespace ctxmap::slam
