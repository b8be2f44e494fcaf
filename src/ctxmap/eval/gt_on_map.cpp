#include "ctxmap/eval/gt_on_map.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <unordered_map>

#include "ctxmap/association/observation.hpp"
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

// The objects' outlines in the map frame, with bounding boxes grown by the tolerance.
std::vector<Shape> map_shapes(const io::GroundTruth& gt, const core::Pose2& map_from_world,
                              double tolerance_m) {
  std::vector<Shape> shapes;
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
    shapes.push_back(std::move(s));
  }
  return shapes;
}

int cell_of(double v, double cell) {
  return static_cast<int>(std::floor(v / cell));
}

// Uniform grid over the objects' boxes: a point tests only the few objects near it. Cells grow
// with the largest object so that a long rack does not fill thousands of cells.
struct ShapeGrid {
  double cell = 1.0;
  std::unordered_map<std::int64_t, std::vector<int>> shapes;

  explicit ShapeGrid(const std::vector<Shape>& all) {
    double largest = 0.0;
    for (const auto& s : all) largest = std::max(largest, (s.hi - s.lo).maxCoeff());
    cell = std::max(1.0, largest / 8.0);
    for (std::size_t k = 0; k < all.size(); ++k)
      for (int cx = cell_of(all[k].lo.x(), cell); cx <= cell_of(all[k].hi.x(), cell); ++cx)
        for (int cy = cell_of(all[k].lo.y(), cell); cy <= cell_of(all[k].hi.y(), cell); ++cy)
          shapes[association::cell_key(cx, cy)].push_back(static_cast<int>(k));
  }
  const std::vector<int>* near(const core::Vec2& p) const {
    const auto it = shapes.find(association::cell_key(cell_of(p.x(), cell), cell_of(p.y(), cell)));
    return it == shapes.end() ? nullptr : &it->second;
  }
};

std::int64_t hit_cell(const core::Vec2& q, double radius, int dx, int dy) {
  return association::cell_key(cell_of(q.x(), radius) + dx, cell_of(q.y(), radius) + dy);
}

// Shapes among `near` that p may belong to (inside, or outside by at most the tolerance).
int candidate_count(const core::Vec2& p, const std::vector<int>& near,
                    const std::vector<Shape>& shapes, double tolerance_m) {
  int n = 0;
  for (int k : near) {
    const Shape& s = shapes[static_cast<std::size_t>(k)];
    if ((p.array() < s.lo.array()).any() || (p.array() > s.hi.array()).any()) continue;
    n += signed_distance(p, s.polygon) <= tolerance_m;
  }
  return n;
}

// Beam endpoints in the map frame, bucketed by the hit radius: a point looks at the 3 x 3 cells
// around its own.
class HitIndex {
 public:
  HitIndex(const std::vector<BeamHit>& hits, const core::Pose2& map_from_world, double radius)
      : hits_(hits), radius_(radius), map_(hits.size()) {
    for (std::size_t h = 0; h < hits.size(); ++h) {
      map_[h] = map_from_world.apply(hits[h].p_world);
      if (!map_[h].allFinite()) continue;
      grid_[key(map_[h], 0, 0)].push_back(h);
    }
  }
  bool empty() const { return grid_.empty(); }
  // Hits on `instance` within the radius of p.
  int count_near(const core::Vec2& p, int instance) const {
    int n = 0;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy) {
        const auto it = grid_.find(key(p, dx, dy));
        if (it == grid_.end()) continue;
        for (std::size_t h : it->second)
          if (hits_[h].instance == instance && (map_[h] - p).norm() <= radius_) ++n;
      }
    return n;
  }

 private:
  std::int64_t key(const core::Vec2& q, int dx, int dy) const {
    return hit_cell(q, radius_, dx, dy);
  }
  const std::vector<BeamHit>& hits_;
  double radius_;
  std::vector<core::Vec2> map_;
  std::unordered_map<std::int64_t, std::vector<std::size_t>> grid_;
};

// The shape p belongs to among `near`, or null: the deepest inside (nearest outside, within the
// tolerance; exact ties: the lower id), unless beam hits near p favour another candidate.
const Shape* owner_of(const core::Vec2& p, const std::vector<int>& near,
                      const std::vector<Shape>& shapes, double tolerance_m, const HitIndex& hits,
                      std::vector<const Shape*>& candidates) {
  const Shape* best = nullptr;
  double best_d = std::numeric_limits<double>::infinity();
  candidates.clear();
  for (int k : near) {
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
  if (!best || candidates.size() < 2 || hits.empty()) return best;
  const Shape* geometric = best;
  int most = 0;
  for (const Shape* s : candidates) {
    const int n = hits.count_near(p, s->object->id);
    // On a tie the geometric choice stands.
    if (n > most || (n == most && n > 0 && s == geometric)) {
      most = n;
      best = s;
    }
  }
  return best;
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
  const std::vector<Shape> shapes = map_shapes(gt, map_from_world, tolerance_m);
  const ShapeGrid grid(shapes);
  const HitIndex hit_index(hits, map_from_world, hit_radius_m);
  std::vector<const Shape*> candidates;
  std::vector<GtPointLabel> labels(map_points.size());
  for (std::size_t i = 0; i < map_points.size(); ++i) {
    const core::Vec2& p = map_points[i];
    if (!p.allFinite()) continue;
    const std::vector<int>* near = grid.near(p);
    if (!near) continue;
    const Shape* best = owner_of(p, *near, shapes, tolerance_m, hit_index, candidates);
    if (!best) continue;
    labels[i] = {false, best->object->id, best->object->class_name, best->object->movability};
  }
  return labels;
}

HitFilter::HitFilter(const std::vector<core::Vec2>& map_points, const io::GroundTruth& gt,
                     const core::Pose2& map_from_world, double tolerance_m, double hit_radius_m)
    : map_from_world_(map_from_world), radius_(hit_radius_m) {
  if (!(hit_radius_m > 0.0))
    throw core::Error("ground truth on the map: beam hit radius must be positive");
  const std::vector<Shape> shapes = map_shapes(gt, map_from_world, tolerance_m);
  const ShapeGrid grid(shapes);
  for (const core::Vec2& p : map_points) {
    if (!p.allFinite()) continue;
    const std::vector<int>* near = grid.near(p);
    if (!near || candidate_count(p, *near, shapes, tolerance_m) < 2) continue;
    // The cells HitIndex::count_near looks at for p.
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy) cells_.insert(hit_cell(p, radius_, dx, dy));
  }
}

bool HitFilter::keep(const core::Vec2& p_world) const {
  // The same expression as HitIndex's, so a hit on a cell border falls on the same side.
  const core::Vec2 m = map_from_world_.apply(p_world);
  return m.allFinite() && cells_.count(hit_cell(m, radius_, 0, 0)) > 0;
}

}  // namespace ctxmap::eval
