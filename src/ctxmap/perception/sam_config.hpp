#pragma once
// The `perception.segmentation.sam` section: which SAM-family model, and how it is prompted (the
// reference automatic mask generator's grid, or the laser). The generator's keys sit directly in
// the section under the reference's names (points_per_side, pred_iou_thresh, ...), so a user's
// SamAutomaticMaskGenerator settings carry over as they are.

#include <string>

#include "ctxmap/core/config_fields.hpp"
#include "ctxmap/perception/amg.hpp"
#include "ctxmap/perception/laser_prompts.hpp"
#include "ctxmap/perception/sam_model.hpp"

namespace ctxmap::perception {

struct SamConfig {
  SamModelConfig model;
  std::string prompts = "grid";  // grid | laser
  AmgConfig amg;
  LaserPromptConfig laser_prompts;
};

template <class V>
void visit_fields(V& v, SamConfig& c) {
  visit_fields(v, c.model);
  v.choice("prompts", c.prompts, {"grid", "laser"},
           "grid: the reference automatic mask generator (points_per_side^2 prompts per crop, the "
           "paper's setting); laser: prompts at the frame's projected scan points that survive "
           "the overlap filter, a few per scan segment (laser_prompts), through the same filters "
           "and NMS: an order of magnitude fewer decodes");
  visit_fields(v, c.amg);
  v.section("laser_prompts", c.laser_prompts, "prompts: laser: where the decoder is prompted");
}

}  // namespace ctxmap::perception
