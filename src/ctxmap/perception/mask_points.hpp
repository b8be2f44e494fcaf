#pragma once
// From a keyframe's kept projected points to per-mask observations: each kept point joins the
// masks holding its pixel, except those whose object stands in front of it (mask_reach.hpp); a
// mask's points, in the map frame, are its observation, split into pieces when they fall apart in
// the map.

#include <string>
#include <vector>

#include "ctxmap/association/observation.hpp"
#include "ctxmap/core/calibration.hpp"
#include "ctxmap/core/geometry.hpp"
#include "ctxmap/perception/map_points.hpp"
#include "ctxmap/perception/mask.hpp"
#include "ctxmap/perception/projection.hpp"

namespace ctxmap::perception {

struct MaskPointsConfig {
  // [m] a point does not join a mask whose object stands more than this in front of it; <= 0
  // disables the test.
  double behind_object_margin = 1.5;
  // Pieces: a mask's points that fall apart into groups linked by steps up to split_gap become one
  // observation per group; groups below split_keep of the largest are strays and are dropped.
  bool split = false;
  double split_gap = 0.3;
  double split_keep = 0.3;
};

// The points of one keyframe that joined each mask, before they become observations.
struct MaskPoints {
  // Per mask, in mask order: the points in the map frame, their ground-truth instances and the
  // image columns they land in.
  std::vector<std::vector<core::Vec2>> points;
  std::vector<std::vector<int>> gt, columns;
  // Per projected point: the first mask it joined, or -1.
  std::vector<int> first_mask;
};

// `projected`: the keyframe's points through project_points, map points (laser -1, beam = index
// into `map`) included; `pose`: the keyframe's base_link pose in the map frame. Map points keep
// their map position exactly; scan points go through `pose`.
MaskPoints points_in_masks(const std::vector<ProjectedPoint>& projected,
                           const std::vector<Mask>& masks, const core::Calibration& calib,
                           const core::Pose2& pose, const std::vector<MapPoint>& map,
                           double behind_object_margin);

// One observation per mask holding points (frame, mask index, majority ground-truth instance,
// the camera's map position as viewpoint), or its pieces (config.split); ids are left 0.
std::vector<association::Observation> mask_observations(const MaskPoints& joined, int frame,
                                                        const core::Vec2& viewpoint,
                                                        const MaskPointsConfig& config);

// A mask's points that fall apart in the map (groups linked by steps up to split_gap) are pieces:
// separate observations of the same mask, with their own image columns and majority instance.
// `gt` and `columns` run parallel to whole.points. A mask that is one group stays one observation.
std::vector<association::Observation> split_into_pieces(association::Observation whole,
                                                        const std::vector<int>& gt,
                                                        const std::vector<int>& columns,
                                                        double split_gap, double split_keep);

// The most frequent known instance (>= 0; ties: the smaller id), or -1 when none is known.
int majority_instance(const std::vector<int>& instances);

// correspondences/NNNNNN.csv: laser,beam,u,v,depth,kept,mask for every projected point but the map
// points the camera does not see; mask is first_mask's entry.
std::string correspondences_csv(const std::vector<ProjectedPoint>& projected,
                                const std::vector<int>& first_mask);

}  // namespace ctxmap::perception
