#include "ctxmap/perception/projection.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>
#include <vector>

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

// A scan in beam order: the points sorted by their bearing from the laser at the base origin, with
// consecutive beam numbers, as one laser sweeping across the scene would give them.
std::vector<LaserPoint> sweep(std::vector<LaserPoint> pts) {
  std::sort(pts.begin(), pts.end(), [](const LaserPoint& a, const LaserPoint& b) {
    return std::atan2(a.p_base.y(), a.p_base.x()) < std::atan2(b.p_base.y(), b.p_base.x());
  });
  for (std::size_t i = 0; i < pts.size(); ++i) pts[i].beam = static_cast<int>(i);
  return pts;
}

core::Calibration forward_camera(double x, double y, double z) {
  core::Calibration c;
  c.camera = core::CameraModel::from_fov(640, 480, std::numbers::pi / 2);  // f = 320
  c.base_to_camera = {x, y, z, 0.0, 0.0, 0.0};
  return c;
}

// Laser at the base origin 0.2 m up; camera 0.3 m to its left and 0.8 m above it. A pillar at x = 3
// (|y| <= 0.15) shades the wall x = 6 from the laser for |y| < 0.3, but from the camera for y in
// (-0.6, 0): the laser sees y in [-0.6, -0.3] where the camera sees the pillar. In the image those
// wall points sit 0.8 * 320 * (1/3 - 1/6) = 43 px above the pillar's own laser points, out of reach
// of the image neighbourhood; the surface test, extruding the pillar from the floor, drops them.
TEST(Projection, SurfaceTestDropsPointsHiddenUnderVerticalParallax) {
  std::vector<LaserPoint> pts;
  for (int i = -5; i <= 5; ++i) pts.push_back(at(3.0, 0.03 * i, 0.2, 0, 1));
  for (int i = -40; i <= 40; ++i)
    if (std::abs(0.05 * i) >= 0.3 + 1e-9) pts.push_back(at(6.0, 0.05 * i, 0.2, 0, 0));
  pts = sweep(pts);
  const core::Calibration c = forward_camera(0.0, 0.3, 1.0);

  ProjectionConfig image_only;
  image_only.occluder_height = 0.0;
  const auto paper = project_points(pts, c, image_only);
  const auto out = project_points(pts, c, {});
  ASSERT_EQ(out.size(), pts.size());
  int hidden = 0, hidden_kept_by_image_test = 0;
  for (std::size_t i = 0; i < out.size(); ++i) {
    const LaserPoint& p = out[i].point;
    if (p.gt_instance == 1) {
      EXPECT_TRUE(out[i].kept) << "pillar y " << p.p_base.y();
      continue;
    }
    const double y = p.p_base.y();
    if (y > -0.6 + 1e-6 && y < 0.0 - 1e-6) {
      ++hidden;
      hidden_kept_by_image_test += paper[i].kept;
      EXPECT_FALSE(out[i].kept) << "hidden wall y " << y;
    } else if (y < -0.65 || y > 0.05) {
      EXPECT_TRUE(out[i].kept) << "visible wall y " << y;
    }
  }
  EXPECT_EQ(hidden, 5);  // y = -0.55 ... -0.35
  EXPECT_EQ(hidden_kept_by_image_test, hidden);
}

// Two wheels at x = 2, the laser 0.12 m up seeing the wall x = 5 between them; the camera, right
// above the laser, sees the body the wheels carry. An opening narrower than bridge_width is taken
// as spanned by that body; a wide one is not.
TEST(Projection, SurfaceTestBridgesNarrowOpenings) {
  auto scene = [](double half_gap) {
    std::vector<LaserPoint> pts;
    for (int i = 0; i <= 5; ++i) {
      pts.push_back(at(2.0, half_gap + 0.03 * i, 0.12, 0, 1));
      pts.push_back(at(2.0, -half_gap - 0.03 * i, 0.12, 0, 1));
    }
    const double shade = half_gap * 2.5;  // the gap as the laser sees it on the wall
    for (int i = -60; i <= 60; ++i)
      if (std::abs(0.05 * i) < shade - 1e-9 || std::abs(0.05 * i) > (half_gap + 0.15) * 2.5 + 1e-9)
        pts.push_back(at(5.0, 0.05 * i, 0.12, 0, 0));
    return sweep(pts);
  };
  const core::Calibration c = forward_camera(0.0, 0.0, 1.0);
  auto kept_in_gap = [&](const std::vector<LaserPoint>& pts, double half_gap,
                         const ProjectionConfig& cfg) {
    int kept = 0, total = 0;
    for (const auto& p : project_points(pts, c, cfg))
      if (p.point.gt_instance == 0 && std::abs(p.point.p_base.y()) < half_gap * 2.5 - 0.1) {
        ++total;
        kept += p.kept;
      }
    EXPECT_GT(total, 5);
    return std::pair(kept, total);
  };
  ProjectionConfig no_bridge;
  no_bridge.bridge_width = 0.0;
  const auto narrow = scene(0.35);  // a 0.7 m opening
  EXPECT_EQ(kept_in_gap(narrow, 0.35, {}).first, 0);
  const auto [kept, total] = kept_in_gap(narrow, 0.35, no_bridge);
  EXPECT_EQ(kept, total);
  const auto wide = scene(0.8);  // 1.6 m
  const auto [wide_kept, wide_total] = kept_in_gap(wide, 0.8, {});
  EXPECT_EQ(wide_kept, wide_total);
}

// Points that are not beams of this scan (laser < 0, the map points a keyframe borrows from the
// SLAM map) are hidden by the scan's surfaces like beams are, name the surface that hides them,
// and never form surfaces themselves.
TEST(Projection, MapPointsAreTestedButBuildNoSurfaces) {
  std::vector<LaserPoint> pts;
  for (int i = -5; i <= 5; ++i) pts.push_back(at(3.0, 0.03 * i, 0.2, 0, 1));  // a pillar, scanned
  pts = sweep(pts);
  const std::size_t pillar = pts.size();
  LaserPoint behind = at(6.0, -0.2, 0.2, 0, 0);  // a map point straight behind the pillar
  behind.laser = -1;
  pts.push_back(behind);
  // A wall of map points at x = 4 beside the pillar, packed as tight as beams: were they joined
  // into a surface it would hide the point behind it.
  for (int i = 0; i < 10; ++i) {
    LaserPoint w = at(4.0, 0.5 + 0.03 * i, 0.2, i, 0);
    w.laser = -1;
    pts.push_back(w);
  }
  LaserPoint beyond = at(7.0, 0.8, 0.2, 0, 0);
  beyond.laser = -1;
  pts.push_back(beyond);
  const core::Calibration c = forward_camera(0.0, 0.3, 1.0);
  ProjectionConfig surface_only;
  surface_only.neighbourhood_px = 0.0;
  const auto out = project_points(pts, c, surface_only);
  ASSERT_EQ(out.size(), pts.size());
  const ProjectedPoint& hidden = out[pillar];
  EXPECT_FALSE(hidden.kept);
  EXPECT_TRUE(hidden.behind_surface);
  EXPECT_FALSE(hidden.behind_neighbour);
  for (int e : hidden.occluder) {
    ASSERT_GE(e, 0);
    ASSERT_LT(e, static_cast<int>(pillar));
    EXPECT_EQ(out[static_cast<std::size_t>(e)].point.gt_instance, 1);
  }
  EXPECT_TRUE(out.back().kept);  // nothing of the scan stands between the camera and it
  EXPECT_FALSE(out.back().behind_surface);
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
