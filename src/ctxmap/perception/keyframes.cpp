#include "ctxmap/perception/keyframes.hpp"

#include <cmath>
#include <numbers>
#include <string>

#include "ctxmap/core/error.hpp"

namespace ctxmap::perception {

std::vector<std::size_t> select_keyframes(const std::vector<io::FrameRecord>& frames,
                                          const core::Trajectory& poses,
                                          const KeyframeConfig& config) {
  if (poses.size() != frames.size())
    throw core::Error("keyframes: " + std::to_string(poses.size()) + " poses for " +
                      std::to_string(frames.size()) + " frames");
  // Poses built from repeated steps land on the thresholds up to rounding (3 x 0.1 m is not exactly
  // 0.3 m); a frame that far should still count.
  constexpr double kSlack = 1e-9;
  std::vector<std::size_t> keyframes;
  const core::Pose2* last = nullptr;
  for (std::size_t f = 0; f < frames.size(); ++f) {
    if (frames[f].image.empty()) continue;
    const core::Pose2& pose = poses[f].pose;
    if (last) {
      const double moved = (pose.translation() - last->translation()).norm();
      const double turned_deg =
          std::abs(core::normalize_angle(pose.theta - last->theta)) * 180.0 / std::numbers::pi;
      if (moved < config.min_translation - kSlack && turned_deg < config.min_rotation_deg - kSlack)
        continue;
    }
    keyframes.push_back(f);
    last = &pose;
  }
  return keyframes;
}

std::vector<std::size_t> select_keyframes(const io::Recording& recording,
                                          const core::Trajectory& poses,
                                          const KeyframeConfig& config) {
  return select_keyframes(recording.frames(), poses, config);
}

}  // namespace ctxmap::perception
