#include "ctxmap/bag/image_convert.hpp"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "ctxmap/core/error.hpp"

namespace ctxmap::bag {
namespace {

Image make(const std::string& enc, std::uint32_t w, std::uint32_t h, std::uint32_t step,
           std::vector<std::uint8_t> data) {
  Image im;
  im.encoding = enc;
  im.width = w;
  im.height = h;
  im.step = step;
  im.data = std::move(data);
  return im;
}

TEST(ImageConvert, RgbWithRowPaddingBecomesBgr) {
  // 2x2 rgb8, rows padded to 8 bytes.
  const Image im = make("rgb8", 2, 2, 8, {10, 20, 30, 40, 50, 60, 0, 0, 1, 2, 3, 4, 5, 6, 9, 9});
  const cv::Mat m = image_to_bgr(im);
  ASSERT_EQ(m.type(), CV_8UC3);
  EXPECT_EQ(m.at<cv::Vec3b>(0, 0), cv::Vec3b(30, 20, 10));
  EXPECT_EQ(m.at<cv::Vec3b>(1, 1), cv::Vec3b(6, 5, 4));
}

TEST(ImageConvert, BgraMonoAndMono16BigEndian) {
  EXPECT_EQ(image_to_bgr(make("bgra8", 1, 1, 4, {1, 2, 3, 4})).at<cv::Vec3b>(0, 0),
            cv::Vec3b(1, 2, 3));
  EXPECT_EQ(image_to_bgr(make("mono8", 1, 1, 1, {77})).at<cv::Vec3b>(0, 0), cv::Vec3b(77, 77, 77));
  Image be = make("mono16", 1, 1, 2, {0xFF, 0x00});  // 65280 big endian
  be.is_bigendian = 1;
  EXPECT_EQ(image_to_bgr(be).at<cv::Vec3b>(0, 0)[0], 254);
  be.is_bigendian = 0;  // little endian: 0x00FF = 255 -> 1
  EXPECT_EQ(image_to_bgr(be).at<cv::Vec3b>(0, 0)[0], 1);
  Image mask = make("mono16", 2, 1, 4, {0x01, 0x00, 0x02, 0x01});
  EXPECT_EQ(image_to_mono16(mask).at<std::uint16_t>(0, 1), 0x0102);
}

TEST(ImageConvert, BayerDemosaicsAFlatRedImage) {
  // RGGB pattern with only the red sites lit: the whole image is red.
  std::vector<std::uint8_t> d(16, 0);
  for (int r = 0; r < 4; r += 2)
    for (int c = 0; c < 4; c += 2) d[static_cast<std::size_t>(r * 4 + c)] = 200;
  const cv::Mat m = image_to_bgr(make("bayer_rggb8", 4, 4, 4, d));
  const cv::Vec3b px = m.at<cv::Vec3b>(1, 1);
  EXPECT_GT(px[2], 150);
  EXPECT_LT(px[0], 50);
  EXPECT_LT(px[1], 50);
}

TEST(ImageConvert, BadImagesThrow) {
  EXPECT_THROW(image_to_bgr(make("rgb8", 0, 0, 0, {})), core::Error);
  EXPECT_THROW(image_to_bgr(make("rgb8", 2, 2, 5, std::vector<std::uint8_t>(20))), core::Error);
  EXPECT_THROW(image_to_bgr(make("rgb8", 2, 2, 6, std::vector<std::uint8_t>(11))), core::Error);
  EXPECT_THROW(image_to_bgr(make("yuv422", 2, 2, 4, std::vector<std::uint8_t>(8))), core::Error);
  EXPECT_THROW(image_to_mono16(make("mono8", 1, 1, 1, {1})), core::Error);
}

std::vector<std::uint8_t> encode(const cv::Mat& m, const std::string& ext) {
  std::vector<std::uint8_t> out;
  cv::imencode(ext, m, out);
  return out;
}

TEST(ImageConvert, CompressedBgrIsKeptByteForByteRgbIsSwapped) {
  cv::Mat m(4, 6, CV_8UC3, cv::Scalar(10, 100, 200));
  CompressedImage ci;
  ci.format = "bgr8; png compressed bgr8";
  ci.data = encode(m, ".png");
  ConvertedImage c = convert_compressed(ci);
  EXPECT_EQ(c.encoded, std::string(ci.data.begin(), ci.data.end()));
  EXPECT_EQ(c.width, 6);
  EXPECT_EQ(c.height, 4);
  ci.format = "rgb8; png compressed rgb8";  // the file holds R and B swapped
  c = convert_compressed(ci);
  ASSERT_TRUE(c.encoded.empty());
  EXPECT_EQ(c.bgr.at<cv::Vec3b>(0, 0), cv::Vec3b(200, 100, 10));
  ci.format = "jpeg";
  ci.data = encode(m, ".jpg");
  EXPECT_FALSE(convert_compressed(ci).encoded.empty());
  EXPECT_FALSE(compressed_is_rgb("rgb8; jpeg compressed bgr8"));
  EXPECT_TRUE(compressed_is_rgb("rgb8; jpeg compressed rgb8"));
  ci.data.clear();
  EXPECT_THROW(convert_compressed(ci), core::Error);
  ci.format = "theora";
  EXPECT_THROW(convert_compressed(ci), core::Error);
}

}  // namespace
}  // namespace ctxmap::bag
