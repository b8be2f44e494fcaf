#include "ctxmap/perception/mask_reach.hpp"

#include <cmath>
#include <cstdint>

namespace ctxmap::perception {

std::vector<int> lowest_rows(const Mask& mask) {
  const cv::Mat& bm = mask.bitmap;
  std::vector<int> rows(static_cast<std::size_t>(bm.cols), -1);
  if (bm.empty()) return rows;
  // The box bounds the search when the segmenter set it; a box reaching past the image is clipped.
  const cv::Rect image(0, 0, bm.cols, bm.rows);
  const cv::Rect area = mask.box.area() > 0 ? (mask.box & image) : image;
  for (int v = area.y + area.height - 1; v >= area.y; --v) {
    const std::uint8_t* row = bm.ptr<std::uint8_t>(v);
    for (int u = area.x; u < area.x + area.width; ++u)
      if (row[u] != 0 && rows[static_cast<std::size_t>(u)] < 0)
        rows[static_cast<std::size_t>(u)] = v;
  }
  return rows;
}

bool object_stands_in_front(const std::vector<int>& mask_lowest_rows, const core::Vec3& p_base,
                            const core::Calibration& calibration, const MaskReachTest& test) {
  if (!(test.margin > 0.0)) return false;
  const core::Iso3 optical_from_base = calibration.optical_from_base();
  const core::Vec3 eye = optical_from_base.inverse().translation();
  const core::Vec2 toward_camera(eye.x() - p_base.x(), eye.y() - p_base.y());
  const double distance = toward_camera.norm();
  if (!(distance > test.margin)) return false;
  const core::Vec2 ahead = p_base.head<2>() + toward_camera * (test.margin / distance);
  const core::Vec3 floor_ahead(ahead.x(), ahead.y(), 0.0);
  const auto pixel = calibration.camera.project(optical_from_base * floor_ahead);
  if (!pixel || !calibration.camera.contains(*pixel)) return false;
  const int u = static_cast<int>(std::floor(pixel->x() + 0.5));
  const int v = static_cast<int>(std::floor(pixel->y() + 0.5));
  if (u < 0 || static_cast<std::size_t>(u) >= mask_lowest_rows.size()) return false;
  return mask_lowest_rows[static_cast<std::size_t>(u)] > v + test.tolerance_px;
}

}  // namespace ctxmap::perception
