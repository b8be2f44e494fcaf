#include "ctxmap/perception/mask_quality.hpp"

#include <algorithm>
#include <opencv2/imgproc.hpp>

#include "ctxmap/core/error.hpp"
#include "ctxmap/perception/oracle_segmenter.hpp"

namespace ctxmap::perception {

namespace {

int mask_area(const Mask& m) {
  // area/box are trusted when set; hand-made masks may leave them empty.
  return m.area > 0 ? m.area : cv::countNonZero(m.bitmap);
}

cv::Rect mask_box(const Mask& m) {
  return m.box.area() > 0 ? m.box : cv::boundingRect(m.bitmap);
}

}  // namespace

double mask_iou(const Mask& a, const Mask& b) {
  if (a.bitmap.size() != b.bitmap.size()) throw core::Error("mask_iou: masks of different sizes");
  const int area_a = mask_area(a);
  const int area_b = mask_area(b);
  if (area_a + area_b == 0) return 0.0;
  const cv::Rect roi = mask_box(a) & mask_box(b);
  int inter = 0;
  if (roi.area() > 0) {
    cv::Mat both;
    cv::bitwise_and(a.bitmap(roi), b.bitmap(roi), both);
    inter = cv::countNonZero(both);
  }
  return static_cast<double>(inter) / (area_a + area_b - inter);
}

MaskQuality evaluate_mask_quality(const std::vector<Mask>& predicted, const cv::Mat& gt_mask,
                                  int min_area) {
  SegmenterConfig oc;
  oc.min_area = std::max(1, min_area);
  const std::vector<Mask> gt = OracleSegmenter(oc).segment(cv::Mat(), gt_mask);
  for (const Mask& p : predicted)
    if (p.bitmap.size() != gt_mask.size())
      throw core::Error("mask quality: a predicted mask is not the ground-truth mask's size");
  MaskQuality q;
  double sum = 0.0;
  for (const Mask& g : gt) {
    double best = 0.0;
    for (const Mask& p : predicted) best = std::max(best, mask_iou(g, p));
    sum += best;
    ++q.instances;
  }
  q.mean_best_iou = q.instances > 0 ? sum / q.instances : 0.0;
  return q;
}

MaskQuality aggregate(const std::vector<MaskQuality>& frames) {
  MaskQuality q;
  double sum = 0.0;
  for (const MaskQuality& f : frames) {
    sum += f.mean_best_iou * f.instances;
    q.instances += f.instances;
  }
  q.mean_best_iou = q.instances > 0 ? sum / q.instances : 0.0;
  return q;
}

}  // namespace ctxmap::perception
