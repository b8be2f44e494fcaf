#include "ctxmap/perception/mask_piece.hpp"

#include <algorithm>
#include <opencv2/imgproc.hpp>

#include "ctxmap/core/error.hpp"

namespace ctxmap::perception {

cv::Rect keep_columns(cv::Mat& bitmap, int first, int last, int padding_px) {
  if (bitmap.type() != CV_8UC1) throw core::Error("keep_columns: the bitmap must be 8UC1");
  const int from = std::clamp(first - std::max(0, padding_px), 0, bitmap.cols);
  const int to = std::clamp(last + std::max(0, padding_px) + 1, from, bitmap.cols);
  if (from > 0) bitmap.colRange(0, from).setTo(0);
  if (to < bitmap.cols) bitmap.colRange(to, bitmap.cols).setTo(0);
  return cv::boundingRect(bitmap);
}

}  // namespace ctxmap::perception
