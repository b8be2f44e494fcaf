#include "ctxmap/core/polygon.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace ctxmap::core {
namespace {

// True unless o -> a -> b turns left by more than rounding: points on an edge, which a rotated
// grid of map points puts there only up to rounding, are dropped rather than kept as vertices.
double cross(const Vec2& o, const Vec2& a, const Vec2& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

bool not_left_turn(const Vec2& o, const Vec2& a, const Vec2& b) {
  return cross(o, a, b) <= 1e-12 * (a - o).norm() * (b - o).norm();
}

}  // namespace

std::vector<Vec2> convex_hull(std::vector<Vec2> pts) {
  std::sort(pts.begin(), pts.end(), [](const Vec2& a, const Vec2& b) {
    return a.x() != b.x() ? a.x() < b.x() : a.y() < b.y();
  });
  pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
  if (pts.size() < 3) return pts;
  std::vector<Vec2> hull(2 * pts.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {  // lower chain
    while (k >= 2 && not_left_turn(hull[k - 2], hull[k - 1], pts[i])) --k;
    hull[k++] = pts[i];
  }
  for (std::size_t i = pts.size() - 1, t = k + 1; i-- > 0;) {  // upper chain
    while (k >= t && not_left_turn(hull[k - 2], hull[k - 1], pts[i])) --k;
    hull[k++] = pts[i];
  }
  hull.resize(k - 1);  // the last point repeats the first
  if (hull.size() < 3) hull.resize(std::min<std::size_t>(hull.size(), 2));
  return hull;
}

OrientedBox min_area_box(const std::vector<Vec2>& points) {
  OrientedBox box;
  const std::vector<Vec2> hull = convex_hull(points);
  if (hull.empty()) return box;
  if (hull.size() == 1) {
    box.center = hull[0];
    return box;
  }
  double best_area = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Vec2 e = hull[(i + 1) % hull.size()] - hull[i];
    if (e.norm() == 0.0) continue;
    // Fold the edge direction into [0, pi/2): a rectangle looks the same under 90-degree turns,
    // so each box has one canonical yaw.
    double yaw = std::atan2(e.y(), e.x());
    yaw = std::fmod(yaw + 2 * std::numbers::pi, std::numbers::pi / 2);
    if (yaw >= std::numbers::pi / 2 - 1e-12) yaw = 0.0;
    const Vec2 u(std::cos(yaw), std::sin(yaw)), v(-u.y(), u.x());
    double u0 = std::numeric_limits<double>::infinity(), u1 = -u0, v0 = u0, v1 = -u0;
    for (const Vec2& q : hull) {
      u0 = std::min(u0, q.dot(u));
      u1 = std::max(u1, q.dot(u));
      v0 = std::min(v0, q.dot(v));
      v1 = std::max(v1, q.dot(v));
    }
    const double area = (u1 - u0) * (v1 - v0);
    // A relative margin keeps the first (lowest-index) edge among equal areas, which rounding
    // would otherwise pick at random.
    if (std::isinf(best_area) || area < best_area - 1e-12 * std::max(1.0, best_area)) {
      best_area = area;
      box.yaw = yaw;
      box.size = {u1 - u0, v1 - v0};
      box.center = u * (u0 + u1) / 2 + v * (v0 + v1) / 2;
    }
  }
  return box;
}

bool in_convex_polygon(const std::vector<Vec2>& ccw, const Vec2& p, double tolerance) {
  if (ccw.size() < 3) return false;
  for (std::size_t e = 0; e < ccw.size(); ++e)
    if (cross(ccw[e], ccw[(e + 1) % ccw.size()], p) < -tolerance) return false;
  return true;
}

}  // namespace ctxmap::core
