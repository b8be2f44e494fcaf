#include "ctxmap/perception/see_over.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "rect_mask.hpp"

namespace ctxmap::perception {
namespace {

using ctxmap::testing::rect_mask;

ProjectedPoint at(double u, double v) {
  ProjectedPoint p;
  p.pixel = core::Vec2(u, v);
  return p;
}

ProjectedPoint seen(double u, double v, double depth) {
  ProjectedPoint p = at(u, v);
  p.depth = depth;
  return p;
}

// A low pallet (mask 0, its two scan ends at v = 300, 2 m away) and a jack's handle rising behind
// it (mask 1, above the pallet in the image), of which the camera sees one point directly at 3 m.
TEST(SeeOver, KeepsOnlyWhatAnotherMaskShowsAtItsDepthBehindAMaskedOccluder) {
  const std::vector<Mask> masks = {rect_mask(90, 280, 60, 40), rect_mask(100, 200, 30, 40),
                                   rect_mask(300, 100, 40, 40)};
  std::vector<ProjectedPoint> pts = {seen(100, 300, 2.0), seen(140, 300, 2.0),
                                     seen(125, 235, 3.0)};  // the ends; the handle, seen directly
  auto hidden_behind = [&](double u, double v, double depth, int a, int b) {
    ProjectedPoint p = seen(u, v, depth);
    p.kept = false;
    p.behind_surface = true;
    p.occluder = {a, b};
    pts.push_back(p);
    return pts.size() - 1;
  };
  const std::size_t over = hidden_behind(110, 220, 3.2, 0, 1);  // the handle, over the pallet
  const std::size_t own = hidden_behind(120, 290, 3.2, 0, 1);   // on the pallet's own mask
  const std::size_t none = hidden_behind(400, 100, 3.2, 0, 1);  // on no mask
  const std::size_t far = hidden_behind(112, 222, 5.0, 0, 1);   // the handle's mask, 2 m deeper
  const std::size_t near = hidden_behind(114, 224, 2.5, 0, 1);  // nearer than the handle
  const std::size_t both = hidden_behind(110, 225, 3.1, 0, 1);
  pts[both].behind_neighbour = true;  // the image test dropped it too
  // A mask that sees nothing directly and does not rise above the occluder's mask.
  const std::size_t bare = hidden_behind(310, 110, 3.0, 0, 1);
  pts.push_back(seen(500, 400, 2.0));  // an unmasked occluder end
  const std::size_t unmasked = hidden_behind(115, 215, 3.1, 0, static_cast<int>(pts.size()) - 1);
  const std::size_t outside = hidden_behind(115, 230, 3.1, -1, 1);  // an end outside the image
  see_over_occluders(pts, masks, 0.25);
  EXPECT_TRUE(pts[over].kept);
  for (std::size_t i : {own, none, far, near, both, bare, unmasked, outside})
    EXPECT_FALSE(pts[i].kept) << i;
  EXPECT_TRUE(pts[0].kept && pts[1].kept && pts[2].kept);  // visible points stay as they were
}

// A charging station (mask 1) rises behind a pallet jack (mask 0, its scan ends at v = 300): the
// laser hits only the jack, so the station's mask holds no point the camera sees directly, and its
// map points are all hidden by the jack's surface. Right below them in the image the jack's mask
// begins: the camera looks over the jack at the station, and they are kept. Where another mask
// (2, a box on the jack) lies between the point's mask (3) and the occluder, or nothing of the
// occluder lies below (mask 4, beyond the jack's end), the point stays dropped.
TEST(SeeOver, KeepsWhatRisesRightAboveTheOccludersMaskWhenItsMaskSeesNothingDirectly) {
  const std::vector<Mask> masks = {rect_mask(90, 280, 360, 40), rect_mask(95, 150, 80, 125),
                                   rect_mask(400, 240, 40, 35), rect_mask(400, 150, 40, 85),
                                   rect_mask(500, 150, 40, 60)};
  std::vector<ProjectedPoint> pts = {seen(100, 300, 2.0), seen(440, 300, 2.0)};
  auto hidden_behind = [&](double u, double v, double depth) {
    ProjectedPoint p = seen(u, v, depth);
    p.kept = false;
    p.behind_surface = true;
    p.occluder = {0, 1};
    pts.push_back(p);
    return pts.size() - 1;
  };
  const std::size_t station = hidden_behind(120, 200, 3.0);
  const std::size_t station_far = hidden_behind(160, 160, 3.6);  // another face, same mask
  const std::size_t past_box = hidden_behind(420, 200, 3.0);     // the box lies below, not the jack
  const std::size_t beyond = hidden_behind(520, 170, 3.0);       // nothing of the jack below
  std::vector<ProjectedPoint> without = pts;
  see_over_occluders(without, masks, 0.25, false);
  for (std::size_t i : {station, station_far, past_box, beyond}) EXPECT_FALSE(without[i].kept) << i;
  see_over_occluders(pts, masks, 0.25, true);
  EXPECT_TRUE(pts[station].kept);
  EXPECT_TRUE(pts[station_far].kept);
  EXPECT_FALSE(pts[past_box].kept);
  EXPECT_FALSE(pts[beyond].kept);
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
