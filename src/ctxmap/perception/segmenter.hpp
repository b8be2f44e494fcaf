#pragma once
// Class-agnostic instance segmentation of camera images: the first perception stage. Backends sit
// behind one interface so the pipeline (and later learned backends such as SAM) can be swapped by
// config alone.

#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "ctxmap/core/calibration.hpp"
#include "ctxmap/core/config_fields.hpp"
#include "ctxmap/perception/mask.hpp"
#include "ctxmap/perception/projection.hpp"
#include "ctxmap/perception/sam_config.hpp"

namespace ctxmap::perception {

struct SegmenterConfig {
  std::string backend = "graph";  // graph | oracle | sam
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
  SamConfig sam;                       // backend sam (docs/segmentation.md)
};

template <class V>
void visit_fields(V& v, SegmenterConfig& c) {
  v.choice(
      "backend", c.backend, {"graph", "oracle", "sam"},
      "graph: built-in weight-free segmenter; oracle: masks from the recording's ground truth; "
      "sam: a SAM-family model through ONNX Runtime (the sam section, docs/segmentation.md)");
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
  v.section("sam", c.sam,
            "backend sam: the model files and how they are prompted; the graph and area keys above "
            "do not apply to it");
  v.rule("sam",
         c.backend != "sam" || (!c.sam.model.encoder.empty() && !c.sam.model.decoder.empty()),
         "backend sam needs sam.encoder and sam.decoder (.onnx files)");
}

// What a segmenter may use of a keyframe besides its image.
struct SegmentFrame {
  const cv::Mat& bgr;      // 8UC3
  const cv::Mat& gt_mask;  // 16UC1 instance ids, may be empty
  // The frame's laser (and map) points in the image, overlap filter applied; may be null.
  const std::vector<ProjectedPoint>* projected = nullptr;
  const core::Calibration* calibration = nullptr;
};

// What a model-backed segmenter did so far, over all images.
struct SegmenterStats {
  bool model = false;  // false: a segmenter without a model; the rest is zero
  long images = 0;
  long encodes = 0;
  long decodes = 0;  // prompts decoded
  double encoder_s = 0.0, decoder_s = 0.0;
  double segment_s = 0.0;  // everything: preprocessing, model runs, filters, NMS
};

class Segmenter {
 public:
  virtual ~Segmenter();
  // bgr_image: 8UC3. gt_mask: the recording's 16UC1 instance mask, may be empty (only backends
  // that need ground truth read it). Deterministic for equal inputs.
  virtual std::vector<Mask> segment(const cv::Mat& bgr_image, const cv::Mat& gt_mask) const = 0;
  // The same with what else is known of the frame (the laser-prompted SAM path uses the scan).
  virtual std::vector<Mask> segment_frame(const SegmentFrame& frame) const {
    return segment(frame.bgr, frame.gt_mask);
  }
  // Throws core::Error, before any image is processed, when images of this size cannot be taken.
  virtual void check_image_size(cv::Size) const {}
  virtual SegmenterStats stats() const { return {}; }
};

// Throws core::Error for an unknown backend or invalid parameters; backend sam loads its models
// here (a missing file, a wrong contract or a missing ONNX Runtime is an error now, not later).
std::unique_ptr<Segmenter> make_segmenter(const SegmenterConfig& config);

}  // namespace ctxmap::perception
