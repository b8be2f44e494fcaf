// Every numeric key of the perception configs has declared bounds: a bad value in a file names
// file, line and key; the same struct built in code fails core::validate naming the key.
#include <gtest/gtest.h>

#include <string>

#include "ctxmap/core/config_fields.hpp"
#include "ctxmap/core/error.hpp"
#include "ctxmap/perception/keyframes.hpp"
#include "ctxmap/perception/projection.hpp"
#include "ctxmap/perception/segmenter.hpp"
#include "yaml_error.hpp"

namespace ctxmap::perception {
namespace {

using ctxmap::testing::yaml_error;

TEST(PerceptionConfigBounds, SegmenterKeys) {
  for (const auto& [text, where] : std::vector<std::pair<std::string, std::string>>{
           {"graph_k: 300\ngraph_scale: 1.5\n", "cfg.yaml:2: graph_scale:"},
           {"graph_scale: 0.05\n", "cfg.yaml:1: graph_scale:"},
           {"graph_sigma: -1\n", "cfg.yaml:1: graph_sigma:"},
           {"graph_k: 0\n", "cfg.yaml:1: graph_k:"},
           {"graph_min_size: 0\n", "cfg.yaml:1: graph_min_size:"},
           {"max_area_fraction: 0\n", "cfg.yaml:1: max_area_fraction:"},
           {"max_border_fraction: 1.2\n", "cfg.yaml:1: max_border_fraction:"},
           {"min_area: 0\n", "cfg.yaml:1: min_area:"},
           {"close_radius: -1\n", "cfg.yaml:1: close_radius:"}}) {
    const std::string what = yaml_error<SegmenterConfig>(text);
    EXPECT_NE(what.find(where), std::string::npos) << what;
  }
  // graph_scale used to be clamped into 0.1..1 silently; now make_segmenter refuses it too.
  SegmenterConfig c;
  c.graph_scale = 2.0;
  try {
    make_segmenter(c);
    ADD_FAILURE() << "no error";
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("segmenter.graph_scale"), std::string::npos) << e.what();
  }
  c.graph_scale = 1.0;
  EXPECT_NO_THROW(make_segmenter(c));
}

TEST(PerceptionConfigBounds, KeyframeAndProjectionKeys) {
  std::string what = yaml_error<KeyframeConfig>("min_translation: -0.1\n");
  EXPECT_NE(what.find("cfg.yaml:1: min_translation:"), std::string::npos) << what;
  what = yaml_error<KeyframeConfig>("min_rotation_deg: -5\n");
  EXPECT_NE(what.find("cfg.yaml:1: min_rotation_deg:"), std::string::npos) << what;
  for (const auto& [text, where] : std::vector<std::pair<std::string, std::string>>{
           {"min_depth: 0\n", "cfg.yaml:1: min_depth:"},
           {"depth_margin: -0.2\n", "cfg.yaml:1: depth_margin:"},
           {"surface_gap: -1\n", "cfg.yaml:1: surface_gap:"},
           {"bridge_width: -1\n", "cfg.yaml:1: bridge_width:"}}) {
    what = yaml_error<ProjectionConfig>(text);
    EXPECT_NE(what.find(where), std::string::npos) << what;
  }
  // "<= 0 disables" keys keep accepting 0 and below.
  ProjectionConfig p;
  core::read_yaml(YAML::Load("neighbourhood_px: 0\noccluder_height: -1\n"), p, "cfg.yaml");
  EXPECT_EQ(p.neighbourhood_px, 0.0);
}

}  // namespace
}  // namespace ctxmap::perception
