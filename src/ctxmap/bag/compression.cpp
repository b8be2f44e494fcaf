#include "ctxmap/bag/compression.hpp"

#include <lz4frame.h>
#include <zstd.h>

#include <memory>

#include "ctxmap/core/error.hpp"

namespace ctxmap::bag {
namespace {

// A container may claim any decompressed size; refuse what no real chunk or message reaches
// before allocating it, so a damaged header cannot exhaust memory.
constexpr std::uint64_t kMaxDecompressedBytes = std::uint64_t{2} << 30;

// Neither codec can expand its input beyond a fixed ratio: a zstd block (at most 128 KiB out)
// takes at least 4 bytes in (an RLE block), an LZ4 sequence at most about 255 bytes per byte in.
// A stated size beyond that is a damaged header, refused before anything is allocated for it.
void check_expected(const char* codec, std::uint64_t expected_size, std::uint64_t input_size) {
  if (expected_size > kMaxDecompressedBytes)
    throw core::Error(std::string(codec) + ": the stated decompressed size " +
                      std::to_string(expected_size) + " bytes exceeds the 2 GiB ctxmap reads");
  const bool zstd = codec[0] == 'z';
  const std::uint64_t bound =
      zstd ? (input_size / 4 + 1) * (std::uint64_t{128} << 10) : input_size * 256 + (1u << 16);
  if (expected_size > bound)
    throw core::Error(std::string(codec) + ": the stated decompressed size " +
                      std::to_string(expected_size) + " bytes is more than " +
                      std::to_string(input_size) + " compressed bytes can hold");
}

std::vector<std::uint8_t> zstd_compress(std::span<const std::uint8_t> data) {
  std::vector<std::uint8_t> out(ZSTD_compressBound(data.size()));
  const std::size_t n = ZSTD_compress(out.data(), out.size(), data.data(), data.size(), 3);
  if (ZSTD_isError(n)) throw core::Error(std::string("zstd: ") + ZSTD_getErrorName(n));
  out.resize(n);
  return out;
}

std::vector<std::uint8_t> zstd_decompress(std::span<const std::uint8_t> data,
                                          std::uint64_t expected_size) {
  check_expected("zstd", expected_size, data.size());
  std::vector<std::uint8_t> out(expected_size);
  const std::size_t n = ZSTD_decompress(out.data(), out.size(), data.data(), data.size());
  if (ZSTD_isError(n)) throw core::Error(std::string("zstd: ") + ZSTD_getErrorName(n));
  if (n != expected_size)
    throw core::Error("zstd: decompressed to " + std::to_string(n) + " bytes, expected " +
                      std::to_string(expected_size));
  return out;
}

struct Lz4Context {
  LZ4F_dctx* dctx = nullptr;
  Lz4Context() {
    const auto rc = LZ4F_createDecompressionContext(&dctx, LZ4F_VERSION);
    if (LZ4F_isError(rc)) throw core::Error(std::string("lz4: ") + LZ4F_getErrorName(rc));
  }
  ~Lz4Context() { LZ4F_freeDecompressionContext(dctx); }
  Lz4Context(const Lz4Context&) = delete;
  Lz4Context& operator=(const Lz4Context&) = delete;
};

std::vector<std::uint8_t> lz4_compress(std::span<const std::uint8_t> data) {
  LZ4F_preferences_t prefs{};
  prefs.frameInfo.contentSize = data.size();
  std::vector<std::uint8_t> out(LZ4F_compressFrameBound(data.size(), &prefs));
  const std::size_t n =
      LZ4F_compressFrame(out.data(), out.size(), data.data(), data.size(), &prefs);
  if (LZ4F_isError(n)) throw core::Error(std::string("lz4: ") + LZ4F_getErrorName(n));
  out.resize(n);
  return out;
}

std::vector<std::uint8_t> lz4_decompress(std::span<const std::uint8_t> data,
                                         std::uint64_t expected_size) {
  check_expected("lz4", expected_size, data.size());
  Lz4Context ctx;
  std::vector<std::uint8_t> out(expected_size);
  std::size_t in_pos = 0;
  std::size_t out_pos = 0;
  std::size_t hint = 1;
  // One frame or several concatenated, as the LZ4 frame format allows.
  while (in_pos < data.size() && hint != 0) {
    std::size_t in_size = data.size() - in_pos;
    std::size_t out_size = out.size() - out_pos;
    hint = LZ4F_decompress(ctx.dctx, out.data() + out_pos, &out_size, data.data() + in_pos,
                           &in_size, nullptr);
    if (LZ4F_isError(hint)) throw core::Error(std::string("lz4: ") + LZ4F_getErrorName(hint));
    in_pos += in_size;
    out_pos += out_size;
    if (in_size == 0 && out_size == 0) {
      // No progress: the output is full but the frame wants to write more.
      throw core::Error("lz4: data decompresses to more than the expected " +
                        std::to_string(expected_size) + " bytes");
    }
    if (hint == 0 && in_pos < data.size()) {
      LZ4F_resetDecompressionContext(ctx.dctx);
      hint = 1;
    }
  }
  if (hint != 0) throw core::Error("lz4: the frame is truncated");
  if (out_pos != expected_size)
    throw core::Error("lz4: decompressed to " + std::to_string(out_pos) + " bytes, expected " +
                      std::to_string(expected_size));
  return out;
}

}  // namespace

std::string to_string(Compression compression) {
  switch (compression) {
    case Compression::kNone:
      return "";
    case Compression::kZstd:
      return "zstd";
    case Compression::kLz4:
      return "lz4";
  }
  return "";
}

Compression compression_from_string(const std::string& name) {
  if (name.empty() || name == "none") return Compression::kNone;
  if (name == "zstd") return Compression::kZstd;
  if (name == "lz4") return Compression::kLz4;
  throw core::Error("unknown compression '" + name + "' (known: none, zstd, lz4)");
}

std::vector<std::uint8_t> compress(Compression compression, std::span<const std::uint8_t> data) {
  switch (compression) {
    case Compression::kZstd:
      return zstd_compress(data);
    case Compression::kLz4:
      return lz4_compress(data);
    case Compression::kNone:
      break;
  }
  return {data.begin(), data.end()};
}

std::vector<std::uint8_t> decompress(Compression compression, std::span<const std::uint8_t> data,
                                     std::uint64_t expected_size) {
  switch (compression) {
    case Compression::kZstd:
      return zstd_decompress(data, expected_size);
    case Compression::kLz4:
      return lz4_decompress(data, expected_size);
    case Compression::kNone:
      break;
  }
  if (data.size() != expected_size)
    throw core::Error("uncompressed data of " + std::to_string(data.size()) + " bytes, expected " +
                      std::to_string(expected_size));
  return {data.begin(), data.end()};
}

std::vector<std::uint8_t> zstd_decompress_unknown_size(std::span<const std::uint8_t> data,
                                                       std::uint64_t max_size) {
  const unsigned long long stated = ZSTD_getFrameContentSize(data.data(), data.size());
  if (stated == ZSTD_CONTENTSIZE_ERROR) throw core::Error("zstd: not a zstd frame");
  if (stated != ZSTD_CONTENTSIZE_UNKNOWN && stated <= max_size) {
    // A multi-frame stream states only its first frame; fall through to streaming then.
    try {
      return zstd_decompress(data, stated);
    } catch (const core::Error&) {
    }
  }
  std::unique_ptr<ZSTD_DCtx, decltype(&ZSTD_freeDCtx)> dctx(ZSTD_createDCtx(), ZSTD_freeDCtx);
  std::vector<std::uint8_t> out;
  std::vector<std::uint8_t> buffer(ZSTD_DStreamOutSize());
  ZSTD_inBuffer in{data.data(), data.size(), 0};
  std::size_t rc = 1;
  for (;;) {
    ZSTD_outBuffer o{buffer.data(), buffer.size(), 0};
    rc = ZSTD_decompressStream(dctx.get(), &o, &in);
    if (ZSTD_isError(rc)) throw core::Error(std::string("zstd: ") + ZSTD_getErrorName(rc));
    out.insert(out.end(), buffer.begin(), buffer.begin() + static_cast<std::ptrdiff_t>(o.pos));
    if (out.size() > max_size)
      throw core::Error("zstd: decompresses to more than " + std::to_string(max_size) + " bytes");
    // Input used up and the output not full: nothing is left inside the decoder.
    if (in.pos == in.size && o.pos < o.size) break;
  }
  if (rc != 0) throw core::Error("zstd: the stream is truncated");
  return out;
}

}  // namespace ctxmap::bag
