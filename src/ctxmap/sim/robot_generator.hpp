#pragma once
// A robot drawn from a seed for generated halls: one or two 2D lasers low on the base, a camera at
// varied height, pitch, field of view, image size and lens distortion.

#include "ctxmap/core/rng.hpp"
#include "ctxmap/sim/scene.hpp"

namespace ctxmap::sim {

// The ranges a random robot is drawn from (docs/scenes.md, "Generated halls").
struct RobotRanges {
  double laser_height_min = 0.1, laser_height_max = 0.3;    // scan plane [m]
  double laser_fov_min = 180, laser_fov_max = 270;          // [deg]
  double laser_res_min = 0.25, laser_res_max = 0.5;         // [deg]
  double camera_height_min = 0.5, camera_height_max = 1.8;  // [m]
  double pitch_max_deg = 25;                                // downwards
  double hfov_min = 60, hfov_max = 110;                     // [deg]
  double k1_min = -0.3, k2_max = 0.05;
};

RobotSpec random_robot(core::Rng& rng, const RobotRanges& ranges = {});

// Half length and half width [m] of the robot's base: the default 0.9 x 0.6 m, grown to hold every
// sensor mount (with 3 cm to spare).
core::Vec2 robot_half_extent(const RobotSpec& robot);

}  // namespace ctxmap::sim
