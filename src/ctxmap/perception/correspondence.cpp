#include "ctxmap/perception/correspondence.hpp"

#include <cmath>
#include <cstdint>
#include <string>

#include "ctxmap/core/error.hpp"

namespace ctxmap::perception {

CorrespondenceStats correspondence_accuracy(const std::vector<ProjectedPoint>& points,
                                            const cv::Mat& gt_mask, const core::CameraModel& camera,
                                            bool kept_only) {
  if (gt_mask.type() != CV_16UC1)
    throw core::Error("correspondence: the ground-truth mask must be 16UC1");
  if (gt_mask.cols != camera.width || gt_mask.rows != camera.height)
    throw core::Error("correspondence: mask is " + std::to_string(gt_mask.cols) + "x" +
                      std::to_string(gt_mask.rows) + ", the camera model " +
                      std::to_string(camera.width) + "x" + std::to_string(camera.height));
  CorrespondenceStats s;
  for (const ProjectedPoint& p : points) {
    if (p.point.gt_instance < 0 || (kept_only && !p.kept)) continue;
    // The pixel holding (u, v), as CameraModel::contains rounds it.
    const int u = static_cast<int>(std::floor(p.pixel.x() + 0.5));
    const int v = static_cast<int>(std::floor(p.pixel.y() + 0.5));
    if (u < 0 || v < 0 || u >= gt_mask.cols || v >= gt_mask.rows) continue;
    ++s.points;
    s.agree += gt_mask.at<std::uint16_t>(v, u) == p.point.gt_instance;
  }
  return s;
}

}  // namespace ctxmap::perception
