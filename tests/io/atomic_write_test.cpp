#include "ctxmap/io/atomic_write.hpp"

#include <gtest/gtest.h>

#include "io_test_util.hpp"

namespace ctxmap::io {
namespace {

namespace fs = std::filesystem;

std::size_t entries(const fs::path& dir) {
  return static_cast<std::size_t>(std::distance(fs::directory_iterator(dir), {}));
}

TEST(AtomicWrite, WritesAndReplacesLeavingNoTempFiles) {
  test::TempDir tmp;
  const auto p = tmp / "sub/dir/file.txt";
  write_file_atomic(p, "first");
  EXPECT_EQ(read_file(p), "first");
  write_file_atomic(p, std::string("second\0x", 8));
  EXPECT_EQ(read_file(p), std::string("second\0x", 8));
  EXPECT_EQ(entries(p.parent_path()), 1u);
}

TEST(AtomicWrite, ErrorNamesFile) {
  test::TempDir tmp;
  test::spit(tmp / "plainfile", "x");
  const auto e = test::expect_error([&] { write_file_atomic(tmp / "plainfile/child", "y"); });
  EXPECT_EQ(e.location().file, (tmp / "plainfile/child").string());
}

TEST(StagingDir, RemovedWhenNotCommitted) {
  test::TempDir tmp;
  fs::path staging;
  {
    StagingDir s(tmp / "out");
    staging = s.path();
    EXPECT_TRUE(fs::is_directory(staging));
    EXPECT_EQ(staging.parent_path(), tmp.path());
    EXPECT_TRUE(staging.filename().string().starts_with("out.tmp-"));
    test::spit(staging / "f", "data");
  }
  EXPECT_FALSE(fs::exists(staging));
  EXPECT_FALSE(fs::exists(tmp / "out"));
  EXPECT_EQ(entries(tmp.path()), 0u);
}

TEST(StagingDir, CommitRenamesAndReplacesOnlyWhenAsked) {
  test::TempDir tmp;
  const auto target = tmp / "out";
  {
    StagingDir s(target);
    test::spit(s.path() / "f", "one");
    s.commit();
    EXPECT_TRUE(s.committed());
  }
  EXPECT_EQ(read_file(target / "f"), "one");
  {
    StagingDir s(target);
    test::spit(s.path() / "g", "two");
    const auto e = test::expect_error([&] { s.commit(); });
    EXPECT_EQ(e.location().file, target.string());
    EXPECT_EQ(read_file(target / "f"), "one");  // untouched
    s.commit(/*replace_existing=*/true);
  }
  EXPECT_FALSE(fs::exists(target / "f"));
  EXPECT_EQ(read_file(target / "g"), "two");
  EXPECT_EQ(entries(tmp.path()), 1u);  // no staging or moved-aside directories left
}

}  // namespace
}  // namespace ctxmap::io
