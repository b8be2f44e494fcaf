#include "ctxmap/perception/projection.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace ctxmap::perception {
namespace {

// Marks points hidden behind a nearer point of their image neighbourhood.
void overlap_filter(std::vector<ProjectedPoint>& pts, const core::CameraModel& camera,
                    double radius_px, double margin) {
  if (!(radius_px > 0) || pts.size() < 2) return;
  // Buckets at least one pixel wide: a bucket no smaller than the radius keeps the 3x3 search
  // complete, and a floor bounds the grid to the image size for tiny radii.
  const double cell = std::max(radius_px, 1.0);
  // Pixels that pass CameraModel::contains lie in [-0.5, size - 0.5).
  const int cols = static_cast<int>(std::ceil(camera.width / cell)) + 1;
  const int rows = static_cast<int>(std::ceil(camera.height / cell)) + 1;
  auto bucket_coord = [cell](double x, int n) {
    return std::clamp(static_cast<int>(std::floor((x + 0.5) / cell)), 0, n - 1);
  };
  const std::size_t n = pts.size();
  std::vector<int> bx(n), by(n);
  std::vector<std::uint32_t> start(static_cast<std::size_t>(cols) * rows + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    bx[i] = bucket_coord(pts[i].pixel.x(), cols);
    by[i] = bucket_coord(pts[i].pixel.y(), rows);
    ++start[static_cast<std::size_t>(by[i]) * cols + bx[i] + 1];
  }
  for (std::size_t b = 1; b < start.size(); ++b) start[b] += start[b - 1];
  // Counting sort into buckets, then each bucket nearest first, so a search can stop at the first
  // point that is not near enough to hide the query point.
  std::vector<std::uint32_t> order(n);
  {
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (std::size_t i = 0; i < n; ++i)
      order[fill[static_cast<std::size_t>(by[i]) * cols + bx[i]]++] = static_cast<std::uint32_t>(i);
  }
  for (std::size_t b = 0; b + 1 < start.size(); ++b)
    std::sort(order.begin() + start[b], order.begin() + start[b + 1],
              [&](std::uint32_t a, std::uint32_t c) { return pts[a].depth < pts[c].depth; });

  const double r2 = radius_px * radius_px;
  std::vector<bool> hidden(n, false);
  for (std::size_t i = 0; i < n; ++i) {
    const double hide_below = pts[i].depth - margin;  // a point nearer than this hides point i
    for (int y = std::max(by[i] - 1, 0); y <= std::min(by[i] + 1, rows - 1) && !hidden[i]; ++y) {
      for (int x = std::max(bx[i] - 1, 0); x <= std::min(bx[i] + 1, cols - 1) && !hidden[i]; ++x) {
        const std::size_t b = static_cast<std::size_t>(y) * cols + x;
        for (std::uint32_t k = start[b]; k < start[b + 1]; ++k) {
          const ProjectedPoint& q = pts[order[k]];
          if (!(q.depth < hide_below)) break;  // the rest of the bucket is deeper still
          if ((q.pixel - pts[i].pixel).squaredNorm() <= r2) {
            hidden[i] = true;
            break;
          }
        }
      }
    }
  }
  // Decided against the unfiltered set: a hidden point can still hide one further behind it.
  for (std::size_t i = 0; i < n; ++i) pts[i].kept = !hidden[i];
}

}  // namespace

std::vector<ProjectedPoint> project_points(const std::vector<LaserPoint>& points,
                                           const core::Calibration& calibration,
                                           const ProjectionConfig& config) {
  const core::Iso3 optical_from_base = calibration.optical_from_base();
  const core::CameraModel& camera = calibration.camera;
  std::vector<ProjectedPoint> out;
  out.reserve(points.size());
  for (const LaserPoint& p : points) {
    const core::Vec3 q = optical_from_base * p.p_base;
    const auto px = camera.project(q, config.min_depth);
    if (!px || !camera.contains(*px)) continue;
    out.push_back({p, *px, q.z(), true});
  }
  overlap_filter(out, camera, config.neighbourhood_px, config.depth_margin);
  return out;
}

}  // namespace ctxmap::perception
