#pragma once
// The composite view a VLM sees for one observation, as in the paper's figures: on the left the
// full frame with the object's mask filled semi-transparent green and outlined (context: where the
// object stands, what is around it), on the right a close-up of the mask's box (detail: text,
// wheels, forks), both at the same height, the whole image bounded so one view costs a few hundred
// image tokens.

#include <opencv2/core.hpp>
#include <string>

#include "ctxmap/core/config_fields.hpp"

namespace ctxmap::reasoning {

struct CompositeConfig {
  int max_side = 768;          // longest side of the composite [px]; larger ones are scaled down
  int jpeg_quality = 85;       // JPEG quality, 1..100
  double crop_padding = 0.25;  // close-up margin on each side, as a fraction of the box's size
  double mask_alpha = 0.45;    // opacity of the green fill over the mask, 0..1
  int outline_px = 2;          // width of the green mask outline at frame resolution [px]; 0 = none
  int piece_padding_px = 8;    // a mask's piece shows its points' columns and this much either side
};

template <class V>
void visit_fields(V& v, CompositeConfig& c) {
  v.field("max_side", c.max_side,
          "longest side of a composite view [px]; larger composites are scaled down, never up",
          core::at_least(16));
  v.field("jpeg_quality", c.jpeg_quality, "JPEG quality of the encoded view",
          core::in_range(1, 100));
  v.field("crop_padding", c.crop_padding,
          "margin around the mask's box in the close-up, as a fraction of the box's width/height "
          "on each side",
          core::in_range(0.0, 10.0));
  v.field("mask_alpha", c.mask_alpha, "opacity of the green fill over the mask",
          core::in_range(0.0, 1.0));
  v.field("outline_px", c.outline_px,
          "width of the green mask outline [px] at the frame's resolution; 0 draws none",
          core::in_range(0, 50));
  v.field(
      "piece_padding_px", c.piece_padding_px,
      "for a piece of a mask (perception.split_masks): the view highlights the mask only in the "
      "image columns the piece's points land in, widened by this many pixels on each side",
      core::at_least(0));
}

// Throws core::Error when the config is out of range (names the field).
void validate(const CompositeConfig& config);

// Full frame with the mask overlaid | 2 px separator | close-up of the padded box scaled to the
// frame's height; then scaled down so the longest side is <= max_side. bgr must be 8UC3,
// mask_bitmap 8UC1 of the same size (non-zero inside), box non-empty and inside the image.
// Throws core::Error on bad input.
cv::Mat render_composite(const cv::Mat& bgr, const cv::Mat& mask_bitmap, const cv::Rect& box,
                         const CompositeConfig& config);

// The padded close-up rectangle render_composite crops: box grown by padding x its size on each
// side, clamped to an image of the given size.
cv::Rect padded_crop(const cv::Rect& box, double padding, cv::Size image);

// JPEG bytes of an 8UC3 (or 8UC1) image; throws core::Error on an empty image or a quality outside
// 1..100.
std::string encode_jpeg(const cv::Mat& bgr, int quality);

// Separator width between the two halves, before scaling [px].
inline constexpr int kCompositeSeparatorPx = 2;

}  // namespace ctxmap::reasoning
