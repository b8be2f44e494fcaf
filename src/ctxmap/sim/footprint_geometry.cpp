#include "ctxmap/sim/footprint_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "ctxmap/core/error.hpp"
#include "ctxmap/sim/prefabs.hpp"

namespace ctxmap::sim {

using core::Vec2;

std::array<Vec2, 4> Box2::corners() const {
  const Vec2 ax(std::cos(yaw), std::sin(yaw));
  const Vec2 ay(-ax.y(), ax.x());
  const Vec2 u = ax * half.x(), v = ay * half.y();
  return {center - u - v, center + u - v, center + u + v, center - u + v};
}

Box2 Box2::axis_aligned(double x0, double y0, double x1, double y1) {
  Box2 b;
  b.center = Vec2(0.5 * (x0 + x1), 0.5 * (y0 + y1));
  b.half = Vec2(0.5 * std::abs(x1 - x0), 0.5 * std::abs(y1 - y0));
  return b;
}

double overlap_depth(const Box2& a, const Box2& b) {
  const auto ca = a.corners(), cb = b.corners();
  double depth = std::numeric_limits<double>::infinity();
  for (const double yaw : {a.yaw, a.yaw + M_PI_2, b.yaw, b.yaw + M_PI_2}) {
    const Vec2 axis(std::cos(yaw), std::sin(yaw));
    double amin = 1e300, amax = -1e300, bmin = 1e300, bmax = -1e300;
    for (const Vec2& c : ca) amin = std::min(amin, c.dot(axis)), amax = std::max(amax, c.dot(axis));
    for (const Vec2& c : cb) bmin = std::min(bmin, c.dot(axis)), bmax = std::max(bmax, c.dot(axis));
    depth = std::min(depth, std::min(amax, bmax) - std::max(amin, bmin));
  }
  return depth;
}

double distance_to_box(const Box2& box, const Vec2& p) {
  const Vec2 d = p - box.center;
  const double c = std::cos(box.yaw), s = std::sin(box.yaw);
  const Vec2 local(c * d.x() + s * d.y(), -s * d.x() + c * d.y());
  const Vec2 out(std::max(0.0, std::abs(local.x()) - box.half.x()),
                 std::max(0.0, std::abs(local.y()) - box.half.y()));
  return out.norm();
}

bool contains(const Box2& outer, const Box2& inner, double tolerance) {
  const double c = std::cos(outer.yaw), s = std::sin(outer.yaw);
  for (const Vec2& p : inner.corners()) {
    const Vec2 d = p - outer.center;
    const Vec2 local(c * d.x() + s * d.y(), -s * d.x() + c * d.y());
    if (std::abs(local.x()) > outer.half.x() + tolerance ||
        std::abs(local.y()) > outer.half.y() + tolerance)
      return false;
  }
  return true;
}

Vec2 prefab_extent(const std::string& prefab) {
  static const std::map<std::string, Vec2> table = {
      {"euro_pallet", {1.2, 0.8}},
      {"pallet_jack", {1.58, 0.54}},
      {"forklift", {2.9, 1.06}},
      {"shelf", {2.74, 1.08}},
      {"box", {0.6, 0.4}},
      {"container", {1.24, 0.84}},
      {"barrier", {2.15, 0.25}},
      {"charging_station", {0.61, 1.6}},
      {"transfer_station", {1.3, 1.3}},
      {"conveyor", {3.0, 0.97}},
      {"tool_cabinet", {0.78, 0.47}},
      {"amr", {0.93, 0.61}},
      {"person", {0.32, 0.62}},
  };
  const auto it = table.find(prefab);
  if (it == table.end()) throw core::Error("no footprint known for prefab '" + prefab + "'");
  return it->second;
}

Vec2 prefab_load_xy(const std::string& prefab, const std::array<double, 3>& scale) {
  const PrefabModel m = build_prefab(prefab, scale, Rgb{0, 0, 0});
  return Vec2(m.load_point->x(), m.load_point->y());
}

double round_to(double v, double step) {
  const double inv = std::round(1.0 / step);
  return std::round(v * inv) / inv;
}

Box2 wall_box(const WallSpec& wall) {
  const Vec2 a(wall.from[0], wall.from[1]), b(wall.to[0], wall.to[1]);
  Box2 box;
  box.center = 0.5 * (a + b);
  box.yaw = std::atan2(b.y() - a.y(), b.x() - a.x());
  box.half = Vec2(0.5 * (b - a).norm(), 0.5 * wall.thickness);
  return box;
}

}  // namespace ctxmap::sim
