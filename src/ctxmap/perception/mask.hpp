#pragma once
// A class-agnostic instance mask of one image.

#include <opencv2/core.hpp>

namespace ctxmap::perception {

struct Mask {
  cv::Mat bitmap;        // CV_8UC1 of the image size, 255 inside
  cv::Rect box;          // tight bounding box of the bitmap
  int area = 0;          // pixels inside
  double score = 1.0;    // segmenter confidence, 0..1
  int gt_instance = -1;  // the oracle's instance id (oracle segmenter only), else -1
};

}  // namespace ctxmap::perception
