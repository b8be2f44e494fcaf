#include "ctxmap/core/camera.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

namespace ctxmap::core {
namespace {

constexpr double kPi = std::numbers::pi;

CameraModel simple_camera() {
  CameraModel c;
  c.width = 640;
  c.height = 480;
  c.fx = 500.0;
  c.fy = 400.0;
  c.cx = 320.0;
  c.cy = 240.0;
  return c;
}

// 640x480 with strong barrel distortion. fx = 600 keeps the image corners (distorted radius
// 0.665) inside the range where r * (1 - 0.3 r^2) is still increasing (up to 0.703), so every
// pixel has exactly one ray.
CameraModel barrel_camera() {
  CameraModel c;
  c.width = 640;
  c.height = 480;
  c.fx = c.fy = 600.0;
  c.cx = 319.5;
  c.cy = 239.5;
  c.distortion.k1 = -0.3;
  return c;
}

TEST(Camera, ProjectWithoutDistortionByHand) {
  const CameraModel c = simple_camera();
  // (0.4, 0.2, 2.0): x/z = 0.2, y/z = 0.1.
  // u = 500 * 0.2 + 320 = 420, v = 400 * 0.1 + 240 = 280.
  const auto px = c.project(Vec3(0.4, 0.2, 2.0));
  ASSERT_TRUE(px.has_value());
  EXPECT_NEAR(px->x(), 420.0, 1e-12);
  EXPECT_NEAR(px->y(), 280.0, 1e-12);
  // The optical axis lands on the principal point; left/up of it (x, y < 0) is u < cx, v < cy.
  const auto centre = c.project(Vec3(0, 0, 5));
  ASSERT_TRUE(centre);
  EXPECT_DOUBLE_EQ(centre->x(), 320.0);
  EXPECT_DOUBLE_EQ(centre->y(), 240.0);
  const auto up_left = c.project(Vec3(-1, -1, 4));
  ASSERT_TRUE(up_left);
  EXPECT_NEAR(up_left->x(), 320.0 - 125.0, 1e-12);
  EXPECT_NEAR(up_left->y(), 240.0 - 100.0, 1e-12);
}

TEST(Camera, ProjectWithDistortionByHand) {
  CameraModel c = simple_camera();
  c.distortion = {.k1 = -0.2, .k2 = 0.04, .p1 = 0.01, .p2 = -0.02, .k3 = 0.008};
  // Point (0.4, 0.2, 2.0): x = 0.2, y = 0.1.
  // r2 = 0.04 + 0.01 = 0.05, r4 = 0.0025, r6 = 0.000125.
  // radial = 1 + k1 r2 + k2 r4 + k3 r6 = 1 - 0.01 + 0.0001 + 0.000001 = 0.990101.
  // x tangential = 2 p1 x y + p2 (r2 + 2 x^2) = 2*0.01*0.2*0.1 + (-0.02)*(0.05 + 0.08)
  //              = 0.0004 - 0.0026 = -0.0022.
  // y tangential = p1 (r2 + 2 y^2) + 2 p2 x y = 0.01*(0.05 + 0.02) + 2*(-0.02)*0.02
  //              = 0.0007 - 0.0008 = -0.0001.
  // xd = 0.2 * 0.990101 - 0.0022 = 0.1980202 - 0.0022 = 0.1958202.
  // yd = 0.1 * 0.990101 - 0.0001 = 0.0990101 - 0.0001 = 0.0989101.
  // u = 500 * 0.1958202 + 320 = 97.9101 + 320 = 417.9101.
  // v = 400 * 0.0989101 + 240 = 39.56404 + 240 = 279.56404.
  const auto px = c.project(Vec3(0.4, 0.2, 2.0));
  ASSERT_TRUE(px.has_value());
  EXPECT_NEAR(px->x(), 417.9101, 1e-9);
  EXPECT_NEAR(px->y(), 279.56404, 1e-9);

  // Radial only, on the x axis: x = 0.5, r2 = 0.25; k1 = -0.3 gives radial = 1 - 0.075 = 0.925,
  // xd = 0.4625, u = 320 + 500 * 0.4625 = 551.25; v stays at cy.
  CameraModel b = simple_camera();
  b.distortion.k1 = -0.3;
  const auto pb = b.project(Vec3(1.0, 0.0, 2.0));
  ASSERT_TRUE(pb);
  EXPECT_NEAR(pb->x(), 551.25, 1e-9);
  EXPECT_NEAR(pb->y(), 240.0, 1e-12);
}

TEST(Camera, PointsBehindOrOnTheCameraPlaneDoNotProject) {
  const CameraModel c = simple_camera();
  EXPECT_FALSE(c.project(Vec3(0, 0, -1)));
  EXPECT_FALSE(c.project(Vec3(0.5, 0.5, -0.01)));
  EXPECT_FALSE(c.project(Vec3(1, 1, 0)));
  EXPECT_FALSE(c.project(Vec3(0, 0, 1e-7)));  // closer than the default min_depth
  EXPECT_FALSE(c.project(Vec3(0, 0, 0.5), 1.0));
  EXPECT_TRUE(c.project(Vec3(0, 0, 1.5), 1.0));
  EXPECT_FALSE(c.project(Vec3(0, 0, std::numeric_limits<double>::quiet_NaN())));
}

TEST(Camera, PixelRayWithoutDistortion) {
  const CameraModel c = simple_camera();
  const Vec3 ray = c.pixel_ray(420.0, 280.0);
  const Vec3 expected = Vec3(0.2, 0.1, 1.0).normalized();
  EXPECT_NEAR((ray - expected).norm(), 0.0, 1e-12);
  EXPECT_NEAR(ray.norm(), 1.0, 1e-12);
  const Vec3 axis = c.pixel_ray(320.0, 240.0);
  EXPECT_NEAR((axis - Vec3::UnitZ()).norm(), 0.0, 1e-15);
}

void expect_pixel_round_trip(const CameraModel& c, double tol_px) {
  int checked = 0;
  for (double v = -0.5; v <= c.height - 0.5; v += (c.height) / 12.0) {
    for (double u = -0.5; u <= c.width - 0.5; u += (c.width) / 16.0) {
      const Vec3 ray = c.pixel_ray(u, v);
      ASSERT_NEAR(ray.norm(), 1.0, 1e-12);
      ASSERT_GT(ray.z(), 0.0);
      for (double depth : {0.5, 3.0}) {
        const auto px = c.project(ray * depth);
        ASSERT_TRUE(px) << u << "," << v;
        EXPECT_NEAR(px->x(), u, tol_px) << "pixel " << u << "," << v;
        EXPECT_NEAR(px->y(), v, tol_px) << "pixel " << u << "," << v;
      }
      ++checked;
    }
  }
  // Exact corners, where distortion is strongest.
  for (double u : {-0.5, c.width - 0.5}) {
    for (double v : {-0.5, c.height - 0.5}) {
      const auto px = c.project(c.pixel_ray(u, v));
      ASSERT_TRUE(px);
      EXPECT_NEAR(px->x(), u, tol_px) << "corner " << u << "," << v;
      EXPECT_NEAR(px->y(), v, tol_px) << "corner " << u << "," << v;
      ++checked;
    }
  }
  EXPECT_GT(checked, 200);
}

TEST(Camera, PixelRayInvertsProjectOverTheImage) {
  expect_pixel_round_trip(simple_camera(), 1e-9);
  expect_pixel_round_trip(barrel_camera(), 1e-6);
  CameraModel full = barrel_camera();
  full.distortion = {.k1 = -0.3, .k2 = 0.08, .p1 = 0.002, .p2 = -0.001, .k3 = -0.01};
  expect_pixel_round_trip(full, 1e-6);
  CameraModel pincushion = simple_camera();
  pincushion.distortion = {.k1 = 0.2, .k2 = 0.05, .p1 = -0.003, .p2 = 0.004, .k3 = 0.0};
  expect_pixel_round_trip(pincushion, 1e-6);
}

TEST(Camera, BarrelDistortionPullsCornersIn) {
  const CameraModel c = barrel_camera();
  // The ray through the image corner is wider than the undistorted pinhole ray would be.
  const Vec3 ray = c.pixel_ray(-0.5, -0.5);
  const double xn = ray.x() / ray.z(), yn = ray.y() / ray.z();
  EXPECT_LT(xn, -320.0 / 600.0);
  EXPECT_LT(yn, -240.0 / 600.0);
  // The distorted radius of that ray is the corner's: r * (1 - 0.3 r^2) = rd.
  const double r = std::hypot(xn, yn);
  const double rd = std::hypot(320.0, 240.0) / 600.0;
  EXPECT_NEAR(r * (1 - 0.3 * r * r), rd, 1e-9);
}

TEST(Camera, UndistortInvertsDistort) {
  CameraModel c = barrel_camera();
  c.distortion = {.k1 = -0.3, .k2 = 0.08, .p1 = 0.002, .p2 = -0.001, .k3 = -0.01};
  for (double x = -0.8; x <= 0.8; x += 0.1) {
    for (double y = -0.6; y <= 0.6; y += 0.1) {
      const Vec2 xn(x, y);
      const Vec2 back = c.undistort(c.distort(xn));
      EXPECT_NEAR((back - xn).norm(), 0.0, 1e-10) << x << "," << y;
    }
  }
  // Without distortion both are the identity.
  const CameraModel p = simple_camera();
  EXPECT_EQ(p.distort(Vec2(0.3, -0.2)), Vec2(0.3, -0.2));
  EXPECT_EQ(p.undistort(Vec2(0.3, -0.2)), Vec2(0.3, -0.2));
}

TEST(Camera, RationalDistortionByHand) {
  CameraModel c = simple_camera();
  c.distortion = {.k1 = -0.2, .k2 = 0.04, .k3 = 0.008, .k4 = 0.1, .k5 = -0.02, .k6 = 0.004};
  EXPECT_TRUE(c.distortion.is_rational());
  // x = 0.2, y = 0.1: r2 = 0.05, r4 = 0.0025, r6 = 0.000125.
  // numerator = 1 - 0.2 * 0.05 + 0.04 * 0.0025 + 0.008 * 0.000125 = 0.990101.
  // denominator = 1 + 0.1 * 0.05 - 0.02 * 0.0025 + 0.004 * 0.000125 = 1.0049505.
  const double radial = 0.990101 / 1.0049505;
  const Vec2 xd = c.distort(Vec2(0.2, 0.1));
  EXPECT_NEAR(xd.x(), 0.2 * radial, 1e-15);
  EXPECT_NEAR(xd.y(), 0.1 * radial, 1e-15);
  // u = fx * xd + cx.
  const auto px = c.project(Vec3(0.4, 0.2, 2.0));
  ASSERT_TRUE(px);
  EXPECT_NEAR(px->x(), 500.0 * 0.2 * radial + 320.0, 1e-12);
  EXPECT_NEAR(px->y(), 400.0 * 0.1 * radial + 240.0, 1e-12);
}

TEST(Camera, RationalUndistortInvertsDistort) {
  CameraModel c = barrel_camera();
  c.distortion = {.k1 = -0.3, .k2 = 0.08, .p1 = 0.002, .p2 = -0.001, .k3 = -0.01,
                  .k4 = 0.1, .k5 = -0.02, .k6 = 0.004};
  for (double x = -0.8; x <= 0.8; x += 0.1) {
    for (double y = -0.6; y <= 0.6; y += 0.1) {
      const Vec2 xn(x, y);
      const Vec2 back = c.undistort(c.distort(xn));
      EXPECT_NEAR((back - xn).norm(), 0.0, 1e-10) << x << "," << y;
    }
  }
  expect_pixel_round_trip(c, 1e-6);
  // The denominator matters: the same lens without k4..k6 maps the point elsewhere.
  CameraModel plumb = c;
  plumb.distortion.k4 = plumb.distortion.k5 = plumb.distortion.k6 = 0.0;
  EXPECT_GT((plumb.distort(Vec2(0.5, 0.3)) - c.distort(Vec2(0.5, 0.3))).norm(), 1e-3);
}

TEST(Camera, ContainsUsesPixelCentreConvention) {
  // Pixel (u, v) covers [u - 0.5, u + 0.5) x [v - 0.5, v + 0.5): a 4x3 image spans
  // [-0.5, 3.5) x [-0.5, 2.5).
  CameraModel c;
  c.width = 4;
  c.height = 3;
  EXPECT_TRUE(c.contains(Vec2(0, 0)));
  EXPECT_TRUE(c.contains(Vec2(3, 2)));
  EXPECT_TRUE(c.contains(Vec2(-0.5, 0)));
  EXPECT_TRUE(c.contains(Vec2(0, -0.5)));
  EXPECT_TRUE(c.contains(Vec2(-0.5, -0.5)));
  EXPECT_FALSE(c.contains(Vec2(-0.5000001, 0)));
  EXPECT_FALSE(c.contains(Vec2(0, -0.5000001)));
  EXPECT_TRUE(c.contains(Vec2(3.4999, 2.4999)));
  EXPECT_FALSE(c.contains(Vec2(3.5, 0)));
  EXPECT_FALSE(c.contains(Vec2(0, 2.5)));
  EXPECT_FALSE(c.contains(Vec2(-1, 1)));
  EXPECT_FALSE(c.contains(Vec2(1, 100)));
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(c.contains(Vec2(nan, 1)));
  EXPECT_FALSE(c.contains(Vec2(1, nan)));
}

TEST(Camera, FromFov) {
  const CameraModel c = CameraModel::from_fov(640, 480, kPi / 2);
  EXPECT_EQ(c.width, 640);
  EXPECT_EQ(c.height, 480);
  // fx = w / 2 / tan(fov / 2) = 320 / tan(45 deg) = 320.
  EXPECT_NEAR(c.fx, 320.0, 1e-12);
  EXPECT_NEAR(c.fy, 320.0, 1e-12);
  EXPECT_DOUBLE_EQ(c.cx, 319.5);
  EXPECT_DOUBLE_EQ(c.cy, 239.5);
  EXPECT_TRUE(c.distortion.is_zero());
  // 60 deg: fx = 400 / tan(30 deg) = 400 * sqrt(3) = 692.8203230275509.
  const CameraModel d = CameraModel::from_fov(800, 600, kPi / 3);
  EXPECT_NEAR(d.fx, 692.8203230275509, 1e-9);
  EXPECT_NEAR(d.fy, d.fx, 0.0);
  // The left and right image edges are half the field of view off the axis.
  const Vec3 left = d.pixel_ray(-0.5, d.cy);
  const Vec3 right = d.pixel_ray(d.width - 0.5, d.cy);
  EXPECT_NEAR(std::atan2(left.x(), left.z()), -kPi / 6, 1e-12);
  EXPECT_NEAR(std::atan2(right.x(), right.z()), kPi / 6, 1e-12);
}

TEST(Camera, BodyFromOptical) {
  const Iso3 t = body_from_optical();
  // Optical z (forward) is body x, optical x (right) is body -y, optical y (down) is body -z.
  EXPECT_NEAR((t * Vec3::UnitZ() - Vec3::UnitX()).norm(), 0.0, 1e-15);
  EXPECT_NEAR((t * Vec3::UnitX() + Vec3::UnitY()).norm(), 0.0, 1e-15);
  EXPECT_NEAR((t * Vec3::UnitY() + Vec3::UnitZ()).norm(), 0.0, 1e-15);
  EXPECT_NEAR(t.linear().determinant(), 1.0, 1e-15);
  EXPECT_NEAR(t.translation().norm(), 0.0, 0.0);
}

}  // namespace
}  // namespace ctxmap::core
