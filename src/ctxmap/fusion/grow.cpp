#include "ctxmap/fusion/grow.hpp"

#include <cmath>
#include <cstdint>
#include <unordered_map>

#include "ctxmap/association/observation.hpp"
#include "ctxmap/core/polygon.hpp"
#include "ctxmap/core/union_find.hpp"

namespace ctxmap::fusion {
namespace {

bool has_object(const SemanticPoint& p) {
  return p.instance > 0 && p.class_name != "unknown" && p.class_name != kUnlabeled;
}

}  // namespace

std::size_t grow_into_unlabeled(std::vector<SemanticPoint>& points, const GrowConfig& config) {
  if (!(config.gap > 0)) return 0;
  const std::size_t n = points.size();
  const auto cell_of = [&](const core::Vec2& p) {
    return std::pair{static_cast<int>(std::floor(p.x() / config.gap)),
                     static_cast<int>(std::floor(p.y() / config.gap))};
  };
  std::unordered_map<std::int64_t, std::vector<std::size_t>> grid;
  for (std::size_t i = 0; i < n; ++i) {
    if (!points[i].p.allFinite()) continue;
    const auto [cx, cy] = cell_of(points[i].p);
    grid[association::cell_key(cx, cy)].push_back(i);
  }
  const auto for_neighbours = [&](std::size_t i, auto&& visit) {
    const auto [cx, cy] = cell_of(points[i].p);
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy) {
        const auto it = grid.find(association::cell_key(cx + dx, cy + dy));
        if (it == grid.end()) continue;
        for (std::size_t j : it->second)
          if (j != i && (points[i].p - points[j].p).norm() <= config.gap) visit(j);
      }
  };
  // Groups of unlabeled points, and the objects each touches.
  core::UnionFind sets(n);
  for (std::size_t i = 0; i < n; ++i)
    if (points[i].p.allFinite() && points[i].instance == 0)
      for_neighbours(i, [&](std::size_t j) {
        if (points[j].instance == 0) sets.unite(i, j);
      });
  std::unordered_map<std::size_t, std::vector<std::size_t>> members;
  std::unordered_map<std::size_t, std::vector<std::size_t>> touched;  // root -> a point per object
  for (std::size_t i = 0; i < n; ++i) {
    if (!points[i].p.allFinite() || points[i].instance != 0) continue;
    const std::size_t root = sets.find(i);
    members[root].push_back(i);
    for_neighbours(i, [&](std::size_t j) {
      if (!has_object(points[j])) return;
      auto& t = touched[root];
      for (std::size_t k : t)
        if (points[k].instance == points[j].instance) return;
      t.push_back(j);
    });
  }
  std::unordered_map<int, std::vector<core::Vec2>> object_points;
  for (const auto& p : points)
    if (has_object(p)) object_points[p.instance].push_back(p.p);
  std::size_t joined = 0;
  for (auto& [root, group] : members) {
    const auto t = touched.find(root);
    if (t == touched.end() || t->second.size() != 1) continue;
    const SemanticPoint owner = points[t->second.front()];
    std::vector<core::Vec2> both = object_points[owner.instance];
    for (std::size_t i : group) both.push_back(points[i].p);
    const core::OrientedBox box = core::min_area_box(both);
    const double shorter = std::min(box.size.x(), box.size.y());
    const double longer = std::max(box.size.x(), box.size.y());
    if (shorter > config.max_width || longer > config.max_length) continue;
    for (std::size_t i : group) {
      points[i].class_name = owner.class_name;
      points[i].instance = owner.instance;
      points[i].movability = owner.movability;
    }
    joined += group.size();
  }
  return joined;
}

}  // namespace ctxmap::fusion
