#include "ctxmap/slam/run_slam.hpp"

#include <chrono>

#include "ctxmap/core/progress.hpp"

namespace ctxmap::slam {

SlamResult run_slam(const std::vector<LaserFrame>& frames, const SlamConfig& config) {
  const auto start = std::chrono::steady_clock::now();
  ParticleFilter filter(config);
  core::Progress progress("slam", frames.size(), "scans");
  std::vector<bool> integrated;
  integrated.reserve(frames.size());
  for (const LaserFrame& f : frames) {
    integrated.push_back(filter.add_frame(f));
    progress.tick();
  }
  progress.finish();
  SlamResult r;
  r.trajectory = place_scans(frames, filter.trajectory(), integrated, config, &r.placement);
  r.stats = filter.stats();
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

}  // namespace ctxmap::slam
