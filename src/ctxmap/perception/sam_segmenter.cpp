#include "ctxmap/perception/sam_segmenter.hpp"

#include <fmt/format.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <chrono>

#include "ctxmap/core/error.hpp"
#include "ctxmap/perception/sam_model.hpp"

namespace ctxmap::perception {

namespace {
// The prompting keys are checked before the models load (seconds for a large encoder).
const SamConfig& validated(const SamConfig& config) {
  core::validate(config, "sam");
  return config;
}
}  // namespace

SamSegmenter::SamSegmenter(const SegmenterConfig& config)
    : SamSegmenter(std::make_shared<SamModel>(validated(config.sam).model), config.sam) {}

SamSegmenter::SamSegmenter(std::shared_ptr<const PromptableModel> model, const SamConfig& config)
    : model_(std::move(model)), config_(config) {
  core::validate(config_, "sam");
}

std::vector<Mask> SamSegmenter::segment(const cv::Mat& bgr_image, const cv::Mat& gt_mask) const {
  return run({bgr_image, gt_mask});
}

std::vector<Mask> SamSegmenter::segment_frame(const SegmentFrame& frame) const {
  return run(frame);
}

void SamSegmenter::check_image_size(cv::Size image) const {
  // The encoder takes any size the resize to 1024 keeps at least a pixel wide (sam_preprocess).
  if (image.width < 1 || image.height < 1 ||
      std::min(image.width, image.height) * 1024.0 / std::max(image.width, image.height) < 0.5)
    throw core::Error(
        fmt::format("SAM cannot take {}x{} images (the shorter side would vanish in "
                    "the 1024 px input)",
                    image.width, image.height));
  // Crop layers too deep for the image fail here rather than on the first image.
  crop_boxes(image, config_.amg.crop_n_layers, config_.amg.crop_overlap_ratio);
}

std::vector<Mask> SamSegmenter::run(const SegmentFrame& frame) const {
  AmgStats stats;
  std::vector<Mask> masks;
  // Isolated: while this thread holds the lock, TBB must not hand it another keyframe's task,
  // which would wait for the same lock.
  tbb::this_task_arena::isolate([&] {
    const std::lock_guard lock(mutex_);
    const auto start = std::chrono::steady_clock::now();
    if (config_.prompts == "laser") {
      if (!frame.projected || !frame.calibration)
        throw core::Error("sam.prompts: laser needs the frame's projected scan",
                          {.file = "", .line = 0, .field = "perception.segmentation.sam.prompts"});
      const std::vector<Prompt> prompts =
          laser_prompts(*frame.projected, *frame.calibration, config_.laser_prompts);
      masks = masks_from_prompts(*model_, frame.bgr, prompts, config_.amg, &stats);
    } else {
      masks = generate_masks(*model_, frame.bgr, config_.amg, &stats);
    }
    totals_ += stats;
    ++images_;
    segment_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  });
  return masks;
}

SegmenterStats SamSegmenter::stats() const {
  const std::lock_guard lock(mutex_);
  SegmenterStats s;
  s.model = true;
  s.images = images_;
  s.encodes = totals_.encodes;
  s.decodes = totals_.decodes;
  s.segment_s = segment_s_;
  if (const auto* sam = dynamic_cast<const SamModel*>(model_.get())) {
    const SamModel::Timing t = sam->timing();
    s.encoder_s = t.encoder_s;
    s.decoder_s = t.decoder_s;
  }
  return s;
}

}  // namespace ctxmap::perception
