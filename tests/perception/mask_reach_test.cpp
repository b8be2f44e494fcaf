#include "ctxmap/perception/mask_reach.hpp"

#include <gtest/gtest.h>

#include <numbers>

#include "rect_mask.hpp"

namespace ctxmap::perception {
namespace {

// Camera 1 m above the floor looking straight ahead, f = 320, principal point (319.5, 239.5): the
// floor at distance d ahead shows in row 239.5 + 320 / d.
core::Calibration level_camera() {
  core::Calibration c;
  c.camera = core::CameraModel::from_fov(640, 480, std::numbers::pi / 2);
  c.base_to_camera = {0.0, 0.0, 1.0, 0.0, 0.0, 0.0};
  return c;
}

using ctxmap::testing::rect_mask;

TEST(MaskReach, LowestRowsPerColumn) {
  Mask m = rect_mask(10, 20, 5, 30);            // rows 20..49
  m.bitmap(cv::Rect(12, 60, 1, 3)).setTo(255);  // a lower blob in column 12 only
  m.box = cv::Rect(10, 20, 5, 43);
  const auto rows = lowest_rows(m);
  ASSERT_EQ(rows.size(), 640u);
  EXPECT_EQ(rows[9], -1);
  EXPECT_EQ(rows[10], 49);
  EXPECT_EQ(rows[12], 62);
  EXPECT_EQ(rows[14], 49);
  EXPECT_EQ(rows[15], -1);
  // A box reaching past the image is clipped, and no box means the whole bitmap.
  m.box = cv::Rect(-5, -5, 1000, 1000);
  EXPECT_EQ(lowest_rows(m)[12], 62);
  m.box = cv::Rect();
  EXPECT_EQ(lowest_rows(m)[12], 62);
  EXPECT_EQ(lowest_rows(Mask{}).size(), 0u);
}

// An object whose mask reaches down to the floor 2 m ahead (row 399.5 -> 400): a point 3 m ahead
// is behind it, one on its face or up to the margin behind the face is not.
TEST(MaskReach, APointBehindTheObjectByMoreThanTheMarginIsNotOnIt) {
  const core::Calibration c = level_camera();
  const auto rows = lowest_rows(rect_mask(300, 250, 41, 151));  // rows 250..400
  const MaskReachTest test{0.5, 1};
  EXPECT_TRUE(object_stands_in_front(rows, {3.0, 0.0, 0.12}, c, test));       // floor 2.5: row 368
  EXPECT_FALSE(object_stands_in_front(rows, {2.0, 0.0, 0.12}, c, test));      // its face
  EXPECT_FALSE(object_stands_in_front(rows, {2.4, 0.0, 0.12}, c, test));      // floor 1.9: row 408
  EXPECT_FALSE(object_stands_in_front(rows, {3.0, 0.0, 0.12}, c, {0.0, 1}));  // test disabled
  // The mask holds nothing in the column where the floor in front of this point shows.
  EXPECT_FALSE(object_stands_in_front(rows, {3.0, 1.5, 0.12}, c, test));
}

TEST(MaskReach, ToleranceRowsAndMissingEvidence) {
  const core::Calibration c = level_camera();
  // The floor 0.5 m in front of a point 4.5 m ahead is 4 m ahead: row 319.5, pixel row 320.
  const MaskReachTest test{0.5, 1};
  EXPECT_FALSE(object_stands_in_front(lowest_rows(rect_mask(300, 250, 41, 72)), {4.5, 0, 0.12}, c,
                                      test));  // lowest row 321: within the tolerance
  EXPECT_TRUE(object_stands_in_front(lowest_rows(rect_mask(300, 250, 41, 73)), {4.5, 0, 0.12}, c,
                                     test));  // lowest row 322
  const auto full = lowest_rows(rect_mask(0, 0, 640, 480));
  // The floor 0.3 m in front of a point 1 m ahead shows below the image: no evidence.
  EXPECT_FALSE(object_stands_in_front(full, {1.0, 0.0, 0.12}, c, {0.3, 1}));
  // A point within the margin of the camera, or behind it.
  EXPECT_FALSE(object_stands_in_front(full, {0.4, 0.0, 0.12}, c, test));
  EXPECT_FALSE(object_stands_in_front(full, {-3.0, 0.0, 0.12}, c, test));
}

}  // namespace
}  // namespace ctxmap::perception
