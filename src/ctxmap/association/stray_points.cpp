#include "ctxmap/association/stray_points.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <utility>

#include "ctxmap/association/observation.hpp"

namespace ctxmap::association {

std::vector<core::Vec2> drop_stray_points(const std::vector<core::Vec2>& points, double gap,
                                          double keep_fraction, double max_extent) {
  const std::size_t n = points.size();
  if (!(gap > 0) || n < 2) return points;
  std::vector<std::size_t> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](std::size_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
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
          const std::size_t ri = find(i), rj = find(j);
          if (ri != rj && (points[i] - points[j]).squaredNorm() <= gap2) parent[ri] = rj;
        }
      }
  }
  std::vector<std::size_t> size_of(n, 0);
  std::size_t largest = 0, largest_root = 0;
  for (const auto& [key, i] : by_cell) {
    const std::size_t root = find(i), size = ++size_of[root];
    if (size > largest || (size == largest && root < largest_root))
      largest = size, largest_root = root;
  }
  core::Vec2 centre = core::Vec2::Zero();
  for (const auto& [key, i] : by_cell)
    if (find(i) == largest_root) centre += points[i];
  centre /= static_cast<double>(largest);
  // A group counts when it is big enough and lies wholly within one object's reach of the largest.
  std::vector<char> within(n, 1);
  if (max_extent > 0)
    for (const auto& [key, i] : by_cell)
      if ((points[i] - centre).norm() > max_extent) within[find(i)] = 0;
  std::vector<core::Vec2> kept;
  kept.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    if (!points[i].allFinite()) continue;
    const std::size_t root = find(i);
    if (root == largest_root ||
        (within[root] != 0 &&
         static_cast<double>(size_of[root]) >= keep_fraction * static_cast<double>(largest)))
      kept.push_back(points[i]);
  }
  return kept;
}

}  // namespace ctxmap::association
