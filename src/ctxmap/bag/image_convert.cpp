#include "ctxmap/bag/image_convert.hpp"

#include <fmt/format.h>

#include <bit>
#include <cctype>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "ctxmap/core/error.hpp"
#include "ctxmap/io/image_header.hpp"

namespace ctxmap::bag {
namespace {

struct Layout {
  int cv_type;
  int bytes_per_pixel;
  int to_bgr;  // cv::cvtColor code, -1 = none (already BGR)
};

// ROS's Bayer names give the top-left 2x2 block; OpenCV's name the block one pixel to the
// lower right, hence the crossed names (as cv_bridge maps them).
bool layout_of(const std::string& encoding, Layout& l) {
  if (encoding == "bgr8")
    l = {CV_8UC3, 3, -1};
  else if (encoding == "rgb8")
    l = {CV_8UC3, 3, cv::COLOR_RGB2BGR};
  else if (encoding == "bgra8")
    l = {CV_8UC4, 4, cv::COLOR_BGRA2BGR};
  else if (encoding == "rgba8")
    l = {CV_8UC4, 4, cv::COLOR_RGBA2BGR};
  else if (encoding == "mono8" || encoding == "8UC1")
    l = {CV_8UC1, 1, cv::COLOR_GRAY2BGR};
  else if (encoding == "mono16" || encoding == "16UC1")
    l = {CV_16UC1, 2, cv::COLOR_GRAY2BGR};
  else if (encoding == "bayer_rggb8")
    l = {CV_8UC1, 1, cv::COLOR_BayerBG2BGR};
  else if (encoding == "bayer_bggr8")
    l = {CV_8UC1, 1, cv::COLOR_BayerRG2BGR};
  else if (encoding == "bayer_gbrg8")
    l = {CV_8UC1, 1, cv::COLOR_BayerGR2BGR};
  else if (encoding == "bayer_grbg8")
    l = {CV_8UC1, 1, cv::COLOR_BayerGB2BGR};
  else
    return false;
  return true;
}

// The image's rows, copied out of the message (step honoured) and byte-swapped when the 16-bit
// data is big endian and this machine is not.
cv::Mat rows_of(const Image& image, const Layout& l) {
  if (image.width == 0 || image.height == 0)
    throw core::Error(fmt::format("zero-sized image ({}x{})", image.width, image.height));
  if (image.width > 65535 || image.height > 65535)
    throw core::Error(
        fmt::format("image {}x{} exceeds 65535 pixels a side", image.width, image.height));
  const std::uint64_t row_bytes = std::uint64_t{image.width} * l.bytes_per_pixel;
  if (image.step < row_bytes)
    throw core::Error(fmt::format("step {} is shorter than a row of {} {} pixels ({} bytes)",
                                  image.step, image.width, image.encoding, row_bytes));
  const std::uint64_t need = std::uint64_t{image.step} * (image.height - 1) + row_bytes;
  if (image.data.size() < need)
    throw core::Error(fmt::format("data holds {} bytes, {}x{} {} with step {} needs {}",
                                  image.data.size(), image.width, image.height, image.encoding,
                                  image.step, need));
  cv::Mat view(static_cast<int>(image.height), static_cast<int>(image.width), l.cv_type,
               const_cast<std::uint8_t*>(image.data.data()), image.step);
  cv::Mat out = view.clone();
  const bool host_big = std::endian::native == std::endian::big;
  if (l.bytes_per_pixel == 2 && (image.is_bigendian != 0) != host_big) {
    for (int r = 0; r < out.rows; ++r) {
      auto* p = out.ptr<std::uint16_t>(r);
      for (int c = 0; c < out.cols; ++c)
        p[c] = static_cast<std::uint16_t>((p[c] >> 8) | (p[c] << 8));
    }
  }
  return out;
}

}  // namespace

cv::Mat image_to_bgr(const Image& image) {
  Layout l{};
  if (!layout_of(image.encoding, l))
    throw core::Error(
        fmt::format("image encoding '{}' is not read (rgb8, bgr8, rgba8, bgra8, "
                    "mono8, mono16, bayer_rggb8/bggr8/gbrg8/grbg8)",
                    image.encoding));
  cv::Mat m = rows_of(image, l);
  if (l.cv_type == CV_16UC1) m.convertTo(m, CV_8UC1, 1.0 / 257.0);
  if (l.to_bgr < 0) return m;
  cv::Mat bgr;
  cv::cvtColor(m, bgr, l.to_bgr);
  return bgr;
}

cv::Mat image_to_mono16(const Image& image) {
  if (image.encoding != "mono16" && image.encoding != "16UC1")
    throw core::Error(fmt::format("instance mask encoding '{}': expected mono16", image.encoding));
  return rows_of(image, {CV_16UC1, 2, -1});
}

bool compressed_is_rgb(const std::string& format) {
  const auto pos = format.find("compressed");
  if (pos == std::string::npos) return false;
  std::string after = format.substr(pos + 10);
  after.erase(0, after.find_first_not_of(' '));
  return after.rfind("rgb", 0) == 0;
}

ConvertedImage convert_compressed(const CompressedImage& image) {
  std::string format;
  for (char ch : image.format)
    format += static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  if (format.find("jpeg") == std::string::npos && format.find("jpg") == std::string::npos &&
      format.find("png") == std::string::npos)
    throw core::Error(
        fmt::format("compressed image format '{}' is not read (jpeg, png)", image.format));
  if (image.data.empty()) throw core::Error("zero-sized image (no data)");
  const std::string bytes(image.data.begin(), image.data.end());
  std::istringstream in(bytes);
  const io::ImageHeader h = io::read_image_header(in, "compressed image");
  ConvertedImage out;
  out.width = h.width;
  out.height = h.height;
  const bool rgb = compressed_is_rgb(format);
  if (!rgb && h.channels == 3 && h.bit_depth == 8) {
    out.encoded = bytes;
    return out;
  }
  out.bgr = cv::imdecode(image.data, cv::IMREAD_COLOR);
  if (out.bgr.empty()) throw core::Error("compressed image does not decode");
  if (rgb) cv::cvtColor(out.bgr, out.bgr, cv::COLOR_RGB2BGR);
  return out;
}

}  // namespace ctxmap::bag
