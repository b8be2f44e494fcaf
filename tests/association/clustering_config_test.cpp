// Every numeric key of ClusteringConfig has declared bounds, checked where the file is read.
#include <gtest/gtest.h>

#include <string>

#include "ctxmap/association/clustering.hpp"
#include "ctxmap/core/config_fields.hpp"
#include "ctxmap/core/error.hpp"

namespace ctxmap::association {
namespace {

TEST(ClusteringConfigBounds, BadValuesNameFileLineAndKey) {
  for (const auto& [text, where] : std::vector<std::pair<std::string, std::string>>{
           {"iou_threshold: 0\n", "cfg.yaml:1: iou_threshold:"},
           {"iou_threshold: 1.01\n", "cfg.yaml:1: iou_threshold:"},
           {"min_points: 5\nresolution: 0\n", "cfg.yaml:2: resolution:"},
           {"dilation_cells: -1\n", "cfg.yaml:1: dilation_cells:"},
           {"min_points: -1\n", "cfg.yaml:1: min_points:"},
           {"occluded_depth: -0.5\n", "cfg.yaml:1: occluded_depth:"},
           {"merge_overlap: -0.1\n", "cfg.yaml:1: merge_overlap:"},
           {"stray_gap: -0.3\n", "cfg.yaml:1: stray_gap:"},
           {"stray_keep: 1.5\n", "cfg.yaml:1: stray_keep:"},
           {"max_object_width: -1\n", "cfg.yaml:1: max_object_width:"},
           {"max_object_length: -4\n", "cfg.yaml:1: max_object_length:"},
           {"max_free_fraction: 2\n", "cfg.yaml:1: max_free_fraction:"}}) {
    ClusteringConfig c;
    try {
      core::read_yaml(YAML::Load(text), c, "cfg.yaml");
      ADD_FAILURE() << "accepted: " << text;
    } catch (const core::Error& e) {
      EXPECT_NE(std::string(e.what()).find(where), std::string::npos) << e.what();
    }
  }
  ClusteringConfig ok;
  core::read_yaml(YAML::Load("iou_threshold: 1\nmerge_overlap: 1\nmax_object_width: 0\n"), ok,
                  "cfg.yaml");
  EXPECT_EQ(ok.iou_threshold, 1.0);
  EXPECT_NO_THROW(core::validate(ClusteringConfig{}, "association"));
}

}  // namespace
}  // namespace ctxmap::association
