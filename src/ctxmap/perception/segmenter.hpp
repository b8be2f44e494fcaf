#pragma once
// Class-agnostic instance segmentation of camera images: the first perception stage. Backends sit
// behind one interface so the pipeline (and later learned backends such as SAM) can be swapped by
// config alone.

#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "ctxmap/core/config_fields.hpp"
#include "ctxmap/perception/mask.hpp"

namespace ctxmap::perception {

struct SegmenterConfig {
  std::string backend = "graph";  // graph | oracle
  // Felzenszwalb graph segmentation (over-segments on purpose; merging below makes objects).
  double graph_sigma = 0.8;  // Gaussian smoothing before segmentation [px]
  double graph_k = 300;      // scale: larger gives larger initial segments
  int graph_min_size = 200;  // smallest initial segment [px]
  double graph_scale = 0.5;  // image scale for the graph pass
  // Region merging and filtering.
  double merge_color_distance = 12.0;  // merge adjacent segments whose mean Lab colours differ less
  double max_area_fraction = 0.25;     // drop segments larger than this share of the image
  double max_border_fraction = 0.35;   // drop segments with more of their outline on the image edge
  int min_area = 150;                  // drop (and ignore as GT) segments smaller than this [px]
  int close_radius = 2;                // morphological closing radius that fills small holes [px]
};

template <class V>
void visit_fields(V& v, SegmenterConfig& c) {
  v.choice(
      "backend", c.backend, {"graph", "oracle"},
      "graph: built-in weight-free segmenter; oracle: masks from the recording's ground truth");
  v.field("graph_sigma", c.graph_sigma, "Gaussian smoothing before graph segmentation [px]",
          core::at_least(0.0));
  v.field("graph_k", c.graph_k, "graph segmentation scale; larger gives larger initial segments",
          core::above(0.0));
  v.field("graph_min_size", c.graph_min_size, "smallest initial graph segment [px at full size]",
          core::at_least(1));
  v.field("graph_scale", c.graph_scale,
          "the graph pass runs on the image scaled by this (labels return to full size, smoothing "
          "and sizes scale with it); 1: full size, slower",
          core::in_range(0.1, 1.0));
  v.field("merge_color_distance", c.merge_color_distance,
          "merge adjacent segments whose mean colours differ less than this (CIE76 Lab delta E)",
          core::at_least(0.0));
  v.field("max_area_fraction", c.max_area_fraction,
          "drop segments larger than this fraction of the image (floor, walls, ceiling)",
          core::Bounds{0.0, 1.0, true, false});
  v.field("max_border_fraction", c.max_border_fraction,
          "drop segments with more than this fraction of their outline on the image border",
          core::in_range(0.0, 1.0));
  v.field("min_area", c.min_area, "drop masks smaller than this [px]; also the GT visibility floor",
          core::at_least(1));
  v.field("close_radius", c.close_radius, "morphological closing radius filling small holes [px]",
          core::at_least(0));
}

class Segmenter {
 public:
  virtual ~Segmenter();
  // bgr_image: 8UC3. gt_mask: the recording's 16UC1 instance mask, may be empty (only backends
  // that need ground truth read it). Deterministic for equal inputs.
  virtual std::vector<Mask> segment(const cv::Mat& bgr_image, const cv::Mat& gt_mask) const = 0;
};

// Throws core::Error for an unknown backend or invalid parameters.
std::unique_ptr<Segmenter> make_segmenter(const SegmenterConfig& config);

}  // namespace ctxmap::perception
