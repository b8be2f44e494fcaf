#pragma once
// Places the scans between integrated ones. The filter integrates a scan only after a minimum
// motion; the scans in between used to get the pose of the last integrated scan composed with the
// odometry since, whose heading error (a few mrad after half a metre of wheel odometry) puts their
// endpoints centimetres off at a few metres' range: enough to blur surfaces over several cells and,
// worse, for their rays to clear the cells that the well-placed scans hit. Here each of them starts
// from the odometry interpolated between the two integrated scans around it and is matched against
// the map of all integrated scans at their final poses (the best particle's map).

#include <vector>

#include "ctxmap/core/config_fields.hpp"
#include "ctxmap/core/trajectory.hpp"
#include "ctxmap/slam/laser_frames.hpp"

namespace ctxmap::slam {

struct SlamConfig;

struct ScanPlacementConfig {
  bool match = true;  // false: interpolated odometry only
  // A match that moves the scan farther than this from its odometry guess is not trusted (a
  // repetitive structure, a scan that sees mostly what the integrated ones did not): the guess is
  // kept. Odometry between integrated scans drifts by millimetres to a few centimetres.
  double max_shift = 0.1;  // [m]
  double max_turn = 0.05;  // [rad]
};

template <class V>
void visit_fields(V& v, ScanPlacementConfig& c) {
  using core::above;
  v.field("match", c.match,
          "match each scan between integrated ones against the map of the integrated scans "
          "(false: odometry interpolated between them)");
  v.field("max_shift", c.max_shift,
          "[m] a match moving the scan farther than this from its odometry guess is rejected",
          above(0.0));
  v.field("max_turn", c.max_turn,
          "[rad] a match turning the scan more than this from its odometry guess is rejected",
          above(0.0));
}

struct PlacementStats {
  int placed = 0;    // scans between integrated ones
  int matched = 0;   // of those, moved by an accepted match
  int rejected = 0;  // match below min_score or beyond max_shift / max_turn: the guess is kept
};

// poses: one per frame (the filter's trajectory); integrated[i] tells whether frames[i] was
// integrated (its pose is kept). Returns the trajectory with every other frame re-placed. Frames
// before the first integrated one keep their pose. Deterministic, independent of thread count.
core::Trajectory place_scans(const std::vector<LaserFrame>& frames, const core::Trajectory& poses,
                             const std::vector<bool>& integrated, const SlamConfig& config,
                             PlacementStats* stats = nullptr);

// The odometry guess of a frame between integrated frames a and b (b < 0: none after it): the
// pose of a composed with the odometry since a, and of b composed back, blended by time, so the
// odometry's drift over the gap is spread over it instead of piling up before b.
core::Pose2 interpolated_guess(const LaserFrame& frame, const LaserFrame& a, const core::Pose2& pa,
                               const LaserFrame* b, const core::Pose2* pb);

}  // namespace ctxmap::slam
