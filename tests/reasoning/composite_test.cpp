#include "ctxmap/reasoning/composite.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <iostream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <string>

#include "ctxmap/core/config_fields.hpp"
#include "ctxmap/core/error.hpp"
#include "ctxmap/io/recording.hpp"
#include "demo_recording.hpp"

namespace ctxmap::reasoning {
namespace {

// A textured frame (so a wrong crop shows up as wrong pixels) with a filled disc as the mask.
struct Scene {
  cv::Mat image;
  cv::Mat mask;
  cv::Rect box;
};

Scene make_scene(int width = 320, int height = 240, cv::Point centre = {200, 120},
                 int radius = 30) {
  Scene s;
  s.image.create(height, width, CV_8UC3);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      s.image.at<cv::Vec3b>(y, x) =
          cv::Vec3b(static_cast<uchar>(40 + (x * 7) % 120), static_cast<uchar>(60 + (y * 5) % 100),
                    static_cast<uchar>(80 + ((x + y) * 3) % 90));
  s.mask = cv::Mat::zeros(height, width, CV_8UC1);
  cv::circle(s.mask, centre, radius, cv::Scalar(255), cv::FILLED);
  s.box = cv::boundingRect(s.mask);
  return s;
}

CompositeConfig no_scaling() {
  CompositeConfig c;
  c.max_side = 4096;
  return c;
}

void expect_error(const std::function<void()>& f, const std::string& part) {
  try {
    f();
    ADD_FAILURE() << "no error, expected one containing '" << part << "'";
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

TEST(Composite, LeftIsTheFrameRightIsTheCloseUpAtTheSameHeight) {
  const Scene s = make_scene();
  const CompositeConfig c = no_scaling();
  const cv::Mat out = render_composite(s.image, s.mask, s.box, c);
  const cv::Rect crop = padded_crop(s.box, c.crop_padding, s.image.size());
  const int right = static_cast<int>(std::lround(crop.width * 240.0 / crop.height));
  ASSERT_EQ(out.type(), CV_8UC3);
  EXPECT_EQ(out.rows, 240);
  EXPECT_EQ(out.cols, 320 + kCompositeSeparatorPx + right);
}

TEST(Composite, CropIsTheBoxGrownByThePaddingAndClampedToTheImage) {
  const Scene s = make_scene();
  const cv::Rect crop = padded_crop(s.box, 0.25, s.image.size());
  EXPECT_EQ(crop & s.box, s.box);  // contains the box
  const int px = static_cast<int>(std::lround(s.box.width * 0.25));
  EXPECT_EQ(crop.x, s.box.x - px);
  EXPECT_EQ(crop.width, s.box.width + 2 * px);
  // A box at the corner cannot grow past the image.
  const cv::Rect corner = padded_crop({0, 0, 40, 20}, 0.5, {100, 100});
  EXPECT_EQ(corner, cv::Rect(0, 0, 60, 30));
}

TEST(Composite, CloseUpShowsTheBoxRegion) {
  const Scene s = make_scene();
  CompositeConfig c = no_scaling();
  c.crop_padding = 0.0;
  // A box as tall as the image: the close-up is the box's pixels, unscaled.
  const cv::Rect box(150, 0, 60, 240);
  cv::Mat mask = cv::Mat::zeros(s.image.size(), CV_8UC1);
  mask(box).setTo(255);
  const cv::Mat out = render_composite(s.image, mask, box, c);
  ASSERT_EQ(out.cols, 320 + kCompositeSeparatorPx + 60);
  const cv::Mat right = out(cv::Rect(320 + kCompositeSeparatorPx, 0, 60, 240));
  EXPECT_EQ(cv::norm(right, s.image(box), cv::NORM_INF), 0.0);
}

TEST(Composite, MaskIsGreenAndTheRestOfTheFrameUnchanged) {
  const Scene s = make_scene();
  const CompositeConfig c = no_scaling();
  const cv::Mat out = render_composite(s.image, s.mask, s.box, c);
  const cv::Mat left = out(cv::Rect(0, 0, 320, 240));
  cv::Mat near_mask;
  cv::dilate(s.mask, near_mask, cv::Mat(), {-1, -1}, c.outline_px + 1);
  int inside = 0;
  for (int y = 0; y < 240; ++y)
    for (int x = 0; x < 320; ++x) {
      const cv::Vec3b before = s.image.at<cv::Vec3b>(y, x);
      const cv::Vec3b after = left.at<cv::Vec3b>(y, x);
      if (s.mask.at<uchar>(y, x)) {
        ++inside;
        ASSERT_GT(after[1], before[1]) << x << "," << y;
        ASSERT_LE(after[0], before[0]) << x << "," << y;
        ASSERT_LE(after[2], before[2]) << x << "," << y;
      } else if (!near_mask.at<uchar>(y, x)) {
        ASSERT_EQ(after, before) << x << "," << y;
      }
    }
  EXPECT_GT(inside, 2000);
}

TEST(Composite, OutlineIsPureGreenOnTheMaskBorder) {
  const Scene s = make_scene();
  const cv::Mat out = render_composite(s.image, s.mask, s.box, no_scaling());
  // The disc's leftmost pixel lies on the contour.
  EXPECT_EQ(out.at<cv::Vec3b>(120, 170), cv::Vec3b(0, 255, 0));
  // Its centre is only tinted.
  EXPECT_NE(out.at<cv::Vec3b>(120, 200), cv::Vec3b(0, 255, 0));
}

TEST(Composite, ScaledDownSoTheLongestSideIsBounded) {
  const Scene s = make_scene(1280, 960, {600, 500}, 120);
  CompositeConfig c;
  c.max_side = 768;
  const cv::Mat out = render_composite(s.image, s.mask, s.box, c);
  EXPECT_LE(std::max(out.cols, out.rows), 768);
  EXPECT_GE(std::max(out.cols, out.rows), 766);
  // The aspect ratio survives the scaling.
  const cv::Mat full = render_composite(s.image, s.mask, s.box, no_scaling());
  EXPECT_NEAR(double(out.cols) / out.rows, double(full.cols) / full.rows, 0.01);
}

TEST(Composite, NeverScaledUp) {
  const Scene s = make_scene(160, 120, {80, 60}, 20);
  CompositeConfig c;
  c.max_side = 768;
  const cv::Mat out = render_composite(s.image, s.mask, s.box, c);
  EXPECT_EQ(out.rows, 120);
  EXPECT_LT(out.cols, 768);
}

TEST(Composite, JpegRoundTrip) {
  const Scene s = make_scene();
  const cv::Mat out = render_composite(s.image, s.mask, s.box, CompositeConfig{});
  const std::string jpeg = encode_jpeg(out, 85);
  ASSERT_GT(jpeg.size(), 4u);
  EXPECT_EQ(static_cast<unsigned char>(jpeg[0]), 0xFF);
  EXPECT_EQ(static_cast<unsigned char>(jpeg[1]), 0xD8);
  const std::vector<uchar> bytes(jpeg.begin(), jpeg.end());
  const cv::Mat decoded = cv::imdecode(bytes, cv::IMREAD_COLOR);
  ASSERT_FALSE(decoded.empty());
  EXPECT_EQ(decoded.size(), out.size());
  // Lossy, but close.
  EXPECT_LT(cv::norm(decoded, out, cv::NORM_L1) / out.total() / 3, 8.0);
  // Lower quality, fewer bytes.
  EXPECT_LT(encode_jpeg(out, 20).size(), jpeg.size());
}

TEST(Composite, BadInputsThrowSayingWhatIsWrong) {
  const Scene s = make_scene();
  const CompositeConfig c;
  expect_error([&] { render_composite(cv::Mat(), s.mask, s.box, c); }, "image is empty");
  cv::Mat grey;
  cv::cvtColor(s.image, grey, cv::COLOR_BGR2GRAY);
  expect_error([&] { render_composite(grey, s.mask, s.box, c); }, "8UC3");
  cv::Mat small_mask = cv::Mat::zeros(120, 160, CV_8UC1);
  expect_error([&] { render_composite(s.image, small_mask, s.box, c); },
               "mask is 160x120 but the image is 320x240");
  const cv::Mat empty_mask = cv::Mat::zeros(s.image.size(), CV_8UC1);
  expect_error([&] { render_composite(s.image, empty_mask, s.box, c); }, "mask is empty");
  expect_error([&] { render_composite(s.image, cv::Mat(), s.box, c); }, "mask is empty");
  expect_error([&] { render_composite(s.image, s.mask, cv::Rect(), c); }, "box is empty");
  expect_error([&] { render_composite(s.image, s.mask, cv::Rect(400, 300, 10, 10), c); },
               "box is empty inside the image");
  CompositeConfig bad;
  bad.mask_alpha = 1.5;
  expect_error([&] { render_composite(s.image, s.mask, s.box, bad); }, "mask_alpha");
  expect_error([&] { encode_jpeg(cv::Mat(), 85); }, "image is empty");
  expect_error([&] { encode_jpeg(s.image, 0); }, "1..100");
}

TEST(Composite, ConfigDefaultsAreDocumentedAndReadBack) {
  const std::string text = core::describe_defaults(CompositeConfig{});
  EXPECT_NE(text.find("max_side: 768"), std::string::npos) << text;
  EXPECT_NE(text.find("mask_alpha: 0.45"), std::string::npos) << text;
  CompositeConfig c;
  core::read_yaml(YAML::Load("{max_side: 512, outline_px: 0}"), c, "test.yaml");
  EXPECT_EQ(c.max_side, 512);
  EXPECT_EQ(c.outline_px, 0);
  EXPECT_EQ(c.jpeg_quality, 85);
}

}  // namespace
}  // namespace ctxmap::reasoning
