#pragma once
// Oriented rectangles on the floor plan: the footprints the hall generator places and the scene
// validation checks for intersections, clearance and containment.

#include <array>
#include <string>

#include "ctxmap/core/geometry.hpp"
#include "ctxmap/sim/scene.hpp"

namespace ctxmap::sim {

struct Box2 {
  core::Vec2 center = core::Vec2::Zero();
  core::Vec2 half = core::Vec2::Zero();  // half extents along the box's own x and y
  double yaw = 0.0;

  std::array<core::Vec2, 4> corners() const;
  double radius() const { return half.norm(); }  // bounding circle
  static Box2 axis_aligned(double x0, double y0, double x1, double y1);
};

// How deep two boxes interpenetrate: the smallest overlap over the separating axes; <= 0 when they
// are apart or only touch (the negative value is the gap along the best separating axis).
double overlap_depth(const Box2& a, const Box2& b);
// Distance from a point to a box (0 inside).
double distance_to_box(const Box2& box, const core::Vec2& p);
// True when every corner of `inner` lies inside `outer` (up to `tolerance`).
bool contains(const Box2& outer, const Box2& inner, double tolerance);

// Nominal footprint extents [m] (x, y) of a prefab, unscaled: the table in docs/scenes.md.
// Throws core::Error for a name without a footprint.
core::Vec2 prefab_extent(const std::string& prefab);
// The xy of a prefab's load point (scaled), where a carried object's frame sits.
core::Vec2 prefab_load_xy(const std::string& prefab, const std::array<double, 3>& scale);

// v rounded to a multiple of step (1e-3, 1e-6, ...), as the nearest double to the decimal, so
// the scene text shows the short decimal.
double round_to(double v, double step);

// The wall boxes of the hall's interior walls (outer walls lie outside [0, size_x] x [0, size_y]).
Box2 wall_box(const WallSpec& wall);

}  // namespace ctxmap::sim
