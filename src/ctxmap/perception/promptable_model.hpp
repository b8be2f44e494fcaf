#pragma once
// A promptable segmentation model (SAM and its family): an image is encoded once, then any number
// of prompts are decoded against that encoding. The automatic mask generator (amg.hpp) and the
// laser-prompted path are written against this interface, so they are tested with a model written
// in C++ and run unchanged on the ONNX models (sam_model.hpp).

#include <cstddef>
#include <limits>
#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "ctxmap/core/geometry.hpp"

namespace ctxmap::perception {

// One prompt: points (and optionally a box) in pixel coordinates of the image that was encoded.
struct Prompt {
  std::vector<core::Vec2> points;  // (u, v) [px]
  std::vector<int> labels;         // one per point: 1 foreground, 0 background
  std::optional<cv::Rect2d> box;   // x, y: top-left corner; width, height [px]
};

// What the model answers for one prompt: mask logits (> mask_threshold is inside) at the encoded
// image's size and the model's own estimate of each mask's IoU.
struct PromptMasks {
  std::vector<cv::Mat> logits;         // CV_32FC1, rows x cols of the encoded image
  std::vector<float> iou_predictions;  // one per logits map
  // Keeps the logits' memory alive where they are views of a model's output buffer.
  std::shared_ptr<const void> storage;
};

class PromptableModel {
 public:
  // A model's encoding of one image; only the model that made it reads it.
  class Embedding {
   public:
    virtual ~Embedding();
    cv::Size image_size;  // the encoded image's size
  };

  virtual ~PromptableModel();
  // bgr: 8UC3. Thread-safe.
  virtual std::unique_ptr<Embedding> encode(const cv::Mat& bgr) const = 0;
  // One PromptMasks per prompt, in order. multimask: the model's several candidate masks per prompt
  // (SAM: 3, for ambiguous prompts), else its single best. Batches prompts as the model allows.
  // Thread-safe.
  virtual std::vector<PromptMasks> decode(const Embedding& embedding,
                                          const std::vector<Prompt>& prompts,
                                          bool multimask) const = 0;
  // The most prompts one decode() call should carry for an image of this size: what it returns
  // for them is held in memory at once (SAM: 3 logits maps of the image's size per prompt).
  virtual std::size_t max_prompts_per_decode(cv::Size /*image*/) const {
    return std::numeric_limits<std::size_t>::max();
  }
};

}  // namespace ctxmap::perception
