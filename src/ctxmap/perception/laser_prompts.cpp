#include "ctxmap/perception/laser_prompts.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <tuple>
#include <utility>

namespace ctxmap::perception {
namespace {

// Distances in the scan plane: the endpoints' z is the laser's mounting height, which says nothing
// about whether two beams hit the same surface.
double planar_distance(const ProjectedPoint& a, const ProjectedPoint& b) {
  return (a.point.p_base.head<2>() - b.point.p_base.head<2>()).norm();
}

// Cuts a run longer than max_length into n = ceil(length / max_length) pieces of equal arc length
// rather than greedily: greedy filling leaves a short remainder (a 7 m wall at 3 m gives 3 + 3 + 1)
// whose prompts would crowd one end, while even pieces spread them along the wall. Each point goes
// to the piece its arc length falls in, so a piece spans less than length / n <= max_length; the
// edge joining two pieces belongs to neither.
void cut_and_emit(const std::vector<ProjectedPoint>& projected, const std::vector<int>& run,
                  int laser, const LaserPromptConfig& config, std::vector<ScanSegment>& out) {
  if (run.empty()) return;
  std::vector<double> arc(run.size(), 0.0);
  for (std::size_t i = 1; i < run.size(); ++i)
    arc[i] = arc[i - 1] + planar_distance(projected[static_cast<std::size_t>(run[i - 1])],
                                          projected[static_cast<std::size_t>(run[i])]);
  const double length = arc.back();
  const int pieces = config.max_segment_length > 0.0 && length > config.max_segment_length
                         ? static_cast<int>(std::ceil(length / config.max_segment_length))
                         : 1;
  const double piece_length = length / pieces;

  const auto min_points = static_cast<std::size_t>(std::max(config.min_points, 1));
  ScanSegment segment{laser, {}};
  int current = 0;
  const auto flush = [&] {
    if (segment.points.size() >= min_points) out.push_back(segment);
    segment.points.clear();
  };
  for (std::size_t i = 0; i < run.size(); ++i) {
    const int piece =
        pieces == 1 ? 0 : std::min(static_cast<int>(arc[i] / piece_length), pieces - 1);
    if (piece != current) {
      flush();
      current = piece;
    }
    segment.points.push_back(run[i]);
  }
  flush();
}

// The image extent of the segment as a wall standing on the floor up to box_height.
std::optional<cv::Rect2d> segment_box(const std::vector<ProjectedPoint>& projected,
                                      const ScanSegment& segment,
                                      const core::Calibration& calibration, double box_height) {
  const core::Iso3 optical_from_base = calibration.optical_from_base();
  double u0 = std::numeric_limits<double>::infinity(), v0 = u0;
  double u1 = -u0, v1 = -u0;
  bool any = false;
  for (const int index : segment.points) {
    const core::Vec3& p = projected[static_cast<std::size_t>(index)].point.p_base;
    for (const double z : {0.0, box_height}) {
      const auto pixel =
          calibration.camera.project(optical_from_base * core::Vec3(p.x(), p.y(), z));
      if (!pixel) continue;
      any = true;
      u0 = std::min(u0, pixel->x());
      u1 = std::max(u1, pixel->x());
      v0 = std::min(v0, pixel->y());
      v1 = std::max(v1, pixel->y());
    }
  }
  if (!any) return std::nullopt;
  const double max_u = calibration.camera.width - 1;
  const double max_v = calibration.camera.height - 1;
  u0 = std::clamp(u0, 0.0, max_u);
  u1 = std::clamp(u1, 0.0, max_u);
  v0 = std::clamp(v0, 0.0, max_v);
  v1 = std::clamp(v1, 0.0, max_v);
  // Zero area covers both a box wholly outside the image (clamped onto an edge) and a degenerate
  // one, neither of which tells the decoder anything.
  if (!(u1 > u0) || !(v1 > v0)) return std::nullopt;
  return cv::Rect2d(u0, v0, u1 - u0, v1 - v0);
}

}  // namespace

std::vector<ScanSegment> scan_segments(const std::vector<ProjectedPoint>& projected,
                                       const LaserPromptConfig& config) {
  std::vector<int> order;
  for (std::size_t i = 0; i < projected.size(); ++i)
    if (projected[i].point.laser >= 0 && projected[i].kept) order.push_back(static_cast<int>(i));
  std::sort(order.begin(), order.end(), [&](int a, int b) {
    const LaserPoint& pa = projected[static_cast<std::size_t>(a)].point;
    const LaserPoint& pb = projected[static_cast<std::size_t>(b)].point;
    return std::tie(pa.laser, pa.beam, a) < std::tie(pb.laser, pb.beam, b);
  });

  std::vector<ScanSegment> segments;
  std::vector<int> run;
  int laser = 0;
  for (const int index : order) {
    const ProjectedPoint& p = projected[static_cast<std::size_t>(index)];
    if (!run.empty()) {
      const ProjectedPoint& last = projected[static_cast<std::size_t>(run.back())];
      // A skipped beam (invalid, outside the image or hidden) means the scan does not show the
      // surface between the two, however close their endpoints are.
      const bool joined = p.point.laser == laser && p.point.beam == last.point.beam + 1 &&
                          planar_distance(last, p) <= config.segment_gap;
      if (!joined) {
        cut_and_emit(projected, run, laser, config, segments);
        run.clear();
      }
    }
    laser = p.point.laser;
    run.push_back(index);
  }
  cut_and_emit(projected, run, laser, config, segments);
  return segments;
}

std::vector<Prompt> laser_prompts(const std::vector<ProjectedPoint>& projected,
                                  const core::Calibration& calibration,
                                  const LaserPromptConfig& config) {
  std::vector<Prompt> prompts;
  const int n = std::max(config.points_per_segment, 1);
  for (const ScanSegment& segment : scan_segments(projected, config)) {
    const auto size = static_cast<long long>(segment.points.size());
    long long previous = -1;
    for (int k = 0; k < n; ++k) {
      // The point holding quantile (k + 0.5) / n: floor((k + 0.5) / n * size), in integers so a
      // quantile landing exactly on a point boundary rounds the same way on every platform.
      const long long at = std::min((2LL * k + 1) * size / (2LL * n), size - 1);
      // With fewer points than prompts several quantiles share a point; the index is monotone in
      // k, so skipping repeats of the previous one leaves one prompt per point.
      if (at == previous) continue;
      previous = at;
      const ProjectedPoint& p =
          projected[static_cast<std::size_t>(segment.points[static_cast<std::size_t>(at)])];
      Prompt prompt;
      prompt.points.push_back(p.pixel);
      prompt.labels.push_back(1);
      prompts.push_back(std::move(prompt));
    }
    if (config.box) {
      if (auto box = segment_box(projected, segment, calibration, config.box_height)) {
        Prompt prompt;
        prompt.box = *box;
        prompts.push_back(std::move(prompt));
      }
    }
  }
  return prompts;
}

}  // namespace ctxmap::perception
