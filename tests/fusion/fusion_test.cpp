#include "ctxmap/fusion/fusion.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "ctxmap/core/error.hpp"

namespace ctxmap::fusion {
namespace {

using association::cell_key;

constexpr double kRes = 0.1;

// The centre of cell (cx, cy) at kRes.
core::Vec2 centre(int cx, int cy) {
  return {(cx + 0.5) * kRes, (cy + 0.5) * kRes};
}

ObjectLabel object(int instance, const std::string& cls, int views,
                   std::vector<std::pair<int, int>> cells,
                   core::Movability m = core::Movability::kMovable) {
  ObjectLabel o;
  o.instance = instance;
  o.class_name = cls;
  o.views = views;
  o.movability = m;
  for (auto [x, y] : cells) o.footprint.push_back(cell_key(x, y));
  std::sort(o.footprint.begin(), o.footprint.end());
  return o;
}

TEST(Fuse, ExactCellToleranceAndUnlabeled) {
  const std::vector<ObjectLabel> objects = {
      object(3, "box", 2, {{0, 0}, {1, 0}}),
      object(5, "shelf", 4, {{10, 10}}, core::Movability::kImmovable)};
  const std::vector<core::Vec2> pts = {centre(1, 0), centre(10, 10), centre(2, 0),  centre(11, 11),
                                       centre(3, 0), centre(-1, -1), centre(20, 20)};
  const auto out = fuse(pts, objects, kRes, 1);
  ASSERT_EQ(out.size(), pts.size());
  EXPECT_EQ(out[0].instance, 3);
  EXPECT_EQ(out[0].class_name, "box");
  EXPECT_EQ(out[0].movability, core::Movability::kMovable);
  EXPECT_EQ(out[1].instance, 5);
  EXPECT_EQ(out[1].movability, core::Movability::kImmovable);
  EXPECT_EQ(out[2].instance, 3);  // one cell beside the footprint
  EXPECT_EQ(out[3].instance, 5);  // diagonal neighbour: Chebyshev distance 1
  EXPECT_EQ(out[5].instance, 3);
  for (int i : {4, 6}) {  // two cells away, far away
    EXPECT_EQ(out[i].instance, 0) << i;
    EXPECT_EQ(out[i].class_name, kUnlabeled);
    EXPECT_EQ(out[i].movability, core::Movability::kUnknown);
  }
  EXPECT_EQ(out[0].p, pts[0]);
  // Without tolerance only exact cells count; with 2 the point two cells away joins.
  EXPECT_EQ(fuse(pts, objects, kRes, 0)[2].instance, 0);
  EXPECT_EQ(fuse(pts, objects, kRes, 2)[4].instance, 3);
}

TEST(Fuse, NearestCellWinsWithinTolerance) {
  // Point in cell (5, 0) near its left edge: object 1 holds (4, 0) (touching), object 2 holds
  // (6, 0) (a cell width away); object 2's more views must not beat distance.
  const std::vector<ObjectLabel> objects = {object(1, "a", 1, {{4, 0}}),
                                            object(2, "b", 9, {{6, 0}})};
  const auto out = fuse({{5 * kRes + 0.01, 0.05}, {6 * kRes - 0.01, 0.05}}, objects, kRes, 1);
  EXPECT_EQ(out[0].instance, 1);
  EXPECT_EQ(out[1].instance, 2);
}

TEST(Fuse, TieGoesToMoreViewsThenSmallerInstance) {
  // Both objects hold cell (0, 0).
  const auto more_views =
      fuse({centre(0, 0)}, {object(2, "a", 1, {{0, 0}}), object(7, "b", 3, {{0, 0}})}, kRes);
  EXPECT_EQ(more_views[0].instance, 7);
  const auto fewer_first =
      fuse({centre(0, 0)}, {object(7, "b", 3, {{0, 0}}), object(2, "a", 1, {{0, 0}})}, kRes);
  EXPECT_EQ(fewer_first[0].instance, 7);  // input order does not matter
  for (bool swap : {false, true}) {
    std::vector<ObjectLabel> objs = {object(9, "b", 2, {{0, 0}}), object(4, "a", 2, {{0, 0}})};
    if (swap) std::swap(objs[0], objs[1]);
    EXPECT_EQ(fuse({centre(0, 0)}, objs, kRes)[0].instance, 4) << swap;
  }
  // The same rule among equally near cells within the tolerance: (1, 0) and (-1, 0) are both
  // one cell from the point at the centre of (0, 0).
  for (bool swap : {false, true}) {
    std::vector<ObjectLabel> objs = {object(9, "b", 5, {{1, 0}}), object(4, "a", 2, {{-1, 0}})};
    if (swap) std::swap(objs[0], objs[1]);
    EXPECT_EQ(fuse({centre(0, 0)}, objs, kRes)[0].instance, 9) << swap;
  }
}

ObjectLabel with_hits(ObjectLabel o, std::vector<std::pair<std::pair<int, int>, int>> hits) {
  for (auto [cell, n] : hits) o.cell_hits.emplace_back(cell_key(cell.first, cell.second), n);
  std::sort(o.cell_hits.begin(), o.cell_hits.end());
  return o;
}

// A load seen in 40 views hit cell (0, 0) in 6 of them (a mask edge bleeding onto its carrier);
// the carrier's 2 views hit it both times. Cell (1, 0) the load hit 30 times, the carrier once.
// Cell (2, 0) a third object seen in 50 views holds only through its hull filling (no hits): the
// load, which saw it once, keeps it, where the view count would give it to the third object.
TEST(Fuse, ShareOfViewsDecidesContestedCells) {
  const ObjectLabel load = with_hits(object(1, "pallet", 40, {{0, 0}, {1, 0}, {2, 0}}),
                                     {{{0, 0}, 6}, {{1, 0}, 30}, {{2, 0}, 1}});
  const ObjectLabel carrier =
      with_hits(object(2, "pallet jack", 2, {{0, 0}, {1, 0}}), {{{0, 0}, 2}, {{1, 0}, 1}});
  const ObjectLabel filler = object(3, "box", 50, {{2, 0}});
  const std::vector<core::Vec2> pts = {centre(0, 0), centre(1, 0), centre(2, 0)};
  for (bool swap : {false, true}) {
    std::vector<ObjectLabel> objs = {load, carrier, filler};
    if (swap) std::reverse(objs.begin(), objs.end());
    const auto share = fuse(pts, objs, kRes, 0, CellOwner::kShare);
    EXPECT_EQ(share[0].instance, 2) << swap;  // 2 / 2 against 6 / 40
    EXPECT_EQ(share[1].instance, 1) << swap;  // 30 / 40 against 1 / 2
    EXPECT_EQ(share[2].instance, 1) << swap;  // 1 / 40 against 0 / 50
    const auto views = fuse(pts, objs, kRes, 0, CellOwner::kViews);
    EXPECT_EQ(views[0].instance, 1) << swap;
    EXPECT_EQ(views[2].instance, 3) << swap;
  }
  // Equal shares (1 / 2 and 20 / 40) fall back to the views, then the instance id.
  const auto tie = fuse({centre(0, 0)},
                        {with_hits(object(5, "a", 2, {{0, 0}}), {{{0, 0}, 1}}),
                         with_hits(object(6, "b", 40, {{0, 0}}), {{{0, 0}, 20}})},
                        kRes, 0, CellOwner::kShare);
  EXPECT_EQ(tie[0].instance, 6);
  EXPECT_EQ(parse_cell_owner("share"), CellOwner::kShare);
  EXPECT_EQ(parse_cell_owner("views"), CellOwner::kViews);
  EXPECT_THROW(parse_cell_owner("most"), core::Error);
}

TEST(Fuse, NegativeCoordinatesUseFloor) {
  const auto out = fuse({{-0.05, -0.05}, {0.05, 0.05}}, {object(1, "a", 1, {{-1, -1}})}, kRes, 0);
  EXPECT_EQ(out[0].instance, 1);
  EXPECT_EQ(out[1].instance, 0);
}

TEST(Fuse, RejectsBadArguments) {
  EXPECT_THROW(fuse({}, {}, 0.0), core::Error);
  EXPECT_THROW(fuse({}, {}, 0.1, -1), core::Error);
  EXPECT_TRUE(fuse({}, {}, 0.1).empty());
}

TEST(Summaries, RectangleOfPoints) {
  // A 2 x 1 m grid of points rotated by 30 degrees around (5, 3).
  const double yaw = std::numbers::pi / 6;
  const core::Vec2 u(std::cos(yaw), std::sin(yaw)), v(-u.y(), u.x()), c(5, 3);
  std::vector<SemanticPoint> pts;
  for (int i = 0; i <= 20; ++i)
    for (int j = 0; j <= 10; ++j) {
      SemanticPoint p;
      p.p = c + u * (-1.0 + 0.1 * i) + v * (-0.5 + 0.1 * j);
      p.instance = 4;
      p.class_name = "pallet";
      pts.push_back(p);
    }
  pts.push_back(SemanticPoint{{100, 100}});  // unlabeled: belongs to no summary
  ObjectLabel o = object(4, "pallet", 3, {{50, 30}});
  o.explanation = "on the floor";
  const auto s = summarize_objects(pts, {o, object(8, "box", 1, {{0, 0}, {1, 0}, {0, 1}})}, kRes);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].instance, 4);
  EXPECT_EQ(s[0].points, 21 * 11);
  EXPECT_EQ(s[0].views, 3);
  EXPECT_EQ(s[0].explanation, "on the floor");
  EXPECT_NEAR((s[0].centroid - c).norm(), 0.0, 1e-9);
  ASSERT_EQ(s[0].footprint_polygon.size(), 4u);  // edge points are collinear and dropped
  double area = 0;
  const auto& h = s[0].footprint_polygon;
  for (std::size_t i = 0; i < h.size(); ++i) {
    const auto& a = h[i];
    const auto& b = h[(i + 1) % h.size()];
    area += a.x() * b.y() - a.y() * b.x();
  }
  EXPECT_NEAR(area / 2, 2.0, 1e-9);  // positive: counter-clockwise
  EXPECT_NEAR((s[0].box.center - c).norm(), 0.0, 1e-9);
  EXPECT_NEAR(s[0].box.size.x(), 2.0, 1e-9);
  EXPECT_NEAR(s[0].box.size.y(), 1.0, 1e-9);
  EXPECT_NEAR(s[0].box.yaw, yaw, 1e-9);

