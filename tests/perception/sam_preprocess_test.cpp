// SAM's encoder input against hand-computed pixels: the resize of the longer side to 1024, the
// reference normalisation and the zero padding (sam), the square resize with ImageNet statistics
// (sam2).

#include <gtest/gtest.h>

#include "ctxmap/core/error.hpp"
#include "ctxmap/perception/sam_model.hpp"

namespace ctxmap::perception {
namespace {

constexpr std::size_t kSide = 1024;
constexpr std::size_t kPlane = kSide * kSide;

float at(const SamInput& in, int channel, int x, int y) {
  return in.chw[channel * kPlane + static_cast<std::size_t>(y) * kSide + x];
}

TEST(SamPreprocess, ResizesTheLongerSideNormalisesAndPadsWithZeros) {
  // Two pixels side by side (BGR): red on the left, blue on the right.
  cv::Mat bgr(1, 2, CV_8UC3);
  bgr.at<cv::Vec3b>(0, 0) = {0, 0, 200};
  bgr.at<cv::Vec3b>(0, 1) = {100, 0, 0};
  const SamInput in = sam_preprocess(bgr);
  ASSERT_EQ(in.chw.size(), 3 * kPlane);
  EXPECT_EQ(in.resized, cv::Size(1024, 512));
  // The outermost output pixels take their source pixel's value unblended.
  EXPECT_NEAR(at(in, 0, 0, 0), (200 - 123.675) / 58.395, 1e-5);      // R, left
  EXPECT_NEAR(at(in, 1, 0, 0), (0 - 116.28) / 57.12, 1e-5);          // G, left
  EXPECT_NEAR(at(in, 2, 0, 0), (0 - 103.53) / 57.375, 1e-5);         // B, left
  EXPECT_NEAR(at(in, 0, 1023, 511), (0 - 123.675) / 58.395, 1e-5);   // R, right
  EXPECT_NEAR(at(in, 2, 1023, 511), (100 - 103.53) / 57.375, 1e-5);  // B, right
  // Halfway, bilinear: the two pixels' mean, up to 8-bit rounding of the resize.
  EXPECT_NEAR(at(in, 0, 511, 100), (100 - 123.675) / 58.395, 1.0 / 58.395);
  // Below the image: zeros after normalisation, in every plane.
  for (int c = 0; c < 3; ++c) {
    EXPECT_EQ(at(in, c, 0, 512), 0.0f);
    EXPECT_EQ(at(in, c, 1023, 1023), 0.0f);
  }
}

TEST(SamPreprocess, RoundsTheShorterSideAsTheReference) {
  // 1000 x 333: scale 1.024, 333 * 1.024 = 340.99 -> int(340.99 + 0.5) = 341.
  EXPECT_EQ(sam_preprocess(cv::Mat(333, 1000, CV_8UC3, cv::Scalar::all(0))).resized,
            cv::Size(1024, 341));
  EXPECT_EQ(sam_preprocess(cv::Mat(480, 640, CV_8UC3, cv::Scalar::all(0))).resized,
            cv::Size(1024, 768));
  // Portrait: the height is the longer side.
  EXPECT_EQ(sam_preprocess(cv::Mat(2048, 1000, CV_8UC3, cv::Scalar::all(0))).resized,
            cv::Size(500, 1024));
}

TEST(SamPreprocess, DownscalesUniformImagesExactly) {
  const SamInput in = sam_preprocess(cv::Mat(1024, 2048, CV_8UC3, cv::Scalar(10, 20, 30)));
  EXPECT_EQ(in.resized, cv::Size(1024, 512));
  EXPECT_NEAR(at(in, 0, 700, 300), (30 - 123.675) / 58.395, 1e-5);
  EXPECT_NEAR(at(in, 1, 700, 300), (20 - 116.28) / 57.12, 1e-5);
  EXPECT_NEAR(at(in, 2, 700, 300), (10 - 103.53) / 57.375, 1e-5);
  EXPECT_EQ(at(in, 0, 700, 600), 0.0f);
}

TEST(Sam2Preprocess, SquashesToTheSquareWithImageNetStatistics) {
  const SamInput in = sam2_preprocess(cv::Mat(480, 640, CV_8UC3, cv::Scalar(10, 20, 30)));
  EXPECT_EQ(in.resized, cv::Size(1024, 1024));
  for (const auto& [x, y] : {std::pair{0, 0}, {1023, 1023}, {500, 900}}) {
    EXPECT_NEAR(at(in, 0, x, y), (30 / 255.0 - 0.485) / 0.229, 1e-5);
    EXPECT_NEAR(at(in, 1, x, y), (20 / 255.0 - 0.456) / 0.224, 1e-5);
    EXPECT_NEAR(at(in, 2, x, y), (10 / 255.0 - 0.406) / 0.225, 1e-5);
  }
}

TEST(SamPreprocess, RejectsImagesItCannotTake) {
  EXPECT_THROW(sam_preprocess(cv::Mat()), core::Error);
  EXPECT_THROW(sam_preprocess(cv::Mat(10, 10, CV_8UC1, cv::Scalar(0))), core::Error);
  EXPECT_THROW(sam2_preprocess(cv::Mat(10, 10, CV_16UC3, cv::Scalar::all(0))), core::Error);
  // 1 x 4000: the height would round to 0 px in the 1024 input.
  EXPECT_THROW(sam_preprocess(cv::Mat(1, 4000, CV_8UC3, cv::Scalar::all(0))), core::Error);
}

}  // namespace
}  // namespace ctxmap::perception
