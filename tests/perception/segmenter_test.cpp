// Segmenter backends and the mask quality metric.
#include "ctxmap/perception/segmenter.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <opencv2/imgproc.hpp>
#include <random>

#include "ctxmap/core/config_fields.hpp"
#include "ctxmap/core/error.hpp"
#include "ctxmap/io/recording.hpp"
#include "ctxmap/perception/mask_quality.hpp"
#include "demo_recording.hpp"

namespace ctxmap::perception {
namespace {

Mask mask_of(const cv::Mat& bitmap) {
  Mask m;
  m.bitmap = bitmap;
  m.area = cv::countNonZero(bitmap);
  m.box = cv::boundingRect(bitmap);
  return m;
}

Mask rect_mask(cv::Size size, cv::Rect r) {
  cv::Mat b = cv::Mat::zeros(size, CV_8UC1);
  cv::rectangle(b, r, cv::Scalar(255), cv::FILLED);
  return mask_of(b);
}

double best_iou(const std::vector<Mask>& masks, const Mask& target) {
  double best = 0.0;
  for (const Mask& m : masks) best = std::max(best, mask_iou(m, target));
  return best;
}

TEST(SegmenterGraph, FindsRectanglesOnNoisyBackgroundAndDropsIt) {
  const cv::Size size(320, 240);
  cv::Mat img(size, CV_8UC3, cv::Scalar(128, 128, 128));
  cv::Mat noise(size, CV_16SC3);
  cv::theRNG().state = 12345;
  cv::randn(noise, cv::Scalar::all(0), cv::Scalar::all(8));
  const cv::Rect red(40, 40, 80, 60), blue(180, 120, 90, 70);
  cv::rectangle(img, red, cv::Scalar(40, 40, 200), cv::FILLED);
  cv::rectangle(img, blue, cv::Scalar(200, 60, 30), cv::FILLED);
  cv::Mat noisy;
  img.convertTo(noisy, CV_16SC3);
  noisy += noise;
  noisy.convertTo(img, CV_8UC3);  // saturates

  const auto seg = make_segmenter({});
  const std::vector<Mask> masks = seg->segment(img, cv::Mat());
  EXPECT_GT(best_iou(masks, rect_mask(size, red)), 0.8);
  EXPECT_GT(best_iou(masks, rect_mask(size, blue)), 0.8);
  cv::Mat bg(size, CV_8UC1, cv::Scalar(255));
  cv::rectangle(bg, red, cv::Scalar(0), cv::FILLED);
  cv::rectangle(bg, blue, cv::Scalar(0), cv::FILLED);
  EXPECT_LT(best_iou(masks, mask_of(bg)), 0.1) << "the background must be dropped";
  for (const Mask& m : masks) {
    EXPECT_EQ(m.area, cv::countNonZero(m.bitmap));
    EXPECT_EQ(m.box, cv::boundingRect(m.bitmap));
    EXPECT_GE(m.score, 0.0);
    EXPECT_LE(m.score, 1.0);
    EXPECT_EQ(m.gt_instance, -1);
  }
  // Deterministic.
  const std::vector<Mask> again = seg->segment(img, cv::Mat());
  ASSERT_EQ(again.size(), masks.size());
  for (std::size_t i = 0; i < masks.size(); ++i)
    EXPECT_EQ(cv::countNonZero(again[i].bitmap != masks[i].bitmap), 0);
}

TEST(SegmenterErrors, BadInputsAreClearErrors) {
  SegmenterConfig oc;
  oc.backend = "oracle";
  const auto oracle = make_segmenter(oc);
  const auto graph = make_segmenter({});
  const cv::Mat img(48, 64, CV_8UC3, cv::Scalar(90, 90, 90));
  EXPECT_THROW(oracle->segment(img, cv::Mat()), core::Error);
  EXPECT_THROW(oracle->segment(img, cv::Mat::zeros(40, 64, CV_16UC1)), core::Error);
  EXPECT_THROW(graph->segment(cv::Mat(), cv::Mat()), core::Error);
  EXPECT_THROW(graph->segment(cv::Mat(48, 64, CV_32FC1), cv::Mat()), core::Error);
  // A uniform image has no objects: empty result, no crash.
  EXPECT_TRUE(graph->segment(img, cv::Mat()).empty());
  SegmenterConfig bad;
  bad.backend = "sam";
  EXPECT_THROW(make_segmenter(bad), core::Error);
  bad = {};
  bad.max_area_fraction = 0;
  EXPECT_THROW(make_segmenter(bad), core::Error);
}

TEST(SegmenterConfigFields, EveryFieldIsDocumented) {
  const std::string text = core::describe_defaults(SegmenterConfig{});
  for (const char* key :
       {"backend", "graph_sigma", "graph_k", "graph_min_size", "merge_color_distance",
        "max_area_fraction", "max_border_fraction", "min_area", "close_radius"})
    EXPECT_NE(text.find(std::string(key) + ":"), std::string::npos) << key;
  EXPECT_EQ(text.find("  # \n"), std::string::npos);
}

TEST(SegmenterMaskQuality, HandMadeCase) {
  const cv::Size size(20, 10);
  cv::Mat gt = cv::Mat::zeros(size, CV_16UC1);
  gt(cv::Rect(0, 0, 10, 10)).setTo(3);  // 100 px
  gt(cv::Rect(10, 0, 5, 10)).setTo(7);  // 50 px
  gt(cv::Rect(19, 9, 1, 1)).setTo(9);   // 1 px: below min_area, not counted
  // Left half of instance 3 (IoU 0.5); exactly instance 7 (IoU 1); a stray mask over both.
  std::vector<Mask> pred = {rect_mask(size, {0, 0, 5, 10}), rect_mask(size, {10, 0, 5, 10})};
  MaskQuality q = evaluate_mask_quality(pred, gt, 10);
  EXPECT_EQ(q.instances, 2);
  EXPECT_DOUBLE_EQ(q.mean_best_iou, 0.75);
  // Instance 3 has no match at all without the first mask.
  q = evaluate_mask_quality({pred[1]}, gt, 10);
  EXPECT_DOUBLE_EQ(q.mean_best_iou, 0.5);
  const MaskQuality total = aggregate({{0.75, 2}, {0.0, 0}, {0.9, 1}});
  EXPECT_EQ(total.instances, 3);
  EXPECT_NEAR(total.mean_best_iou, 0.8, 1e-12);
  EXPECT_EQ(aggregate({}).instances, 0);
  EXPECT_DOUBLE_EQ(aggregate({}).mean_best_iou, 0.0);
}

TEST(SegmenterDemoHall, MaskQualityGraphVsOracle) {
  const io::Recording rec = io::Recording::open(testing::demo_recording());
  ASSERT_TRUE(rec.ground_truth() && rec.ground_truth()->has_masks);
  SegmenterConfig gc, oc;
  oc.backend = "oracle";
  const auto graph = make_segmenter(gc);
  const auto oracle = make_segmenter(oc);
  std::vector<MaskQuality> gq, oq;
  double graph_seconds = 0.0;
  int images = 0;
  cv::Size frame_size;
  for (std::size_t i = 0; i < rec.frames().size() && images < 20; ++i) {
    const cv::Mat img = rec.load_image(i);
    if (img.empty()) continue;
    ++images;
    frame_size = img.size();
    const cv::Mat gt = rec.load_gt_mask(i);
    const auto t0 = std::chrono::steady_clock::now();
    const std::vector<Mask> gm = graph->segment(img, gt);
    graph_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const std::vector<Mask> om = oracle->segment(img, gt);
    gq.push_back(evaluate_mask_quality(gm, gt, gc.min_area));
    oq.push_back(evaluate_mask_quality(om, gt, gc.min_area));
    for (const Mask& m : om) EXPECT_GT(m.gt_instance, 0);
  }
  ASSERT_EQ(images, 20);
  const MaskQuality g = aggregate(gq), o = aggregate(oq);
  std::printf(
      "demo hall, %d frames %dx%d, %d visible instances: graph mean best IoU %.3f, "
      "oracle %.3f, graph %.1f ms/frame\n",
      images, frame_size.width, frame_size.height, g.instances, g.mean_best_iou, o.mean_best_iou,
      1000.0 * graph_seconds / images);
  ASSERT_GT(g.instances, 0);
  EXPECT_DOUBLE_EQ(o.mean_best_iou, 1.0);  // the oracle reproduces the ground truth exactly
  // Measured 0.488 (20 frames, 194 instances, default config); the floor catches regressions.
  EXPECT_GT(g.mean_best_iou, 0.40);
}

}  // namespace
}  // namespace ctxmap::perception
