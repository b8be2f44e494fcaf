#include "ctxmap/sim/robot_generator.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "ctxmap/sim/footprint_geometry.hpp"

namespace ctxmap::sim {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// The largest distorted radius the lens reaches before its radial curve turns back; the renderer
// must undistort every pixel, so the image corner has to stay below it.
double monotonic_limit(double k1, double k2) {
  double best = 0;
  for (double r = 0; r < 5; r += 0.001) {
    const double slope = 1 + 3 * k1 * r * r + 5 * k2 * r * r * r * r;
    if (slope <= 0.05) break;
    best = r * (1 + k1 * r * r + k2 * r * r * r * r);
  }
  return best;
}

LaserSimSpec random_laser(core::Rng& rng, const RobotRanges& g, const std::string& name) {
  LaserSimSpec l;
  l.name = name;
  l.pose.z = round_to(rng.uniform(g.laser_height_min, g.laser_height_max), 0.001);
  l.fov_deg = round_to(rng.uniform(g.laser_fov_min, g.laser_fov_max), 1.0);
  const double steps[] = {0.25, 0.3, 1.0 / 3.0, 0.4, 0.5};
  l.resolution_deg = steps[static_cast<int>(rng.uniform() * 5) % 5];
  if (l.resolution_deg < g.laser_res_min || l.resolution_deg > g.laser_res_max)
    l.resolution_deg = g.laser_res_max;
  return l;
}

}  // namespace

RobotSpec random_robot(core::Rng& rng, const RobotRanges& g) {
  RobotSpec r;
  r.lasers.clear();
  if (rng.bernoulli(0.5)) {
    LaserSimSpec front = random_laser(rng, g, "laser_front");
    front.pose.x = 0.42;
    r.lasers.push_back(front);
  } else {
    LaserSimSpec a = random_laser(rng, g, "laser_front_left");
    LaserSimSpec b = random_laser(rng, g, "laser_rear_right");
    a.pose.x = 0.42, a.pose.y = 0.27, a.pose.yaw = round_to(45 * kDeg, 1e-6);
    b.pose.x = -0.42, b.pose.y = -0.27, b.pose.yaw = round_to(-135 * kDeg, 1e-6);
    r.lasers = {a, b};
  }
  CameraSimSpec& c = r.camera;
  const int sizes[3][2] = {{640, 480}, {800, 600}, {960, 540}};
  const int s = static_cast<int>(rng.uniform() * 3) % 3;
  c.width = sizes[s][0], c.height = sizes[s][1];
  c.hfov_deg = round_to(rng.uniform(g.hfov_min, g.hfov_max), 0.1);
  c.pose.x = 0.3;
  c.pose.z = round_to(rng.uniform(g.camera_height_min, g.camera_height_max), 0.001);
  c.pose.pitch = round_to(rng.uniform(0, g.pitch_max_deg) * kDeg, 1e-6);
  double k1 = round_to(rng.uniform(g.k1_min, 0), 0.001);
  const double k2 = round_to(rng.uniform(0, g.k2_max), 0.001);
  // The image corner in normalized coordinates; weaken k1 until the lens covers it.
  const double corner =
      std::tan(0.5 * c.hfov_deg * kDeg) * std::hypot(1.0, static_cast<double>(c.height) / c.width);
  while (k1 < 0 && monotonic_limit(k1, k2) < 1.1 * corner) k1 = round_to(0.8 * k1, 0.001);
  c.distortion = {k1, k2, 0, 0, 0};
  return r;
}

core::Vec2 robot_half_extent(const RobotSpec& robot) {
  double hx = 0.45, hy = 0.3;
  auto grow = [&](const core::XyzRpy& p) {
    hx = std::max(hx, std::abs(p.x) + 0.03);
    hy = std::max(hy, std::abs(p.y) + 0.03);
  };
  for (const LaserSimSpec& l : robot.lasers) grow(l.pose);
  grow(robot.camera.pose);
  return {hx, hy};
}

}  // namespace ctxmap::sim
