#include "ctxmap/perception/projection.hpp"

#include <gtest/gtest.h>

#include <numbers>

#include "ctxmap/core/config_fields.hpp"

namespace ctxmap::perception {
namespace {

LaserPoint at(double x, double y, double z, int beam = 0, int gt = -1) {
  LaserPoint p;
  p.beam = beam;
  p.p_base = core::Vec3(x, y, z);
  p.gt_instance = gt;
  return p;
}

// Camera 0.2 m forward, 0.1 m left and 0.5 m up on the robot, turned to look along base +y.
core::Calibration side_camera() {
  core::Calibration c;
  c.camera.width = 640;
  c.camera.height = 480;
  c.camera.fx = 500.0;
  c.camera.fy = 510.0;
  c.camera.cx = 320.0;
  c.camera.cy = 240.0;
  c.camera.distortion = {-0.2, 0.05, 0.001, -0.002, 0.0};
  c.base_to_camera = {0.2, 0.1, 0.5, 0.0, 0.0, std::numbers::pi / 2};
  return c;
}

TEST(Projection, HandComputedPixelWithDistortion) {
  // base (0.6, 4.1, 0.3) - camera (0.2, 0.1, 0.5) = (0.4, 4.0, -0.2) in base axes.
  // Camera yawed 90 deg: body x = base +y, body y = base -x, body z = base z.
  // Optical (x right = -body y, y down = -body z, z = body x) = (0.4, 0.2, 4.0).
  // Normalized: x = 0.4 / 4 = 0.1, y = 0.2 / 4 = 0.05, r2 = 0.01 + 0.0025 = 0.0125.
  // radial = 1 + 0.0125 * (-0.2 + 0.0125 * 0.05) = 1 - 0.0024921875 = 0.9975078125.
  // xd = 0.1 * 0.9975078125 + 2 * 0.001 * 0.1 * 0.05 + (-0.002) * (0.0125 + 2 * 0.01)
  //    = 0.09975078125 + 0.00001 - 0.000065 = 0.09969578125.
  // yd = 0.05 * 0.9975078125 + 0.001 * (0.0125 + 2 * 0.0025) + 2 * (-0.002) * 0.1 * 0.05
  //    = 0.049875390625 + 0.0000175 - 0.00002 = 0.049872890625.
  // u = 500 * 0.09969578125 + 320 = 369.847890625, v = 510 * 0.049872890625 + 240 =
  // 265.43517421875.
  const auto out = project_points({at(0.6, 4.1, 0.3, 7, 3)}, side_camera(), {});
  ASSERT_EQ(out.size(), 1u);
  EXPECT_NEAR(out[0].pixel.x(), 369.847890625, 1e-9);
  EXPECT_NEAR(out[0].pixel.y(), 265.43517421875, 1e-9);
  EXPECT_NEAR(out[0].depth, 4.0, 1e-12);
  EXPECT_TRUE(out[0].kept);
  EXPECT_EQ(out[0].point.beam, 7);
  EXPECT_EQ(out[0].point.gt_instance, 3);
}

TEST(Projection, BehindCameraAndOutsideImageDropped) {
  const auto out = project_points(
      {
          at(0.6, -3.9, 0.3, 0),  // optical z = -4: behind the camera
          at(0.2, 0.12, 0.5, 1),  // optical z = 0.02 < min_depth 0.05
          at(3.4, 4.1, 0.5, 2),   // x/z = 0.8 -> xd ~ 0.714, u ~ 677 > 640
          at(0.6, 4.1, 0.3, 3),   // the visible point of the test above
      },
      side_camera(), {});
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].point.beam, 3);
}

TEST(Projection, CameraBehindEveryPointGivesEmpty) {
  core::Calibration c = side_camera();
  c.base_to_camera = {20.0, 0.0, 0.5, 0.0, 0.0, 0.0};  // 20 m ahead, looking further ahead
  std::vector<LaserPoint> pts;
  for (int i = 0; i < 100; ++i) pts.push_back(at(0.1 * i, 0.05 * i - 2.5, 0.3, i));
  EXPECT_TRUE(project_points(pts, c, {}).empty());
  EXPECT_TRUE(project_points({}, c, {}).empty());
}

