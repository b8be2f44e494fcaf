#include "ctxmap/pipeline/fusion_stage.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "ctxmap/core/config_fields.hpp"
#include "ctxmap/core/error.hpp"
#include "ctxmap/pipeline/eval_stage.hpp"
#include "yaml_error.hpp"

namespace ctxmap::pipeline {
namespace {

using ctxmap::testing::yaml_error;

TEST(FusionStageConfig, BadValuesNameFileLineAndKey) {
  for (const auto& [text, where] : std::vector<std::pair<std::string, std::string>>{
           {"fill_hull: true\ntolerance_cells: -1\n", "cfg.yaml:2: tolerance_cells:"},
           {"merge_alike_cells: -2\n", "cfg.yaml:1: merge_alike_cells:"},
           {"grow_gap: -0.1\n", "cfg.yaml:1: grow_gap:"},
           {"merge_pieces_share: 1.5\n", "cfg.yaml:1: merge_pieces_share:"},
           {"cell_owner: most\n", "cfg.yaml:1: cell_owner:"}}) {
    const std::string what = yaml_error<FusionStageConfig>(text);
    EXPECT_NE(what.find(where), std::string::npos) << what;
  }
  // The object-size limit and the truth tolerance are no keys of fusion's (one knob each).
  for (const char* gone :
       {"grow_max_width: 1\n", "grow_max_length: 1\n", "oracle_tolerance_m: 1\n"})
    EXPECT_FALSE(yaml_error<FusionStageConfig>(gone).empty());
  FusionStageConfig ok;
  core::read_yaml(YAML::Load("merge_alike_cells: -1\ngrow_gap: 0\n"), ok, "cfg.yaml");
  EXPECT_EQ(ok.grow.gap, 0.0);
  EXPECT_EQ(ok.cell_owner, "share");
  EXPECT_EQ(ok.merge_pieces_share, 0.25);
}

TEST(EvalStageConfig, NegativeToleranceNamesFileLineAndKey) {
  const std::string what = yaml_error<EvalStageConfig>("tolerance_m: -0.01\n");
  EXPECT_NE(what.find("cfg.yaml:1: tolerance_m:"), std::string::npos) << what;
}

// A config built in code fails at the stage's start the same way, before any file is read.
TEST(FuseStage, ValidatesItsConfigFirst) {
  FusionStageConfig bad;
  bad.tolerance_cells = -3;
  const std::filesystem::path nowhere = "/nonexistent/ctxmap-run";
  try {
    run_fuse_stage(bad, association::ClusteringConfig{}, 0.1, nowhere);
    ADD_FAILURE() << "no error";
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("fusion.tolerance_cells"), std::string::npos) << e.what();
  }
  association::ClusteringConfig clustering;
  clustering.max_object_width = -1.0;
  try {
    run_fuse_stage(FusionStageConfig{}, clustering, 0.1, nowhere);
    ADD_FAILURE() << "no error";
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("association.max_object_width"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace ctxmap::pipeline
