#pragma once
// Stage metric of segmentation: how well the predicted masks cover the ground-truth instances,
// independent of how many extra masks there are (the association stage filters those).

#include <opencv2/core.hpp>
#include <vector>

#include "ctxmap/perception/mask.hpp"

namespace ctxmap::perception {

struct MaskQuality {
  double mean_best_iou = 0.0;  // mean over instances of the best IoU among predicted masks
  int instances = 0;           // GT instances counted (visible with >= min_area pixels)
};

// Intersection over union of two masks' bitmaps (0 if both are empty).
double mask_iou(const Mask& a, const Mask& b);

// gt_mask: 16UC1 (or 8UC1) instance ids, 0 = no object. Instances with fewer than min_area
// pixels are not counted (barely visible ones say little about the segmenter). Throws core::Error
// if a predicted bitmap is not gt_mask's size.
MaskQuality evaluate_mask_quality(const std::vector<Mask>& predicted, const cv::Mat& gt_mask,
                                  int min_area);

// Over frames, weighted by instances, so a frame with many objects counts as much as they do.
MaskQuality aggregate(const std::vector<MaskQuality>& frames);

}  // namespace ctxmap::perception
