#include "ctxmap/io/image_header.hpp"

#include <array>
#include <cstdint>
#include <fstream>
#include <limits>

#include "ctxmap/core/error.hpp"

namespace ctxmap::io {

namespace {

constexpr std::array<unsigned char, 8> kPngSignature = {0x89, 'P',  'N',  'G',
                                                        '\r', '\n', 0x1a, '\n'};

[[noreturn]] void fail(const std::string& name, const std::string& message) {
  throw core::Error(message, {name, 0, ""});
}

// Reads exactly n bytes or fails with "truncated": a partial header is never a valid image.
void read_exact(std::istream& in, unsigned char* out, std::size_t n, const std::string& name,
                const char* what) {
  in.read(reinterpret_cast<char*>(out), static_cast<std::streamsize>(n));
  if (static_cast<std::size_t>(in.gcount()) != n)
    fail(name, std::string("truncated image file (ends inside the ") + what + ")");
}

std::uint32_t be32(const unsigned char* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) |
         std::uint32_t{p[3]};
}
std::uint16_t be16(const unsigned char* p) {
  return static_cast<std::uint16_t>((p[0] << 8) | p[1]);
}

ImageHeader read_png(std::istream& in, const std::string& name) {
  // After the signature the PNG specification requires IHDR as the first chunk, 13 bytes long.
  std::array<unsigned char, 8 + 13> b{};
  read_exact(in, b.data(), b.size(), name, "PNG IHDR chunk");
  if (be32(b.data()) != 13 || b[4] != 'I' || b[5] != 'H' || b[6] != 'D' || b[7] != 'R')
    fail(name, "corrupt PNG: the first chunk is not a valid IHDR");
  const std::uint32_t w = be32(b.data() + 8);
  const std::uint32_t h = be32(b.data() + 12);
  const int depth = b[16];
  const int colour = b[17];
  constexpr auto kMax = static_cast<std::uint32_t>(std::numeric_limits<int>::max());
  if (w == 0 || h == 0 || w > kMax || h > kMax)
    fail(name, "corrupt PNG: invalid image size " + std::to_string(w) + "x" + std::to_string(h));
  ImageHeader hdr;
  hdr.format = ImageFormat::kPng;
  hdr.width = static_cast<int>(w);
  hdr.height = static_cast<int>(h);
  hdr.bit_depth = depth;
  switch (colour) {
    case 0:
      hdr.channels = 1;
      break;  // greyscale
    case 2:
      hdr.channels = 3;
      break;  // RGB
    case 3:
      hdr.channels = 1;
      break;  // palette
    case 4:
      hdr.channels = 2;
      break;  // greyscale + alpha
    case 6:
      hdr.channels = 4;
      break;  // RGBA
    default:
      fail(name, "corrupt PNG: invalid colour type " + std::to_string(colour));
  }
  if (depth != 1 && depth != 2 && depth != 4 && depth != 8 && depth != 16)
    fail(name, "corrupt PNG: invalid bit depth " + std::to_string(depth));
  return hdr;
}

ImageHeader read_jpeg(std::istream& in, const std::string& name) {
  // Walk the marker segments up to the first start-of-frame; metadata segments (EXIF, ICC) can be
  // large, so they are skipped by seeking rather than read.
  while (true) {
    unsigned char m[2];
    read_exact(in, m, 1, name, "JPEG markers");
    if (m[0] != 0xFF) fail(name, "corrupt JPEG: expected a marker before the frame header");
    do {  // any number of 0xFF fill bytes may precede a marker code
      read_exact(in, m + 1, 1, name, "JPEG markers");
    } while (m[1] == 0xFF);
    const int code = m[1];
    if (code == 0x00) fail(name, "corrupt JPEG: stray 0xFF00 outside entropy-coded data");
    // Standalone markers carry no length.
    if (code == 0x01 || (code >= 0xD0 && code <= 0xD7)) continue;
    if (code == 0xD8) fail(name, "corrupt JPEG: repeated start-of-image marker");
    if (code == 0xD9) fail(name, "corrupt JPEG: end of image before a frame header");
    if (code == 0xDA) fail(name, "corrupt JPEG: scan data before a frame header");
    unsigned char len_bytes[2];
    read_exact(in, len_bytes, 2, name, "JPEG segment length");
    const int len = be16(len_bytes);
    if (len < 2) fail(name, "corrupt JPEG: invalid segment length");
    const bool is_sof =
        code >= 0xC0 && code <= 0xCF && code != 0xC4 && code != 0xC8 && code != 0xCC;
    if (is_sof) {
      if (len < 8) fail(name, "corrupt JPEG: frame header too short");
      unsigned char f[6];
      read_exact(in, f, 6, name, "JPEG frame header");
      ImageHeader hdr;
      hdr.format = ImageFormat::kJpeg;
      hdr.bit_depth = f[0];
      hdr.height = be16(f + 1);
      hdr.width = be16(f + 3);
      hdr.channels = f[5];
      if (hdr.height == 0) fail(name, "unsupported JPEG: height defined later by a DNL marker");
      if (hdr.width == 0 || hdr.channels == 0) fail(name, "corrupt JPEG: zero width or components");
      return hdr;
    }
    in.seekg(len - 2, std::ios::cur);
    if (!in) fail(name, "truncated image file (ends inside a JPEG segment)");
  }
}

}  // namespace

ImageHeader read_image_header(std::istream& in, const std::string& name) {
  unsigned char first[2];
  in.read(reinterpret_cast<char*>(first), 2);
  if (in.gcount() == 0) fail(name, "empty image file");
  if (in.gcount() == 2 && first[0] == 0xFF && first[1] == 0xD8) return read_jpeg(in, name);
  if (in.gcount() == 2 && first[0] == kPngSignature[0] && first[1] == kPngSignature[1]) {
    unsigned char rest[6];
    read_exact(in, rest, 6, name, "PNG signature");
    for (int i = 0; i < 6; ++i)
      if (rest[i] != kPngSignature[i + 2]) fail(name, "corrupt PNG signature");
    return read_png(in, name);
  }
  if (in.gcount() < 2)
    fail(name, "truncated image file (" + std::to_string(in.gcount()) + " byte)");
  fail(name, "not a PNG or JPEG file (unknown header bytes)");
}

ImageHeader read_image_header(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path.string(), "cannot open image file");
  return read_image_header(in, path.string());
}

}  // namespace ctxmap::io
