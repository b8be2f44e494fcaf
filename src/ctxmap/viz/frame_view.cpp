#include "ctxmap/viz/frame_view.hpp"

#include <map>
#include <opencv2/imgproc.hpp>

#include "ctxmap/core/error.hpp"
#include "ctxmap/viz/colors.hpp"

namespace ctxmap::viz {

cv::Mat render_frame_view(const io::Recording& rec, std::size_t frame) {
  const cv::Mat image = rec.load_image(frame);
  if (image.empty())
    throw core::Error("frame " + std::to_string(frame) + " has no image",
                      {rec.dir().string(), 0, ""});
  cv::Mat overlay = image.clone();
  const cv::Mat mask = rec.load_gt_mask(frame);
  std::map<int, cv::Point2d> centroids;
  std::map<int, int> counts;
  if (!mask.empty()) {
    cv::Mat colored = image.clone();
    for (int v = 0; v < mask.rows; ++v)
      for (int u = 0; u < mask.cols; ++u) {
        const int id = mask.at<std::uint16_t>(v, u);
        if (id == 0) continue;
        const cv::Scalar c = instance_color(id);
        colored.at<cv::Vec3b>(v, u) = cv::Vec3b(c[0], c[1], c[2]);
        centroids[id] += cv::Point2d(u, v);
        ++counts[id];
      }
    cv::addWeighted(colored, 0.6, image, 0.4, 0, overlay);
    for (auto& [id, sum] : centroids) {
      const cv::Point at(static_cast<int>(sum.x / counts[id]),
                         static_cast<int>(sum.y / counts[id]));
      cv::putText(overlay, std::to_string(id), at, cv::FONT_HERSHEY_SIMPLEX, 0.5,
                  cv::Scalar(0, 0, 0), 3, cv::LINE_AA);
      cv::putText(overlay, std::to_string(id), at, cv::FONT_HERSHEY_SIMPLEX, 0.5,
                  cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
    }
  }
  // Laser points through the calibration, coloured by the instance their beam hit.
  cv::Mat points = image.clone();
  const auto& calib = rec.calibration();
  const core::Iso3 optical_from_base = calib.optical_from_base();
  for (std::size_t l = 0; l < calib.lasers.size(); ++l) {
    const core::Scan scan = rec.load_scan(frame, l);
    const auto ids = rec.ground_truth() && rec.ground_truth()->has_beams
                         ? rec.load_gt_beams(frame, l)
                         : std::vector<std::uint16_t>{};
    const core::Iso3 base_from_laser = calib.lasers[l].extrinsics.to_iso3();
    for (std::size_t b = 0; b < scan.ranges.size(); ++b) {
      if (!calib.lasers[l].is_valid(scan.ranges[b])) continue;
      const double a = calib.lasers[l].beam_angle(static_cast<int>(b));
      const core::Vec3 p =
          optical_from_base * (base_from_laser * core::Vec3(scan.ranges[b] * std::cos(a),
                                                            scan.ranges[b] * std::sin(a), 0));
      const auto px = calib.camera.project(p);
      if (!px || !calib.camera.contains(*px)) continue;
      const int id = b < ids.size() ? ids[b] : 0;
      cv::circle(
          points,
          cv::Point(static_cast<int>(std::lround(px->x())), static_cast<int>(std::lround(px->y()))),
          2, id ? instance_color(id) : cv::Scalar(0, 0, 255), cv::FILLED);
    }
  }
  cv::Mat out;
  cv::hconcat(std::vector<cv::Mat>{image, overlay, points}, out);
  return out;
}

}  // namespace ctxmap::viz
