#include "ctxmap/association/footprint.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>

#include "ctxmap/core/error.hpp"
#include "ctxmap/core/polygon.hpp"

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

Footprint make_region(const Footprint& footprint, const std::vector<core::Vec2>& points,
                      const core::Vec2& viewpoint, double depth, double resolution) {
  if (!(resolution > 0)) throw core::Error("footprint resolution must be positive");
  if (!(depth > 0) || !viewpoint.allFinite()) return footprint;
  // Half-cell steps, so the march along a diagonal ray misses no cell it crosses by much.
  const double step = resolution / 2;
  const int steps = static_cast<int>(std::ceil(depth / step));
  Footprint cells = footprint;
  for (const auto& p : points) {
    const core::Vec2 ray = p - viewpoint;
    const double length = ray.norm();
    if (!p.allFinite() || !(length > 1e-9)) continue;
    const core::Vec2 dir = ray / length;
    for (int k = 1; k <= steps; ++k) {
      const core::Vec2 q = p + dir * std::min(k * step, depth);
      cells.push_back(cell_key(static_cast<int>(std::floor(q.x() / resolution)),
                               static_cast<int>(std::floor(q.y() / resolution))));
    }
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

std::vector<core::Vec2> cell_hull(const Footprint& cells) {
  std::vector<core::Vec2> centres;
  centres.reserve(cells.size());
  for (std::int64_t key : cells) centres.emplace_back(cell_x(key), cell_y(key));
  return core::convex_hull(std::move(centres));
}

Footprint hull_cells(const Footprint& cells) {
  return cells.size() < 2 ? cells : hull_cells(cells, cell_hull(cells));
}

Footprint hull_cells(const Footprint& cells, const std::vector<core::Vec2>& hull) {
  if (hull.size() < 2) return cells;
  double x0 = hull[0].x(), x1 = x0, y0 = hull[0].y(), y1 = y0;
  for (const core::Vec2& p : hull) {
    x0 = std::min(x0, p.x()), x1 = std::max(x1, p.x());
    y0 = std::min(y0, p.y()), y1 = std::max(y1, p.y());
  }
  // Cell coordinates are integers, so the hull's cross products are exact; the tolerance only
  // absorbs the hull's own rounding.
  constexpr double kOnEdge = 1e-9;
  Footprint out = cells;
  for (int x = static_cast<int>(x0); x <= static_cast<int>(x1); ++x)
    for (int y = static_cast<int>(y0); y <= static_cast<int>(y1); ++y) {
      const core::Vec2 p(x, y);
      const bool inside =
          hull.size() >= 3
              ? core::in_convex_polygon(hull, p, kOnEdge)
              : std::abs((hull[1].x() - hull[0].x()) * (p.y() - hull[0].y()) -
                         (hull[1].y() - hull[0].y()) * (p.x() - hull[0].x())) <= kOnEdge;
      if (inside) out.push_back(cell_key(x, y));
    }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

bool fits_rectangle(const Footprint& cells, double resolution, double max_width,
                    double max_length) {
  if (max_width <= 0 || max_length <= 0) return false;
  if (cells.empty()) return true;
  const core::Vec2 sides = core::min_area_box(cell_hull(cells)).size;
  // + 1: cell centres span one cell less than the cells do.
  return (sides.minCoeff() + 1) * resolution <= max_width &&
         (sides.maxCoeff() + 1) * resolution <= max_length;
}

}  // namespace ctxmap::association
