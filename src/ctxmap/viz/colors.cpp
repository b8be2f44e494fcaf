#include "ctxmap/viz/colors.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>

namespace ctxmap::viz {

cv::Scalar movability_color(core::Movability m) {
  switch (m) {
    case core::Movability::kImmovable:
      return {180, 119, 31};  // blue
    case core::Movability::kMovable:
      return {14, 127, 255};  // orange
    case core::Movability::kMobile:
      return {40, 39, 214};  // red
    case core::Movability::kUnknown:
      break;
  }
  return {150, 150, 150};
}

cv::Scalar instance_color(int id) {
  if (id <= 0) return {200, 200, 200};
  // Golden-ratio hue steps give neighbouring ids clearly different colours.
  const double hue = std::fmod(id * 0.618033988749895, 1.0) * 180.0;
  cv::Mat hsv(1, 1, CV_8UC3, cv::Scalar(hue, 200, 230)), bgr;
  cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
  const cv::Vec3b c = bgr.at<cv::Vec3b>(0, 0);
  return {double(c[0]), double(c[1]), double(c[2])};
}

}  // namespace ctxmap::viz
