#pragma once
// The part of a mask that one piece of it shows: the segment stage splits a mask whose points fall
// apart in the map (a pallet jack and its load in one mask), and the VLM should see the piece, not
// the whole mask.

#include <opencv2/core.hpp>

namespace ctxmap::perception {

// Clears the bitmap (8UC1) outside the columns first - padding_px .. last + padding_px and returns
// the tight box of what is left, empty when nothing is.
cv::Rect keep_columns(cv::Mat& bitmap, int first, int last, int padding_px);

}  // namespace ctxmap::perception
