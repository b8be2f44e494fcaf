#pragma once
// Renders RGB images and exactly aligned instance masks by casting one ray per pixel centre through
// the (distorted) camera model into the world.

#include <opencv2/core.hpp>
#include <vector>

#include "ctxmap/core/camera.hpp"
#include "ctxmap/core/rng.hpp"
#include "ctxmap/sim/world.hpp"

namespace ctxmap::sim {

struct RenderedView {
  cv::Mat color;  // CV_32FC3 linear RGB 0..1, before camera effects
  cv::Mat mask;   // CV_16UC1 instance ids, 0 = structure
  cv::Mat depth;  // CV_32FC1 distance along the optical axis [m], 0 = nothing
};

class CameraRenderer {
 public:
  CameraRenderer(const World& world, const core::CameraModel& model);

  RenderedView render(const core::Iso3& world_from_optical) const;
  // Camera effects on one or more views (averaged = motion blur): vignetting, noise, 8-bit BGR.
  cv::Mat finish(const std::vector<cv::Mat>& colors, const CameraSimSpec& spec,
                 core::Rng& rng) const;

  const core::CameraModel& model() const { return model_; }

 private:
  static constexpr int kTile = 16;
  static constexpr int kGammaSize = 4096;
  static constexpr int kGaussians = 1 << 16;
  std::vector<double> gamma_;
  std::vector<double> gaussians_;
  const World& world_;
  core::CameraModel model_;
  std::vector<core::Vec3> rays_;  // per pixel, optical frame, unit length
  int tiles_x_ = 0, tiles_y_ = 0;
  std::vector<Eigen::Vector4d>
      tile_bounds_;  // normalized x/z, y/z bounds: min x, max x, min y, max y
};

}  // namespace ctxmap::sim
