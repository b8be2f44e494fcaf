#include <gtest/gtest.h>

#include "ctxmap/bag/export.hpp"
#include "ctxmap/core/error.hpp"

namespace ctxmap::bag {
namespace {

// The one-line message a bad option gives, or "" when none was thrown.
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const core::Error& e) {
    return e.what();
  }
  return "";
}

TEST(ExportOptions, ParsesTheCommandLineSpellings) {
  EXPECT_EQ(export_storage_from_string("mcap"), Storage::kMcap);
  EXPECT_EQ(export_storage_from_string("sqlite3"), Storage::kSqlite3);
  EXPECT_EQ(export_compression_from_string("none"), Compression::kNone);
  EXPECT_EQ(export_compression_from_string("zstd"), Compression::kZstd);
  EXPECT_EQ(export_compression_from_string("lz4"), Compression::kLz4);
  EXPECT_TRUE(jpeg_images_from_string("jpeg"));
  EXPECT_FALSE(jpeg_images_from_string("raw"));
}

TEST(ExportOptions, UnknownValuesAreOneLineErrorsNamingOptionAndChoices) {
  const std::string storage = error_of([] { export_storage_from_string("ros1"); });
  EXPECT_EQ(storage, "--storage: unknown value 'ros1' (choose mcap or sqlite3)");
  const std::string compression = error_of([] { export_compression_from_string("gzip"); });
  EXPECT_EQ(compression, "--compression: unknown value 'gzip' (choose none, zstd or lz4)");
  const std::string images = error_of([] { jpeg_images_from_string("png"); });
  EXPECT_EQ(images, "--images: unknown value 'png' (choose jpeg or raw)");
  EXPECT_NE(error_of([] { export_storage_from_string(""); }), "");
  EXPECT_NE(error_of([] { export_compression_from_string(""); }), "");
  EXPECT_NE(error_of([] { export_storage_from_string("MCAP"); }), "");
}

TEST(ExportOptions, Lz4IsRefusedForSqlite3AndRos1ForAnyWriter) {
  ExportOptions o;
  o.storage = Storage::kSqlite3;
  o.compression = Compression::kLz4;
  const std::string lz4 = error_of([&] { validate(o); });
  EXPECT_NE(lz4.find("lz4"), std::string::npos) << lz4;
  EXPECT_NE(lz4.find("sqlite3"), std::string::npos) << lz4;
  EXPECT_EQ(lz4.find('\n'), std::string::npos);
  o.compression = Compression::kZstd;
  EXPECT_EQ(error_of([&] { validate(o); }), "");
  o.storage = Storage::kMcap;
  o.compression = Compression::kLz4;
  EXPECT_EQ(error_of([&] { validate(o); }), "");
  o.storage = Storage::kRos1;
  EXPECT_NE(error_of([&] { validate(o); }), "");
  o = ExportOptions{};
  o.chunk_bytes = 0;
  EXPECT_NE(error_of([&] { validate(o); }), "");
}

TEST(ExportOptions, WriterOptionsCarryStorageCompressionAndChunkSize) {
  ExportOptions o;
  o.storage = Storage::kSqlite3;
  o.compression = Compression::kZstd;
  o.chunk_bytes = 12345;
  const WriterOptions w = writer_options(o);
  EXPECT_EQ(w.storage, Storage::kSqlite3);
  EXPECT_EQ(w.compression, Compression::kZstd);
  EXPECT_EQ(w.chunk_bytes, 12345u);
}

}  // namespace
}  // namespace ctxmap::bag
