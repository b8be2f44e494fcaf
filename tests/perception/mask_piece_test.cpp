#include "ctxmap/perception/mask_piece.hpp"

#include <gtest/gtest.h>

#include "ctxmap/core/error.hpp"

namespace ctxmap::perception {
namespace {

TEST(MaskPiece, KeepsTheColumnsAndPadding) {
  cv::Mat bitmap = cv::Mat::zeros(20, 30, CV_8UC1);
  bitmap(cv::Rect(2, 5, 26, 10)).setTo(255);  // columns 2..27, rows 5..14
  cv::Mat piece = bitmap.clone();
  EXPECT_EQ(keep_columns(piece, 10, 12, 2), cv::Rect(8, 5, 7, 10));  // columns 8..14
  EXPECT_EQ(cv::countNonZero(piece), 70);
  // Padding past the image edges is clipped; columns outside the mask leave nothing.
  piece = bitmap.clone();
  EXPECT_EQ(keep_columns(piece, 0, 29, 5), cv::Rect(2, 5, 26, 10));
  piece = bitmap.clone();
  EXPECT_EQ(keep_columns(piece, 28, 29, 0).area(), 0);
  EXPECT_EQ(cv::countNonZero(piece), 0);
  cv::Mat wrong(4, 4, CV_32F);
  EXPECT_THROW(keep_columns(wrong, 0, 1, 0), core::Error);
}

}  // namespace
}  // namespace ctxmap::perception
