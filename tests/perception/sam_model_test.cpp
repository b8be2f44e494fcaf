// SamModel over ONNX Runtime on tiny generated models (tests/support/tiny_sam.hpp) whose outputs
// are known in closed form: what reaches the decoder (coordinates in its 1024 frame, the padding
// point, box corners), which of its masks come back, batching, SAM 2's low-resolution masks, and
// the one-line errors for models with the wrong contract.

#include "ctxmap/perception/sam_model.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <opencv2/imgproc.hpp>

#include "ctxmap/core/error.hpp"
#include "ctxmap/perception/sam_segmenter.hpp"
#include "temp_dir.hpp"
#include "tiny_sam.hpp"

namespace ctxmap::perception {
namespace {

namespace fs = std::filesystem;
using ctxmap::testing::TempDir;

#define SKIP_WITHOUT_ONNXRUNTIME()                             \
  if (!built_with_onnxruntime())                               \
  GTEST_SKIP() << "built without ONNX Runtime (scripts/setup " \
                  "installs it)"

struct Models {
  TempDir dir{"sam"};
  SamModelConfig config;
};

// SAM 1 tiny models in a temp dir, with decoder parameters p.
std::unique_ptr<Models> sam_models(const test::TinySamDecoderParams& p = {}) {
  auto m = std::make_unique<Models>();
  m->config.encoder = (m->dir / "encoder.onnx").string();
  m->config.decoder = (m->dir / "decoder.onnx").string();
  m->config.threads = 1;
  test::write_tiny_sam_encoder(m->config.encoder);
  test::write_tiny_sam_decoder(m->config.decoder, p);
  return m;
}

std::unique_ptr<Models> sam2_models(const test::TinySam2DecoderParams& p = {}) {
  auto m = std::make_unique<Models>();
  m->config.family = "sam2";
  m->config.encoder = (m->dir / "encoder.onnx").string();
  m->config.decoder = (m->dir / "decoder.onnx").string();
  m->config.threads = 1;
  test::write_tiny_sam2_encoder(m->config.encoder);
  test::write_tiny_sam2_decoder(m->config.decoder, p);
  return m;
}

Prompt point(double u, double v) {
  return {{core::Vec2(u, v)}, {1}, std::nullopt};
}

int inside(const cv::Mat& logits) {
  cv::Mat in = logits > 0.0f;
  return cv::countNonZero(in);
}

TEST(SamModel, DecodesAtThePromptInImagePixelsWithTheMultimaskOutputs) {
  SKIP_WITHOUT_ONNXRUNTIME();
  test::TinySamDecoderParams p;  // radius 30, 20, 30, 40 px; softness 10
  p.iou_slope = 0.5f;
  const auto m = sam_models(p);
  const SamModel model(m->config);
  EXPECT_EQ(model.family(), "sam");
  EXPECT_FALSE(model.batched());  // the official export: one prompt per run
  const cv::Mat image(480, 640, CV_8UC3, cv::Scalar(40, 80, 120));
  const auto e = model.encode(image);
  ASSERT_EQ(e->image_size, image.size());
  // (320, 240) is (512, 384) in the 1024 frame (scale 1.6), back to (320, 240) by the decoder.
  const auto multi = model.decode(*e, {point(320, 240)}, true);
  ASSERT_EQ(multi.size(), 1u);
  ASSERT_EQ(multi[0].logits.size(), 3u);  // masks 1..3 of 4
  for (int k = 0; k < 3; ++k) {
    const cv::Mat& l = multi[0].logits[k];
    ASSERT_EQ(l.size(), image.size());
    const float r = p.radius[k + 1];
    EXPECT_FLOAT_EQ(l.at<float>(240, 320), r * r / 10.0f);
    // Exactly on the circle's axis: d = r - 1 inside, d = r + 1 outside.
    EXPECT_GT(l.at<float>(240, 320 + static_cast<int>(r) - 1), 0.0f);
    EXPECT_LT(l.at<float>(240, 320 + static_cast<int>(r) + 1), 0.0f);
    // iou_base - slope * y_1024 / 1024 with y_1024 = 384.
    EXPECT_NEAR(multi[0].iou_predictions[k], p.iou_base[k + 1] - 0.5 * 384 / 1024, 1e-6);
  }
  // Single-mask: the decoder's mask 0.
  const auto single = model.decode(*e, {point(100, 50)}, false);
  ASSERT_EQ(single[0].logits.size(), 1u);
  EXPECT_FLOAT_EQ(single[0].logits[0].at<float>(50, 100), 30.0f * 30.0f / 10.0f);
  EXPECT_NEAR(single[0].iou_predictions[0], p.iou_base[0] - 0.5 * (50 * 1.6) / 1024, 1e-6);
  EXPECT_EQ(model.timing().encoder_runs, 1);
  EXPECT_EQ(model.timing().decoder_runs, 2);
}

TEST(SamModel, BoxCornersAndBackgroundPointsReachTheDecoder) {
  SKIP_WITHOUT_ONNXRUNTIME();
  const auto m = sam_models();
  const SamModel model(m->config);
  const cv::Mat image(480, 640, CV_8UC3, cv::Scalar::all(0));
  const auto e = model.encode(image);
  // The tiny decoder centres its masks on the mean of the points with labels >= 0: a box's two
  // corners (labels 2, 3) average to its centre; with the padding point counted it would not.
  Prompt box;
  box.box = cv::Rect2d(300, 200, 40, 80);  // centre (320, 240)
  const auto out = model.decode(*e, {box}, false);
  EXPECT_FLOAT_EQ(out[0].logits[0].at<float>(240, 320), 90.0f);
  // A foreground and a background point: their mean, (200, 100).
  Prompt two{{core::Vec2(150, 100), core::Vec2(250, 100)}, {1, 0}, std::nullopt};
  EXPECT_FLOAT_EQ(model.decode(*e, {two}, false)[0].logits[0].at<float>(100, 200), 90.0f);
}

TEST(SamModel, BatchesPromptsWhenTheDecoderTakesABatch) {
  SKIP_WITHOUT_ONNXRUNTIME();
  test::TinySamDecoderParams p;
  p.dynamic_batch = true;
  const auto m = sam_models(p);
  const SamModel model(m->config);
  EXPECT_TRUE(model.batched());
  const cv::Mat image(120, 160, CV_8UC3, cv::Scalar::all(0));
  const auto e = model.encode(image);
  std::vector<Prompt> prompts;
  for (int i = 0; i < 5; ++i) prompts.push_back(point(20 + 30 * i, 60));
  Prompt box;
  box.box = cv::Rect2d(10, 10, 20, 20);  // two corners, no padding point: as long as a point's
  prompts.push_back(box);                // prompt (point and padding), the same batch
  // Two points and the padding point: a tensor of another shape, its own run.
  prompts.push_back({{core::Vec2(10, 20), core::Vec2(30, 20)}, {1, 1}, std::nullopt});
  const auto out = model.decode(*e, prompts, true);
  ASSERT_EQ(out.size(), 7u);
  for (int i = 0; i < 5; ++i)
    EXPECT_FLOAT_EQ(out[i].logits[0].at<float>(60, 20 + 30 * i), 20.0f * 20.0f / 10.0f) << i;
  EXPECT_FLOAT_EQ(out[5].logits[0].at<float>(20, 20), 20.0f * 20.0f / 10.0f);
  EXPECT_FLOAT_EQ(out[6].logits[0].at<float>(20, 20), 20.0f * 20.0f / 10.0f);
  EXPECT_EQ(model.timing().decoder_runs, 2);
}

TEST(SamModel, SingleMaskExportsGiveOneMaskEitherWay) {
  SKIP_WITHOUT_ONNXRUNTIME();
  test::TinySamDecoderParams p;
  p.multimask_outputs = false;
  const auto m = sam_models(p);
  const SamModel model(m->config);
  const auto e = model.encode(cv::Mat(100, 100, CV_8UC3, cv::Scalar::all(0)));
  EXPECT_EQ(model.decode(*e, {point(50, 50)}, true)[0].logits.size(), 1u);
}

TEST(SamModel, Sam2MasksAreResizedFromTheSquaredLowResolutionFrame) {
  SKIP_WITHOUT_ONNXRUNTIME();
  auto m = sam2_models();     // radius 5, 7.5, 10 low-res px, iou 0.80, 0.95, 0.90
  m->config.family = "auto";  // told apart by the encoder's high-resolution outputs
  const SamModel model(m->config);
  EXPECT_EQ(model.family(), "sam2");
  const cv::Mat image(480, 640, CV_8UC3, cv::Scalar::all(0));
  const auto e = model.encode(image);
  const auto multi = model.decode(*e, {point(320, 240)}, true);
  ASSERT_EQ(multi[0].logits.size(), 3u);
  const float r = 10.0f;  // mask 2, low-res px: x4 in the 1024 frame, then x 640/1024, x 480/1024
  const cv::Mat& l = multi[0].logits[2];
  ASSERT_EQ(l.size(), image.size());
  EXPECT_GT(l.at<float>(240, 320), 0.0f);
  EXPECT_GT(l.at<float>(240, 320 + static_cast<int>(0.9 * r * 4 * 0.625)), 0.0f);
  EXPECT_LT(l.at<float>(240, 320 + static_cast<int>(1.1 * r * 4 * 0.625) + 1), 0.0f);
  EXPECT_GT(l.at<float>(240 + static_cast<int>(0.9 * r * 4 * 0.46875), 320), 0.0f);
  EXPECT_LT(l.at<float>(240 + static_cast<int>(1.1 * r * 4 * 0.46875) + 1, 320), 0.0f);
  // An ellipse of semi-axes 25 x 18.75 px: area pi * 25 * 18.75 = 1473 px.
  EXPECT_NEAR(inside(l), 1473, 60);
  // Single-mask from a multimask-only export: the best predicted one (mask 1, iou 0.95).
  const auto single = model.decode(*e, {point(320, 240)}, false);
  ASSERT_EQ(single[0].logits.size(), 1u);
  EXPECT_FLOAT_EQ(single[0].iou_predictions[0], 0.95f);
  EXPECT_NEAR(inside(single[0].logits[0]), 3.14159 * 7.5 * 4 * 0.625 * 7.5 * 4 * 0.46875, 40);
}

// The message of the core::Error that f throws, or "" when it throws none.
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const core::Error& e) {
    return core::format_error(e.message(), e.location());
  }
  return {};
}

