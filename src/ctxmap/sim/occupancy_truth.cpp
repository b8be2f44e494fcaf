#include "ctxmap/sim/occupancy_truth.hpp"

#include <algorithm>
#include <cmath>

#include "ctxmap/core/error.hpp"

namespace ctxmap::sim {
namespace {

using core::Vec3;

// Overlap of less than this counts as touching, so a box whose faces lie on cell borders covers
// exactly the cells inside them despite rounding.
constexpr double kTouch = 1e-9;

// Separating-axis test between an axis-aligned box (centre ac, half extents ae) and an oriented box
// (centre bc, axes = columns of rot, half extents be): true when their interiors overlap.
bool aabb_obb_overlap(const Vec3& ac, const Vec3& ae, const Vec3& bc, const Eigen::Matrix3d& rot,
                      const Vec3& be) {
  const Vec3 t = bc - ac;
  // The small constant keeps nearly parallel edge pairs from producing a zero axis.
  const Eigen::Matrix3d abs_r = rot.cwiseAbs().array() + 1e-12;
  for (int i = 0; i < 3; ++i) {
    const double rb = be.dot(abs_r.row(i));
    if (std::abs(t[i]) >= ae[i] + rb - kTouch) return false;
  }
  for (int j = 0; j < 3; ++j) {
    const double ra = ae.dot(abs_r.col(j));
    if (std::abs(t.dot(rot.col(j))) >= ra + be[j] - kTouch) return false;
  }
  for (int i = 0; i < 3; ++i) {
    const int i1 = (i + 1) % 3, i2 = (i + 2) % 3;
    for (int j = 0; j < 3; ++j) {
      const int j1 = (j + 1) % 3, j2 = (j + 2) % 3;
      // Parallel edges span no axis (the face axes above decide), and the touch tolerance scales
      // with the length of the unnormalised axis A_i x B_j.
      const double len = std::sqrt(std::max(0.0, 1.0 - rot(i, j) * rot(i, j)));
      if (len < 1e-6) continue;
      const double ra = ae[i1] * abs_r(i2, j) + ae[i2] * abs_r(i1, j);
      const double rb = be[j1] * abs_r(i, j2) + be[j2] * abs_r(i, j1);
      const double d = std::abs(t[i2] * rot(i1, j) - t[i1] * rot(i2, j));
      if (d >= ra + rb - kTouch * len) return false;
    }
  }
  return true;
}

// Squared distance from p to the axis-aligned box lo..hi.
double dist2_to_box(const Vec3& p, const Vec3& lo, const Vec3& hi) {
  return (p.cwiseMax(lo).cwiseMin(hi) - p).squaredNorm();
}

bool cell_overlaps(const Primitive& p, const Vec3& lo, const Vec3& hi) {
  const Vec3 c = p.world_from_local.translation();
  const Eigen::Matrix3d rot = p.world_from_local.linear();
  switch (p.shape) {
    case Shape::kBox:
      return aabb_obb_overlap(0.5 * (lo + hi), 0.5 * (hi - lo), c, rot, p.half_size);
    case Shape::kSphere: {
      const double r = p.radius - kTouch;
      return r > 0 && dist2_to_box(c, lo, hi) < r * r;
    }
    case Shape::kCylinder: {
      const double h = p.half_size.z();
      if (std::abs(rot(2, 2)) > 1.0 - 1e-9) {
        if (c.z() + h <= lo.z() + kTouch || c.z() - h >= hi.z() - kTouch) return false;
        const Vec3 flat_lo(lo.x(), lo.y(), c.z()), flat_hi(hi.x(), hi.y(), c.z());
        const double r = p.radius - kTouch;
        return r > 0 && dist2_to_box(c, flat_lo, flat_hi) < r * r;
      }
      constexpr int kN = 8;
      for (int iz = 0; iz < 3; ++iz) {
        const double z = lo.z() + (hi.z() - lo.z()) * iz / 2.0;
        for (int iy = 0; iy < kN; ++iy)
          for (int ix = 0; ix < kN; ++ix) {
            const Vec3 w(lo.x() + (hi.x() - lo.x()) * (ix + 0.5) / kN,
                         lo.y() + (hi.y() - lo.y()) * (iy + 0.5) / kN, z);
            const Vec3 l = p.local_from_world * w;
            if (std::abs(l.z()) < h && l.x() * l.x() + l.y() * l.y() < p.radius * p.radius)
              return true;
          }
      }
      return false;
    }
    default:
      return false;
  }
}

}  // namespace

cv::Mat true_occupancy(const World& world, double z_min, double z_max, double origin_x,
                       double origin_y, double resolution, int width, int height) {
  if (!(resolution > 0.0) || width < 0 || height < 0 || z_max < z_min)
    throw core::Error("true_occupancy: invalid grid geometry or height range");
  cv::Mat out(height, width, CV_8UC1, cv::Scalar(0));
  for (const Primitive& p : world.primitives()) {
    if (p.shape == Shape::kFloor || p.shape == Shape::kCeiling) continue;
    if (p.aabb_max.z() <= z_min || p.aabb_min.z() >= z_max) continue;
    const int x0 =
        std::max(0, static_cast<int>(std::floor((p.aabb_min.x() - origin_x) / resolution)));
    const int y0 =
        std::max(0, static_cast<int>(std::floor((p.aabb_min.y() - origin_y) / resolution)));
    const int x1 =
        std::min(width - 1, static_cast<int>(std::floor((p.aabb_max.x() - origin_x) / resolution)));
    const int y1 = std::min(height - 1,
                            static_cast<int>(std::floor((p.aabb_max.y() - origin_y) / resolution)));
    for (int cy = y0; cy <= y1; ++cy)
      for (int cx = x0; cx <= x1; ++cx) {
        std::uint8_t& cell = out.at<std::uint8_t>(cy, cx);
        if (cell) continue;
        const Vec3 lo(origin_x + cx * resolution, origin_y + cy * resolution, z_min);
        const Vec3 hi(origin_x + (cx + 1) * resolution, origin_y + (cy + 1) * resolution, z_max);
        if (cell_overlaps(p, lo, hi)) cell = 255;
      }
  }
  return out;
}

}  // namespace ctxmap::sim
