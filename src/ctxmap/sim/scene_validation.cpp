#include "ctxmap/sim/scene_validation.hpp"

#include <fmt/format.h>

#include <cmath>

#include "ctxmap/sim/robot_generator.hpp"
#include "ctxmap/sim/scene_placer.hpp"

namespace ctxmap::sim {
namespace {

using core::Vec2;

void check_objects(const Scene& scene, const Footprints& f, const std::vector<Box2>& walls,
                   const std::vector<Box2>& blocked, double tol, std::vector<std::string>& out) {
  const Box2 hall = Box2::axis_aligned(0, 0, scene.hall.size_x, scene.hall.size_y);
  for (std::size_t i = 0; i < f.boxes.size(); ++i) {
    const std::string& name = scene.objects[i].name;
    if (!contains(hall, f.boxes[i], tol)) out.push_back(name + " is not inside the hall");
    for (const Box2& w : walls)
      if (overlap_depth(w, f.boxes[i]) > tol) out.push_back(name + " intersects an interior wall");
    for (const Box2& b : blocked)
      if (overlap_depth(b, f.boxes[i]) > tol) out.push_back(name + " stands on cut-off floor");
    for (std::size_t j = i + 1; j < f.boxes.size(); ++j) {
      if (f.stack[i] == f.stack[j]) continue;
      if ((f.boxes[i].center - f.boxes[j].center).norm() >
          f.boxes[i].radius() + f.boxes[j].radius())
        continue;
      const double d = overlap_depth(f.boxes[i], f.boxes[j]);
      if (d > tol)
        out.push_back(
            fmt::format("{} and {} intersect by {:.3f} m", name, scene.objects[j].name, d));
    }
  }
}

// Obstacles the robot must keep clear of: objects, interior walls, cut-off floor.
std::vector<Box2> obstacles(const Footprints& f, const std::vector<Box2>& walls,
                            const std::vector<Box2>& blocked) {
  std::vector<Box2> all = f.boxes;
  all.insert(all.end(), walls.begin(), walls.end());
  all.insert(all.end(), blocked.begin(), blocked.end());
  return all;
}

void check_route(const Scene& scene, const std::vector<Box2>& obs, double margin,
                 std::vector<std::string>& out) {
  const Vec2 half = robot_half_extent(scene.robot);
  const double turn = half.norm() + margin;
  const double W = scene.hall.size_x, H = scene.hall.size_y;
  const auto& wp = scene.route.waypoints;
  for (std::size_t k = 0; k < wp.size(); ++k) {
    const Vec2 p(wp[k].x, wp[k].y);
    if (p.x() < turn || p.y() < turn || p.x() > W - turn || p.y() > H - turn)
      out.push_back(fmt::format("waypoint {} is too close to the hall walls to turn", k));
    for (const Box2& o : obs)
      if (distance_to_box(o, p) < turn) {
        out.push_back(fmt::format("waypoint {} is too close to an obstacle to turn", k));
        break;
      }
    if (k == 0) continue;
    const Vec2 a(wp[k - 1].x, wp[k - 1].y);
    Box2 swept;
    swept.center = 0.5 * (a + p);
    swept.yaw = std::atan2(p.y() - a.y(), p.x() - a.x());
    swept.half = Vec2(0.5 * (p - a).norm() + half.x() + margin, half.y() + margin);
    if (!contains(Box2::axis_aligned(0, 0, W, H), swept, 0))
      out.push_back(fmt::format("route segment {} leaves the hall", k));
    for (const Box2& o : obs)
      if (overlap_depth(o, swept) > 0) {
        out.push_back(
            fmt::format("route segment {} passes closer than {} m to an obstacle", k, margin));
        break;
      }
  }
}

void check_aisles(const Scene& scene, const std::vector<AisleSpec>& aisles,
                  std::vector<std::string>& out) {
  const auto& wp = scene.route.waypoints;
  for (const AisleSpec& a : aisles) {
    bool driven = false;
    for (std::size_t k = 1; k < wp.size() && !driven; ++k) {
      const double lo = std::min(wp[k - 1].x, wp[k].x), hi = std::max(wp[k - 1].x, wp[k].x);
      driven = std::abs(wp[k - 1].y - a.y) < 0.05 && std::abs(wp[k].y - a.y) < 0.05 &&
               lo <= a.x0 + 0.05 && hi >= a.x1 - 0.05;
    }
    if (!driven) out.push_back(fmt::format("the aisle at y = {} is not driven end to end", a.y));
    if (a.width < 1.4 - 1e-9 || a.width > 4.0 + 1e-9)
      out.push_back(fmt::format("the aisle at y = {} is {} m wide", a.y, a.width));
  }
}

}  // namespace

std::vector<std::string> validate_generated_scene(const Scene& scene,
                                                  const std::vector<AisleSpec>& aisles,
                                                  const std::vector<Box2>& blocked,
                                                  const ValidationLimits& limits) {
  std::vector<std::string> out;
  const Footprints f = object_footprints(scene.objects);
  std::vector<Box2> walls;
  for (const WallSpec& w : scene.hall.walls) walls.push_back(wall_box(w));
  check_objects(scene, f, walls, blocked, limits.touch_tolerance, out);
  check_route(scene, obstacles(f, walls, blocked), limits.route_margin, out);
  check_aisles(scene, aisles, out);
  return out;
}

}  // namespace ctxmap::sim