TEST(SamModel, RejectsModelsWithTheWrongContractInOneLine) {
  SKIP_WITHOUT_ONNXRUNTIME();
  const auto m = sam_models();
  const fs::path bad = m->dir / "bad.onnx";

  test::write_tiny_sam_decoder(bad, {}, {.rename = {{"point_coords", "coords"}}});
  SamModelConfig c = m->config;
  c.decoder = bad.string();
  std::string why = error_of([&] { SamModel{c}; });
  EXPECT_NE(why.find(bad.string()), std::string::npos) << why;
  EXPECT_NE(why.find("no input 'point_coords'"), std::string::npos) << why;
  EXPECT_EQ(why.find('\n'), std::string::npos) << why;

  test::write_tiny_sam_decoder(bad, {},
                               {.retype_inputs = {{"orig_im_size", test::onnx::ElemType::kInt64}}});
  why = error_of([&] { SamModel{c}; });
  EXPECT_NE(why.find("input 'orig_im_size': expected FLOAT [2], the model declares INT64 [2]"),
            std::string::npos)
      << why;

  c = m->config;
  c.encoder = bad.string();
  test::write_tiny_sam_encoder(bad, {.embedding_channels = 128});
  why = error_of([&] { SamModel{c}; });
  EXPECT_NE(why.find("output 'image_embeddings': expected FLOAT [1,256,64,64], the model "
                     "declares FLOAT [1,128,64,64]"),
            std::string::npos)
      << why;

  // SAM 1 files given as SAM 2.
  c = m->config;
  c.family = "sam2";
  why = error_of([&] { SamModel{c}; });
  EXPECT_NE(why.find(m->config.encoder), std::string::npos) << why;
  EXPECT_NE(why.find("'image'"), std::string::npos) << why;
}

