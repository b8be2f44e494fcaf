#include "ctxmap/sim/camera_renderer.hpp"

#include <gtest/gtest.h>

#include <numbers>

#include "ctxmap/sim/recorder.hpp"
#include "sim_test_util.hpp"

namespace ctxmap::sim {
namespace {

class CameraRendererTest : public ::testing::Test {
 protected:
  Scene scene = parse_scene(testing::simple_scene_yaml(), "simple.yaml");
  World world{scene};
  core::CameraModel camera = core::CameraModel::from_fov(160, 120, 80 * std::numbers::pi / 180);
};

TEST_F(CameraRendererTest, MaskAndDepthMatchTheGeometry) {
  const CameraRenderer renderer(world, camera);
  // Camera at (5, 4.5, 0.5) looking along -y at the box face y = 3 (1.5 m away, box spans
  // x 4.5..5.5).
  core::Iso3 world_from_body = core::Iso3::Identity();
  world_from_body.linear() = core::rotation_rpy(0, 0, -std::numbers::pi / 2);
  world_from_body.translation() = core::Vec3(5.0, 4.5, 0.5);
  const RenderedView v = renderer.render(world_from_body * core::body_from_optical());
  const int cu = 80, cv = 60;
  EXPECT_EQ(v.mask.at<std::uint16_t>(cv, cu), 1);
  EXPECT_NEAR(v.depth.at<float>(cv, cu), 1.5, 1e-4);
  // The box is 1 m wide at 1.5 m: it spans fx * 0.5 / 1.5 pixels either side of the centre.
  const double half_px = camera.fx * 0.5 / 1.5;
  EXPECT_EQ(v.mask.at<std::uint16_t>(cv, static_cast<int>(cu - half_px + 2)), 1);
  EXPECT_EQ(v.mask.at<std::uint16_t>(cv, static_cast<int>(cu + half_px - 2)), 1);
  EXPECT_EQ(v.mask.at<std::uint16_t>(cv, static_cast<int>(cu + half_px + 3)), 0);
  // Every masked pixel's depth is the plane's: z = 1.5 m along the optical axis.
  for (int u = 0; u < 160; ++u)
    if (v.mask.at<std::uint16_t>(cv, u) == 1) {
      EXPECT_NEAR(v.depth.at<float>(cv, u), 1.5, 1e-4) << u;
    }
}

TEST_F(CameraRendererTest, EveryMaskPixelOfAnObjectIsThatObjectsSurface) {
  const CameraRenderer renderer(world, camera);
  core::Iso3 world_from_body = core::Iso3::Identity();
  world_from_body.translation() = core::Vec3(2.0, 4.0, 1.0);
  const core::Iso3 world_from_optical = world_from_body * core::body_from_optical();
  const RenderedView v = renderer.render(world_from_optical);
  // Re-cast every pixel without culling: the tiled culling must never change the result.
  int checked = 0;
  for (int r = 0; r < 120; r += 3)
    for (int c = 0; c < 160; c += 3) {
      const core::Vec3 dir = world_from_optical.linear() * camera.pixel_ray(c, r);
      const auto hit = world.cast(world_from_optical.translation(), dir, 1e6);
      ASSERT_TRUE(hit.has_value());
      EXPECT_EQ(v.mask.at<std::uint16_t>(r, c), world.primitives()[hit->primitive].instance);
      ++checked;
    }
  EXPECT_GT(checked, 2000);
}

TEST_F(CameraRendererTest, FinishedImageIsEightBitBgrOfTheModelSize) {
  const CameraRenderer renderer(world, camera);
  core::Iso3 pose = core::Iso3::Identity();
  pose.translation() = core::Vec3(2, 4, 1);
  const RenderedView v = renderer.render(pose * core::body_from_optical());
  core::Rng rng(1);
  const cv::Mat img = renderer.finish({v.color}, scene.robot.camera, rng);
  EXPECT_EQ(img.type(), CV_8UC3);
  EXPECT_EQ(img.cols, 160);
  EXPECT_EQ(img.rows, 120);
}

}  // namespace
}  // namespace ctxmap::sim
