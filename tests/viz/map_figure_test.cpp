#include "ctxmap/viz/map_figure.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "temp_dir.hpp"

namespace ctxmap::viz {
namespace {

TEST(MapFigure, DrawsGridTrajectoriesAndLegend) {
  // A 4 x 3 m grid: free inside, an occupied wall along y = 2.5 m, the rest unknown.
  slam::OccupancyGrid g(0.0, 0.0, 0.05, 80, 60);
  for (int cy = 0; cy < 60; ++cy)
    for (int cx = 0; cx < 80; ++cx) {
      const std::size_t i = g.index(cx, cy);
      if (cy >= 50) continue;
      g.observed_data()[i] = 1;
      g.log_odds_data()[i] = cy == 49 ? 3.0f : -2.0f;
    }
  core::Trajectory a, b;
  for (int i = 0; i <= 10; ++i) {
    a.push_back({i, 0, {0.5 + 0.3 * i, 1.0, 0.0}});
    b.push_back({i, 0, {0.5 + 0.3 * i, 1.5, 0.0}});
  }
  MapFigureOptions opt;
  opt.pixels_per_metre = 50;
  opt.title = "test map";
  const cv::Mat img = render_map_figure(g, a, opt, &b);
  ASSERT_EQ(img.type(), CV_8UC3);
  EXPECT_EQ(img.rows, 190);  // 150 map rows, the legend needs more
  EXPECT_GT(img.cols, 200);
  auto px = [&](double x, double y) {
    return img.at<cv::Vec3b>(static_cast<int>((3.0 - y) * 50), static_cast<int>(x * 50));
  };
  EXPECT_EQ(px(3.5, 2.47), cv::Vec3b(0, 0, 0));       // wall
  EXPECT_EQ(px(3.5, 0.3), cv::Vec3b(254, 254, 254));  // free
  EXPECT_EQ(px(3.5, 2.8), cv::Vec3b(205, 205, 205));  // unknown
  const cv::Vec3b on_a = px(2.0, 1.0), on_b = px(2.0, 1.5);
  EXPECT_GT(on_a[1], on_a[0] + 50);  // green
  EXPECT_GT(on_b[2], on_b[0] + 50);  // red-orange

  const ctxmap::testing::TempDir tmp("map-figure");
  const auto path = tmp / "map.png";
  write_png(path, img);
  const cv::Mat back = cv::imread(path.string());
  ASSERT_EQ(back.size(), img.size());
  EXPECT_EQ(cv::norm(back, img, cv::NORM_INF), 0.0);
}

}  // namespace
}  // namespace ctxmap::viz
