#pragma once
// Which of a cluster's observations go into its VLM query. Multi-view (the default) sends several
// composites in one query, chosen so that each adds something: a large, detailed mask first, then
// views from other sides of the object. `single` is the paper's single-view ablation.

#include <cstddef>
#include <string>
#include <vector>

#include "ctxmap/core/config_fields.hpp"
#include "ctxmap/core/geometry.hpp"

namespace ctxmap::reasoning {

struct ViewSelectionConfig {
  std::string views = "multi";  // multi | single
  int max_views = 4;            // views per query in multi mode
  int min_mask_area = 400;      // smaller masks are skipped unless no mask reaches it [px]
};

template <class V>
void visit_fields(V& v, ViewSelectionConfig& c) {
  v.choice("views", c.views, {"multi", "single"},
           "multi: up to max_views views per object in one query, chosen for mask size and "
           "viewpoint spread; single: only the view with the largest mask (paper's ablation)");
  v.field("max_views", c.max_views, "most views per query in multi mode", core::at_least(1));
  v.field("min_mask_area", c.min_mask_area,
          "masks smaller than this are not used unless none of the object's masks reaches it [px]",
          core::at_least(0));
}

// Throws core::Error naming the field when the config is out of range.
void validate(const ViewSelectionConfig& config);

struct ViewCandidate {
  int observation = 0;             // observation id
  int frame = 0;                   // frame index (recording)
  int mask = 0;                    // mask index within that frame
  int mask_area = 0;               // [px]
  core::Vec2 viewpoint{0, 0};      // camera position, map frame [m]; non-finite = unknown
  core::Vec2 object_centre{0, 0};  // the object's centre, map frame [m]
  double mask_score = 1.0;         // segmenter confidence
};

// Indices into candidates, in selection order. Only candidates with mask_area >= min_mask_area
// take part, or all of them when none does.
//   single: the best view: largest mask area, ties by higher score, then smaller observation id.
//   multi:  the best view first; then, until max_views are chosen or none is left, the candidate
//           with the highest gain = spread x (mask_area / largest eligible mask_area), where spread
//           is the angle [rad, 0..pi] between its bearing (object_centre -> viewpoint) and the
//           nearest bearing already chosen. Views without a bearing (unknown viewpoint, or the
//           viewpoint on the centre) have spread 0 and do not count as chosen bearings; while no
//           chosen view has a bearing, every spread is pi. Gain ties go to the best view as above.
// Deterministic: the result depends only on the candidates' values, not on their order except
// for exact duplicates.
std::vector<std::size_t> select_views(const std::vector<ViewCandidate>& candidates,
                                      const ViewSelectionConfig& config);

}  // namespace ctxmap::reasoning
