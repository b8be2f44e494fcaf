#include "ctxmap/eval/gt_on_map.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <unordered_map>

#include "ctxmap/core/error.hpp"
#include "ctxmap/eval/trajectory_metrics.hpp"

namespace ctxmap::eval {

core::Pose2 map_from_world(const core::Trajectory& estimate_map,
                           const std::vector<core::Pose2>& truth_world) {
  if (estimate_map.empty() || truth_world.empty())
    throw core::Error("ground truth on the map: empty trajectory");
  if (estimate_map.size() != truth_world.size())
    throw core::Error("ground truth on the map: " + std::to_string(estimate_map.size()) +
                      " estimated poses but " + std::to_string(truth_world.size()) +
                      " ground-truth poses");
  bool same = true;
  for (std::size_t i = 0; i < truth_world.size() && same; ++i)
    same = estimate_map[i].pose == truth_world[i];
  if (same) return {};

  std::vector<core::Vec2> e, r;
  e.reserve(truth_world.size());
  r.reserve(truth_world.size());
  for (std::size_t i = 0; i < truth_world.size(); ++i) {
    e.push_back(estimate_map[i].pose.translation());
    r.push_back(truth_world[i].translation());
  }
  double spread = 0.0;
  for (const auto& p : e) spread = std::max(spread, (p - e.front()).norm());
  // A robot turning on the spot leaves the rotation undetermined by positions alone.
  if (spread < 1e-6) return estimate_map.front().pose * truth_world.front().inverse();
  return align_rigid_2d(e, r).inverse();
}

namespace {

struct Shape {
  const io::GtObject* object = nullptr;
  std::vector<core::Vec2> polygon;  // map frame
  core::Vec2 lo, hi;                // bounding box, grown by the tolerance
};

double segment_distance(const core::Vec2& p, const core::Vec2& a, const core::Vec2& b) {
  const core::Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

// Negative inside (minus the depth), positive outside: one number orders "deepest inside" before
// "nearest outside".
double signed_distance(const core::Vec2& p, const std::vector<core::Vec2>& poly) {
  double d = std::numeric_limits<double>::infinity();
  bool inside = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    d = std::min(d, segment_distance(p, poly[j], poly[i]));
    // Crossing test rather than edge orientation, so a clockwise footprint does not flip it.
    if ((poly[i].y() > p.y()) != (poly[j].y() > p.y())) {
      const double x = poly[j].x() + (p.y() - poly[j].y()) * (poly[i].x() - poly[j].x()) /
                                         (poly[i].y() - poly[j].y());
      if (p.x() < x) inside = !inside;
    }
  }
  return poly.size() >= 3 && inside ? -d : d;
}

std::vector<core::Vec2> world_outline(const io::GtObject& o) {
  if (!o.footprint.empty()) return o.footprint;
  if (o.box_size.x() <= 0.0 || o.box_size.y() <= 0.0) return {};
  const core::Pose2 box{o.box_center.x(), o.box_center.y(), o.box_yaw};
  const double hx = 0.5 * o.box_size.x(), hy = 0.5 * o.box_size.y();
  return {box.apply({-hx, -hy}), box.apply({hx, -hy}), box.apply({hx, hy}), box.apply({-hx, hy})};
}

std::int64_t key(std::int64_t cx, std::int64_t cy) {
  return (cx << 32) ^ (cy & 0xffffffff);
}

}  // namespace

std::vector<GtPointLabel> ground_truth_labels(const std::vector<core::Vec2>& map_points,
                                              const io::GroundTruth& gt,
                                              const core::Pose2& map_from_world, double tolerance_m,
                                              const std::vector<BeamHit>& hits,
                                              double hit_radius_m) {
  if (!(tolerance_m >= 0.0)) throw core::Error("ground truth on the map: negative tolerance");
  if (!hits.empty() && !(hit_radius_m > 0.0))
    throw core::Error("ground truth on the map: beam hit radius must be positive");
  std::vector<Shape> shapes;
  double largest = 0.0;
  for (const auto& o : gt.objects) {
    Shape s;
    s.object = &o;
    for (const auto& q : world_outline(o)) s.polygon.push_back(map_from_world.apply(q));
    if (s.polygon.empty()) continue;
    s.lo = s.hi = s.polygon.front();
    for (const auto& q : s.polygon) {
      s.lo = s.lo.cwiseMin(q);
      s.hi = s.hi.cwiseMax(q);
    }
    s.lo.array() -= tolerance_m;
    s.hi.array() += tolerance_m;
    largest = std::max(largest, (s.hi - s.lo).maxCoeff());
    shapes.push_back(std::move(s));
  }

  // Uniform grid over the objects' boxes: a point tests only the few objects near it. Cells grow
  // with the largest object so that a long rack does not fill thousands of cells.
  const double cell = std::max(1.0, largest / 8.0);
  std::unordered_map<std::int64_t, std::vector<int>> grid;
  for (std::size_t k = 0; k < shapes.size(); ++k) {
    const auto x0 = static_cast<std::int64_t>(std::floor(shapes[k].lo.x() / cell));
    const auto x1 = static_cast<std::int64_t>(std::floor(shapes[k].hi.x() / cell));
    const auto y0 = static_cast<std::int64_t>(std::floor(shapes[k].lo.y() / cell));
    const auto y1 = static_cast<std::int64_t>(std::floor(shapes[k].hi.y() / cell));
    for (auto cx = x0; cx <= x1; ++cx)
      for (auto cy = y0; cy <= y1; ++cy) grid[key(cx, cy)].push_back(static_cast<int>(k));
  }

  // Beam endpoints in the map frame, bucketed by hit_radius_m: a point looks at the 3 x 3 cells
  // around its own.
  std::unordered_map<std::int64_t, std::vector<std::size_t>> hit_grid;
  std::vector<core::Vec2> hit_map(hits.size());
  const auto hit_cell = [&](const core::Vec2& q) {
    return std::pair{static_cast<std::int64_t>(std::floor(q.x() / hit_radius_m)),
                     static_cast<std::int64_t>(std::floor(q.y() / hit_radius_m))};
  };
  for (std::size_t h = 0; h < hits.size(); ++h) {
    hit_map[h] = map_from_world.apply(hits[h].p_world);
    if (!hit_map[h].allFinite()) continue;
    const auto [cx, cy] = hit_cell(hit_map[h]);
    hit_grid[key(cx, cy)].push_back(h);
  }
  const auto hits_near = [&](const core::Vec2& p, int instance) {
    int n = 0;
    const auto [cx, cy] = hit_cell(p);
    for (std::int64_t dx = -1; dx <= 1; ++dx)
      for (std::int64_t dy = -1; dy <= 1; ++dy) {
        const auto it = hit_grid.find(key(cx + dx, cy + dy));
        if (it == hit_grid.end()) continue;
        for (std::size_t h : it->second)
          if (hits[h].instance == instance && (hit_map[h] - p).norm() <= hit_radius_m) ++n;
      }
    return n;
  };

  std::vector<const Shape*> candidates;
  std::vector<GtPointLabel> labels(map_points.size());
  for (std::size_t i = 0; i < map_points.size(); ++i) {
    const core::Vec2& p = map_points[i];
    if (!p.allFinite()) continue;
    const auto it = grid.find(key(static_cast<std::int64_t>(std::floor(p.x() / cell)),
                                  static_cast<std::int64_t>(std::floor(p.y() / cell))));
    if (it == grid.end()) continue;
    const Shape* best = nullptr;
    double best_d = std::numeric_limits<double>::infinity();
    candidates.clear();
    for (int k : it->second) {
      const Shape& s = shapes[static_cast<std::size_t>(k)];
      if ((p.array() < s.lo.array()).any() || (p.array() > s.hi.array()).any()) continue;
      const double d = signed_distance(p, s.polygon);
      if (d > tolerance_m) continue;
      candidates.push_back(&s);
      if (d < best_d || (d == best_d && best && s.object->id < best->object->id)) {
        best = &s;
        best_d = d;
      }
    }
    if (!best) continue;
    if (candidates.size() > 1 && !hit_grid.empty()) {
      const Shape* geometric = best;
      int most = 0;
      for (const Shape* s : candidates) {
        const int n = hits_near(p, s->object->id);
        // On a tie the geometric choice stands.
        if (n > most || (n == most && n > 0 && s == geometric)) {
          most = n;
          best = s;
        }
      }
    }
    labels[i] = {false, best->object->id, best->object->class_name, best->object->movability};
  }
  return labels;
}

}  // namespace ctxmap::eval
