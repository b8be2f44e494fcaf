#pragma once
// A rectangular mask in a 640 x 480 image, for tests that need masks of known extent.

#include "ctxmap/perception/mask.hpp"

namespace ctxmap::testing {

inline perception::Mask rect_mask(int x, int y, int w, int h) {
  perception::Mask m;
  m.bitmap = cv::Mat::zeros(480, 640, CV_8UC1);
  m.box = cv::Rect(x, y, w, h);
  m.bitmap(m.box).setTo(255);
  m.area = w * h;
  return m;
}

}  // namespace ctxmap::testing
