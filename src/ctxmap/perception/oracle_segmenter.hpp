#pragma once
// Masks straight from the recording's ground-truth instance mask: an upper bound for the stages
// downstream of segmentation, and a way to test them without segmentation errors.

#include "ctxmap/perception/segmenter.hpp"

namespace ctxmap::perception {

class OracleSegmenter : public Segmenter {
 public:
  explicit OracleSegmenter(SegmenterConfig config) : config_(std::move(config)) {}
  // One mask per non-zero instance id with at least min_area pixels, in increasing id order,
  // gt_instance set, score 1. Throws core::Error if gt_mask is empty, not 16UC1/8UC1, or not the
  // image's size.
  std::vector<Mask> segment(const cv::Mat& bgr_image, const cv::Mat& gt_mask) const override;

 private:
  SegmenterConfig config_;
};

}  // namespace ctxmap::perception
