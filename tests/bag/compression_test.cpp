// zstd and LZ4-frame compression as MCAP chunks and rosbag2 use them: round trips, damaged
// streams, sizes that do not match what the container states, and sizes no input could hold.
#include "ctxmap/bag/compression.hpp"

#include <gtest/gtest.h>
#include <lz4frame.h>
#include <zstd.h>

#include "ctxmap/core/error.hpp"
#include "ctxmap/core/rng.hpp"

namespace ctxmap::bag {
namespace {

using Bytes = std::vector<std::uint8_t>;

Bytes sample(std::size_t n, std::uint64_t seed = 1) {
  core::Rng rng(seed);
  Bytes b(n);
  for (std::size_t i = 0; i < n; ++i)
    b[i] = static_cast<std::uint8_t>((i / 7) ^ (rng.next_u64() % 4));
  return b;
}

TEST(Compression, EveryCodecRoundTrips) {
  for (const Compression c : {Compression::kNone, Compression::kZstd, Compression::kLz4}) {
    for (const std::size_t n :
         {std::size_t{0}, std::size_t{1}, std::size_t{1000}, std::size_t{3} << 20}) {
      const Bytes in = sample(n);
      const Bytes packed = compress(c, in);
      if (c != Compression::kNone && n > 1000) {
        EXPECT_LT(packed.size(), in.size());
      }
      EXPECT_EQ(decompress(c, packed, in.size()), in) << to_string(c) << " " << n;
    }
  }
}

TEST(Compression, NamesAreMcapsAndUnknownNamesAreErrors) {
  EXPECT_EQ(to_string(Compression::kNone), "");
  EXPECT_EQ(to_string(Compression::kZstd), "zstd");
  EXPECT_EQ(to_string(Compression::kLz4), "lz4");
  EXPECT_EQ(compression_from_string(""), Compression::kNone);
  EXPECT_EQ(compression_from_string("none"), Compression::kNone);
  EXPECT_EQ(compression_from_string("zstd"), Compression::kZstd);
  EXPECT_EQ(compression_from_string("lz4"), Compression::kLz4);
  try {
    compression_from_string("bz2");
    FAIL();
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("'bz2'"), std::string::npos);
  }
}

TEST(Compression, ASizeOtherThanStatedIsAnError) {
  const Bytes in = sample(5000);
  for (const Compression c : {Compression::kNone, Compression::kZstd, Compression::kLz4}) {
    const Bytes packed = compress(c, in);
    EXPECT_THROW(decompress(c, packed, in.size() - 1), core::Error) << to_string(c);
    EXPECT_THROW(decompress(c, packed, in.size() + 1), core::Error) << to_string(c);
  }
}

TEST(Compression, DamagedOrTruncatedStreamsAreErrors) {
  const Bytes in = sample(20000, 3);
  for (const Compression c : {Compression::kZstd, Compression::kLz4}) {
    const Bytes packed = compress(c, in);
    Bytes cut(packed.begin(), packed.begin() + static_cast<std::ptrdiff_t>(packed.size() / 2));
    EXPECT_THROW(decompress(c, cut, in.size()), core::Error) << to_string(c);
    core::Rng rng(9);
    for (int i = 0; i < 200; ++i) {
      Bytes bad = packed;
      bad[rng.next_u64() % bad.size()] ^= static_cast<std::uint8_t>(1u << (rng.next_u64() % 8));
      try {
        // Either an error or, where the damage hit nothing checked, the right size.
        EXPECT_EQ(decompress(c, bad, in.size()).size(), in.size());
      } catch (const core::Error&) {
      }
    }
  }
}

TEST(Compression, StatedSizesNoInputCouldHoldAreRefusedUpFront) {
  const Bytes packed = compress(Compression::kZstd, sample(100));
  try {
    decompress(Compression::kZstd, packed, std::uint64_t{1} << 30);
    FAIL();
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("can hold"), std::string::npos) << e.what();
  }
  const Bytes lz = compress(Compression::kLz4, sample(100));
  EXPECT_THROW(decompress(Compression::kLz4, lz, std::uint64_t{1} << 30), core::Error);
  EXPECT_THROW(decompress(Compression::kZstd, packed, std::uint64_t{3} << 30), core::Error);
  // Highly compressible data still decompresses: the bound is the codecs', not a guess.
  const Bytes zeros(std::size_t{8} << 20, 0);
  for (const Compression c : {Compression::kZstd, Compression::kLz4})
    EXPECT_EQ(decompress(c, compress(c, zeros), zeros.size()), zeros) << to_string(c);
}

TEST(Compression, ConcatenatedLz4FramesDecompress) {
  const Bytes a = sample(3000, 1), b = sample(5000, 2);
  Bytes both = compress(Compression::kLz4, a);
  const Bytes pb = compress(Compression::kLz4, b);
  both.insert(both.end(), pb.begin(), pb.end());
  Bytes want = a;
  want.insert(want.end(), b.begin(), b.end());
  EXPECT_EQ(decompress(Compression::kLz4, both, want.size()), want);
}

TEST(Compression, ZstdOfUnknownSizeStreamsWithinItsBound) {
  const Bytes in = sample(300000, 4);
  // A frame without its content size, as a streaming compressor writes it.
  std::unique_ptr<ZSTD_CCtx, decltype(&ZSTD_freeCCtx)> cctx(ZSTD_createCCtx(), ZSTD_freeCCtx);
  ZSTD_CCtx_setParameter(cctx.get(), ZSTD_c_contentSizeFlag, 0);
  Bytes out(ZSTD_compressBound(in.size()));
  ZSTD_inBuffer ib{in.data(), in.size(), 0};
  ZSTD_outBuffer ob{out.data(), out.size(), 0};
  ASSERT_EQ(ZSTD_compressStream2(cctx.get(), &ob, &ib, ZSTD_e_end), 0u);
  out.resize(ob.pos);
  ASSERT_EQ(ZSTD_getFrameContentSize(out.data(), out.size()), ZSTD_CONTENTSIZE_UNKNOWN);
  EXPECT_EQ(zstd_decompress_unknown_size(out, in.size()), in);
  EXPECT_THROW(zstd_decompress_unknown_size(out, in.size() - 1), core::Error);
  const Bytes framed = compress(Compression::kZstd, in);  // with its size: the fast path
  EXPECT_EQ(zstd_decompress_unknown_size(framed, in.size()), in);
  const Bytes junk = {1, 2, 3, 4, 5, 6, 7, 8};
  EXPECT_THROW(zstd_decompress_unknown_size(junk, 100), core::Error);
}

}  // namespace
}  // namespace ctxmap::bag
