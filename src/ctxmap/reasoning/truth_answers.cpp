#include "ctxmap/reasoning/truth_answers.hpp"

#include <cmath>
#include <map>
#include <nlohmann/json.hpp>

namespace ctxmap::reasoning {

cv::Mat floor_range_image(const core::Calibration& calibration) {
  const core::CameraModel& camera = calibration.camera;
  cv::Mat range(camera.height, camera.width, CV_32FC1);
  const core::Iso3 base_from_optical = calibration.optical_from_base().inverse();
  const core::Vec3 eye = base_from_optical.translation();
  for (int v = 0; v < camera.height; ++v) {
    auto* row = range.ptr<float>(v);
    for (int u = 0; u < camera.width; ++u) {
      const core::Vec3 ray = base_from_optical.linear() * camera.pixel_ray(u, v);
      if (!(ray.z() < 0.0) || !(eye.z() > 0.0)) {
        row[u] = std::numeric_limits<float>::infinity();
        continue;
      }
      const double t = -eye.z() / ray.z();
      row[u] = static_cast<float>(t * ray.head<2>().norm());
    }
  }
  return range;
}

ShownContent shown_content(const std::vector<ShownTruth>& views, const cv::Mat& floor_range) {
  std::map<int, double> share_sum;
  ShownContent out;
  for (const ShownTruth& view : views) {
    if (view.gt_ids.size() != floor_range.size() || view.shown.size() != floor_range.size() ||
        view.gt_ids.type() != CV_16UC1 || view.shown.type() != CV_8UC1)
      continue;
    std::map<int, long> marked;
    long total = 0;
    for (int v = 0; v < view.shown.rows; ++v) {
      const auto* inside = view.shown.ptr<std::uint8_t>(v);
      const auto* ids = view.gt_ids.ptr<std::uint16_t>(v);
      const auto* range = floor_range.ptr<float>(v);
      for (int u = 0; u < view.shown.cols; ++u) {
        if (!inside[u]) continue;
        ++total;
        if (ids[u] != 0)
          ++marked[ids[u]];
        else
          ++marked[range[u] < view.object_range ? kShownFloor : kShownWall];
      }
    }
    if (total == 0) continue;
    ++out.views;
    for (const auto& [label, n] : marked)
      share_sum[label] += static_cast<double>(n) / static_cast<double>(total);
  }
  if (out.views == 0) return out;
  // std::map iterates labels in ascending order, so a strict comparison keeps the smaller one.
  double best = -1.0;
  for (const auto& [label, sum] : share_sum)
    if (sum > best) best = sum, out.label = label;
  out.share = best / out.views;
  return out;
}

TruthAnswer truth_answer(const ShownContent& content, const io::GroundTruth& truth) {
  if (content.label == kShownWall) return {"wall", core::Movability::kImmovable};
  if (content.label == kShownFloor) return {"floor", core::Movability::kImmovable};
  if (const io::GtObject* object = truth.find(content.label))
    return {object->class_name, object->movability};
  return {std::string(core::kUnknownClass), core::Movability::kUnknown};
}

std::string reply_text(const TruthAnswer& answer, const std::string& explanation) {
  return nlohmann::json{{"object_class", answer.object_class},
                        {"movability", std::string(core::to_string(answer.movability))},
                        {"short_explanation", explanation}}
      .dump();
}

}  // namespace ctxmap::reasoning
