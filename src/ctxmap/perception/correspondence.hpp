#pragma once
// The projection stage's metric: how often a projected laser point lands on a pixel of the instance
// its beam hit, measured against ground-truth masks.

#include <cstddef>
#include <opencv2/core.hpp>
#include <vector>

#include "ctxmap/core/camera.hpp"
#include "ctxmap/perception/projection.hpp"

namespace ctxmap::perception {

struct CorrespondenceStats {
  std::size_t points = 0;  // points with a known gt instance that were counted
  std::size_t agree = 0;   // of those, points whose pixel holds their instance in the mask
  double accuracy() const { return points == 0 ? 0.0 : double(agree) / double(points); }
  CorrespondenceStats& operator+=(const CorrespondenceStats& o) {
    points += o.points;
    agree += o.agree;
    return *this;
  }
};

// Share of points whose pixel's gt instance (gt_mask, 16UC1) equals the beam's gt instance.
// Points with gt_instance < 0 are ignored; kept_only skips points the overlap filter dropped.
// The camera model is what the points were projected with: a mask of another size (or type) would
// silently compare the wrong pixels, so it is a core::Error.
CorrespondenceStats correspondence_accuracy(const std::vector<ProjectedPoint>& points,
                                            const cv::Mat& gt_mask, const core::CameraModel& camera,
                                            bool kept_only);

}  // namespace ctxmap::perception
