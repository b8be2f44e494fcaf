#include "ctxmap/viz/semantic_figure.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <opencv2/imgproc.hpp>

#include "ctxmap/viz/map_figure.hpp"

namespace ctxmap::viz {
namespace {

// A 6 x 4 m map_server grid at 5 cm: free inside, a wall along the top, unknown outside a 0.5 m
// margin; origin (-1, -1).
io::MapServerMap grid() {
  io::MapServerMap m;
  m.resolution = 0.05;
  m.origin = {-1.0, -1.0, 0.0};
  m.image = cv::Mat(80, 120, CV_8UC1, cv::Scalar(205));
  m.image(cv::Rect(10, 10, 100, 60)).setTo(254);
  m.image(cv::Rect(10, 10, 100, 2)).setTo(0);
  return m;
}

fusion::SemanticPoint point(double x, double y, const std::string& cls, int inst,
                            core::Movability m) {
  fusion::SemanticPoint p;
  p.p = {x, y};
  p.class_name = cls;
  p.instance = inst;
  p.movability = m;
  return p;
}

std::vector<fusion::SemanticPoint> points() {
  std::vector<fusion::SemanticPoint> pts;
  for (int i = 0; i < 10; ++i) {
    pts.push_back(point(0.5 + 0.05 * i, 0.5, "pallet", 1, core::Movability::kMovable));
    pts.push_back(point(3.0, 0.2 + 0.05 * i, "forklift", 2, core::Movability::kMobile));
    pts.push_back(point(-0.4 + 0.3 * i, 2.4, "shelf", 3, core::Movability::kImmovable));
    pts.push_back(point(4.5, 0.5 + 0.1 * i, fusion::kUnlabeled, 0, core::Movability::kUnknown));
  }
  return pts;
}

constexpr double kScale = 50.0;

cv::Vec3b at(const cv::Mat& img, double x, double y, int rows_above = 0) {
  const double top = -1.0 + 80 * 0.05;
  return img.at<cv::Vec3b>(rows_above + static_cast<int>(std::floor((top - y) * kScale)),
                           static_cast<int>(std::floor((x + 1.0) * kScale)));
}

cv::Vec3b bgr(const cv::Scalar& s) {
  return {static_cast<uchar>(s[0]), static_cast<uchar>(s[1]), static_cast<uchar>(s[2])};
}

SemanticFigureOptions options() {
  SemanticFigureOptions o;
  o.pixels_per_metre = kScale;
  return o;
}

TEST(SemanticFigure, SizesAndPointColours) {
  const auto pts = points();
  const cv::Mat sem = render_semantic_map(grid(), pts, options());
  ASSERT_EQ(sem.type(), CV_8UC3);
  EXPECT_GE(sem.rows, 200);  // the map's 4 m at 50 px/m
  EXPECT_GT(sem.cols, 300);  // map plus legend
  EXPECT_EQ(at(sem, 0.5, 0.5), bgr(class_color_bgr("pallet")));
  EXPECT_EQ(at(sem, 3.0, 0.3), bgr(class_color_bgr("forklift")));
  EXPECT_EQ(at(sem, 4.5, 0.5), bgr(class_color_bgr(fusion::kUnlabeled)));
  EXPECT_EQ(at(sem, 2.0, 1.5), cv::Vec3b(255, 255, 255));  // free cell
  const cv::Vec3b unknown = at(sem, 4.9, -0.9), wall = at(sem, 2.0, 2.45);
  EXPECT_EQ(unknown[0], unknown[1]);
  EXPECT_LT(unknown[0], 255);
  EXPECT_LT(wall[0], unknown[0]);  // occupied darker than unknown, both light
  EXPECT_GT(wall[0], 120);

  const cv::Mat mov = render_movability_map(grid(), pts, options());
  EXPECT_EQ(mov.size(), sem.size());
  EXPECT_EQ(at(mov, 0.5, 0.5), bgr(movability_point_color(core::Movability::kMovable)));
  EXPECT_EQ(at(mov, 3.0, 0.3), bgr(movability_point_color(core::Movability::kMobile)));
  EXPECT_EQ(at(mov, 0.2, 2.4), bgr(movability_point_color(core::Movability::kImmovable)));
  EXPECT_EQ(at(mov, 4.5, 0.5), bgr(movability_point_color(core::Movability::kUnknown)));

  // A title adds a band above; the map moves down by it.
  SemanticFigureOptions titled = options();
  titled.title = "semantic map";
  const cv::Mat t = render_semantic_map(grid(), pts, titled);
  const int band = t.rows - sem.rows;
  EXPECT_GT(band, 0);
  EXPECT_EQ(at(t, 0.5, 0.5, band), bgr(class_color_bgr("pallet")));

  // Default scale: the map part is about 1000 px wide whatever the grid's size.
  EXPECT_NEAR(semantic_figure_scale(grid(), {}) * 6.0, 1000.0, 1e-6);
  const cv::Mat big = render_semantic_map(grid(), pts);
  EXPECT_GE(big.cols, 800 + 100);
  EXPECT_LE(big.cols, 1200 + 300);
}

TEST(SemanticFigure, AbsentClassesAreMarkedInTheLegend) {
  const auto pts = points();
  const cv::Mat plain = render_semantic_map(grid(), pts, options());
  SemanticFigureOptions o = options();
  o.absent_from_gt = {"forklift"};
  const cv::Mat marked = render_semantic_map(grid(), pts, o);
  ASSERT_EQ(plain.cols, marked.cols);
  EXPECT_GE(marked.rows, plain.rows);  // the footnote may lengthen the legend
  const int map_cols = static_cast<int>(std::lround(120 * 0.05 * kScale));
  const cv::Rect common(0, 0, plain.cols, plain.rows);
  cv::Mat diff;
  cv::absdiff(plain, marked(common), diff);
  cv::cvtColor(diff, diff, cv::COLOR_BGR2GRAY);
  // The map is the same; only the legend column changes (the '*' and its footnote).
  EXPECT_EQ(cv::countNonZero(diff(cv::Rect(0, 0, map_cols, plain.rows))), 0);
  EXPECT_GT(cv::countNonZero(diff(cv::Rect(map_cols, 0, plain.cols - map_cols, plain.rows))), 20);
}

TEST(SemanticFigure, WrongObjectsAreBoxedInRed) {
  const auto pts = points();
  SemanticFigureOptions o = options();
  o.wrong_instances = {1};
  const cv::Mat img = render_semantic_map(grid(), pts, o);
  const cv::Mat plain = render_semantic_map(grid(), pts, options());
  const cv::Vec3b red(0, 0, 255);
  auto red_in = [&](const cv::Mat& m, double x0, double y0, double x1, double y1) {
    int n = 0;
    const double top = 3.0;
    const cv::Rect r(static_cast<int>((x0 + 1) * kScale), static_cast<int>((top - y1) * kScale),
                     static_cast<int>((x1 - x0) * kScale), static_cast<int>((y1 - y0) * kScale));
    for (int y = r.y; y < r.y + r.height; ++y)
      for (int x = r.x; x < r.x + r.width; ++x) n += m.at<cv::Vec3b>(y, x) == red;
    return n;
  };
  // Around the pallet (x 0.5-0.95, y 0.5): red pixels; around the forklift and in the plain
  // figure: none.
  EXPECT_GT(red_in(img, 0.2, 0.2, 1.3, 0.8), 40);
  EXPECT_EQ(red_in(img, 2.6, 0.0, 3.4, 0.9), 0);
  EXPECT_EQ(red_in(plain, 0.2, 0.2, 1.3, 0.8), 0);
  // The pallet's own points keep their colour inside the box.
  EXPECT_EQ(at(img, 0.7, 0.5), bgr(class_color_bgr("pallet")));
}

TEST(SemanticFigure, SideBySide) {
  const cv::Mat a(100, 150, CV_8UC3, cv::Scalar(10, 20, 30));
  const cv::Mat b(80, 120, CV_8UC3, cv::Scalar(40, 50, 60));
  const cv::Mat s = side_by_side(a, b, "prediction", "ground truth");
  EXPECT_GT(s.cols, 150 + 120);
  EXPECT_GT(s.rows, 100);
  const int band = s.rows - 100;
  EXPECT_EQ(s.at<cv::Vec3b>(band + 50, 75), cv::Vec3b(10, 20, 30));
  EXPECT_EQ(s.at<cv::Vec3b>(band + 40, s.cols - 60), cv::Vec3b(40, 50, 60));
  EXPECT_EQ(s.at<cv::Vec3b>(band + 95, s.cols - 60), cv::Vec3b(255, 255, 255));  // padding
}

}  // namespace
}  // namespace ctxmap::viz
