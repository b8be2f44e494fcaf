#include "ctxmap/perception/mask_points.hpp"

#include <gtest/gtest.h>

#include <numbers>

#include "ctxmap/perception/mask_io.hpp"
#include "rect_mask.hpp"

namespace ctxmap::perception {
namespace {

using ctxmap::testing::rect_mask;

core::Calibration level_camera() {
  core::Calibration c;
  c.camera = core::CameraModel::from_fov(640, 480, std::numbers::pi / 2);
  c.base_to_camera = {0.0, 0.0, 1.0, 0.0, 0.0, 0.0};
  return c;
}

ProjectedPoint projected(double u, double v, int laser, int beam, core::Vec3 p_base, int gt,
                         bool kept = true) {
  ProjectedPoint p;
  p.point.laser = laser;
  p.point.beam = beam;
  p.point.p_base = p_base;
  p.point.gt_instance = gt;
  p.pixel = core::Vec2(u, v);
  p.depth = p_base.x();
  p.kept = kept;
  return p;
}

// Kept points join every mask holding their pixel; scan points go through the pose, map points
// keep their map position; dropped points join none.
TEST(MaskPoints, KeptPointsJoinTheMasksHoldingThem) {
  const std::vector<Mask> masks = {rect_mask(100, 100, 50, 50), rect_mask(120, 100, 100, 50)};
  const std::vector<MapPoint> map = {{core::Vec2(9.0, 9.0), 0, 3}};
  const std::vector<ProjectedPoint> pts = {
      projected(110.2, 120, 0, 0, {2.0, 0.5, 0.0}, 1),       // mask 0 only
      projected(130.6, 120, 0, 1, {2.0, 0.0, 0.0}, 2),       // both
      projected(300, 300, 0, 2, {2.0, -1.0, 0.0}, 1),        // none
      projected(130, 120, 0, 3, {2.0, 0.0, 0.0}, 1, false),  // dropped
      projected(200, 120, -1, 0, {9.0, 9.0, 0.0}, 3)};       // a map point in mask 1
  const core::Pose2 pose{1.0, 0.0, 0.0};
  const MaskPoints j = points_in_masks(pts, masks, level_camera(), pose, map, 0.0);
  EXPECT_EQ(j.first_mask, (std::vector<int>{0, 0, -1, -1, 1}));
  ASSERT_EQ(j.points.size(), 2u);
  EXPECT_EQ(j.points[0], (std::vector<core::Vec2>{{3.0, 0.5}, {3.0, 0.0}}));
  EXPECT_EQ(j.points[1], (std::vector<core::Vec2>{{3.0, 0.0}, {9.0, 9.0}}));
  EXPECT_EQ(j.gt[1], (std::vector<int>{2, 3}));
  EXPECT_EQ(j.columns[0], (std::vector<int>{110, 131}));

  const auto obs = mask_observations(j, 12, core::Vec2(1.0, 0.0), MaskPointsConfig{});
  ASSERT_EQ(obs.size(), 2u);
  EXPECT_EQ(obs[1].frame, 12);
  EXPECT_EQ(obs[1].mask, 1);
  EXPECT_EQ(obs[1].gt_instance, 2);  // a tie goes to the smaller id
  EXPECT_EQ(obs[1].viewpoint, core::Vec2(1.0, 0.0));
  EXPECT_EQ(obs[1].columns, (std::array<int, 2>{-1, -1}));

  // The CSV leaves out the map points the camera does not see, and names each point's mask.
  std::vector<ProjectedPoint> with_hidden = pts;
  with_hidden.push_back(projected(10, 10, -1, 0, {9.0, 9.0, 0.0}, 3, false));
  std::vector<int> first = j.first_mask;
  first.push_back(-1);
  const std::string csv = correspondences_csv(with_hidden, first);
  EXPECT_EQ(csv,
            "laser,beam,u,v,depth,kept,mask\n"
            "0,0,110.20,120.00,2.000,1,0\n"
            "0,1,130.60,120.00,2.000,1,0\n"
            "0,2,300.00,300.00,2.000,1,-1\n"
            "0,3,130.00,120.00,2.000,0,-1\n"
            "-1,0,200.00,120.00,9.000,1,1\n");
}

// A mask whose points fall into groups farther apart than split_gap becomes one observation per
// group with the group's columns and majority instance; a small group is a stray and goes.
TEST(MaskPoints, PointsThatFallApartArePieces) {
  association::Observation whole;
  whole.frame = 3;
  whole.points = {{0.0, 0.0}, {0.1, 0.0}, {0.2, 0.0}, {2.0, 0.0}, {2.1, 0.0}, {5.0, 0.0}};
  const std::vector<int> gt = {1, 1, 2, 4, 4, 9};
  const std::vector<int> columns = {10, 12, 14, 50, 52, 90};
  const auto pieces = split_into_pieces(whole, gt, columns, 0.3, 0.5);
  ASSERT_EQ(pieces.size(), 2u);
  EXPECT_EQ(pieces[0].points.size(), 3u);
  EXPECT_EQ(pieces[0].columns, (std::array<int, 2>{10, 14}));
  EXPECT_EQ(pieces[0].gt_instance, 1);
  EXPECT_EQ(pieces[0].frame, 3);
  EXPECT_EQ(pieces[1].columns, (std::array<int, 2>{50, 52}));
  EXPECT_EQ(pieces[1].gt_instance, 4);
  // One group, or no gap, keeps the mask whole.
  EXPECT_EQ(split_into_pieces(whole, gt, columns, 0.0, 0.5).size(), 1u);
  EXPECT_EQ(split_into_pieces(whole, gt, columns, 10.0, 0.5).size(), 1u);
  EXPECT_EQ(majority_instance({-1, -1}), -1);
  EXPECT_EQ(majority_instance({0, 3, 3, -1, 0, 2}), 0);
}

// Map points within range of the camera become points of the frame, at their laser's height.
TEST(MapPoints, WithinRangeBecomeFramePoints) {
  core::Calibration calib = level_camera();
  calib.lasers.resize(1);
  calib.lasers[0].extrinsics.z = 0.3;
  const std::vector<MapPoint> map = {{core::Vec2(3.0, 0.0), 0, 5}, {core::Vec2(30.0, 0.0), 0, 6}};
  std::vector<LaserPoint> points;
  append_map_points(map, core::Pose2{1.0, 0.0, 0.0}, calib, 10.0, points);
  ASSERT_EQ(points.size(), 1u);
  EXPECT_EQ(points[0].laser, -1);
  EXPECT_EQ(points[0].beam, 0);
  EXPECT_EQ(points[0].gt_instance, 5);
  EXPECT_NEAR(points[0].p_base.x(), 2.0, 1e-12);
  EXPECT_DOUBLE_EQ(points[0].p_base.z(), 0.3);
}

}  // namespace
}  // namespace ctxmap::perception
