#include "ctxmap/perception/laser_prompts.hpp"

#include <gtest/gtest.h>

#include <cstddef>
#include <numeric>
#include <vector>

namespace ctxmap::perception {
namespace {

ProjectedPoint scan_point(int laser, int beam, double x, double y, bool kept = true) {
  ProjectedPoint p;
  p.point.laser = laser;
  p.point.beam = beam;
  p.point.p_base = core::Vec3(x, y, 0.3);
  // Distinct, easily recognised pixels: the tests only read them back.
  p.pixel = core::Vec2(10.0 * beam + laser, 100.0 + laser);
  p.depth = x;
  p.kept = kept;
  return p;
}

// Beams first..first+count-1 of `laser`, endpoints `spacing` apart along base y at x.
std::vector<ProjectedPoint> run(int laser, int first, int count, double x, double spacing) {
  std::vector<ProjectedPoint> out;
  for (int i = 0; i < count; ++i) out.push_back(scan_point(laser, first + i, x, spacing * i));
  return out;
}

std::vector<int> iota(int first, int count) {
  std::vector<int> v(static_cast<std::size_t>(count));
  std::iota(v.begin(), v.end(), first);
  return v;
}

double path_length(const std::vector<ProjectedPoint>& projected, const ScanSegment& s) {
  double length = 0.0;
  for (std::size_t i = 1; i < s.points.size(); ++i)
    length += (projected[static_cast<std::size_t>(s.points[i])].point.p_base.head<2>() -
               projected[static_cast<std::size_t>(s.points[i - 1])].point.p_base.head<2>())
                  .norm();
  return length;
}

TEST(LaserPrompts, StraightRunOfAdjacentBeamsIsOneSegment) {
  const auto projected = run(0, 20, 10, 2.0, 0.05);
  const auto segments = scan_segments(projected, {});
  ASSERT_EQ(segments.size(), 1u);
  EXPECT_EQ(segments[0].laser, 0);
  EXPECT_EQ(segments[0].points, iota(0, 10));
}

TEST(LaserPrompts, JumpBetweenNeighbouringBeamsSplits) {
  auto projected = run(0, 0, 10, 2.0, 0.05);
  for (std::size_t i = 5; i < projected.size(); ++i) projected[i].point.p_base.x() += 0.5;
  const auto segments = scan_segments(projected, {});
  ASSERT_EQ(segments.size(), 2u);
  EXPECT_EQ(segments[0].points, iota(0, 5));
  EXPECT_EQ(segments[1].points, iota(5, 5));
}

TEST(LaserPrompts, DroppedPointSplits) {
  auto projected = run(0, 0, 10, 2.0, 0.05);
  projected[5].kept = false;
  const auto segments = scan_segments(projected, {});
  ASSERT_EQ(segments.size(), 2u);
  EXPECT_EQ(segments[0].points, iota(0, 5));
  EXPECT_EQ(segments[1].points, iota(6, 4));
}

TEST(LaserPrompts, MissingBeamSplitsEvenWhenEndpointsAreClose) {
  auto projected = run(0, 0, 10, 2.0, 0.05);
  for (std::size_t i = 5; i < projected.size(); ++i) projected[i].point.beam += 1;
  const auto segments = scan_segments(projected, {});
  ASSERT_EQ(segments.size(), 2u);
  EXPECT_EQ(segments[0].points, iota(0, 5));
  EXPECT_EQ(segments[1].points, iota(5, 5));
}

TEST(LaserPrompts, MapPointsAreIgnored) {
  // Map points interleaved with the scan, at the scan's own beam numbers and positions: were they
  // taken as beams they would break the run (duplicate beams) or form segments of their own.
  std::vector<ProjectedPoint> projected;
  for (int i = 0; i < 10; ++i) {
    projected.push_back(scan_point(0, i, 2.0, 0.05 * i));
    projected.push_back(scan_point(-1, i, 2.0, 0.05 * i));
  }
  const auto segments = scan_segments(projected, {});
  ASSERT_EQ(segments.size(), 1u);
  std::vector<int> expected;
  for (int i = 0; i < 10; ++i) expected.push_back(2 * i);
  EXPECT_EQ(segments[0].points, expected);

  std::vector<ProjectedPoint> map_only = run(-1, 0, 10, 2.0, 0.05);
  EXPECT_TRUE(scan_segments(map_only, {}).empty());
  EXPECT_TRUE(laser_prompts(map_only, {}, {}).empty());
}

TEST(LaserPrompts, TwoLasersGiveSeparateSegmentsInLaserThenBeamOrder) {
  // Same beams and endpoints for both lasers, laser 1 first and each in reverse beam order: only
  // the laser index tells them apart, and the output is sorted regardless of input order.
  std::vector<ProjectedPoint> projected;
  for (int i = 4; i >= 0; --i) projected.push_back(scan_point(1, i, 2.0, 0.05 * i));
  for (int i = 4; i >= 0; --i) projected.push_back(scan_point(0, i, 2.0, 0.05 * i));
  const auto segments = scan_segments(projected, {});
  ASSERT_EQ(segments.size(), 2u);
  EXPECT_EQ(segments[0].laser, 0);
  EXPECT_EQ(segments[0].points, (std::vector<int>{9, 8, 7, 6, 5}));
  EXPECT_EQ(segments[1].laser, 1);
  EXPECT_EQ(segments[1].points, (std::vector<int>{4, 3, 2, 1, 0}));
}

TEST(LaserPrompts, SegmentWithTooFewPointsIsDropped) {
  const auto projected = run(0, 0, 2, 2.0, 0.05);
  LaserPromptConfig config;
  config.min_points = 3;
  EXPECT_TRUE(scan_segments(projected, config).empty());
  EXPECT_TRUE(laser_prompts(projected, {}, config).empty());
  config.min_points = 2;
  EXPECT_EQ(scan_segments(projected, config).size(), 1u);
}

TEST(LaserPrompts, LongWallIsCutIntoPiecesOfAtMostMaxLength) {
  // 141 points 5 cm apart: a 7 m wall.
  const auto projected = run(0, 0, 141, 3.0, 0.05);
  LaserPromptConfig config;
  config.max_segment_length = 3.0;
  const auto segments = scan_segments(projected, config);
  ASSERT_EQ(segments.size(), 3u);
  std::vector<int> all;
  for (const auto& s : segments) {
    EXPECT_EQ(s.laser, 0);
    EXPECT_LE(path_length(projected, s), 3.0 + 1e-9);
    // Even pieces (7 / 3 m each), not 3 + 3 + 1.
    EXPECT_GE(path_length(projected, s), 2.0);
    all.insert(all.end(), s.points.begin(), s.points.end());
  }
  EXPECT_EQ(all, iota(0, 141));
}

TEST(LaserPrompts, PointPromptsAtQuantilesAlongTheSegment) {
  const auto projected = run(0, 0, 9, 2.0, 0.05);
  LaserPromptConfig config;
  config.points_per_segment = 3;
  const auto prompts = laser_prompts(projected, {}, config);
  ASSERT_EQ(prompts.size(), 3u);
  const int expected[] = {1, 4, 7};
  for (std::size_t k = 0; k < 3; ++k) {
    ASSERT_EQ(prompts[k].points.size(), 1u);
    ASSERT_EQ(prompts[k].labels.size(), 1u);
    EXPECT_EQ(prompts[k].labels[0], 1);
    EXPECT_FALSE(prompts[k].box.has_value());
    EXPECT_EQ(prompts[k].points[0], projected[static_cast<std::size_t>(expected[k])].pixel);
  }
}

TEST(LaserPrompts, SegmentShorterThanPromptCountGetsOnePromptPerPoint) {
  const auto projected = run(0, 0, 2, 2.0, 0.05);
  LaserPromptConfig config;
  config.min_points = 1;
  config.points_per_segment = 3;
  const auto prompts = laser_prompts(projected, {}, config);
  ASSERT_EQ(prompts.size(), 2u);
  EXPECT_EQ(prompts[0].points[0], projected[0].pixel);
  EXPECT_EQ(prompts[1].points[0], projected[1].pixel);
}

// Distortion-free 640 x 480 camera, f = 500 px, 1 m above base_link looking along base +x.
core::Calibration forward_camera() {
  core::Calibration c;
  c.camera.width = 640;
  c.camera.height = 480;
  c.camera.fx = 500.0;
  c.camera.fy = 500.0;
  c.camera.cx = 320.0;
  c.camera.cy = 240.0;
  c.base_to_camera = {0.0, 0.0, 1.0, 0.0, 0.0, 0.0};
  return c;
}

// Beams 0..10 at x, y from +0.5 (left, small u) to -0.5 in 0.1 m steps.
std::vector<ProjectedPoint> crossing_wall(double x) {
  std::vector<ProjectedPoint> out;
  for (int i = 0; i <= 10; ++i) out.push_back(scan_point(0, i, x, 0.5 - 0.1 * i));
  return out;
}

TEST(LaserPrompts, BoxPromptSpansSegmentFromFloorToBoxHeight) {
  const auto projected = crossing_wall(4.0);
  LaserPromptConfig config;
  config.box = true;
  config.box_height = 2.0;
  const auto prompts = laser_prompts(projected, forward_camera(), config);
  ASSERT_EQ(prompts.size(), 4u);
  for (std::size_t k = 0; k < 3; ++k) EXPECT_FALSE(prompts[k].box.has_value());
  const Prompt& box = prompts[3];
  EXPECT_TRUE(box.points.empty());
  EXPECT_TRUE(box.labels.empty());
  ASSERT_TRUE(box.box.has_value());
  // Optical x = -base y, y = -(base z - 1), z = base x = 4.
  const double u_left = 320.0 - 500.0 * 0.5 / 4.0;            // y = +0.5: 257.5
  const double u_right = 320.0 + 500.0 * 0.5 / 4.0;           // y = -0.5: 382.5
  const double v_top = 240.0 - 500.0 * (2.0 - 1.0) / 4.0;     // z = 2: 115
  const double v_bottom = 240.0 + 500.0 * (1.0 - 0.0) / 4.0;  // z = 0: 365
  EXPECT_NEAR(box.box->x, u_left, 1e-9);
  EXPECT_NEAR(box.box->y, v_top, 1e-9);
  EXPECT_NEAR(box.box->x + box.box->width, u_right, 1e-9);
  EXPECT_NEAR(box.box->y + box.box->height, v_bottom, 1e-9);
}

TEST(LaserPrompts, BoxPromptIsClippedToTheImage) {
  // At 1 m the floor and 2 m lie 500 px below and 500 px above the principal point.
  const auto projected = crossing_wall(1.0);
  LaserPromptConfig config;
  config.box = true;
  const auto prompts = laser_prompts(projected, forward_camera(), config);
  ASSERT_EQ(prompts.size(), 4u);
  ASSERT_TRUE(prompts[3].box.has_value());
  const cv::Rect2d& box = *prompts[3].box;
  EXPECT_NEAR(box.x, 320.0 - 500.0 * 0.5, 1e-9);
  EXPECT_NEAR(box.x + box.width, 320.0 + 500.0 * 0.5, 1e-9);
  EXPECT_DOUBLE_EQ(box.y, 0.0);
  EXPECT_DOUBLE_EQ(box.y + box.height, 479.0);
}

TEST(LaserPrompts, NoBoxPromptWhenNothingProjects) {
  // Behind the camera: no corner projects. Point prompts do not depend on the calibration (their
  // pixels are the projection's), so they are still given.
  const auto projected = crossing_wall(-4.0);
  LaserPromptConfig config;
  config.box = true;
  const auto prompts = laser_prompts(projected, forward_camera(), config);
  ASSERT_EQ(prompts.size(), 3u);
  for (const auto& p : prompts) EXPECT_FALSE(p.box.has_value());

  // In front but 5.5 to 6.5 m to the left at 4 m: u from 320 - 500 * 6.5 / 4 to -367.5, all left of
  // the image, so the clipped box is empty.
  auto beside = crossing_wall(4.0);
  for (auto& p : beside) p.point.p_base.y() += 6.0;
  const auto beside_prompts = laser_prompts(beside, forward_camera(), config);
  ASSERT_EQ(beside_prompts.size(), 3u);
  for (const auto& p : beside_prompts) EXPECT_FALSE(p.box.has_value());
}

}  // namespace
}  // namespace ctxmap::perception
