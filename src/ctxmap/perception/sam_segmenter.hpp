#pragma once
// The SAM backend of the segment stage: a PromptableModel (SamModel over ONNX Runtime) prompted by
// the reference automatic mask generator's grid or by the laser (sam.prompts). One image is
// segmented at a time: ONNX Runtime already spreads each run over the configured threads.

#include <memory>
#include <mutex>

#include "ctxmap/perception/promptable_model.hpp"
#include "ctxmap/perception/sam_config.hpp"
#include "ctxmap/perception/segmenter.hpp"

namespace ctxmap::perception {

class SamSegmenter : public Segmenter {
 public:
  // Loads config.sam.model; throws core::Error naming the file and tensor on a bad model.
  explicit SamSegmenter(const SegmenterConfig& config);
  // Any promptable model (tests: a closed-form one).
  SamSegmenter(std::shared_ptr<const PromptableModel> model, const SamConfig& config);

  // The grid path; prompts: laser needs the frame (segment_frame).
  std::vector<Mask> segment(const cv::Mat& bgr_image, const cv::Mat& gt_mask) const override;
  std::vector<Mask> segment_frame(const SegmentFrame& frame) const override;
  void check_image_size(cv::Size image) const override;
  SegmenterStats stats() const override;

 private:
  std::vector<Mask> run(const SegmentFrame& frame) const;

  std::shared_ptr<const PromptableModel> model_;
  SamConfig config_;
  mutable std::mutex mutex_;
  mutable AmgStats totals_;
  mutable long images_ = 0;
  mutable double segment_s_ = 0.0;
};

}  // namespace ctxmap::perception
