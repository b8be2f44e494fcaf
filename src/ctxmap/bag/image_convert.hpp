#pragma once
// sensor_msgs/Image and CompressedImage to what a recording stores: 8-bit BGR (docs/
// recording-format.md "Images"). Raw images are converted (Bayer demosaiced with OpenCV, 16-bit
// grey scaled to 8 bits) and stored lossless as PNG; compressed images already in BGR order are
// kept byte for byte, those compressed from RGB-ordered data are decoded, swapped and re-stored.
#include <cstdint>
#include <opencv2/core.hpp>
#include <string>

#include "ctxmap/bag/ros_messages.hpp"

namespace ctxmap::bag {

// Throws core::Error (message without the topic: the caller adds it) for an unknown encoding, a
// step shorter than a row, data shorter than step * height, or a zero-sized image.
// mono16 is scaled to 8 bits (value / 257, so 65535 -> 255).
cv::Mat image_to_bgr(const Image& image);

// A 16-bit single-channel image (ground-truth instance masks: mono16), exactly as stored.
cv::Mat image_to_mono16(const Image& image);

struct ConvertedImage {
  std::string encoded;  // the original file bytes, kept as they are (BGR-ordered JPEG / PNG)
  cv::Mat bgr;          // or the decoded image (RGB-ordered data, or not 8-bit 3-channel)
  int width = 0, height = 0;
};

// format: "jpeg", "png", or image_transport's "<encoding>; <jpeg|png> compressed <encoding>".
// Throws core::Error for an unknown format or data that is not such an image.
ConvertedImage convert_compressed(const CompressedImage& image);

// True when a CompressedImage format string says the compressed data holds RGB, not BGR, order.
bool compressed_is_rgb(const std::string& format);

}  // namespace ctxmap::bag
