#pragma once
// The built-in segmenter: needs no weights, no GPU and no ground truth, so every recording can run
// the whole pipeline. Felzenszwalb over-segmentation, then colour merging to object-sized regions,
// then dropping what is structure (floor, walls, ceiling) or noise.

#include "ctxmap/perception/segmenter.hpp"

namespace ctxmap::perception {

class GraphSegmenter : public Segmenter {
 public:
  explicit GraphSegmenter(SegmenterConfig config) : config_(std::move(config)) {}
  // gt_mask is ignored. Masks are ordered by decreasing score, then top-left box corner.
  //
  // Steps:
  //  1. cv::ximgproc graph segmentation with graph_sigma (its own Gaussian smoothing), graph_k and
  //     graph_min_size.
  //  2. Region adjacency graph over the segments; edges sorted by mean Lab distance are merged
  //     greedily with union-find while the *current* merged means stay within
  //     merge_color_distance, so a chain of small steps cannot drift across an object boundary.
  //  3. Drop regions with area > max_area_fraction of the image, or with more than
  //     max_border_fraction of their outline pixels on the image border (floor and walls enter
  //     the view from the edges; objects rarely do over most of their outline).
  //  4. Morphological closing (close_radius) fills small holes; drop results < min_area.
  // score = 0.5 * compactness + 0.5 * contrast, both in 0..1: compactness = 4 pi area /
  // perimeter^2 (1 for a disc, ~0.79 for a square, small for slivers); contrast = d / (d + 20)
  // with d the boundary-weighted mean Lab distance to the adjacent regions (20 ~ a clearly
  // visible colour difference gives 0.5).
  std::vector<Mask> segment(const cv::Mat& bgr_image, const cv::Mat& gt_mask) const override;

 private:
  SegmenterConfig config_;
};

}  // namespace ctxmap::perception
