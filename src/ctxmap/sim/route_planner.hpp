#pragma once
// The route of a generated hall: along the driving lanes and through every block's corridors
// (serpentine through rack aisles), block by block, then back to the start so the trajectory
// closes loops that SLAM can recognize.

#include "ctxmap/sim/hall_layout.hpp"
#include "ctxmap/sim/scene.hpp"

namespace ctxmap::sim {

struct RoutePlan {
  std::vector<core::Vec2> points;  // waypoints, consecutive ones differ in one coordinate
  double length = 0.0;
};

// `turn_clear` is the radius the robot sweeps turning in place plus the margin: lane crossings
// closer than that to cut-off floor are not used.
RoutePlan plan_route(const HallLayout& layout, double turn_clear);

}  // namespace ctxmap::sim
