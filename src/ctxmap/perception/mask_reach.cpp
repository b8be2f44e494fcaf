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

std::optional<std::array<int, 2>> floor_pixel_in_front(const core::Vec3& p_base,
                                                       const core::Calibration& calibration,
                                                       double margin) {
  if (!(margin > 0.0)) return std::nullopt;
  const core::Iso3 optical_from_base = calibration.optical_from_base();
  const core::Vec3 eye = optical_from_base.inverse().translation();
  const core::Vec2 toward_camera(eye.x() - p_base.x(), eye.y() - p_base.y());
  const double distance = toward_camera.norm();
  if (!(distance > margin)) return std::nullopt;
  const core::Vec2 ahead = p_base.head<2>() + toward_camera * (margin / distance);
  const auto pixel =
      calibration.camera.project(optical_from_base * core::Vec3(ahead.x(), ahead.y(), 0.0));
  if (!pixel || !calibration.camera.contains(*pixel)) return std::nullopt;
  return std::array<int, 2>{static_cast<int>(std::floor(pixel->x() + 0.5)),
                            static_cast<int>(std::floor(pixel->y() + 0.5))};
}

bool mask_reaches_below(const std::vector<int>& mask_lowest_rows,
                        const std::optional<std::array<int, 2>>& floor_pixel, int tolerance_px) {
  if (!floor_pixel) return false;
  const auto [u, v] = *floor_pixel;
  if (u < 0 || static_cast<std::size_t>(u) >= mask_lowest_rows.size()) return false;
  return mask_lowest_rows[static_cast<std::size_t>(u)] > v + tolerance_px;
}

bool object_stands_in_front(const std::vector<int>& mask_lowest_rows, const core::Vec3& p_base,
                            const core::Calibration& calibration, const MaskReachTest& test) {
  return mask_reaches_below(
      mask_lowest_rows, floor_pixel_in_front(p_base, calibration, test.margin), test.tolerance_px);
}

}  // namespace ctxmap::perception
