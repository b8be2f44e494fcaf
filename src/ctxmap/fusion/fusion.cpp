#include "ctxmap/fusion/fusion.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string_view>
#include <unordered_map>

#include "ctxmap/core/error.hpp"

namespace ctxmap::fusion {
namespace {

using association::cell_key;
using association::cell_x;
using association::cell_y;

// Strict weak order of the tie rule: more views first, then the smaller instance id.
bool preferred(const ObjectLabel& a, const ObjectLabel& b) {
  if (a.views != b.views) return a.views > b.views;
  return a.instance < b.instance;
}

// Distance from p to the square of cell (cx, cy); 0 inside it.
double distance_to_cell(const core::Vec2& p, int cx, int cy, double res) {
  const double dx = std::max({cx * res - p.x(), 0.0, p.x() - (cx + 1) * res});
  const double dy = std::max({cy * res - p.y(), 0.0, p.y() - (cy + 1) * res});
  return std::hypot(dx, dy);
}

// True unless o -> a -> b turns left by more than rounding: points on an edge, which a rotated
// grid of map points puts there only up to rounding, are dropped rather than kept as vertices.
bool not_left_turn(const core::Vec2& o, const core::Vec2& a, const core::Vec2& b) {
  const double c = (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
  return c <= 1e-12 * (a - o).norm() * (b - o).norm();
}

}  // namespace

std::vector<SemanticPoint> fuse(const std::vector<core::Vec2>& gm_points,
                                const std::vector<ObjectLabel>& objects, double resolution,
                                int tolerance_cells) {
  if (!(resolution > 0.0)) throw core::Error("fusion: resolution must be positive");
  if (tolerance_cells < 0) throw core::Error("fusion: tolerance_cells must be >= 0");
  // Each cell keeps only its preferred object: the tie rule is a total order, so deciding per
  // cell up front gives the same answer as deciding per point and keeps the lookup O(1).
  std::unordered_map<std::int64_t, int> owner;
  for (std::size_t i = 0; i < objects.size(); ++i)
    for (const std::int64_t key : objects[i].footprint) {
      auto [it, inserted] = owner.try_emplace(key, static_cast<int>(i));
      if (!inserted && preferred(objects[i], objects[static_cast<std::size_t>(it->second)]))
        it->second = static_cast<int>(i);
    }

  std::vector<SemanticPoint> out;
  out.reserve(gm_points.size());
  for (const core::Vec2& p : gm_points) {
    SemanticPoint sp;
    sp.p = p;
    const int cx = static_cast<int>(std::floor(p.x() / resolution));
    const int cy = static_cast<int>(std::floor(p.y() / resolution));
    int best = -1;
    if (auto it = owner.find(cell_key(cx, cy)); it != owner.end()) {
      best = it->second;
    } else if (tolerance_cells > 0 && !owner.empty()) {
      double best_d = std::numeric_limits<double>::infinity();
      for (int dy = -tolerance_cells; dy <= tolerance_cells; ++dy)
        for (int dx = -tolerance_cells; dx <= tolerance_cells; ++dx) {
          auto it = owner.find(cell_key(cx + dx, cy + dy));
          if (it == owner.end()) continue;
          const double d = distance_to_cell(p, cx + dx, cy + dy, resolution);
          // Distances equal up to rounding (cells mirrored about the point) are a tie.
          const double eps = 1e-9 * resolution;
          if (best < 0 || d < best_d - eps ||
              (d <= best_d + eps && preferred(objects[static_cast<std::size_t>(it->second)],
                                              objects[static_cast<std::size_t>(best)]))) {
            best = it->second;
            best_d = d;
          }
        }
    }
    if (best >= 0) {
      const ObjectLabel& o = objects[static_cast<std::size_t>(best)];
      sp.class_name = o.class_name;
      sp.instance = o.instance;
      sp.movability = o.movability;
    }
    out.push_back(std::move(sp));
  }
  return out;
}

std::vector<core::Vec2> convex_hull(std::vector<core::Vec2> pts) {
  std::sort(pts.begin(), pts.end(), [](const core::Vec2& a, const core::Vec2& b) {
    return a.x() != b.x() ? a.x() < b.x() : a.y() < b.y();
  });
  pts.erase(std::unique(pts.begin(), pts.end()), pts.end());
  if (pts.size() < 3) return pts;
  std::vector<core::Vec2> hull(2 * pts.size());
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

OrientedBox min_area_box(const std::vector<core::Vec2>& points) {
  OrientedBox box;
  const std::vector<core::Vec2> hull = convex_hull(points);
  if (hull.empty()) return box;
  if (hull.size() == 1) {
    box.center = hull[0];
    return box;
  }
  double best_area = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const core::Vec2 e = hull[(i + 1) % hull.size()] - hull[i];
    if (e.norm() == 0.0) continue;
    // Fold the edge direction into [0, pi/2): a rectangle looks the same under 90-degree turns,
    // so each box has one canonical yaw.
    double yaw = std::atan2(e.y(), e.x());
    yaw = std::fmod(yaw + 2 * std::numbers::pi, std::numbers::pi / 2);
    if (yaw >= std::numbers::pi / 2 - 1e-12) yaw = 0.0;
    const core::Vec2 u(std::cos(yaw), std::sin(yaw)), v(-u.y(), u.x());
    double u0 = std::numeric_limits<double>::infinity(), u1 = -u0, v0 = u0, v1 = -u0;
    for (const core::Vec2& q : hull) {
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

std::vector<ObjectSummary> summarize_objects(const std::vector<SemanticPoint>& points,
                                             const std::vector<ObjectLabel>& objects,
                                             double resolution) {
  std::unordered_map<int, std::vector<core::Vec2>> by_instance;
  for (const SemanticPoint& p : points)
    if (p.instance != 0) by_instance[p.instance].push_back(p.p);
  std::vector<ObjectSummary> out;
  out.reserve(objects.size());
  for (const ObjectLabel& o : objects) {
    ObjectSummary s;
    s.instance = o.instance;
    s.class_name = o.class_name;
    s.movability = o.movability;
    s.explanation = o.explanation;
    s.views = o.views;
    std::vector<core::Vec2> pts;
    if (auto it = by_instance.find(o.instance); it != by_instance.end()) pts = it->second;
    s.points = static_cast<int>(pts.size());
    if (pts.empty())
      for (const std::int64_t key : o.footprint)
        pts.emplace_back((cell_x(key) + 0.5) * resolution, (cell_y(key) + 0.5) * resolution);
    if (!pts.empty()) {
      core::Vec2 sum = core::Vec2::Zero();
      for (const core::Vec2& q : pts) sum += q;
      s.centroid = sum / static_cast<double>(pts.size());
      s.footprint_polygon = convex_hull(pts);
      s.box = min_area_box(pts);
    }
    out.push_back(std::move(s));
  }
  return out;
}

Rgb class_color(const std::string& class_name) {
  if (class_name == kUnlabeled) return {110, 110, 110};
  // 20 saturated colours that read on a white map (tab10 plus darker or stronger extras; pure
  // red is left to the figures' "wrong object" boxes).
  static constexpr Rgb kPalette[] = {
      {31, 119, 180},  {255, 127, 14},  {44, 160, 44},  {214, 39, 40},  {148, 103, 189},
      {140, 86, 75},   {227, 119, 194}, {188, 189, 34}, {23, 190, 207}, {0, 0, 128},
      {255, 215, 0},   {0, 128, 128},   {128, 0, 0},    {170, 110, 40}, {240, 50, 230},
      {100, 100, 255}, {160, 220, 40},  {0, 160, 255},  {0, 90, 50},    {120, 40, 140}};
  // FNV-1a with a salt chosen so the ontology's and demo scenes' classes (shelf, charging
  // station, transfer station, conveyor, barrier, pallet, box, container, pallet jack, forklift,
  // tool cabinet, amr, person, wall, human) all get different colours.
  std::uint32_t h = 2166136261u;
  auto feed = [&](std::string_view s) {
    for (unsigned char c : s) {
      h ^= c;
      h *= 16777619u;
    }
  };
  feed("ctxmap373:");
  feed(class_name);
  return kPalette[h % std::size(kPalette)];
}

}  // namespace ctxmap::fusion
