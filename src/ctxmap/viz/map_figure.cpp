#include "ctxmap/viz/map_figure.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "ctxmap/core/error.hpp"
#include "ctxmap/io/atomic_write.hpp"
#include "ctxmap/slam/map_export.hpp"

namespace ctxmap::viz {
namespace {

const cv::Scalar kPathColor(60, 160, 60);    // the route colour of the overview
const cv::Scalar kSecondColor(40, 90, 220);  // red-orange, distinct from green on grey
const cv::Scalar kText(20, 20, 20);

void text(cv::Mat& img, const std::string& s, cv::Point at, double scale = 0.5,
          cv::Scalar color = kText) {
  cv::putText(img, s, at, cv::FONT_HERSHEY_SIMPLEX, scale, color, 1, cv::LINE_AA);
}

// The longest of 1, 2, 5 x 10^k metres that fits in a quarter of the map's width.
double scale_bar_length(double map_width_m) {
  const double target = std::max(map_width_m / 4.0, 1e-3);
  double best = 1e-3;
  for (double base = 1e-3; base <= 1e6; base *= 10)
    for (double m : {1.0, 2.0, 5.0})
      if (base * m <= target) best = base * m;
  return best;
}

}  // namespace

cv::Mat render_map_figure(const slam::OccupancyGrid& grid, const core::Trajectory& path,
                          const MapFigureOptions& opt, const core::Trajectory* second) {
  const double s = opt.pixels_per_metre;
  const double res = grid.resolution();
  const cv::Mat grey = slam::to_map_server(grid).image;
  const int cols = std::max(1, static_cast<int>(std::lround(grid.width() * res * s)));
  const int rows = std::max(1, static_cast<int>(std::lround(grid.height() * res * s)));
  cv::Mat map;
  if (grey.empty()) {
    map = cv::Mat(rows, cols, CV_8UC1, cv::Scalar(205));
  } else {
    // Nearest neighbour: cells stay crisp squares instead of blurring walls into grey.
    cv::resize(grey, map, cv::Size(cols, rows), 0, 0, cv::INTER_NEAREST);
  }
  cv::Mat img;
  cv::cvtColor(map, img, cv::COLOR_GRAY2BGR);
  const double top = grid.origin_y() + grid.height() * res;
  auto px = [&](const core::Vec2& p) {
    return cv::Point(static_cast<int>(std::lround((p.x() - grid.origin_x()) * s)),
                     static_cast<int>(std::lround((top - p.y()) * s)));
  };
  auto draw = [&](const core::Trajectory& t, const cv::Scalar& color) {
    std::vector<cv::Point> pts;
    for (const auto& p : t) pts.push_back(px(p.pose.translation()));
    if (pts.empty()) return;
    cv::polylines(img, pts, false, color, 2, cv::LINE_AA);
    cv::circle(img, pts.front(), 5, color, 2, cv::LINE_AA);  // start
  };
  // The second trajectory goes below, so the estimate stays readable where they coincide.
  if (second) draw(*second, kSecondColor);
  draw(path, kPathColor);

  // Scale bar in the lower-left corner on a white plate.
  const double bar_m = scale_bar_length(grid.width() * res);
  const int bar_px = static_cast<int>(std::lround(bar_m * s));
  const std::string bar_text =
      bar_m >= 1.0 ? cv::format("%g m", bar_m) : cv::format("%g cm", bar_m * 100);
  const cv::Point b0(12, img.rows - 14);
  cv::rectangle(img, b0 + cv::Point(-6, -26), b0 + cv::Point(bar_px + 6, 8),
                cv::Scalar(255, 255, 255), cv::FILLED);
  cv::line(img, b0, b0 + cv::Point(bar_px, 0), kText, 3);
  for (int x : {0, bar_px}) cv::line(img, b0 + cv::Point(x, -5), b0 + cv::Point(x, 5), kText, 1);
  text(img, bar_text, b0 + cv::Point(0, -10), 0.45);

  // Legend in a column of its own, so it never hides part of the map.
  constexpr int kLegendWidth = 190;
  cv::Mat canvas(std::max(img.rows, 190), img.cols + kLegendWidth, CV_8UC3,
                 cv::Scalar(255, 255, 255));
  img.copyTo(canvas(cv::Rect(0, 0, img.cols, img.rows)));
  const int x0 = img.cols + 10;
  int y = 24;
  if (!opt.title.empty()) {
    text(canvas, opt.title, cv::Point(x0, y), 0.5);
    y += 28;
  }
  const std::pair<const char*, int> cells[] = {{"occupied", 0}, {"free", 254}, {"unknown", 205}};
  for (const auto& [name, level] : cells) {
    cv::rectangle(canvas, cv::Rect(x0, y - 12, 14, 14), cv::Scalar::all(level), cv::FILLED);
    cv::rectangle(canvas, cv::Rect(x0, y - 12, 14, 14), cv::Scalar(120, 120, 120), 1);
    text(canvas, name, cv::Point(x0 + 20, y));
    y += 22;
  }
  auto legend_line = [&](const std::string& name, const cv::Scalar& color) {
    cv::line(canvas, cv::Point(x0, y - 5), cv::Point(x0 + 14, y - 5), color, 2, cv::LINE_AA);
    text(canvas, name, cv::Point(x0 + 20, y));
    y += 22;
  };
  legend_line(opt.path_label, kPathColor);
  if (second) legend_line(opt.second_label, kSecondColor);
  y += 8;
  text(canvas, cv::format("cell: %g cm", res * 100), cv::Point(x0, y), 0.45,
       cv::Scalar(60, 60, 60));
  text(canvas, "circle: start", cv::Point(x0, y + 20), 0.45, cv::Scalar(60, 60, 60));
  return canvas;
}

void write_png(const std::filesystem::path& path, const cv::Mat& image) {
  std::vector<std::uint8_t> buf;
  if (image.empty() || !cv::imencode(".png", image, buf))
    throw core::Error("cannot encode the figure as PNG", {path.string(), 0, ""});
  io::write_file_atomic(path,
                        std::string_view(reinterpret_cast<const char*>(buf.data()), buf.size()));
}

}  // namespace ctxmap::viz
