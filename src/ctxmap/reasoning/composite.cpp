#include "ctxmap/reasoning/composite.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "ctxmap/core/error.hpp"

namespace ctxmap::reasoning {

namespace {

const cv::Scalar kGreen(0, 255, 0);
const cv::Scalar kSeparator(255, 255, 255);

std::string size_text(cv::Size s) {
  return std::to_string(s.width) + "x" + std::to_string(s.height);
}

}  // namespace

void validate(const CompositeConfig& c) {
  core::validate(c);  // the bounds declared with the fields
}

cv::Rect padded_crop(const cv::Rect& box, double padding, cv::Size image) {
  const int px = static_cast<int>(std::lround(box.width * padding));
  const int py = static_cast<int>(std::lround(box.height * padding));
  const cv::Rect grown(box.x - px, box.y - py, box.width + 2 * px, box.height + 2 * py);
  return grown & cv::Rect(cv::Point(0, 0), image);
}

cv::Mat render_composite(const cv::Mat& bgr, const cv::Mat& mask_bitmap, const cv::Rect& box,
                         const CompositeConfig& config) {
  validate(config);
  if (bgr.empty()) throw core::Error("composite view: the image is empty");
  if (bgr.type() != CV_8UC3)
    throw core::Error("composite view: the image must be 8-bit BGR (8UC3), got " +
                      std::to_string(bgr.channels()) + " channel(s) of depth " +
                      std::to_string(bgr.depth()));
  if (mask_bitmap.empty()) throw core::Error("composite view: the mask is empty (no bitmap)");
  if (mask_bitmap.type() != CV_8UC1)
    throw core::Error("composite view: the mask must be 8-bit single-channel (8UC1)");
  if (mask_bitmap.size() != bgr.size())
    throw core::Error("composite view: the mask is " + size_text(mask_bitmap.size()) +
                      " but the image is " + size_text(bgr.size()));
  if (cv::countNonZero(mask_bitmap) == 0)
    throw core::Error("composite view: the mask is empty (no pixel set)");
  const cv::Rect inside = box & cv::Rect(cv::Point(0, 0), bgr.size());
  if (box.empty() || inside.empty())
    throw core::Error("composite view: the mask's box is empty" +
                      std::string(box.empty() ? "" : " inside the image") + " (" +
                      std::to_string(box.x) + "," + std::to_string(box.y) + " " +
                      std::to_string(box.width) + "x" + std::to_string(box.height) + ")");

  // Left: the frame with the mask blended towards green, so the object stays recognisable
  // underneath, and an outline so thin or small masks are still found at a glance.
  cv::Mat left = bgr.clone();
  cv::Mat green(bgr.size(), CV_8UC3, kGreen);
  cv::Mat blended;
  cv::addWeighted(bgr, 1.0 - config.mask_alpha, green, config.mask_alpha, 0.0, blended);
  blended.copyTo(left, mask_bitmap);
  if (config.outline_px > 0) {
    std::vector<std::vector<cv::Point>> contours;
    cv::findContours(mask_bitmap.clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
    cv::drawContours(left, contours, -1, kGreen, config.outline_px, cv::LINE_8);
  }

  // Right: the raw frame around the object, so the close-up shows its texture, text and parts
  // without the tint.
  const cv::Rect crop = padded_crop(inside, config.crop_padding, bgr.size());
  const int height = bgr.rows;
  const int crop_width =
      std::max(1, static_cast<int>(std::lround(crop.width * double(height) / crop.height)));
  cv::Mat right;
  cv::resize(bgr(crop), right, cv::Size(crop_width, height), 0, 0,
             crop.height > height ? cv::INTER_AREA : cv::INTER_CUBIC);

  cv::Mat composite(height, left.cols + kCompositeSeparatorPx + right.cols, CV_8UC3, kSeparator);
  left.copyTo(composite(cv::Rect(0, 0, left.cols, height)));
  right.copyTo(composite(cv::Rect(left.cols + kCompositeSeparatorPx, 0, right.cols, height)));

  const int longest = std::max(composite.cols, composite.rows);
  if (longest <= config.max_side) return composite;
  // Floor, so neither side ends up above max_side after rounding.
  const double scale = double(config.max_side) / longest;
  const cv::Size scaled(std::max(1, static_cast<int>(composite.cols * scale)),
                        std::max(1, static_cast<int>(composite.rows * scale)));
  cv::Mat out;
  cv::resize(composite, out, scaled, 0, 0, cv::INTER_AREA);
  return out;
}

std::string encode_jpeg(const cv::Mat& bgr, int quality) {
  if (bgr.empty()) throw core::Error("JPEG encoding: the image is empty");
  if (bgr.type() != CV_8UC3 && bgr.type() != CV_8UC1)
    throw core::Error("JPEG encoding: the image must be 8-bit BGR (8UC3) or grey (8UC1)");
  if (quality < 1 || quality > 100)
    throw core::Error("JPEG encoding: quality must be in 1..100, got " + std::to_string(quality));
  std::vector<uchar> bytes;
  if (!cv::imencode(".jpg", bgr, bytes, {cv::IMWRITE_JPEG_QUALITY, quality}))
    throw core::Error("JPEG encoding failed");
  return std::string(bytes.begin(), bytes.end());
}

}  // namespace ctxmap::reasoning
