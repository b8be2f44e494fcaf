#include "ctxmap/core/camera.hpp"

#include <cmath>

namespace ctxmap::core {

CameraModel CameraModel::from_fov(int width, int height, double horizontal_fov_rad) {
  CameraModel c;
  c.width = width;
  c.height = height;
  c.fx = c.fy = 0.5 * width / std::tan(0.5 * horizontal_fov_rad);
  c.cx = 0.5 * (width - 1);
  c.cy = 0.5 * (height - 1);
  return c;
}

Vec2 CameraModel::distort(const Vec2& xn) const {
  const Distortion& d = distortion;
  const double x = xn.x(), y = xn.y();
  const double r2 = x * x + y * y;
  double radial = 1.0 + r2 * (d.k1 + r2 * (d.k2 + r2 * d.k3));
  // Only a rational lens divides, so plumb_bob results stay bit-identical to before.
  if (d.is_rational()) radial /= 1.0 + r2 * (d.k4 + r2 * (d.k5 + r2 * d.k6));
  return {x * radial + 2.0 * d.p1 * x * y + d.p2 * (r2 + 2.0 * x * x),
          y * radial + d.p1 * (r2 + 2.0 * y * y) + 2.0 * d.p2 * x * y};
}

Vec2 CameraModel::undistort(const Vec2& xd) const {
  if (distortion.is_zero()) return xd;
  // Newton iteration on distort(x) = xd with a numeric Jacobian: converges in a few steps even for
  // strong barrel distortion where plain fixed-point iteration oscillates.
  Vec2 x = xd;
  for (int it = 0; it < 30; ++it) {
    const Vec2 f = distort(x) - xd;
    if (f.squaredNorm() < 1e-26) break;
    constexpr double h = 1e-7;
    Eigen::Matrix2d j;
    j.col(0) = (distort(x + Vec2(h, 0)) - distort(x - Vec2(h, 0))) / (2 * h);
    j.col(1) = (distort(x + Vec2(0, h)) - distort(x - Vec2(0, h))) / (2 * h);
    x -= j.partialPivLu().solve(f);
  }
  return x;
}

std::optional<Vec2> CameraModel::project(const Vec3& p, double min_depth) const {
  if (!(p.z() > min_depth)) return std::nullopt;
  const Vec2 xd = distort(Vec2(p.x() / p.z(), p.y() / p.z()));
  return Vec2(fx * xd.x() + cx, fy * xd.y() + cy);
}

Vec3 CameraModel::pixel_ray(double u, double v) const {
  const Vec2 xn = undistort(Vec2((u - cx) / fx, (v - cy) / fy));
  return Vec3(xn.x(), xn.y(), 1.0).normalized();
}

bool CameraModel::contains(const Vec2& px) const {
  // Pixel u covers [u - 0.5, u + 0.5): std::round would send -0.5 to pixel -1.
  const double u = std::floor(px.x() + 0.5), v = std::floor(px.y() + 0.5);
  return u >= 0 && v >= 0 && u < width && v < height;
}

Iso3 body_from_optical() {
  Iso3 t = Iso3::Identity();
  // Columns: optical x (right) = -body y, optical y (down) = -body z, optical z (forward) = body x.
  t.linear() << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  return t;
}

}  // namespace ctxmap::core