TEST(SamModel, NamesAMissingOrUnreadableModelFile) {
  SKIP_WITHOUT_ONNXRUNTIME();
  const auto m = sam_models();
  SamModelConfig c = m->config;
  c.decoder = (m->dir / "missing.onnx").string();
  std::string why = error_of([&] { SamModel{c}; });
  EXPECT_NE(why.find("missing.onnx: no such model file"), std::string::npos) << why;

  const fs::path junk = m->dir / "junk.onnx";
  std::ofstream(junk) << "not a model\n";
  c.decoder = junk.string();
  why = error_of([&] { SamModel{c}; });
  EXPECT_NE(why.find("junk.onnx: ONNX Runtime cannot load the model"), std::string::npos) << why;
  EXPECT_EQ(why.find('\n'), std::string::npos) << why;

  c = m->config;
  c.encoder.clear();
  why = error_of([&] { SamModel{c}; });
  EXPECT_NE(why.find("perception.segmentation.sam.encoder"), std::string::npos) << why;
}

TEST(SamModel, ImageSizesTheEncoderCannotTakeAreRefusedBeforeAnyImage) {
  SKIP_WITHOUT_ONNXRUNTIME();
  const auto m = sam_models();
  SegmenterConfig config;
  config.backend = "sam";
  config.sam.model = m->config;
  const auto segmenter = make_segmenter(config);
  EXPECT_NO_THROW(segmenter->check_image_size({640, 480}));
  EXPECT_NO_THROW(segmenter->check_image_size({2048, 2}));  // 2 * 0.5 = 1 px high in the input
  const std::string why = error_of([&] { segmenter->check_image_size({4000, 1}); });
  EXPECT_NE(why.find("SAM cannot take 4000x1 images"), std::string::npos) << why;
  EXPECT_NE(error_of([&] { segmenter->check_image_size({0, 0}); }), "");
}

