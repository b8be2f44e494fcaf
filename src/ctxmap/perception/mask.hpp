#pragma once
// A class-agnostic instance mask of one image.

#include <cmath>
#include <cstdint>
#include <opencv2/core.hpp>

#include "ctxmap/core/geometry.hpp"

namespace ctxmap::perception {

struct Mask {
  cv::Mat bitmap;        // CV_8UC1 of the image size, 255 inside
  cv::Rect box;          // tight bounding box of the bitmap
  int area = 0;          // pixels inside
  double score = 1.0;    // segmenter confidence, 0..1
  int gt_instance = -1;  // the oracle's instance id (oracle segmenter only), else -1
};

// Whether the mask holds the pixel at image point (u, v), rounded as CameraModel::contains rounds
// it (std::lround would take -0.5 to -1); false outside the bitmap.
inline bool mask_holds(const Mask& mask, const core::Vec2& pixel) {
  const int u = static_cast<int>(std::floor(pixel.x() + 0.5));
  const int v = static_cast<int>(std::floor(pixel.y() + 0.5));
  const cv::Mat& bm = mask.bitmap;
  return u >= 0 && v >= 0 && u < bm.cols && v < bm.rows && bm.at<std::uint8_t>(v, u) != 0;
}

}  // namespace ctxmap::perception
