// RLE and per-frame mask files.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgproc.hpp>
#include <random>

#include "ctxmap/core/error.hpp"
#include "ctxmap/io/atomic_write.hpp"
#include "ctxmap/perception/mask_io.hpp"
#include "temp_dir.hpp"

namespace ctxmap::perception {
namespace {

namespace fs = std::filesystem;

Mask make_mask(const cv::Mat& bitmap) {
  Mask m;
  m.bitmap = bitmap;
  m.area = cv::countNonZero(bitmap);
  m.box = cv::boundingRect(bitmap);
  return m;
}

TEST(SegmenterRle, HandCheckedSmallMask) {
  // 3 wide, 2 high:  . # .
  //                  . # #
  // column-major: 0 0 | 1 1 | 0 1  ->  runs 2 zeros, 2 ones, 1 zero, 1 one
  cv::Mat b = (cv::Mat_<std::uint8_t>(2, 3) << 0, 255, 0, 0, 255, 255);
  const Rle rle = encode_rle(b);
  EXPECT_EQ(rle.width, 3);
  EXPECT_EQ(rle.height, 2);
  EXPECT_EQ(rle.counts, (std::vector<std::uint32_t>{2, 2, 1, 1}));
  EXPECT_EQ(cv::countNonZero(decode_rle(rle) != b), 0);

  // A mask starting inside begins with an empty run of zeros (COCO convention).
  cv::Mat full(2, 2, CV_8UC1, cv::Scalar(255));
  EXPECT_EQ(encode_rle(full).counts, (std::vector<std::uint32_t>{0, 4}));
  EXPECT_EQ(encode_rle(cv::Mat::zeros(2, 2, CV_8UC1)).counts, (std::vector<std::uint32_t>{4}));
}

TEST(SegmenterRle, RandomRoundTripIsExact) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    const int w = 1 + static_cast<int>(rng() % 50);
    const int h = 1 + static_cast<int>(rng() % 50);
    cv::Mat b(h, w, CV_8UC1);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) b.at<std::uint8_t>(y, x) = (rng() % 3 == 0) ? 255 : 0;
    const cv::Mat back = decode_rle(encode_rle(b));
    ASSERT_EQ(back.size(), b.size());
    EXPECT_EQ(cv::countNonZero(back != b), 0);
  }
}

TEST(SegmenterRle, BadCountsAreAnError) {
  EXPECT_THROW(decode_rle(Rle{3, 2, {2, 2}}), core::Error);
}

TEST(SegmenterMaskIo, FileRoundTripAndErrorsNameField) {
  const ctxmap::testing::TempDir dir("mask-io");
  cv::Mat a = cv::Mat::zeros(30, 40, CV_8UC1);
  cv::rectangle(a, cv::Rect(5, 6, 10, 7), cv::Scalar(255), cv::FILLED);
  cv::Mat b = cv::Mat::zeros(30, 40, CV_8UC1);
  cv::circle(b, {30, 20}, 5, cv::Scalar(255), cv::FILLED);
  FrameMasks f{12, 40, 30, {make_mask(a), make_mask(b)}, {}};
  f.masks[0].score = 0.25;
  f.masks[1].gt_instance = 42;
  const fs::path p = dir / "masks" / "000012.json";
  write_frame_masks(p, f);
  const FrameMasks r = read_frame_masks(p);
  EXPECT_EQ(r.frame, 12);
  EXPECT_EQ(r.width, 40);
  EXPECT_EQ(r.height, 30);
  ASSERT_EQ(r.masks.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(cv::countNonZero(r.masks[i].bitmap != f.masks[i].bitmap), 0);
    EXPECT_EQ(r.masks[i].box, f.masks[i].box);
    EXPECT_EQ(r.masks[i].area, f.masks[i].area);
    EXPECT_DOUBLE_EQ(r.masks[i].score, f.masks[i].score);
    EXPECT_EQ(r.masks[i].gt_instance, f.masks[i].gt_instance);
  }

  // Corrupt the second mask's counts: the error names file and field.
  std::string text = io::read_file(p);
  const auto pos = text.rfind("\"counts\":[");
  ASSERT_NE(pos, std::string::npos);
  text.insert(pos + 10, "1,");
  io::write_file(p, text);
  try {
    read_frame_masks(p);
    FAIL() << "expected core::Error";
  } catch (const core::Error& e) {
    EXPECT_EQ(e.location().file, p.string());
    EXPECT_EQ(e.location().field, "masks[1].rle.counts");
  }
  try {
    frame_masks_from_json(R"({"frame": 1, "width": 4, "masks": []})", "x.json");
    FAIL() << "expected core::Error";
  } catch (const core::Error& e) {
    EXPECT_EQ(e.location().field, "height");
  }
  EXPECT_THROW(frame_masks_from_json("{not json", "x.json"), core::Error);
}

}  // namespace
}  // namespace ctxmap::perception
