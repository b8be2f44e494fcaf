#include "ctxmap/perception/sam_model.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <chrono>
#include <opencv2/imgproc.hpp>

#include "ctxmap/core/error.hpp"

namespace ctxmap::perception {

namespace {

constexpr int kInputSide = 1024;
constexpr int kLowRes = 256;  // mask_input and SAM 2's mask output side

using Clock = std::chrono::steady_clock;

long elapsed_us(Clock::time_point start) {
  return static_cast<long>(
      std::chrono::duration_cast<std::chrono::microseconds>(Clock::now() - start).count());
}

void check_image(const cv::Mat& bgr) {
  if (bgr.empty() || bgr.type() != CV_8UC3)
    throw core::Error(fmt::format("SAM takes 8-bit 3-channel images; got a {}x{} image of type {}",
                                  bgr.cols, bgr.rows, bgr.type()));
}

// sam: bilinear up, area-averaged down, what PIL's antialiased resize (the reference's) comes
// close to; both axes scale alike there. sam2: bilinear, as the exporter's own inference (the
// square squeeze can shrink one axis while it stretches the other).
cv::Mat resized(const cv::Mat& rgb, cv::Size size, bool area_when_shrinking) {
  cv::Mat out;
  const bool down = size.width < rgb.cols && size.height < rgb.rows;
  cv::resize(rgb, out, size, 0, 0, down && area_when_shrinking ? cv::INTER_AREA : cv::INTER_LINEAR);
  return out;
}

// 1 x 3 x 1024 x 1024 planes of (rgb * scale - mean) / std over the image's area, 0 elsewhere.
SamInput planes(const cv::Mat& rgb, double scale, const std::array<double, 3>& mean,
                const std::array<double, 3>& std_dev) {
  SamInput in;
  in.resized = rgb.size();
  const std::size_t plane = static_cast<std::size_t>(kInputSide) * kInputSide;
  in.chw.assign(3 * plane, 0.0f);
  for (int y = 0; y < rgb.rows; ++y) {
    const auto* row = rgb.ptr<cv::Vec3b>(y);
    for (int x = 0; x < rgb.cols; ++x)
      for (int c = 0; c < 3; ++c)
        in.chw[c * plane + static_cast<std::size_t>(y) * kInputSide + x] =
            static_cast<float>((row[x][c] * scale - mean[c]) / std_dev[c]);
  }
  return in;
}

TensorSpec spec(std::string name, std::vector<std::int64_t> dims) {
  return {std::move(name), TensorType::kFloat, std::move(dims)};
}

struct SamEmbedding : PromptableModel::Embedding {
  cv::Size resized;                    // sam: the image inside the 1024 frame
  OnnxSession::Output embed;           // [1,256,64,64]
  OnnxSession::Output feats0, feats1;  // sam2: [1,32,256,256], [1,64,128,128]
};

// mask_input for a batch: zeros, allocated once per thread rather than once per decode.
const float* zeros(std::size_t count) {
  thread_local std::vector<float> buffer;
  if (buffer.size() < count) buffer.assign(count, 0.0f);
  return buffer.data();
}

// Which of a prompt's M decoder masks ctxmap uses: the reference's multimask outputs 1..3 of 4, or
// its single-mask output 0; a 3-mask export has no single output (the best-scored one stands in);
// a single-mask export gives its one mask either way.
std::vector<int> chosen_masks(int m, bool multimask, const float* iou) {
  if (m == 1) return {0};
  if (m == 4) return multimask ? std::vector<int>{1, 2, 3} : std::vector<int>{0};
  std::vector<int> all(m);
  for (int i = 0; i < m; ++i) all[i] = i;
  if (multimask) return all;
  return {static_cast<int>(std::max_element(iou, iou + m) - iou)};
}

}  // namespace

SamInput sam_preprocess(const cv::Mat& bgr) {
  check_image(bgr);
  const double scale = static_cast<double>(kInputSide) / std::max(bgr.cols, bgr.rows);
  const cv::Size size(static_cast<int>(bgr.cols * scale + 0.5),
                      static_cast<int>(bgr.rows * scale + 0.5));
  if (size.width < 1 || size.height < 1)
    throw core::Error(
        fmt::format("a {}x{} image is too narrow for SAM's 1024 px input", bgr.cols, bgr.rows));
  cv::Mat rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  return planes(resized(rgb, size, true), 1.0, {123.675, 116.28, 103.53}, {58.395, 57.12, 57.375});
}

SamInput sam2_preprocess(const cv::Mat& bgr) {
  check_image(bgr);
  cv::Mat rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  return planes(resized(rgb, {kInputSide, kInputSide}, false), 1.0 / 255.0, {0.485, 0.456, 0.406},
                {0.229, 0.224, 0.225});
}

void check_sam_available(const SamModelConfig& config) {
  core::validate(config, "sam");
  for (const auto& [key, path] :
       {std::pair{"encoder", &config.encoder}, {"decoder", &config.decoder}}) {
    if (path->empty())
      throw core::Error(
          "a SAM model needs its " + std::string(key) + " .onnx file",
          {.file = "", .line = 0, .field = "perception.segmentation.sam." + std::string(key)});
    std::error_code ec;
    if (!std::filesystem::is_regular_file(*path, ec))
      throw core::Error("no such model file", {.file = *path, .line = 0, .field = ""});
  }
  onnxruntime_version(config.onnxruntime_library);
}

SamModel::SamModel(const SamModelConfig& config) : config_(config) {
  // Both files and the runtime before the first session, which takes seconds for a large encoder.
  check_sam_available(config);
  encoder_ =
      std::make_unique<OnnxSession>(config.encoder, config.threads, config.onnxruntime_library);
  decoder_ =
      std::make_unique<OnnxSession>(config.decoder, config.threads, config.onnxruntime_library);
  const std::vector<std::int64_t> image_dims{1, 3, kInputSide, kInputSide};
  family_ = config.family;
  if (family_ == "auto") family_ = encoder_->output("high_res_feats_0") ? "sam2" : "sam";
  if (family_ == "sam") {
    // Exporters name the encoder's input and output differently; the shapes are the contract.
    if (encoder_->inputs().size() != 1)
      throw core::Error(fmt::format("a SAM image encoder takes one input (FLOAT [1,3,1024,1024]); "
                                    "this model takes {}",
                                    encoder_->inputs().size()),
                        {.file = config.encoder, .line = 0, .field = ""});
    encoder_input_ = encoder_->inputs()[0].name;
    embedding_output_ = encoder_->output("image_embeddings") || encoder_->outputs().empty()
                            ? "image_embeddings"
                            : encoder_->outputs()[0].name;
    encoder_->check_contract({spec(encoder_input_, image_dims)},
                             {spec(embedding_output_, {1, 256, 64, 64})});
    decoder_->check_contract(
        {spec("image_embeddings", {1, 256, 64, 64}), spec("point_coords", {1, -1, 2}),
         spec("point_labels", {1, -1}), spec("mask_input", {1, 1, kLowRes, kLowRes}),
         spec("has_mask_input", {1}), spec("orig_im_size", {2})},
        {spec("masks", {1, -1, -1, -1}), spec("iou_predictions", {1, -1})});
  } else {
    encoder_input_ = "image";
    encoder_->check_contract(
        {spec("image", image_dims)},
        {spec("high_res_feats_0", {1, 32, 256, 256}), spec("high_res_feats_1", {1, 64, 128, 128}),
         spec("image_embed", {1, 256, 64, 64})});
    decoder_->check_contract(
        {spec("image_embed", {1, 256, 64, 64}), spec("high_res_feats_0", {1, 32, 256, 256}),
         spec("high_res_feats_1", {1, 64, 128, 128}), spec("point_coords", {1, -1, 2}),
         spec("point_labels", {1, -1}), spec("mask_input", {1, 1, kLowRes, kLowRes}),
         spec("has_mask_input", {1})},
        {spec("masks", {1, -1, kLowRes, kLowRes}), spec("iou_predictions", {1, -1})});
  }
  batched_ = decoder_->input("point_coords")->dims[0] < 0;
}

SamModel::~SamModel() = default;

std::size_t SamModel::max_prompts_per_decode(cv::Size image) const {
  const std::size_t mask_bytes =
      std::max<std::size_t>(1, static_cast<std::size_t>(image.area())) * sizeof(float) * 4;
  return std::max<std::size_t>(
      1, (static_cast<std::size_t>(config_.max_batch_mib) << 20) / mask_bytes);
}

SamModel::Timing SamModel::timing() const {
  return {encoder_us_.load() * 1e-6, decoder_us_.load() * 1e-6, encoder_runs_.load(),
          decoder_runs_.load()};
}

std::unique_ptr<PromptableModel::Embedding> SamModel::encode(const cv::Mat& bgr) const {
  const bool sam2 = family_ == "sam2";
  const SamInput in = sam2 ? sam2_preprocess(bgr) : sam_preprocess(bgr);
  auto e = std::make_unique<SamEmbedding>();
  e->image_size = bgr.size();
  e->resized = in.resized;
  const auto start = Clock::now();
  const std::vector<OnnxSession::Input> inputs{
      {encoder_input_, TensorType::kFloat, {1, 3, kInputSide, kInputSide}, in.chw.data()}};
  if (sam2) {
    auto out = encoder_->run(inputs, {"high_res_feats_0", "high_res_feats_1", "image_embed"});
    e->feats0 = std::move(out[0]);
    e->feats1 = std::move(out[1]);
    e->embed = std::move(out[2]);
  } else {
    e->embed = std::move(encoder_->run(inputs, {embedding_output_})[0]);
  }
  encoder_us_ += elapsed_us(start);
  ++encoder_runs_;
  return e;
}

namespace {

// A prompt's points in the decoder's 1024 frame (x, y, label): its points, then a box's corners
// (labels 2, 3) or, for sam, the official decoder's "no box" padding point (0, 0, -1); sam2's
// decoder adds its own.
using DecoderPoint = std::array<float, 3>;
std::vector<DecoderPoint> decoder_points(const Prompt& p, double sx, double sy, bool sam2) {
  std::vector<DecoderPoint> pts;
  for (std::size_t i = 0; i < p.points.size(); ++i)
    pts.push_back({static_cast<float>(p.points[i].x() * sx),
                   static_cast<float>(p.points[i].y() * sy),
                   static_cast<float>(i < p.labels.size() ? p.labels[i] : 1)});
  if (p.box) {
    pts.push_back({static_cast<float>(p.box->x * sx), static_cast<float>(p.box->y * sy), 2.0f});
    pts.push_back({static_cast<float>((p.box->x + p.box->width) * sx),
                   static_cast<float>((p.box->y + p.box->height) * sy), 3.0f});
  } else if (!sam2) {
    pts.push_back({0.0f, 0.0f, -1.0f});
  }
  return pts;
}

// One decoder run's prompts: consecutive prompts with as many points as the first (one tensor
// shape), flattened.
struct DecoderBatch {
  std::vector<std::size_t> prompts;  // indices into the prompts decoded
  std::vector<float> coords, labels;
  std::int64_t points = 0;  // per prompt
  void add(std::size_t prompt, const std::vector<DecoderPoint>& pts) {
    prompts.push_back(prompt);
    for (const auto& p : pts) {
      coords.push_back(p[0]);
      coords.push_back(p[1]);
      labels.push_back(p[2]);
    }
  }
};

// The decoder's inputs for a batch; they point into `batch`, `e` and `orig`.
std::vector<OnnxSession::Input> decoder_inputs(const SamEmbedding& e, const DecoderBatch& batch,
                                               bool sam2, const std::array<float, 2>& orig) {
  const auto b = static_cast<std::int64_t>(batch.prompts.size());
  // No mask prompt: has_mask_input 0 as one element, which the exported graphs broadcast over
  // the batch (a [B] tensor would broadcast against the embedding's last axis instead). SAM 2's
  // export sizes its dense embedding by mask_input's batch, SAM's by the image's.
  const std::int64_t mask_batch = sam2 ? b : 1;
  std::vector<OnnxSession::Input> inputs;
  if (sam2) {
    inputs = {{"image_embed", TensorType::kFloat, {1, 256, 64, 64}, e.embed.data},
              {"high_res_feats_0", TensorType::kFloat, {1, 32, 256, 256}, e.feats0.data},
              {"high_res_feats_1", TensorType::kFloat, {1, 64, 128, 128}, e.feats1.data}};
  } else {
    inputs = {{"image_embeddings", TensorType::kFloat, {1, 256, 64, 64}, e.embed.data},
              {"orig_im_size", TensorType::kFloat, {2}, orig.data()}};
  }
  inputs.push_back({"point_coords", TensorType::kFloat, {b, batch.points, 2}, batch.coords.data()});
  inputs.push_back({"point_labels", TensorType::kFloat, {b, batch.points}, batch.labels.data()});
  inputs.push_back({"mask_input",
                    TensorType::kFloat,
                    {mask_batch, 1, kLowRes, kLowRes},
                    zeros(static_cast<std::size_t>(mask_batch) * kLowRes * kLowRes)});
  inputs.push_back({"has_mask_input", TensorType::kFloat, {1}, zeros(1)});
  return inputs;
}

// Each prompt's chosen masks out of one run's outputs, into `out`: views of sam's full-size
// output (kept alive by PromptMasks::storage, no copy), sam2's low-resolution logits resized to
// the image. Throws core::Error naming the decoder when the shapes are not the contract's.
void take_masks(const OnnxSession::Output& masks, const OnnxSession::Output& iou,
                const DecoderBatch& batch, bool multimask, bool sam2, cv::Size image,
                const std::string& decoder, std::vector<PromptMasks>& out) {
  const auto b = static_cast<std::int64_t>(batch.prompts.size());
  const int out_h = sam2 ? kLowRes : image.height, out_w = sam2 ? kLowRes : image.width;
  if (masks.shape.size() != 4 || masks.shape[0] != b || masks.shape[1] < 1 ||
      masks.shape[2] != out_h || masks.shape[3] != out_w || iou.shape.size() != 2 ||
      iou.shape[0] != b || iou.shape[1] != masks.shape[1])
    throw core::Error(fmt::format("the decoder returned masks of shape [{}] and "
                                  "iou_predictions of shape [{}] for {} prompts on a {}x{} image",
                                  fmt::join(masks.shape, ","), fmt::join(iou.shape, ","), b,
                                  image.width, image.height),
                      {.file = decoder, .line = 0, .field = ""});
  const int m = static_cast<int>(masks.shape[1]);
  const std::size_t plane = static_cast<std::size_t>(out_h) * out_w;
  for (std::int64_t k = 0; k < b; ++k) {
    PromptMasks& pm = out[batch.prompts[static_cast<std::size_t>(k)]];
    const float* scores = iou.data + k * m;
    for (int j : chosen_masks(m, multimask, scores)) {
      const float* data = masks.data + (static_cast<std::size_t>(k) * m + j) * plane;
      cv::Mat logits(out_h, out_w, CV_32FC1, const_cast<float*>(data));
      if (sam2) {
        cv::Mat full;
        cv::resize(logits, full, image, 0, 0, cv::INTER_LINEAR);
        logits = full;
      } else {
        pm.storage = masks.storage;
      }
      pm.logits.push_back(logits);
      pm.iou_predictions.push_back(scores[j]);
    }
  }
}

}  // namespace

std::vector<PromptMasks> SamModel::decode(const Embedding& embedding,
                                          const std::vector<Prompt>& prompts,
                                          bool multimask) const {
  const auto* e = dynamic_cast<const SamEmbedding*>(&embedding);
  if (!e) throw core::Error("SamModel::decode: the embedding was made by another model");
  const bool sam2 = family_ == "sam2";
  const int w = e->image_size.width, h = e->image_size.height;
  // Image pixels to the decoder's 1024 frame: sam scales by the resize of the longer side (the
  // image sits top-left, padded), sam2 squeezes the image to 1024 x 1024.
  const double sx = sam2 ? double(kInputSide) / w : double(e->resized.width) / w;
  const double sy = sam2 ? double(kInputSide) / h : double(e->resized.height) / h;
  const std::size_t max_batch = max_prompts_per_decode(e->image_size);
  const std::array<float, 2> orig{static_cast<float>(h), static_cast<float>(w)};

  std::vector<PromptMasks> out(prompts.size());
  std::size_t next = 0;
  while (next < prompts.size()) {
    DecoderBatch batch;
    const auto first = decoder_points(prompts[next], sx, sy, sam2);
    batch.points = static_cast<std::int64_t>(first.size());
    batch.add(next, first);
    for (std::size_t i = next + 1;
         batched_ && i < prompts.size() && batch.prompts.size() < max_batch; ++i) {
      const auto pts = decoder_points(prompts[i], sx, sy, sam2);
      if (pts.size() != first.size()) break;
      batch.add(i, pts);
    }
    next = batch.prompts.back() + 1;
    if (first.empty()) continue;  // sam2 with neither points nor box: nothing to decode
    const auto start = Clock::now();
    const auto result =
        decoder_->run(decoder_inputs(*e, batch, sam2, orig), {"masks", "iou_predictions"});
    decoder_us_ += elapsed_us(start);
    ++decoder_runs_;
    take_masks(result[0], result[1], batch, multimask, sam2, e->image_size, config_.decoder, out);
  }
  return out;
}

}  // namespace ctxmap::perception
