#pragma once
// Which camera frames the perception stages look at: consecutive images overlap almost entirely,
// so detecting and associating every one of them costs time without adding observations.

#include <cstddef>
#include <vector>

#include "ctxmap/core/config_fields.hpp"
#include "ctxmap/core/trajectory.hpp"
#include "ctxmap/io/recording.hpp"

namespace ctxmap::perception {

struct KeyframeConfig {
  double min_translation = 0.3;
  double min_rotation_deg = 15.0;
};

template <class V>
void visit_fields(V& v, KeyframeConfig& c) {
  v.field("min_translation", c.min_translation,
          "[m] a frame becomes a keyframe once the robot moved this far since the last one",
          core::at_least(0.0));
  v.field("min_rotation_deg", c.min_rotation_deg,
          "[deg] ... or turned this much since the last one", core::at_least(0.0));
}

// Rows of `frames` that are keyframes: among frames with an image the first one, then each frame
// whose pose moved >= min_translation or turned >= min_rotation_deg since the last keyframe.
// poses holds one pose per frame, in the same order; a size mismatch is a core::Error.
std::vector<std::size_t> select_keyframes(const std::vector<io::FrameRecord>& frames,
                                          const core::Trajectory& poses,
                                          const KeyframeConfig& config);
std::vector<std::size_t> select_keyframes(const io::Recording& recording,
                                          const core::Trajectory& poses,
                                          const KeyframeConfig& config);

}  // namespace ctxmap::perception
