#include "ctxmap/perception/projection.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <utility>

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
  for (std::size_t i = 0; i < n; ++i) pts[i].behind_neighbour = hidden[i];
}

// One vertical wall of the 2.5D scan model: the segment between two neighbouring beam endpoints in
// the base_link xy-plane, from the floor (z = 0) to `top`.
struct Surface {
  core::Vec2 a, b;
  double top = 0.0;
  std::uint32_t ia = 0, ib = 0;  // the endpoints' indices in the scan's point list
};

// Surfaces between neighbouring beams closer than `gap`, and bridges over openings up to `bridge`
// wide through which the laser sees farther: between a vehicle's wheels, a rack's uprights or a
// pallet's blocks the camera, looking from elsewhere, sees the body, beams or deck that stand
// above or below the scan plane.
std::vector<Surface> scan_surfaces(const std::vector<LaserPoint>& points,
                                   const std::vector<core::Vec2>& laser_origins, double height,
                                   double gap, double bridge, double margin) {
  std::vector<std::uint32_t> order;
  for (std::size_t i = 0; i < points.size(); ++i)
    if (points[i].laser >= 0) order.push_back(static_cast<std::uint32_t>(i));
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    return std::pair(points[a].laser, points[a].beam) < std::pair(points[b].laser, points[b].beam);
  });
  auto origin = [&](const LaserPoint& p) {
    return p.laser >= 0 && static_cast<std::size_t>(p.laser) < laser_origins.size()
               ? laser_origins[static_cast<std::size_t>(p.laser)]
               : core::Vec2(0, 0);
  };
  std::vector<double> range(order.size());
  for (std::size_t k = 0; k < order.size(); ++k) {
    const LaserPoint& p = points[order[k]];
    range[k] = (p.p_base.head<2>() - origin(p)).norm();
  }
  std::vector<Surface> out;
  auto add = [&](std::size_t k, std::size_t m) {
    const LaserPoint& p = points[order[k]];
    const LaserPoint& q = points[order[m]];
    out.push_back({p.p_base.head<2>(), q.p_base.head<2>(),
                   std::max({height, p.p_base.z(), q.p_base.z()}), order[k], order[m]});
  };
  for (std::size_t k = 0; k + 1 < order.size(); ++k) {
    const LaserPoint& p = points[order[k]];
    const LaserPoint& next = points[order[k + 1]];
    if (next.laser != p.laser) continue;
    const core::Vec2 a = p.p_base.head<2>();
    if (next.beam == p.beam + 1 && (next.p_base.head<2>() - a).norm() <= gap) {
      add(k, k + 1);
      continue;
    }
    if (!(bridge > 0)) continue;
    // An opening starts here when the laser sees deeper (or nothing) next; it is bridged to the
    // first point back within `bridge` of this one if everything seen through it lies deeper than
    // both ends. The search ends where the scan comes back nearer without closing the opening.
    double shallowest_inside = std::numeric_limits<double>::infinity();
    for (std::size_t m = k + 1; m < order.size(); ++m) {
      const LaserPoint& q = points[order[m]];
      if (q.laser != p.laser) break;
      const bool opening = m > k + 1 || q.beam > p.beam + 1;
      if (opening && (q.p_base.head<2>() - a).norm() <= bridge &&
          shallowest_inside > std::max(range[k], range[m]) + margin) {
        add(k, m);
        break;
      }
      shallowest_inside = std::min(shallowest_inside, range[m]);
      if (shallowest_inside <= range[k] + margin) break;
    }
  }
  return out;
}

// Azimuth bins around the camera's position in the xy-plane, each listing the surfaces whose
// angular extent overlaps it, so a ray is only tested against surfaces in its direction.
class SurfaceIndex {
 public:
  SurfaceIndex(const std::vector<Surface>& surfaces, core::Vec2 eye) : eye_(eye), bins_(kBins) {
    for (std::uint32_t s = 0; s < surfaces.size(); ++s) {
      int b0 = bin(surfaces[s].a), b1 = bin(surfaces[s].b);
      // The shorter way round: a surface cannot subtend more than half a turn unless it passes
      // through the eye, and then it spans every direction anyway.
      if (b1 < b0) std::swap(b0, b1);
      if (b1 - b0 > kBins / 2) {
        for (int b = b1; b < kBins; ++b) bins_[b].push_back(s);
        for (int b = 0; b <= b0; ++b) bins_[b].push_back(s);
      } else {
        for (int b = b0; b <= b1; ++b) bins_[b].push_back(s);
      }
    }
  }
  const std::vector<std::uint32_t>& along(core::Vec2 p) const { return bins_[bin(p)]; }

