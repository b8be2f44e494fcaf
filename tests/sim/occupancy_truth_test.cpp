#include "ctxmap/sim/occupancy_truth.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "ctxmap/sim/scene.hpp"
#include "ctxmap/sim/world.hpp"

namespace ctxmap::sim {
namespace {

World world_with(const std::string& objects) {
  return World(parse_scene("name: t\nhall: {size_x: 10.0, size_y: 8.0, height: 3.0}\nobjects:\n" +
                               objects + "route: {waypoints: [{x: 1, y: 1}, {x: 2, y: 1}]}\n",
                           "test.yaml"));
}

int count(const cv::Mat& m) {
  return cv::countNonZero(m);
}

TEST(OccupancyTruth, BoxCoversExactlyItsCells) {
  // x in [4.5, 5.5], y in [1.75, 2.25], z in [0, 1]: on cell borders of a 5 cm grid at (4, 1).
  const World w = world_with(
      "  - {id: 1, class: box, movability: movable, pose: {x: 5.0, y: 2.0},"
      " parts: [{shape: box, size: [1.0, 0.5, 1.0], pose: {z: 0.5}}]}\n");
  const cv::Mat t = true_occupancy(w, 0.12, 0.12, 4.0, 1.0, 0.05, 40, 30);
  ASSERT_EQ(t.size(), cv::Size(40, 30));
  ASSERT_EQ(t.type(), CV_8UC1);
  for (int cy = 0; cy < 30; ++cy)
    for (int cx = 0; cx < 40; ++cx) {
      const bool inside = cx >= 10 && cx < 30 && cy >= 15 && cy < 25;
      EXPECT_EQ(t.at<std::uint8_t>(cy, cx) != 0, inside) << cx << "," << cy;
    }
}

TEST(OccupancyTruth, OnlyWhatCrossesTheScanHeights) {
  const World w = world_with(
      "  - {id: 1, class: shelf, movability: immovable, pose: {x: 5.0, y: 2.0},"
      " parts: [{shape: box, size: [1.0, 0.5, 1.0], pose: {z: 1.5}}]}\n");
  EXPECT_EQ(count(true_occupancy(w, 0.12, 0.12, 4.0, 1.0, 0.05, 40, 30)), 0);
  // A column reaching up to the box does see it.
  EXPECT_EQ(count(true_occupancy(w, 0.12, 1.2, 4.0, 1.0, 0.05, 40, 30)), 200);
  // Floor and ceiling never count, walls do: the west wall spans x in [-0.3, 0].
  const cv::Mat walls = true_occupancy(w, 0.12, 0.12, -1.0, 1.0, 0.05, 40, 10);
  for (int cx = 0; cx < 40; ++cx) {
    const bool wall = cx >= 14 && cx < 20;
    EXPECT_EQ(walls.at<std::uint8_t>(5, cx) != 0, wall) << cx;
  }
}

TEST(OccupancyTruth, RotatedBoxAndCylinder) {
  const World w = world_with(
      "  - {id: 1, class: box, movability: movable, pose: {x: 3.0, y: 3.0, yaw: 0.7853981634},"
      " parts: [{shape: box, size: [1.0, 1.0, 0.5], pose: {z: 0.25}}]}\n"
      "  - {id: 2, class: pillar, movability: immovable, pose: {x: 6.0, y: 3.0},"
      " parts: [{shape: cylinder, size: [0.6, 0.6, 2.0], pose: {z: 1.0}}]}\n"
      "  - {id: 3, class: ball, movability: movable, pose: {x: 8.0, y: 3.0},"
      " parts: [{shape: sphere, radius: 0.3, pose: {z: 0.2}}]}\n");
  const double res = 0.05;
  const cv::Mat t = true_occupancy(w, 0.12, 0.12, 0.0, 0.0, res, 200, 160);
  auto cells_near = [&](double x, double y, double r) {
    int n = 0;
    for (int cy = 0; cy < t.rows; ++cy)
      for (int cx = 0; cx < t.cols; ++cx)
        if (t.at<std::uint8_t>(cy, cx) &&
            std::hypot((cx + 0.5) * res - x, (cy + 0.5) * res - y) < r)
          ++n;
    return n;
  };
  // Covered area: between the solid's cross-section and that plus one ring of border cells.
  const int box = cells_near(3.0, 3.0, 1.0);
  EXPECT_GE(box, 1.0 / (res * res));
  EXPECT_LE(box, (1.0 + 4 * 1.0 * res * std::sqrt(2.0)) / (res * res));
  const double pr2 = std::numbers::pi * 0.3 * 0.3;
  const int cyl = cells_near(6.0, 3.0, 0.6);
  EXPECT_GE(cyl, pr2 / (res * res));
  EXPECT_LE(cyl, (pr2 + 2 * std::numbers::pi * 0.3 * res * std::sqrt(2.0)) / (res * res));
  // The sphere (centre z 0.2) cut at z = 0.12: radius sqrt(0.09 - 0.0064).
  const double sr2 = std::numbers::pi * (0.09 - 0.0064);
  const int sph = cells_near(8.0, 3.0, 0.6);
  EXPECT_GE(sph, sr2 / (res * res));
  EXPECT_LE(sph, (sr2 + 2 * std::numbers::pi * 0.29 * res * std::sqrt(2.0)) / (res * res));
  // Nothing else inside the hall.
  EXPECT_EQ(count(t(cv::Rect(10, 10, 180, 140))), box + cyl + sph);
}

}  // namespace
}  // namespace ctxmap::sim
