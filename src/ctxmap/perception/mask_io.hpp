#pragma once
// Masks of one frame on disk, in the run directory: JSON with COCO-style uncompressed RLE, so
// pycocotools and other tools can read them (counts are column-major run lengths, starting with a
// run of zeros that may be empty).
//
//   {"frame": i, "width": w, "height": h,
//    "masks": [{"id": 0, "box": [x, y, w, h], "area": a, "score": s, "gt_instance": g,
//               "rle": {"counts": [...]}}]}
//
// "id" is the mask's position in the frame; "gt_instance" is written only for oracle masks.

#include <cstdint>
#include <filesystem>
#include <opencv2/core.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "ctxmap/perception/mask.hpp"

namespace ctxmap::perception {

struct Rle {
  int width = 0;
  int height = 0;
  std::vector<std::uint32_t> counts;  // alternating runs 0,1,0,... in column-major order
};

// bitmap: 8UC1, non-zero = inside.
Rle encode_rle(const cv::Mat& bitmap);
// 8UC1 with 255 inside. Throws core::Error unless the counts add up to width * height.
cv::Mat decode_rle(const Rle& rle);

struct FrameMasks {
  int frame = 0;
  int width = 0;
  int height = 0;
  std::vector<Mask> masks;
  // Read without decoding: each mask's RLE (masks[i] then has no bitmap); empty otherwise.
  std::vector<Rle> rles;
};

std::string frame_masks_to_json(const FrameMasks& frame);
// file names the source in errors, which also name the offending field (e.g. masks[2].rle.counts).
// Checks that each mask decodes to the stated size, area and box. With decode = false the bitmaps
// are left out and the RLEs kept in `rles` (for readers that need few masks' pixels: they
// decode_rle those); then only the run lengths' total is checked.
FrameMasks frame_masks_from_json(std::string_view text, const std::string& file,
                                 bool decode = true);

// Atomic: a reader never sees a half-written file.
void write_frame_masks(const std::filesystem::path& path, const FrameMasks& frame);
FrameMasks read_frame_masks(const std::filesystem::path& path, bool decode = true);

}  // namespace ctxmap::perception