 private:
  static constexpr int kBins = 2048;
  int bin(core::Vec2 p) const {
    const double a = std::atan2(p.y() - eye_.y(), p.x() - eye_.x());  // [-pi, pi]
    return std::clamp(static_cast<int>((a + std::numbers::pi) / (2 * std::numbers::pi) * kBins), 0,
                      kBins - 1);
  }
  core::Vec2 eye_;
  std::vector<std::vector<std::uint32_t>> bins_;
};

// Marks points whose ray from the camera centre passes through a scan surface more than `margin`
// before the point.
void surface_filter(std::vector<ProjectedPoint>& pts, const std::vector<LaserPoint>& all,
                    const std::vector<int>& projected_index, const core::Calibration& calibration,
                    const ProjectionConfig& config) {
  const double height = config.occluder_height, margin = config.depth_margin;
  if (!(height > 0) || pts.empty()) return;
  std::vector<core::Vec2> laser_origins;
  for (const core::LaserSpec& l : calibration.lasers)
    laser_origins.emplace_back(l.extrinsics.x, l.extrinsics.y);
  const std::vector<Surface> surfaces =
      scan_surfaces(all, laser_origins, height, config.surface_gap, config.bridge_width, margin);
  const core::Vec3 eye = calibration.optical_from_base().inverse().translation();
  if (surfaces.empty()) return;
  const core::Vec2 eye2 = eye.head<2>();
  const SurfaceIndex index(surfaces, eye2);
  for (ProjectedPoint& p : pts) {
    const core::Vec3 ray = p.point.p_base - eye;
    const core::Vec2 d = ray.head<2>();
    const double length = ray.norm();
    if (!(length > margin)) continue;
    const double t_max = 1.0 - margin / length;  // crossings beyond this are within the margin
    for (std::uint32_t s : index.along(p.point.p_base.head<2>())) {
      const Surface& w = surfaces[s];
      // eye2 + t d = a + u (b - a): Cramer's rule on the 2x2 system.
      const core::Vec2 e = w.b - w.a, r = w.a - eye2;
      const double det = e.x() * d.y() - e.y() * d.x();
      if (std::abs(det) < 1e-12) continue;  // parallel to the ray: seen edge-on, hides nothing
      const double t = (e.x() * r.y() - e.y() * r.x()) / det;
      const double u = (d.x() * r.y() - d.y() * r.x()) / det;
      if (t <= 0 || t >= t_max || u < 0 || u > 1) continue;
      const double z = eye.z() + t * ray.z();
      if (z >= 0 && z <= w.top) {
        p.behind_surface = true;
        p.occluder = {projected_index[w.ia], projected_index[w.ib]};
        break;
      }
    }
  }
}

}  // namespace

std::vector<ProjectedPoint> project_points(const std::vector<LaserPoint>& points,
                                           const core::Calibration& calibration,
                                           const ProjectionConfig& config) {
  const core::Iso3 optical_from_base = calibration.optical_from_base();
  const core::CameraModel& camera = calibration.camera;
  std::vector<ProjectedPoint> out;
  out.reserve(points.size());
  std::vector<int> projected_index(points.size(), -1);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const LaserPoint& p = points[i];
    const core::Vec3 q = optical_from_base * p.p_base;
    const auto px = camera.project(q, config.min_depth);
    if (!px || !camera.contains(*px)) continue;
    projected_index[i] = static_cast<int>(out.size());
    ProjectedPoint pp;
    pp.point = p;
    pp.pixel = *px;
    pp.depth = q.z();
    out.push_back(pp);
  }
  overlap_filter(out, camera, config.neighbourhood_px, config.depth_margin);
  surface_filter(out, points, projected_index, calibration, config);
  for (ProjectedPoint& p : out) p.kept = !p.behind_neighbour && !p.behind_surface;
  return out;
}

}  // namespace ctxmap::perception
