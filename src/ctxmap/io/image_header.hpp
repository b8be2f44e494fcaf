#pragma once
// Image size from the first bytes of a PNG or JPEG file, without decoding: Recording::open checks
// every image and mask of a recording this way, which is far cheaper than decoding thousands of
// frames just to learn that one has the wrong size.

#include <filesystem>
#include <istream>
#include <string>

namespace ctxmap::io {

enum class ImageFormat { kPng, kJpeg };

struct ImageHeader {
  ImageFormat format = ImageFormat::kPng;
  int width = 0;
  int height = 0;
  int channels = 0;   // PNG: from the colour type (palette = 1); JPEG: number of components
  int bit_depth = 0;  // bits per sample (PNG bit depth, JPEG sample precision)
};

// Throws core::Error naming the file for unreadable, truncated, unknown or zero-sized images.
ImageHeader read_image_header(const std::filesystem::path& path);
// The same from a stream; `name` is the file named in errors.
ImageHeader read_image_header(std::istream& in, const std::string& name);

}  // namespace ctxmap::io
