#pragma once
// SAM's automatic mask generator, step for step as the reference implementation
// (segment_anything/automatic_mask_generator.py) does it, over any PromptableModel: a point grid
// per crop, multimask decodes in batches, the predicted-IoU and stability filters, masks touching a
// crop edge dropped unless it is the image edge, box NMS within a crop and across crops (smaller
// crops preferred), then small holes and islands removed. The config keys carry the reference's
// names so a user's SAM settings carry over. The same filters serve prompts given from outside
// (the laser-prompted path, laser_prompts.hpp).

#include <opencv2/core.hpp>
#include <vector>

#include "ctxmap/core/config_fields.hpp"
#include "ctxmap/perception/mask.hpp"
#include "ctxmap/perception/promptable_model.hpp"

namespace ctxmap::perception {

struct AmgConfig {
  int points_per_side = 32;       // grid of points_per_side^2 prompts on the first crop layer
  int points_per_batch = 64;      // prompts decoded together
  double pred_iou_thresh = 0.88;  // keep masks whose predicted IoU is above this
  double stability_score_thresh = 0.95;  // keep masks whose stability score is at least this
  double stability_score_offset = 1.0;   // logit offset of the stability score
  double mask_threshold = 0.0;           // logits above this are inside a mask
  double box_nms_thresh = 0.7;           // box IoU above which NMS drops the lower-scored mask
  int crop_n_layers = 0;                 // 0: the whole image only; n: n more layers of crops
  double crop_nms_thresh = 0.7;          // box NMS across crops
  double crop_overlap_ratio = 512.0 / 1500.0;  // crop overlap, as a fraction of the image side
  int crop_n_points_downscale_factor = 1;      // points per side divided by this per layer
  int min_mask_region_area = 0;  // holes and islands smaller than this are removed [px]; 0: off
};

template <class V>
void visit_fields(V& v, AmgConfig& c) {
  v.field("points_per_side", c.points_per_side,
          "the point grid has points_per_side x points_per_side prompts (reference default)",
          core::at_least(1));
  v.field("points_per_batch", c.points_per_batch,
          "prompts decoded together (memory against speed; results do not depend on it)",
          core::at_least(1));
  v.field("pred_iou_thresh", c.pred_iou_thresh,
          "keep masks whose predicted IoU is above this; <= 0 disables the filter");
  v.field("stability_score_thresh", c.stability_score_thresh,
          "keep masks whose stability score (area above mask_threshold + offset over area above "
          "mask_threshold - offset) is at least this; <= 0 disables the filter");
  v.field("stability_score_offset", c.stability_score_offset, "logit offset of the stability score",
          core::at_least(0.0));
  v.field("mask_threshold", c.mask_threshold, "mask logits above this are inside the mask");
  v.field("box_nms_thresh", c.box_nms_thresh,
          "box IoU above which non-maximum suppression drops the lower-scored mask",
          core::in_range(0.0, 1.0));
  v.field("crop_n_layers", c.crop_n_layers,
          "0: prompts on the whole image only; n: also layers 1..n of 2^i x 2^i overlapping crops",
          core::at_least(0));
  v.field("crop_nms_thresh", c.crop_nms_thresh,
          "box IoU above which NMS across crops drops the mask of the larger crop",
          core::in_range(0.0, 1.0));
  v.field("crop_overlap_ratio", c.crop_overlap_ratio,
          "how far neighbouring crops overlap, as a fraction of the image's shorter side (scaled "
          "by 2 / crops per side)",
          core::in_range(0.0, 1.0));
  v.field("crop_n_points_downscale_factor", c.crop_n_points_downscale_factor,
          "points per side in crop layer i: points_per_side / factor^i", core::at_least(1));
  v.field("min_mask_region_area", c.min_mask_region_area,
          "[px] holes and islands smaller than this are removed from each mask, then NMS runs "
          "again preferring unchanged masks; 0 disables",
          core::at_least(0));
}

// What a generation did: how many images were encoded and prompts decoded, and how many masks
// each filter let through (masks = decoded prompts x masks per prompt).
struct AmgStats {
  long encodes = 0;
  long decodes = 0;  // prompts decoded (a prompt with 3 multimask outputs counts once)
  long masks_decoded = 0;
  long after_iou = 0;        // passed pred_iou_thresh
  long after_stability = 0;  // then stability_score_thresh
  long after_crop_edge = 0;  // then the crop-edge rule
  long after_nms = 0;        // then box NMS within crops and across crops
  long masks = 0;            // returned (after small-region removal and its NMS)
  AmgStats& operator+=(const AmgStats& o);
};

// --- The reference's building blocks, exposed for tests ---

// Points of an n x n grid in [0, 1]^2, cell centres (offset 1 / 2n), row-major with x fastest.
std::vector<core::Vec2> point_grid(int n_per_side);
// Crop boxes of every layer (layer 0: the whole image), with the layer of each.
struct CropBox {
  cv::Rect box;  // x0, y0, width, height in image pixels
  int layer = 0;
};
std::vector<CropBox> crop_boxes(cv::Size image, int n_layers, double overlap_ratio);
// (# logits > threshold + offset) / (# logits > threshold - offset); 0 for an empty union.
double stability_score(const cv::Mat& logits, double mask_threshold, double offset);
// Box of a binary mask as the reference gives it: x0, y0, x1, y1 with x1, y1 the last column and
// row inside (inclusive); all zero for an empty mask.
cv::Vec4i mask_box_xyxy(const cv::Mat& binary);
// IoU of two boxes in the reference's convention (area (x1 - x0) * (y1 - y0), no +1).
double box_iou_xyxy(const cv::Vec4i& a, const cv::Vec4i& b);
// Greedy NMS: indices of the boxes kept, by descending score (ties: lower index first); a box is
// dropped when its IoU with a kept box is above iou_threshold.
std::vector<int> box_nms(const std::vector<cv::Vec4i>& boxes, const std::vector<double>& scores,
                         double iou_threshold);
// Whether a box (image coordinates) lies within 20 px of an edge of its crop that is not also an
// edge of the image.
bool box_near_crop_edge(const cv::Vec4i& box, const cv::Rect& crop, cv::Size image);
// Removes 8-connected holes (holes = true) or islands smaller than area_threshold from a binary
// (0 / 255) mask; when every island is small the largest is kept. Returns whether any region was
// below the threshold (as the reference: true also when a lone small island is kept as it is).
bool remove_small_regions(cv::Mat& binary, int area_threshold, bool holes);

// --- Generation ---

// The reference AMG on one image. Masks in the order the final NMS keeps them; score = predicted
// IoU (clamped to [0, 1]); bitmap at the image's size. Throws core::Error for invalid config.
std::vector<Mask> generate_masks(const PromptableModel& model, const cv::Mat& bgr,
                                 const AmgConfig& config, AmgStats* stats = nullptr);

// The same filters on given prompts over the whole image (one crop, no grid): the laser-prompted
// path. Prompts with a box are decoded single-mask (a box is not ambiguous), others multimask.
std::vector<Mask> masks_from_prompts(const PromptableModel& model, const cv::Mat& bgr,
                                     const std::vector<Prompt>& prompts, const AmgConfig& config,
                                     AmgStats* stats = nullptr);

}  // namespace ctxmap::perception
