#include "ctxmap/bag/robot_model.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "bag/support/recording_bag.hpp"
#include "ctxmap/core/error.hpp"

namespace ctxmap::bag {
namespace {

LaserScan scan(float amin, float inc, std::size_t n, const std::string& frame) {
  LaserScan s;
  s.header = {1, frame};
  s.angle_min = amin;
  s.angle_increment = inc;
  s.angle_max = amin + inc * static_cast<float>(n - 1);
  s.range_min = 0.05f;
  s.range_max = 30.0f;
  s.ranges.assign(n, 1.0f);
  return s;
}

std::vector<core::Vec3> base_points(const core::LaserSpec& spec, const std::vector<float>& r) {
  std::vector<core::Vec3> out;
  for (const auto& p : core::scan_points_laser(spec, r))
    out.push_back(spec.extrinsics.to_iso3() * p);
  return out;
}

// A wall at x = 2 m in base_link, seen by a laser mounted upside down at (0.3, 0.1, 0.2): after
// the conversion, every beam endpoint lands on the wall, beams run counter-clockwise and the
// stored extrinsic is upright.
TEST(RobotModel, UpsideDownLaserSeesTheWallWhereItIs) {
  const std::size_t n = 91;
  const float inc = static_cast<float>(M_PI / 180.0);
  LaserScan s = scan(static_cast<float>(-M_PI / 4), inc, n, "flipped");
  const core::Iso3 mount = core::XyzRpy{0.3, 0.1, 0.2, M_PI, 0, 0}.to_iso3();
  std::vector<double> y_expected;
  for (std::size_t i = 0; i < n; ++i) {
    const double a = s.angle_min + static_cast<double>(i) * s.angle_increment;
    // Upside down, the beam at laser angle a points at -a in base_link.
    s.ranges[i] = static_cast<float>((2.0 - 0.3) / std::cos(a));
    y_expected.push_back(0.1 - std::sin(a) * s.ranges[i]);
  }
  core::LaserSpec spec;
  LaserConversion conv;
  laser_geometry(s, "/flipped/scan", mount, spec, conv);
  EXPECT_TRUE(conv.flipped);
  EXPECT_TRUE(conv.reverse);
  EXPECT_GT(spec.angle_increment, 0.0);
  EXPECT_NEAR(spec.extrinsics.roll, 0.0, 1e-12);
  EXPECT_NEAR(spec.extrinsics.z, 0.2, 1e-12);
  const auto pts = base_points(spec, conv.apply(s.ranges));
  ASSERT_EQ(pts.size(), n);
  for (std::size_t j = 0; j < n; ++j) {
    EXPECT_NEAR(pts[j].x(), 2.0, 1e-5) << j;
    EXPECT_NEAR(pts[j].z(), 0.2, 1e-9);
    EXPECT_NEAR(pts[j].y(), y_expected[n - 1 - j], 1e-5) << j;  // reversed order
    if (j > 0) {
      EXPECT_GT(pts[j].y(), pts[j - 1].y());  // counter-clockwise
    }
  }
}

TEST(RobotModel, Float32AnglesComeBackAsTheDriversDoubles) {
  // A SICK-like laser: 0.5 deg steps from -135 deg, computed in double, sent as float32.
  const double inc = 0.5 * (M_PI / 180.0);
  const double amin = -135.0 * (M_PI / 180.0);
  LaserScan s = scan(static_cast<float>(amin), static_cast<float>(inc), 541, "l");
  s.angle_max = static_cast<float>(-amin);
  core::LaserSpec spec;
  LaserConversion conv;
  laser_geometry(s, "/l/scan", core::Iso3::Identity(), spec, conv);
  EXPECT_EQ(spec.angle_increment, inc);
  EXPECT_EQ(spec.angle_min, amin);
  EXPECT_EQ(spec.angle_max, -amin);
  EXPECT_EQ(spec.beam_count(), 541);
  // No short decimal of a degree rounds to this float: its shortest decimal in radians is kept.
  const float odd = 0.0123456f;
  s = scan(-0.5f, odd, 11, "l");
  laser_geometry(s, "/l/scan", core::Iso3::Identity(), spec, conv);
  EXPECT_EQ(static_cast<float>(spec.angle_increment), odd);
  EXPECT_EQ(spec.angle_increment, 0.0123456);
}

TEST(RobotModel, NegativeIncrementReversesBeams) {
  const std::size_t n = 5;
  LaserScan s = scan(0.5f, -0.25f, n, "l");
  for (std::size_t i = 0; i < n; ++i) s.ranges[i] = static_cast<float>(i + 1);
  core::LaserSpec spec;
  LaserConversion conv;
  laser_geometry(s, "/l/scan", core::Iso3::Identity(), spec, conv);
  EXPECT_TRUE(conv.negative_increment);
  EXPECT_TRUE(conv.reverse);
  EXPECT_NEAR(spec.angle_min, -0.5, 1e-7);
  EXPECT_NEAR(spec.angle_increment, 0.25, 1e-7);
  EXPECT_EQ(spec.beam_count(), 5);
  EXPECT_EQ(conv.apply(s.ranges), (std::vector<float>{5, 4, 3, 2, 1}));
  // Beam 0 (angle -0.5 now) is the old last beam, which pointed at 0.5 - 4 * 0.25 = -0.5.
  EXPECT_THROW(conv.apply(std::vector<float>(4, 1.0f)), core::Error);
}

TEST(RobotModel, CameraOpticalFrameBecomesBodyFrame) {
  TransformTree tree;
  const core::XyzRpy body{0.25, -0.05, 1.1, 0.0, 0.1, 0.2};
  // Chained through an intermediate mount frame, as URDFs do.
  const core::Iso3 mount = core::XyzRpy{0.2, 0, 1.0, 0, 0, 0}.to_iso3();
  tree.add(testing::static_tf("base_link", "mount", mount), true);
  tree.add(testing::static_tf("mount", "cam_optical",
                              mount.inverse() * body.to_iso3() * core::body_from_optical()),
           true);
  tree.add(testing::static_tf("base_link", "laser", core::Iso3::Identity()), true);
  CameraInfo info;
  info.header.frame_id = "cam_optical";
  info.width = 64;
  info.height = 48;
  info.k = {50, 0, 31.5, 0, 51, 23.5, 0, 0, 1};
  info.distortion_model = "plumb_bob";
  info.d = {0.1, -0.01, 0.001, 0.002, 0.0};
  CameraInput cam{"/cam/image_raw", "/cam/camera_info", info, ""};
  const RobotModel m =
      build_robot_model({{"/scan", "scan", scan(-1.0f, 0.01f, 201, "laser")}}, cam, tree, {});
  EXPECT_TRUE(m.calibration.base_to_camera.to_iso3().isApprox(body.to_iso3(), 1e-9));
  EXPECT_EQ(m.calibration.camera.fx, 50);
  EXPECT_EQ(m.calibration.camera.cy, 23.5);
  EXPECT_EQ(m.calibration.camera.distortion.k1, 0.1);
  EXPECT_EQ(m.calibration.camera.distortion.p2, 0.002);
}

TEST(RobotModel, CameraInfoProblemsNameTheTopic) {
  CameraInfo info;
  info.width = 64;
  info.height = 48;
  info.k = {0, 0, 31.5, 0, 0, 23.5, 0, 0, 1};
  try {
    camera_from_info(info, "/cam/camera_info");
    FAIL();
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("/cam/camera_info"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("focal length"), std::string::npos);
  }
  info.k = {50, 0, 31.5, 0, 50, 23.5, 0, 0, 1};
  info.distortion_model = "equidistant";
  info.d = {0.1, 0, 0, 0};
  EXPECT_THROW(camera_from_info(info, "/c"), core::Error);
  info.distortion_model = "rational_polynomial";
  info.d = {0.1, 0.01, 0, 0, 0, 0, 0, 0};
  EXPECT_EQ(camera_from_info(info, "/c").distortion.k1, 0.1);
  info.d[5] = 0.2;  // k4, k5, k6: the rational model's denominator
  info.d[7] = -0.05;
  const auto rational = camera_from_info(info, "/c").distortion;
  EXPECT_EQ(rational.k4, 0.2);
  EXPECT_EQ(rational.k6, -0.05);
  info.d.push_back(0.01);  // s1, a thin-prism term: not in the camera model
  EXPECT_THROW(camera_from_info(info, "/c"), core::Error);
  info.distortion_model = "plumb_bob";
  info.d = {0.1, 0.01, 0, 0, 0, 0.2};  // a sixth plumb_bob coefficient is no plumb_bob lens
  EXPECT_THROW(camera_from_info(info, "/c"), core::Error);
  info.width = 0;
  EXPECT_THROW(camera_from_info(info, "/c"), core::Error);
}

TEST(RobotModel, MissingExtrinsicNamesTheConfigKey) {
  TransformTree tree;
  const CameraInput none;
  try {
    build_robot_model({{"/front/scan", "front", scan(-1.0f, 0.01f, 11, "front_laser")}}, none, tree,
                      {});
    FAIL();
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("import.extrinsics"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("front_laser"), std::string::npos);
  }
  ImportConfig c;
  c.extrinsics.push_back({"front_laser", {0.4, 0, 0.2, 0, 0, 0}});
  const RobotModel m = build_robot_model(
      {{"/front/scan", "front", scan(-1.0f, 0.01f, 11, "front_laser")}}, none, tree, c);
  EXPECT_EQ(m.calibration.lasers[0].extrinsics.x, 0.4);
  EXPECT_FALSE(m.has_camera);
}

TEST(RobotModel, TwoLasersOnOneFrameAreRefused) {
  TransformTree tree;
  EXPECT_THROW(build_robot_model({{"/scan", "a", scan(-1.0f, 0.01f, 11, "base_link")},
                                  {"/scan_filtered", "b", scan(-1.0f, 0.01f, 11, "base_link")}},
                                 {}, tree, {}),
               core::Error);
}

}  // namespace
}  // namespace ctxmap::bag
