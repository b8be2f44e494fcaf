#include "ctxmap/perception/see_over.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace ctxmap::perception {
namespace {

Mask rect_mask(int x, int y, int w, int h) {
  Mask m;
  m.bitmap = cv::Mat::zeros(480, 640, CV_8UC1);
  m.box = cv::Rect(x, y, w, h);
  m.bitmap(m.box).setTo(255);
  m.area = w * h;
  return m;
}

ProjectedPoint at(double u, double v) {
  ProjectedPoint p;
  p.pixel = core::Vec2(u, v);
  return p;
}

ProjectedPoint hidden_behind(double u, double v, int a, int b) {
  ProjectedPoint p = at(u, v);
  p.kept = false;
  p.behind_surface = true;
  p.occluder = {a, b};
  return p;
}

// A low pallet (mask 0, its two scan ends at v = 300) and a jack's handle rising behind it (mask
// 1, above the pallet in the image).
TEST(SeeOver, KeepsOnlyWhatAnotherMaskShowsBehindAMaskedOccluder) {
  const std::vector<Mask> masks = {rect_mask(90, 280, 60, 40), rect_mask(100, 200, 30, 40)};
  std::vector<ProjectedPoint> pts = {at(100, 300), at(140, 300)};  // the occluder's ends
  pts.push_back(hidden_behind(110, 220, 0, 1));  // on the handle's mask: seen over the pallet
  pts.push_back(hidden_behind(120, 290, 0, 1));  // on the pallet's own mask: hidden by it
  pts.push_back(hidden_behind(400, 100, 0, 1));  // on no mask: nothing says what is there
  ProjectedPoint both = hidden_behind(110, 225, 0, 1);
  both.behind_neighbour = true;  // the image test dropped it too
  pts.push_back(both);
  pts.push_back(at(500, 400));                    // an unmasked occluder end
  pts.push_back(hidden_behind(115, 215, 0, 6));   // on the handle, but its occluder is unmasked
  pts.push_back(hidden_behind(115, 230, -1, 1));  // an occluder end outside the image
  see_over_occluders(pts, masks);
  EXPECT_TRUE(pts[2].kept);
  EXPECT_FALSE(pts[3].kept);
  EXPECT_FALSE(pts[4].kept);
  EXPECT_FALSE(pts[5].kept);
  EXPECT_FALSE(pts[7].kept);
  EXPECT_FALSE(pts[8].kept);
  EXPECT_TRUE(pts[0].kept && pts[1].kept && pts[6].kept);  // visible points stay as they were
}

TEST(SeeOver, MaskAtRoundsToThePixelAndTakesTheFirstMask) {
  const std::vector<Mask> masks = {rect_mask(10, 10, 5, 5), rect_mask(12, 12, 10, 10)};
  EXPECT_EQ(mask_at(masks, core::Vec2(9.6, 10.0)), 0);   // rounds to column 10
  EXPECT_EQ(mask_at(masks, core::Vec2(9.4, 10.0)), -1);  // column 9
  EXPECT_EQ(mask_at(masks, core::Vec2(13.0, 13.0)), 0);  // in both: the first
  EXPECT_EQ(mask_at(masks, core::Vec2(20.0, 20.0)), 1);
  EXPECT_EQ(mask_at(masks, core::Vec2(-3.0, 700.0)), -1);
}

}  // namespace
}  // namespace ctxmap::perception
