#pragma once
// SAM-family models exported to ONNX, as a PromptableModel: an image encoder run once per image
// and a prompt decoder run in batches. Two contracts, checked by name, element type and shape
// when the models load:
// - sam (SAM ViT-B/L/H, MobileSAM): encoder FLOAT [1,3,1024,1024] (any input name) ->
//   image_embeddings FLOAT [1,256,64,64]; the image's longer side resized to 1024, normalised
//   with the reference pixel mean and std, zero-padded right and bottom. The official ONNX decoder
//   (segment_anything/utils/onnx.py): image_embeddings, point_coords [B,N,2], point_labels [B,N],
//   mask_input [B,1,256,256], has_mask_input [B], orig_im_size [2] -> masks [B,M,H,W],
//   iou_predictions [B,M], low_res_masks; M = 4 (mask 0 single-mask, 1..3 multimask) or 1
//   (--return-single-mask); a padding point (0, 0) with label -1 when the prompt has no box.
// - sam2 (SAM 2 as samexporter's export_sam2.py splits it): encoder image [1,3,1024,1024] ->
//   high_res_feats_0 [1,32,256,256], high_res_feats_1 [1,64,128,128], image_embed
//   [1,256,64,64]; the image resized to 1024 x 1024, scaled to [0, 1], ImageNet mean and std. The
//   decoder takes those three, point_coords, point_labels, mask_input, has_mask_input and gives
//   masks [B,3,256,256] (low-resolution logits of the 1024 x 1024 frame, resized here to the
//   image bilinearly) and iou_predictions [B,3]; it adds its own padding point.
// B is the batch: decodes run in batches when the decoder's first dim is symbolic (the official
// SAM export fixes it to 1: one prompt per run).

#include <array>
#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include "ctxmap/core/config_fields.hpp"
#include "ctxmap/perception/onnx_session.hpp"
#include "ctxmap/perception/promptable_model.hpp"

namespace ctxmap::perception {

struct SamModelConfig {
  std::string family = "auto";      // auto | sam | sam2
  std::string encoder;              // .onnx file
  std::string decoder;              // .onnx file
  int threads = 0;                  // intra-op threads per model; 0: the machine's cores
  std::string onnxruntime_library;  // empty: see onnx_session.hpp
  // Upper bound on the masks one decode holds [MiB]: 64 prompts at 1920 x 1080 with 4 masks each
  // would be 2 GiB of logits.
  int max_batch_mib = 256;
};

template <class V>
void visit_fields(V& v, SamModelConfig& c) {
  v.choice("family", c.family, {"auto", "sam", "sam2"},
           "sam: SAM ViT-B/L/H or MobileSAM (an image encoder and the official ONNX decoder); "
           "sam2: SAM 2 as samexporter splits it (encoder with the two high-resolution feature "
           "maps, decoder taking them); auto: sam2 when the encoder has an output "
           "high_res_feats_0, else sam");
  v.field("encoder", c.encoder, "the image encoder's .onnx file");
  v.field("decoder", c.decoder, "the prompt decoder's .onnx file");
  v.field("threads", c.threads, "ONNX Runtime intra-op threads per model; 0: the machine's cores",
          core::at_least(0));
  v.field("onnxruntime_library", c.onnxruntime_library,
          "libonnxruntime.so to load; empty: $CTXMAP_ONNXRUNTIME_LIBRARY, then the library found "
          "at build time, then the loader's path");
  v.field("max_batch_mib", c.max_batch_mib,
          "[MiB] most mask logits held at once (one decode call, points_per_batch prompts): "
          "batches are cut to fit; speed and memory only, never the masks",
          core::at_least(1));
}

// What can be known of a SAM model without loading it: both files exist and ONNX Runtime loads.
// `ctxmap run` checks it before SLAM spends its minutes. Throws core::Error naming the file.
void check_sam_available(const SamModelConfig& config);

// The encoder's input for an image, exposed for tests.
struct SamInput {
  std::vector<float> chw;  // 1 x 3 x 1024 x 1024, RGB planes
  cv::Size resized;        // the image's size inside the 1024 x 1024 input
};
// sam: longest side to 1024 (the reference's rounding: int(side * 1024 / longest + 0.5)),
// bilinear up, area-averaged down; (RGB - mean) / std with mean (123.675, 116.28, 103.53), std
// (58.395, 57.12, 57.375); zeros (after normalisation) right of and below the image.
SamInput sam_preprocess(const cv::Mat& bgr);
// sam2: resized to 1024 x 1024 (bilinear up, area down), (RGB / 255 - mean) / std with the
// ImageNet mean (0.485, 0.456, 0.406) and std (0.229, 0.224, 0.225).
SamInput sam2_preprocess(const cv::Mat& bgr);

class SamModel : public PromptableModel {
 public:
  // Loads both models and checks their contracts; throws core::Error naming the file and tensor.
  explicit SamModel(const SamModelConfig& config);
  ~SamModel() override;

  std::unique_ptr<Embedding> encode(const cv::Mat& bgr) const override;
  std::vector<PromptMasks> decode(const Embedding& embedding, const std::vector<Prompt>& prompts,
                                  bool multimask) const override;
  // max_batch_mib over the masks of one prompt at the image's size (4 maps for sam's output).
  std::size_t max_prompts_per_decode(cv::Size image) const override;

  // sam or sam2 (family auto resolved).
  const std::string& family() const { return family_; }
  // Whether the decoder takes several prompts per run.
  bool batched() const { return batched_; }
  // Time spent and runs made so far (all threads).
  struct Timing {
    double encoder_s = 0.0, decoder_s = 0.0;
    long encoder_runs = 0, decoder_runs = 0;
  };
  Timing timing() const;

 private:
  SamModelConfig config_;
  std::string family_;
  std::unique_ptr<OnnxSession> encoder_, decoder_;
  std::string embedding_output_;  // sam: the encoder's output name
  std::string encoder_input_;
  bool batched_ = false;
  mutable std::atomic<long> encoder_us_{0}, decoder_us_{0}, encoder_runs_{0}, decoder_runs_{0};
};

}  // namespace ctxmap::perception