  // No points: geometry from the footprint cells' centres.
  EXPECT_EQ(s[1].points, 0);
  EXPECT_NEAR((s[1].centroid - core::Vec2(0.05 + 0.1 / 3, 0.05 + 0.1 / 3)).norm(), 0, 1e-12);
  EXPECT_EQ(s[1].footprint_polygon.size(), 3u);
}

TEST(ClassColor, StableAndDistinctForTheOntology) {
  EXPECT_EQ(class_color("pallet"), class_color("pallet"));
  const std::vector<std::string> names = {"shelf",
                                          "charging station",
                                          "transfer station",
                                          "conveyor",
                                          "barrier",
                                          "pallet",
                                          "box",
                                          "container",
                                          "pallet jack",
                                          "forklift",
                                          "tool cabinet",
                                          "amr",
                                          "person",
                                          "wall",
                                          "human"};
  for (std::size_t i = 0; i < names.size(); ++i)
    for (std::size_t j = i + 1; j < names.size(); ++j)
      EXPECT_FALSE(class_color(names[i]) == class_color(names[j])) << names[i] << " " << names[j];
  for (const auto& n : names) EXPECT_FALSE(class_color(n) == class_color(kUnlabeled)) << n;
}

}  // namespace
}  // namespace ctxmap::fusion
