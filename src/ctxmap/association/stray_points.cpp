#include "ctxmap/association/stray_points.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>

#include "ctxmap/association/observation.hpp"
#include "ctxmap/core/union_find.hpp"

namespace ctxmap::association {

std::vector<std::vector<std::size_t>> point_groups(const std::vector<core::Vec2>& points,
                                                   double gap) {
  const std::size_t n = points.size();
  core::UnionFind sets(n);
  // Points within `gap` of each other lie in the same or adjacent gap-sized cells; cells sorted
  // by key stand in for a hash grid (called once per observation: no per-call tables).
  std::vector<std::pair<std::int64_t, std::size_t>> by_cell;
  by_cell.reserve(n);
  for (std::size_t i = 0; i < n; ++i)
    if (points[i].allFinite())
      by_cell.emplace_back(cell_key(static_cast<int>(std::floor(points[i].x() / gap)),
                                    static_cast<int>(std::floor(points[i].y() / gap))),
                           i);
  std::sort(by_cell.begin(), by_cell.end());
  const double gap2 = gap * gap;
  for (const auto& [key, i] : by_cell) {
    const int cx = cell_x(key), cy = cell_y(key);
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy) {
        const std::int64_t k = cell_key(cx + dx, cy + dy);
        auto it = std::lower_bound(by_cell.begin(), by_cell.end(), std::pair(k, std::size_t{0}));
        for (; it != by_cell.end() && it->first == k; ++it) {
          const std::size_t j = it->second;
          if (j <= i) continue;
          if ((points[i] - points[j]).squaredNorm() <= gap2) sets.unite(i, j);
        }
      }
  }
  std::vector<std::vector<std::size_t>> groups;
  std::vector<std::size_t> group_of(n, n);
  for (std::size_t i = 0; i < n; ++i) {
    if (!points[i].allFinite()) continue;
    std::size_t& g = group_of[sets.find(i)];
    if (g == n) {
      g = groups.size();
      groups.emplace_back();
    }
    groups[g].push_back(i);
  }
  return groups;
}

std::vector<std::vector<std::size_t>> kept_groups(const std::vector<core::Vec2>& points, double gap,
                                                  double keep_fraction, double max_extent) {
  auto groups = point_groups(points, gap);
  if (groups.empty()) return groups;
  std::size_t largest = 0;  // the first of the largest groups
  for (std::size_t g = 1; g < groups.size(); ++g)
    if (groups[g].size() > groups[largest].size()) largest = g;
  const auto largest_size = static_cast<double>(groups[largest].size());
  core::Vec2 centre = core::Vec2::Zero();
  for (std::size_t i : groups[largest]) centre += points[i];
  centre /= largest_size;
  // A group counts when it is big enough and lies wholly within one object's reach of the largest.
  const auto counts = [&](std::size_t g) {
    if (g == largest) return true;
    if (static_cast<double>(groups[g].size()) < keep_fraction * largest_size) return false;
    if (max_extent > 0)
      for (std::size_t i : groups[g])
        if ((points[i] - centre).norm() > max_extent) return false;
    return true;
  };
  std::vector<std::vector<std::size_t>> kept;
  for (std::size_t g = 0; g < groups.size(); ++g)
    if (counts(g)) kept.push_back(std::move(groups[g]));
  return kept;
}

std::vector<core::Vec2> drop_stray_points(const std::vector<core::Vec2>& points, double gap,
                                          double keep_fraction, double max_extent) {
  if (!(gap > 0) || points.size() < 2) return points;
  std::vector<char> keep(points.size(), 0);
  for (const auto& g : kept_groups(points, gap, keep_fraction, max_extent))
    for (std::size_t i : g) keep[i] = 1;
  std::vector<core::Vec2> out;
  out.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i)
    if (keep[i] != 0) out.push_back(points[i]);
  return out;
}

}  // namespace ctxmap::association
