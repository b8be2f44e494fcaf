#include "ctxmap/association/footprint.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>

#include "ctxmap/core/error.hpp"

namespace ctxmap::association {

Footprint make_footprint(const std::vector<core::Vec2>& points, double resolution,
                         int dilation_cells) {
  if (!(resolution > 0)) throw core::Error("footprint resolution must be positive");
  if (dilation_cells < 0) throw core::Error("footprint dilation must not be negative");
  const std::size_t side = 2 * static_cast<std::size_t>(dilation_cells) + 1;
  Footprint cells;
  cells.reserve(points.size() * side * side);
  for (const auto& p : points) {
    if (!std::isfinite(p.x()) || !std::isfinite(p.y())) continue;
    const int cx = static_cast<int>(std::floor(p.x() / resolution));
    const int cy = static_cast<int>(std::floor(p.y() / resolution));
    for (int dx = -dilation_cells; dx <= dilation_cells; ++dx)
      for (int dy = -dilation_cells; dy <= dilation_cells; ++dy)
        cells.push_back(cell_key(cx + dx, cy + dy));
  }
  std::sort(cells.begin(), cells.end());
  cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
  return cells;
}

double footprint_iou(const Footprint& a, const Footprint& b) {
  std::size_t i = 0, j = 0, common = 0;
  while (i < a.size() && j < b.size()) {
    if (a[i] < b[j]) {
      ++i;
    } else if (b[j] < a[i]) {
      ++j;
    } else {
      ++common;
      ++i;
      ++j;
    }
  }
  const std::size_t all = a.size() + b.size() - common;
  return all == 0 ? 0.0 : static_cast<double>(common) / static_cast<double>(all);
}

Footprint footprint_union(const Footprint& a, const Footprint& b) {
  Footprint out;
  out.reserve(a.size() + b.size());
  std::set_union(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(out));
  return out;
}

}  // namespace ctxmap::association
