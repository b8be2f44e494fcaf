#include "ctxmap/perception/mask_points.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <optional>

#include "ctxmap/association/stray_points.hpp"
#include "ctxmap/perception/mask_reach.hpp"

namespace ctxmap::perception {

int majority_instance(const std::vector<int>& instances) {
  std::map<int, int> votes;
  for (int id : instances)
    if (id >= 0) ++votes[id];
  int best = -1, count = 0;
  for (const auto& [id, n] : votes)
    if (n > count) best = id, count = n;
  return best;
}

MaskPoints points_in_masks(const std::vector<ProjectedPoint>& projected,
                           const std::vector<Mask>& masks, const core::Calibration& calib,
                           const core::Pose2& pose, const std::vector<MapPoint>& map,
                           double behind_object_margin) {
  std::vector<std::vector<int>> mask_bottoms;
  if (behind_object_margin > 0.0)
    for (const auto& mask : masks) mask_bottoms.push_back(lowest_rows(mask));
  const cv::Size image(calib.camera.width, calib.camera.height);
  MaskPoints out;
  out.points.resize(masks.size());
  out.gt.resize(masks.size());
  out.columns.resize(masks.size());
  out.first_mask.assign(projected.size(), -1);
  for (std::size_t i = 0; i < projected.size(); ++i) {
    const ProjectedPoint& p = projected[i];
    if (!p.kept) continue;
    // Where the floor in front of the point shows depends on the point alone.
    const auto floor = mask_bottoms.empty()
                           ? std::nullopt
                           : floor_pixel_in_front(p.point.p_base, calib, behind_object_margin);
    for (std::size_t m = 0; m < masks.size(); ++m) {
      if (masks[m].bitmap.size() != image || !mask_holds(masks[m], p.pixel)) continue;
      if (floor && mask_reaches_below(mask_bottoms[m], floor, 1)) continue;
      if (out.first_mask[i] < 0) out.first_mask[i] = static_cast<int>(m);
      out.points[m].push_back(p.point.laser < 0
                                  ? map[static_cast<std::size_t>(p.point.beam)].p
                                  : pose.apply(core::Vec2(p.point.p_base.x(), p.point.p_base.y())));
      out.gt[m].push_back(p.point.gt_instance);
      out.columns[m].push_back(static_cast<int>(std::floor(p.pixel.x() + 0.5)));
    }
  }
  return out;
}

std::vector<association::Observation> split_into_pieces(association::Observation whole,
                                                        const std::vector<int>& gt,
                                                        const std::vector<int>& columns,
                                                        double split_gap, double split_keep) {
  if (!(split_gap > 0)) return {std::move(whole)};
  const auto groups = association::kept_groups(whole.points, split_gap, split_keep, 0.0);
  if (groups.size() < 2) return {std::move(whole)};
  std::vector<association::Observation> pieces;
  for (const auto& g : groups) {
    association::Observation piece = whole;
    piece.points.clear();
    piece.columns = {std::numeric_limits<int>::max(), std::numeric_limits<int>::min()};
    std::vector<int> piece_gt;
    for (std::size_t i : g) {
      piece.points.push_back(whole.points[i]);
      piece_gt.push_back(gt[i]);
      piece.columns = {std::min(piece.columns[0], columns[i]),
                       std::max(piece.columns[1], columns[i])};
    }
    piece.gt_instance = majority_instance(piece_gt);
    pieces.push_back(std::move(piece));
  }
  return pieces;
}

std::vector<association::Observation> mask_observations(const MaskPoints& joined, int frame,
                                                        const core::Vec2& viewpoint,
                                                        const MaskPointsConfig& config) {
  std::vector<association::Observation> out;
  for (std::size_t m = 0; m < joined.points.size(); ++m) {
    if (joined.points[m].empty()) continue;
    association::Observation o;
    o.points = joined.points[m];
    o.frame = frame;
    o.mask = static_cast<int>(m);
    o.gt_instance = majority_instance(joined.gt[m]);
    o.viewpoint = viewpoint;
    if (!config.split) {
      out.push_back(std::move(o));
      continue;
    }
    for (auto& piece : split_into_pieces(std::move(o), joined.gt[m], joined.columns[m],
                                         config.split_gap, config.split_keep))
      out.push_back(std::move(piece));
  }
  return out;
}

std::string correspondences_csv(const std::vector<ProjectedPoint>& projected,
                                const std::vector<int>& first_mask) {
  std::string csv = "laser,beam,u,v,depth,kept,mask\n";
  for (std::size_t i = 0; i < projected.size(); ++i) {
    const ProjectedPoint& p = projected[i];
    if (p.point.laser < 0 && !p.kept) continue;  // a map point the camera does not see
    csv += fmt::format("{},{},{:.2f},{:.2f},{:.3f},{},{}\n", p.point.laser, p.point.beam,
                       p.pixel.x(), p.pixel.y(), p.depth, p.kept ? 1 : 0, first_mask[i]);
  }
  return csv;
}

}  // namespace ctxmap::perception