// Laser at the base origin, camera 0.3 m to its left at the same height looking forward: the laser
// sees the wall (x = 6) behind the near object (x = 2, |y| <= 0.2) where the camera sees the
// object.
TEST(Projection, OverlapFilterDropsWallBehindNearObject) {
  core::Calibration c;
  c.camera = core::CameraModel::from_fov(640, 480, std::numbers::pi / 2);  // fx = 320, cx = 319.5
  c.base_to_camera = {0.0, 0.3, 0.0, 0.0, 0.0, 0.0};
  std::vector<LaserPoint> pts;
  int beam = 0;
  for (int i = -10; i <= 10; ++i) pts.push_back(at(2.0, 0.02 * i, 0.0, beam++, 1));
  const int first_wall = beam;
  // The object hides y in (-0.6, 0.6) of the wall from the laser.
  for (int i = -60; i <= 60; ++i)
    if (std::abs(0.05 * i) >= 0.6 - 1e-9) pts.push_back(at(6.0, 0.05 * i, 0.0, beam++, 0));

  const ProjectionConfig cfg;
  const auto out = project_points(pts, c, cfg);
  ASSERT_EQ(out.size(), pts.size());
  // From the camera the object spans u = 319.5 + 320 * [0.05, 0.25] = [335.5, 399.5].
  const double obj_u0 = 319.5 + 320 * 0.05, obj_u1 = 319.5 + 320 * 0.25;
  int wall_on_object = 0, wall_elsewhere = 0;
  for (const auto& p : out) {
    EXPECT_NEAR(p.pixel.y(), 239.5, 1e-9);
    if (p.point.beam < first_wall) {
      EXPECT_TRUE(p.kept) << "object beam " << p.point.beam;
      continue;
    }
    const double u = p.pixel.x();
    if (u >= obj_u0 && u <= obj_u1) {
      // Wall y in [-1.2, -0.6]: rel. to the camera -1.5..-0.9 at depth 6, u = 367.5..399.5.
      EXPECT_FALSE(p.kept) << "wall at u " << u;
      ++wall_on_object;
    } else if (u < obj_u0 - cfg.neighbourhood_px || u > obj_u1 + cfg.neighbourhood_px) {
      EXPECT_TRUE(p.kept) << "wall at u " << u;
      ++wall_elsewhere;
    }
  }
  EXPECT_GE(wall_on_object, 10);
  EXPECT_GE(wall_elsewhere, 80);
}

TEST(Projection, FilterDisabledKeepsAll) {
  ProjectionConfig cfg;
  cfg.neighbourhood_px = 0.0;
  core::Calibration c;
  c.camera = core::CameraModel::from_fov(640, 480, std::numbers::pi / 2);
  const auto out = project_points({at(2.0, 0.0, 0.0), at(6.0, 0.0, 0.0)}, c, cfg);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_TRUE(out[0].kept && out[1].kept);
  cfg.neighbourhood_px = 4.0;
  const auto filtered = project_points({at(2.0, 0.0, 0.0), at(6.0, 0.0, 0.0)}, c, cfg);
  EXPECT_TRUE(filtered[0].kept);
  EXPECT_FALSE(filtered[1].kept);
}

TEST(Projection, ConfigFieldsRoundTrip) {
  ProjectionConfig cfg;
  core::read_yaml(YAML::Load("{neighbourhood_px: 6, depth_margin: 0.5}"), cfg, "test.yaml");
  EXPECT_EQ(cfg.neighbourhood_px, 6.0);
  EXPECT_EQ(cfg.depth_margin, 0.5);
  EXPECT_EQ(cfg.min_depth, 0.05);
  EXPECT_NE(core::describe_defaults(ProjectionConfig{}).find("neighbourhood_px: 4"),
            std::string::npos);
  EXPECT_THROW(core::read_yaml(YAML::Load("{depth_marg: 1}"), cfg, "test.yaml"), core::Error);
}

}  // namespace
}  // namespace ctxmap::perception
