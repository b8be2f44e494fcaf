#include "ctxmap/perception/oracle_segmenter.hpp"

#include <algorithm>
#include <climits>
#include <map>
#include <opencv2/imgproc.hpp>

#include "ctxmap/core/error.hpp"

namespace ctxmap::perception {

std::vector<Mask> OracleSegmenter::segment(const cv::Mat& bgr_image, const cv::Mat& gt_mask) const {
  if (gt_mask.empty())
    throw core::Error("oracle segmenter needs a ground-truth mask, but the frame has none");
  if (gt_mask.type() != CV_16UC1 && gt_mask.type() != CV_8UC1)
    throw core::Error("oracle segmenter: ground-truth mask must be 16UC1 or 8UC1");
  if (!bgr_image.empty() && gt_mask.size() != bgr_image.size())
    throw core::Error("oracle segmenter: ground-truth mask is " + std::to_string(gt_mask.cols) +
                      "x" + std::to_string(gt_mask.rows) + " but the image is " +
                      std::to_string(bgr_image.cols) + "x" + std::to_string(bgr_image.rows));
  cv::Mat ids;
  gt_mask.convertTo(ids, CV_32S);
  // One pass for areas and boxes, so instances below min_area cost no full-image compare.
  struct Extent {
    int area = 0;
    int x0 = INT32_MAX, y0 = INT32_MAX, x1 = -1, y1 = -1;
  };
  std::map<int, Extent> extents;
  for (int y = 0; y < ids.rows; ++y) {
    const int* row = ids.ptr<int>(y);
    for (int x = 0; x < ids.cols; ++x) {
      if (row[x] == 0) continue;
      Extent& e = extents[row[x]];
      ++e.area;
      e.x0 = std::min(e.x0, x);
      e.y0 = std::min(e.y0, y);
      e.x1 = std::max(e.x1, x);
      e.y1 = std::max(e.y1, y);
    }
  }
  std::vector<Mask> masks;
  for (const auto& [id, e] : extents) {
    if (e.area < config_.min_area) continue;
    Mask m;
    m.box = cv::Rect(e.x0, e.y0, e.x1 - e.x0 + 1, e.y1 - e.y0 + 1);
    m.bitmap = cv::Mat::zeros(ids.size(), CV_8UC1);
    cv::Mat roi = m.bitmap(m.box);
    cv::compare(ids(m.box), id, roi, cv::CMP_EQ);
    m.area = e.area;
    m.score = 1.0;
    m.gt_instance = id;
    masks.push_back(std::move(m));
  }
  return masks;
}

}  // namespace ctxmap::perception
