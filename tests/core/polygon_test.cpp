#include "ctxmap/core/polygon.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace ctxmap::core {
namespace {

TEST(Polygon, BoxCanonicalYawAndDegenerateSets) {
  // An axis-aligned 1 (x) by 3 (y) rectangle: yaw folds to 0, size along x first.
  const auto box = min_area_box({{0, 0}, {1, 0}, {1, 3}, {0, 3}});
  EXPECT_NEAR(box.yaw, 0.0, 1e-12);
  EXPECT_NEAR(box.size.x(), 1.0, 1e-12);
  EXPECT_NEAR(box.size.y(), 3.0, 1e-12);
  EXPECT_NEAR((box.center - core::Vec2(0.5, 1.5)).norm(), 0.0, 1e-12);
  const auto one = min_area_box({{2, 2}, {2, 2}});
  EXPECT_EQ(one.center, core::Vec2(2, 2));
  EXPECT_EQ(one.size, core::Vec2(0, 0));
  const auto seg = min_area_box({{0, 0}, {1, 1}, {2, 2}});
  EXPECT_NEAR(seg.size.norm(), std::sqrt(8.0), 1e-12);
  EXPECT_EQ(convex_hull({{0, 0}, {1, 1}, {2, 2}}).size(), 2u);
  EXPECT_TRUE(min_area_box({}).size.isZero());
}

TEST(Polygon, HullDropsInteriorCollinearAndDuplicatePoints) {
  const auto hull = convex_hull({{0, 0}, {2, 0}, {1, 0}, {2, 2}, {0, 2}, {1, 1}, {0, 0}, {2, 1}});
  ASSERT_EQ(hull.size(), 4u);
  EXPECT_EQ(hull[0], Vec2(0, 0));  // counter-clockwise from the lowest x (then y)
  EXPECT_EQ(hull[1], Vec2(2, 0));
  EXPECT_EQ(hull[2], Vec2(2, 2));
  EXPECT_EQ(hull[3], Vec2(0, 2));
}

TEST(Polygon, RotatedRectangleBox) {
  // A 4 x 1 rectangle turned by 30 degrees about (1, 2).
  const double yaw = std::numbers::pi / 6;
  const Vec2 u(std::cos(yaw), std::sin(yaw)), v(-u.y(), u.x()), c(1, 2);
  std::vector<Vec2> pts;
  for (double a : {-2.0, 2.0})
    for (double b : {-0.5, 0.5}) pts.push_back(c + a * u + b * v);
  pts.push_back(c);  // inside
  const OrientedBox box = min_area_box(pts);
  EXPECT_NEAR(box.yaw, yaw, 1e-9);
  EXPECT_NEAR(box.size.x(), 4.0, 1e-9);
  EXPECT_NEAR(box.size.y(), 1.0, 1e-9);
  EXPECT_NEAR((box.center - c).norm(), 0.0, 1e-9);
}

TEST(Polygon, InsideCountsTheBoundaryAndHonoursTheTolerance) {
  const std::vector<Vec2> square = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  EXPECT_TRUE(in_convex_polygon(square, {0.5, 0.5}));
  EXPECT_TRUE(in_convex_polygon(square, {1.0, 0.5}));  // on an edge
  EXPECT_TRUE(in_convex_polygon(square, {0.0, 0.0}));  // a vertex
  EXPECT_FALSE(in_convex_polygon(square, {1.001, 0.5}));
  EXPECT_TRUE(in_convex_polygon(square, {1.001, 0.5}, 0.01));     // cross product 0.001
  EXPECT_FALSE(in_convex_polygon({{0, 0}, {1, 0}}, {0.5, 0.0}));  // not a polygon
}

}  // namespace
}  // namespace ctxmap::core