TEST(SamModel, TheEncoderSeesThePreprocessedImage) {
  SKIP_WITHOUT_ONNXRUNTIME();
  // The tiny encoder averages 16 x 16 patches; the tiny decoder ignores the embedding. What the
  // encoder computed is reachable only through a session of its own.
  const auto m = sam_models();
  const OnnxSession encoder(m->config.encoder, 1);
  const cv::Mat image(480, 640, CV_8UC3, cv::Scalar(10, 20, 30));
  const SamInput in = sam_preprocess(image);
  const auto out = encoder.run({{"images", TensorType::kFloat, {1, 3, 1024, 1024}, in.chw.data()}},
                               {"image_embeddings"});
  ASSERT_EQ(out[0].shape, (std::vector<std::int64_t>{1, 256, 64, 64}));
  const auto emb = [&](int c, int i, int j) { return out[0].data[(c * 64 + i) * 64 + j]; };
  // Channel c copies RGB plane c % 3: inside the image (rows < 768 / 16 = 48) the normalised
  // colour, in the padding 0.
  EXPECT_NEAR(emb(0, 10, 10), (30 - 123.675) / 58.395, 1e-4);
  EXPECT_NEAR(emb(4, 10, 10), (20 - 116.28) / 57.12, 1e-4);
  EXPECT_NEAR(emb(2, 47, 63), (10 - 103.53) / 57.375, 1e-4);
  EXPECT_EQ(emb(0, 48, 0), 0.0f);
}

}  // namespace
}  // namespace ctxmap::perception
