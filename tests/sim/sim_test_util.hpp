#pragma once
// Small scenes written inline, so each test states the geometry it checks.

#include <string>

#include "ctxmap/sim/scene.hpp"

namespace ctxmap::sim::testing {

// A 10 x 8 m hall, one box and one cylinder at known places, a two-waypoint route.
inline std::string simple_scene_yaml() {
  return R"(name: simple
seed: 3
hall: {size_x: 10.0, size_y: 8.0, height: 3.0}
objects:
  - id: 1
    class: box
    movability: movable
    pose: {x: 5.0, y: 2.0}
    parts: [{shape: box, size: [1.0, 2.0, 1.0], pose: {z: 0.5}, color: [200, 120, 40]}]
  - id: 2
    class: pillar
    movability: immovable
    pose: {x: 5.0, y: 6.0}
    parts: [{shape: cylinder, size: [0.6, 0.6, 2.0], pose: {z: 1.0}, color: [40, 120, 200]}]
robot:
  laser_rate_hz: 10.0
  camera_rate_hz: 5.0
  camera: {width: 160, height: 120}
route:
  speed: 0.5
  waypoints: [{x: 1.5, y: 4.0}, {x: 3.0, y: 4.0}]
)";
}

}  // namespace ctxmap::sim::testing
