#include "ctxmap/io/image_header.hpp"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "io_test_util.hpp"

namespace ctxmap::io {
namespace {

using test::expect_error;

std::string encode(const cv::Mat& m, const std::string& ext) {
  std::vector<uchar> buf;
  EXPECT_TRUE(cv::imencode(ext, m, buf));
  return std::string(buf.begin(), buf.end());
}

ImageHeader parse(const std::string& bytes) {
  std::istringstream in(bytes);
  return read_image_header(in, "mem.img");
}

TEST(ImageHeader, PngSizeDepthChannels) {
  const auto h = parse(encode(cv::Mat(17, 33, CV_8UC3, cv::Scalar(1, 2, 3)), ".png"));
  EXPECT_EQ(h.format, ImageFormat::kPng);
  EXPECT_EQ(h.width, 33);
  EXPECT_EQ(h.height, 17);
  EXPECT_EQ(h.channels, 3);
  EXPECT_EQ(h.bit_depth, 8);
  const auto m = parse(encode(cv::Mat(5, 7, CV_16UC1, cv::Scalar(400)), ".png"));
  EXPECT_EQ(m.width, 7);
  EXPECT_EQ(m.height, 5);
  EXPECT_EQ(m.channels, 1);
  EXPECT_EQ(m.bit_depth, 16);
}

TEST(ImageHeader, JpegSkipsMetadataSegments) {
  const std::string jpg = encode(cv::Mat(41, 63, CV_8UC3, cv::Scalar(9, 99, 199)), ".jpg");
  auto h = parse(jpg);
  EXPECT_EQ(h.format, ImageFormat::kJpeg);
  EXPECT_EQ(h.width, 63);
  EXPECT_EQ(h.height, 41);
  EXPECT_EQ(h.channels, 3);
  // A large APP1 segment (as EXIF) and fill bytes before the frame header.
  std::string app1 = "\xFF\xE1";
  const int len = 3000;
  app1 += static_cast<char>(len >> 8);
  app1 += static_cast<char>(len & 0xFF);
  app1 += std::string(len - 2, 'x');
  const std::string with_app = jpg.substr(0, 2) + app1 + "\xFF" + jpg.substr(2);
  h = parse(with_app);
  EXPECT_EQ(h.width, 63);
  EXPECT_EQ(h.height, 41);
}

TEST(ImageHeader, FileVersionNamesFile) {
  test::TempDir tmp;
  test::spit(tmp / "a.png", encode(cv::Mat(3, 4, CV_8UC3), ".png"));
  EXPECT_EQ(read_image_header(tmp / "a.png").width, 4);
  EXPECT_EQ(expect_error([&] { read_image_header(tmp / "nope.png"); }).location().file,
            (tmp / "nope.png").string());
}

TEST(ImageHeader, GarbageAndTruncation) {
  const std::string png = encode(cv::Mat(3, 4, CV_8UC3), ".png");
  const std::string jpg = encode(cv::Mat(3, 4, CV_8UC3), ".jpg");
  EXPECT_NE(std::string(expect_error([] { parse(""); }).what()).find("empty"), std::string::npos);
  EXPECT_NE(
      std::string(expect_error([] { parse("GIF89a......"); }).what()).find("not a PNG or JPEG"),
      std::string::npos);
  for (std::size_t n : {1, 5, 8, 12, 20, 28}) {
    const auto e = expect_error([&] { parse(png.substr(0, n)); });
    EXPECT_EQ(e.location().file, "mem.img");
  }
  for (std::size_t n : {1, 3, 4, 6, 10}) expect_error([&] { parse(jpg.substr(0, n)); });
  std::string bad = png;
  bad[12] = 'X';  // chunk type no longer IHDR
  EXPECT_NE(std::string(expect_error([&] { parse(bad); }).what()).find("IHDR"), std::string::npos);
  bad = png;
  bad[16] = bad[17] = bad[18] = bad[19] = 0;  // width 0
  expect_error([&] { parse(bad); });
}

}  // namespace
}  // namespace ctxmap::io
