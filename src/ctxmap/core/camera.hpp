#pragma once
// Pinhole camera with radial-tangential (Brown-Conrady, OpenCV "plumb_bob") distortion, optionally
// with the rational radial denominator (OpenCV / ROS "rational_polynomial").
// Points are in the optical frame: z forward, x right, y down. Pixel (u, v) = (column, row) with
// integer coordinates at pixel centres, as OpenCV; pixel (i, j) covers [i - 0.5, i + 0.5) x
// [j - 0.5, j + 0.5), so the pixel holding (u, v) is (floor(u + 0.5), floor(v + 0.5)).

#include <optional>

#include "ctxmap/core/geometry.hpp"

namespace ctxmap::core {

// OpenCV / ROS lens distortion: plumb_bob (k1, k2, p1, p2, k3) and, with any of k4..k6 nonzero,
// rational_polynomial, whose radial factor is
// (1 + k1 r^2 + k2 r^4 + k3 r^6) / (1 + k4 r^2 + k5 r^4 + k6 r^6).
struct Distortion {
  double k1 = 0.0, k2 = 0.0, p1 = 0.0, p2 = 0.0, k3 = 0.0;
  double k4 = 0.0, k5 = 0.0, k6 = 0.0;
  bool is_rational() const { return k4 != 0 || k5 != 0 || k6 != 0; }
  bool is_zero() const {
    return k1 == 0 && k2 == 0 && p1 == 0 && p2 == 0 && k3 == 0 && !is_rational();
  }
  bool operator==(const Distortion&) const = default;
};

struct CameraModel {
  int width = 640;
  int height = 480;
  double fx = 0.0, fy = 0.0, cx = 0.0, cy = 0.0;
  Distortion distortion;

  // A distortion-free camera of the given size and horizontal field of view, principal point
  // centred.
  static CameraModel from_fov(int width, int height, double horizontal_fov_rad);

  // Normalized (x/z, y/z) -> distorted normalized coordinates.
  Vec2 distort(const Vec2& xn) const;
  // Inverse of distort by fixed-point iteration; exact to ~1e-12 for realistic lenses.
  Vec2 undistort(const Vec2& xd) const;

  // Optical-frame point -> pixel. Empty when the point is not in front of the camera (z <=
  // min_depth).
  std::optional<Vec2> project(const Vec3& p_optical, double min_depth = 1e-6) const;
  // Pixel -> unit ray direction in the optical frame (undistorted).
  Vec3 pixel_ray(double u, double v) const;
  bool contains(const Vec2& pixel) const;  // the rounded pixel lies inside the image
  bool operator==(const CameraModel&) const = default;
};

// Optical frame expressed in the camera body frame (x forward, y left, z up), as ROS does.
Iso3 body_from_optical();

}  // namespace ctxmap::core
