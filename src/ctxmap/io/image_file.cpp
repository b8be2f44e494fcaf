#include "ctxmap/io/image_file.hpp"

#include <fmt/format.h>

#include <cstdint>
#include <opencv2/imgcodecs.hpp>
#include <vector>

#include "ctxmap/core/error.hpp"
#include "ctxmap/io/atomic_write.hpp"

namespace ctxmap::io {

namespace {

[[noreturn]] void fail(const std::string& name, const std::string& message) {
  throw core::Error(message, {name, 0, ""});
}

std::uint32_t be32(std::string_view b, std::size_t at) {
  return (std::uint32_t{static_cast<unsigned char>(b[at])} << 24) |
         (std::uint32_t{static_cast<unsigned char>(b[at + 1])} << 16) |
         (std::uint32_t{static_cast<unsigned char>(b[at + 2])} << 8) |
         std::uint32_t{static_cast<unsigned char>(b[at + 3])};
}

unsigned byte(std::string_view b, std::size_t at) {
  return static_cast<unsigned char>(b[at]);
}

// PNG: the 8-byte signature, then chunks of length, type, data and CRC until IEND.
void check_png(std::string_view b, const std::string& name) {
  std::size_t pos = 8;
  while (pos + 8 <= b.size()) {
    const std::uint64_t length = be32(b, pos);
    const std::string type(b.substr(pos + 4, 4));
    if (pos + 12 + length > b.size())
      fail(name, "truncated PNG file (ends inside its " + type + " chunk)");
    if (type == "IEND") return;
    pos += 12 + length;
  }
  fail(name, "truncated PNG file (no IEND chunk)");
}

// After a start-of-scan segment: the entropy-coded data runs to the next marker that is not a
// stuffed byte (FF 00), a restart marker (FF D0..D7) or fill (FF FF). Returns that marker's offset.
std::size_t skip_entropy_data(std::string_view b, std::size_t pos, const std::string& name) {
  while (pos + 1 < b.size()) {
    if (byte(b, pos) != 0xFF) {
      ++pos;
      continue;
    }
    const unsigned next = byte(b, pos + 1);
    if (next == 0x00 || (next >= 0xD0 && next <= 0xD7) || next == 0xFF) {
      pos += next == 0xFF ? 1 : 2;
      continue;
    }
    return pos;
  }
  fail(name, "truncated JPEG file (ends inside the image data, no end-of-image marker)");
}

// JPEG: SOI, then marker segments (a progressive file has several scans) until EOI.
void check_jpeg(std::string_view b, const std::string& name) {
  std::size_t pos = 2;
  while (pos + 1 < b.size()) {
    if (byte(b, pos) != 0xFF) {  // stray bytes between segments: libjpeg skips them too
      ++pos;
      continue;
    }
    const unsigned marker = byte(b, pos + 1);
    if (marker == 0xD9) return;
    if (marker == 0xFF) {
      ++pos;
      continue;
    }
    if (marker == 0x01 || (marker >= 0xD0 && marker <= 0xD7)) {  // no length field
      pos += 2;
      continue;
    }
    if (pos + 4 > b.size()) break;
    const std::size_t length = (byte(b, pos + 2) << 8) | byte(b, pos + 3);
    if (pos + 2 + length > b.size())
      fail(name,
           fmt::format("truncated JPEG file (ends inside the segment of marker 0x{:02X})", marker));
    pos += 2 + length;
    if (marker == 0xDA) pos = skip_entropy_data(b, pos, name);
  }
  fail(name, "truncated JPEG file (no end-of-image marker)");
}

}  // namespace

void check_image_complete(std::string_view bytes, const std::string& name) {
  if (bytes.size() >= 8 && bytes.substr(0, 8) == "\x89PNG\r\n\x1a\n") return check_png(bytes, name);
  if (bytes.size() >= 2 && byte(bytes, 0) == 0xFF && byte(bytes, 1) == 0xD8)
    return check_jpeg(bytes, name);
  fail(name, "not a PNG or JPEG file");
}

cv::Mat read_image_file(const std::filesystem::path& path, int flags) {
  const std::string name = path.string();
  const std::string bytes = read_file(path);
  check_image_complete(bytes, name);
  cv::Mat image;
  try {
    const cv::Mat buffer(1, static_cast<int>(bytes.size()), CV_8UC1,
                         const_cast<char*>(bytes.data()));
    image = cv::imdecode(buffer, flags);
  } catch (const cv::Exception& e) {
    fail(name, std::string("cannot decode image: ") + e.what());
  }
  if (image.empty()) fail(name, "cannot decode image");
  return image;
}

}  // namespace ctxmap::io
