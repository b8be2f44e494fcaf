#include "ctxmap/reasoning/view_selection.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>
#include <vector>

#include "ctxmap/core/config_fields.hpp"
#include "ctxmap/core/error.hpp"

namespace ctxmap::reasoning {
namespace {

const core::Vec2 kCentre(5.0, 3.0);

ViewCandidate at_angle(int id, double degrees, int area, double score = 0.9) {
  const double a = degrees * std::numbers::pi / 180.0;
  ViewCandidate c;
  c.observation = id;
  c.frame = 10 * id;
  c.mask = 0;
  c.mask_area = area;
  c.viewpoint = kCentre + 2.5 * core::Vec2(std::cos(a), std::sin(a));
  c.object_centre = kCentre;
  c.mask_score = score;
  return c;
}

// 24 views every 15 degrees around the object, the largest masks all near 0 degrees, as when a
// robot drives past one side of an object slowly and the other sides quickly.
std::vector<ViewCandidate> ring() {
  std::vector<ViewCandidate> v;
  for (int i = 0; i < 24; ++i) {
    const int from_zero = std::min(i, 24 - i);  // steps from 0 degrees
    v.push_back(at_angle(i, 15.0 * i, 5000 - 150 * from_zero));
  }
  return v;
}

double bearing_deg(const ViewCandidate& c) {
  const core::Vec2 d = c.viewpoint - c.object_centre;
  return std::atan2(d.y(), d.x()) * 180.0 / std::numbers::pi;
}

double angle_deg(double a, double b) {
  const double d = std::fabs(std::remainder(a - b, 360.0));
  return d;
}

TEST(ViewSelection, SinglePicksTheLargestMask) {
  ViewSelectionConfig c;
  c.views = "single";
  std::vector<ViewCandidate> v = {at_angle(0, 0, 800), at_angle(1, 90, 3000),
                                  at_angle(2, 180, 1200)};
  EXPECT_EQ(select_views(v, c), std::vector<std::size_t>{1});
}

TEST(ViewSelection, SingleBreaksTiesByScoreThenObservationId) {
  ViewSelectionConfig c;
  c.views = "single";
  std::vector<ViewCandidate> v = {at_angle(7, 0, 1000, 0.5), at_angle(3, 90, 1000, 0.8),
                                  at_angle(5, 180, 1000, 0.8)};
  EXPECT_EQ(select_views(v, c), std::vector<std::size_t>{1});
  v[1].mask_score = 0.5;
  v[2].mask_score = 0.5;
  EXPECT_EQ(select_views(v, c), std::vector<std::size_t>{1});  // id 3 < 5 < 7
}

TEST(ViewSelection, MultiStartsWithTheLargestAndSpreadsAroundTheObject) {
  const std::vector<ViewCandidate> v = ring();
  const ViewSelectionConfig c;  // multi, 4 views
  const std::vector<std::size_t> chosen = select_views(v, c);
  ASSERT_EQ(chosen.size(), 4u);
  EXPECT_EQ(chosen.front(), 0u);
  EXPECT_EQ(std::set<std::size_t>(chosen.begin(), chosen.end()).size(), 4u);
  // Not four neighbours: every pair of chosen bearings is far apart.
  double nearest = 360;
  for (std::size_t a = 0; a < chosen.size(); ++a)
    for (std::size_t b = a + 1; b < chosen.size(); ++b)
      nearest = std::min(nearest, angle_deg(bearing_deg(v[chosen[a]]), bearing_deg(v[chosen[b]])));
  EXPECT_GE(nearest, 60.0);
  // The second view is from the far side.
  EXPECT_NEAR(angle_deg(bearing_deg(v[chosen[1]]), 0.0), 180.0, 1e-6);
}

TEST(ViewSelection, MultiPrefersALargerMaskAtASimilarSpread) {
  // Two candidates opposite the first view, one with a much smaller mask.
  std::vector<ViewCandidate> v = {at_angle(0, 0, 5000), at_angle(1, 180, 600),
                                  at_angle(2, 165, 4000)};
  ViewSelectionConfig c;
  c.max_views = 2;
  EXPECT_EQ(select_views(v, c), (std::vector<std::size_t>{0, 2}));
}

TEST(ViewSelection, RespectsMaxViews) {
  const std::vector<ViewCandidate> v = ring();
  ViewSelectionConfig c;
  for (int n : {1, 2, 3, 6}) {
    c.max_views = n;
    EXPECT_EQ(select_views(v, c).size(), static_cast<std::size_t>(n));
  }
  c.max_views = 100;
  EXPECT_EQ(select_views(v, c).size(), v.size());
  EXPECT_TRUE(select_views({}, c).empty());
}

TEST(ViewSelection, SkipsSmallMasksUnlessNoneIsLargeEnough) {
  std::vector<ViewCandidate> v = {at_angle(0, 0, 5000), at_angle(1, 180, 300), at_angle(2, 90, 450),
                                  at_angle(3, 270, 100)};
  ViewSelectionConfig c;  // min_mask_area 400
  EXPECT_EQ(select_views(v, c), (std::vector<std::size_t>{0, 2}));
  // None reaches the minimum: all take part rather than the object getting no view.
  for (auto& x : v) x.mask_area = std::min(x.mask_area, 350);
  const std::vector<std::size_t> chosen = select_views(v, c);
  EXPECT_EQ(chosen.size(), 4u);
  c.views = "single";
  v[3].mask_area = 360;
  EXPECT_EQ(select_views(v, c), std::vector<std::size_t>{3});
}

TEST(ViewSelection, UnknownViewpointsComeLast) {
  std::vector<ViewCandidate> v = {at_angle(0, 0, 5000), at_angle(1, 90, 4900),
                                  at_angle(2, 180, 800)};
  v[1].viewpoint = core::Vec2(std::nan(""), std::nan(""));
  ViewSelectionConfig c;
  EXPECT_EQ(select_views(v, c), (std::vector<std::size_t>{0, 2, 1}));
}

TEST(ViewSelection, DeterministicWhateverTheInputOrder) {
  std::vector<ViewCandidate> v = ring();
  // Equal areas everywhere make every step a tie.
  for (auto& x : v) x.mask_area = 1000;
  const ViewSelectionConfig c;
  const std::vector<std::size_t> first = select_views(v, c);
  EXPECT_EQ(select_views(v, c), first);
  std::vector<int> ids;
  for (std::size_t i : first) ids.push_back(v[i].observation);
  std::vector<ViewCandidate> reversed(v.rbegin(), v.rend());
  std::vector<int> ids_reversed;
  for (std::size_t i : select_views(reversed, c)) ids_reversed.push_back(reversed[i].observation);
  EXPECT_EQ(ids_reversed, ids);
  EXPECT_EQ(ids.front(), 0);  // smallest id wins the tie
}

TEST(ViewSelection, ConfigReadsTheChoice) {
  ViewSelectionConfig c;
  core::read_yaml(YAML::Load("{views: single, max_views: 2}"), c, "test.yaml");
  EXPECT_EQ(c.views, "single");
  EXPECT_EQ(c.max_views, 2);
  EXPECT_THROW(core::read_yaml(YAML::Load("{views: all}"), c, "test.yaml"), core::Error);
  EXPECT_NE(core::describe_defaults(ViewSelectionConfig{}).find("views: multi"), std::string::npos);
}

TEST(ViewSelection, BadConfigNamesTheField) {
  ViewSelectionConfig c;
  c.views = "all";
  try {
    select_views(ring(), c);
    ADD_FAILURE() << "no error";
  } catch (const core::Error& e) {
    EXPECT_EQ(e.location().field, "views");
  }
  c = {};
  c.max_views = 0;
  EXPECT_THROW(select_views(ring(), c), core::Error);
}

}  // namespace
}  // namespace ctxmap::reasoning
