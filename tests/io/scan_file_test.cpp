#include "ctxmap/io/scan_file.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "io_test_util.hpp"

namespace ctxmap::io {
namespace {

using test::expect_error;
using test::TempDir;

std::vector<float> tricky_ranges() {
  return {0.0f,
          1.5f,
          0.1f,
          1e-30f,
          3.4028235e38f,
          std::numeric_limits<float>::quiet_NaN(),
          std::numeric_limits<float>::infinity(),
          -std::numeric_limits<float>::infinity(),
          std::nextafter(1.0f, 2.0f),
          -0.0f};
}

void expect_same(const std::vector<float>& a, const std::vector<float>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::isnan(a[i]))
      EXPECT_TRUE(std::isnan(b[i])) << i;
    else
      EXPECT_EQ(std::memcmp(&a[i], &b[i], sizeof(float)), 0) << i << ": " << a[i] << " " << b[i];
  }
}

TEST(ScanFile, BinaryRoundTripKeepsEveryBit) {
  TempDir tmp;
  const auto p = tmp / "a.scan";
  write_scan_binary(p, tricky_ranges());
  expect_same(read_scan(p), tricky_ranges());
  EXPECT_EQ(read_scan_size(p), tricky_ranges().size());
  EXPECT_EQ(std::filesystem::file_size(p), 12 + 4 * tricky_ranges().size());
  const std::string bytes = test::slurp(p);
  EXPECT_EQ(bytes.substr(0, 8), "CTXSCAN1");
  EXPECT_EQ(static_cast<unsigned char>(bytes[8]), tricky_ranges().size());  // little-endian count
  EXPECT_EQ(bytes.substr(16, 4), std::string("\x00\x00\xc0\x3f", 4));       // 1.5f little-endian
}

TEST(ScanFile, CsvRoundTripIncludingNanAndInf) {
  TempDir tmp;
  const auto p = tmp / "a.csv";
  write_scan_csv(p, tricky_ranges());
  expect_same(read_scan(p), tricky_ranges());
  EXPECT_EQ(read_scan_size(p), tricky_ranges().size());
  const std::string text = test::slurp(p);
  EXPECT_NE(text.find(",nan,inf,-inf,"), std::string::npos) << text;
}

TEST(ScanFile, CsvAcceptsCaseVariantsAndCrlf) {
  TempDir tmp;
  const auto p = tmp / "b.csv";
  test::spit(p, "1.25,NaN,Inf,+2,-infinity,3e-1\r\n");
  const auto r = read_scan(p);
  ASSERT_EQ(r.size(), 6u);
  EXPECT_EQ(r[0], 1.25f);
  EXPECT_TRUE(std::isnan(r[1]));
  EXPECT_EQ(r[2], std::numeric_limits<float>::infinity());
  EXPECT_EQ(r[3], 2.0f);
  EXPECT_EQ(r[4], -std::numeric_limits<float>::infinity());
  EXPECT_EQ(r[5], 0.3f);
}

TEST(ScanFile, EmptyScans) {
  TempDir tmp;
  write_scan_binary(tmp / "e.scan", {});
  write_scan_csv(tmp / "e.csv", {});
  EXPECT_TRUE(read_scan(tmp / "e.scan").empty());
  EXPECT_TRUE(read_scan(tmp / "e.csv").empty());
  EXPECT_EQ(read_scan_size(tmp / "e.scan"), 0u);
}

TEST(ScanFile, BadCsvValueNamesFileLineAndBeam) {
  TempDir tmp;
  const auto p = tmp / "bad.csv";
  test::spit(p, "1.0,2.0,2.5m,4\n");
  const auto e = expect_error([&] { read_scan(p); });
  EXPECT_EQ(e.location().file, p.string());
  EXPECT_EQ(e.location().line, 1);
  EXPECT_EQ(e.location().field, "beam[2]");
  EXPECT_NE(std::string(e.what()).find("2.5m"), std::string::npos) << e.what();
}

TEST(ScanFile, CsvWithSecondLineIsRejected) {
  TempDir tmp;
  const auto p = tmp / "two.csv";
  test::spit(p, "1,2\n3,4\n");
  const auto e = expect_error([&] { read_scan_size(p); });
  EXPECT_EQ(e.location().line, 2);
}

TEST(ScanFile, TruncatedBinaryScan) {
  TempDir tmp;
  const auto p = tmp / "t.scan";
  write_scan_binary(p, {1, 2, 3, 4});
  std::string bytes = test::slurp(p);
  test::spit(p, bytes.substr(0, bytes.size() - 3));
  for (auto fn : {+[](const std::filesystem::path& q) { (void)read_scan(q); },
                  +[](const std::filesystem::path& q) { (void)read_scan_size(q); }}) {
    const auto e = expect_error([&] { fn(p); });
    EXPECT_EQ(e.location().file, p.string());
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
  }
  test::spit(p, bytes.substr(0, 10));  // inside the header
  EXPECT_NE(std::string(expect_error([&] { read_scan(p); }).what()).find("truncated"),
            std::string::npos);
  test::spit(p, bytes + "x");
  EXPECT_NE(std::string(expect_error([&] { read_scan_size(p); }).what()).find("unexpected bytes"),
            std::string::npos);
}

TEST(ScanFile, BadMagicAndHugeCount) {
  TempDir tmp;
  const auto p = tmp / "m.scan";
  test::spit(p, std::string("CTXBEAM1\x01\x00\x00\x00\x00\x00\x80\x3f", 16));
  EXPECT_NE(std::string(expect_error([&] { read_scan(p); }).what()).find("bad magic"),
            std::string::npos);
  // A corrupt count of ~4 billion must be caught by the size check, not allocated.
  test::spit(p, std::string("CTXSCAN1\xff\xff\xff\xff", 12));
  expect_error([&] { read_scan(p); });
  expect_error([&] { read_scan_size(p); });
}

TEST(ScanFile, UnknownExtensionAndMissingFile) {
  TempDir tmp;
  test::spit(tmp / "x.txt", "1,2");
  EXPECT_NE(std::string(expect_error([&] { read_scan(tmp / "x.txt"); }).what()).find(".txt"),
            std::string::npos);
  const auto e = expect_error([&] { read_scan(tmp / "missing.scan"); });
  EXPECT_EQ(e.location().file, (tmp / "missing.scan").string());
}

TEST(ScanFile, BeamIdsRoundTrip) {
  TempDir tmp;
  const auto p = tmp / "a.beams";
  const std::vector<std::uint16_t> ids = {0, 1, 2, 65535, 300, 0};
  write_beam_ids(p, ids);
  EXPECT_EQ(read_beam_ids(p), ids);
  EXPECT_EQ(read_beam_count(p), ids.size());
  EXPECT_EQ(test::slurp(p).substr(0, 8), "CTXBEAM1");
  std::string bytes = test::slurp(p);
  test::spit(p, bytes.substr(0, bytes.size() - 1));
  expect_error([&] { read_beam_ids(p); });
  expect_error([&] { read_beam_count(p); });
}

}  // namespace
}  // namespace ctxmap::io
