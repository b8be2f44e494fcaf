#pragma once
// The robot's true motion along the scene's waypoints: turn in place towards the next waypoint,
// drive straight to it, optionally turn to a given heading and pause.

#include <vector>

#include "ctxmap/core/geometry.hpp"
#include "ctxmap/sim/scene.hpp"

namespace ctxmap::sim {

class Route {
 public:
  explicit Route(const RouteSpec& spec);

  double duration() const { return segments_.empty() ? 0.0 : segments_.back().t1; }
  core::Pose2 pose_at(double t) const;  // clamped to [0, duration]
  double length() const { return length_; }

 private:
  struct Segment {
    double t0, t1;
    core::Pose2 from, to;
  };
  void add(const core::Pose2& to, double duration);

  std::vector<Segment> segments_;
  core::Pose2 last_;
  double length_ = 0.0;
};

}  // namespace ctxmap::sim
