// `ctxmap run` as one call: every stage, then the resume rules: nothing redone when nothing
// changed, a corrupt or missing artifact redone with everything after it, a changed config section
// redoing its stage onwards only.
#include "ctxmap/pipeline/run.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "ctxmap/io/atomic_write.hpp"
#include "demo_recording.hpp"
#include "redone.hpp"
#include "temp_dir.hpp"

namespace ctxmap::pipeline {
namespace {

namespace fs = std::filesystem;

TEST(RunPipeline, AllStagesThenResumeRules) {
  ctxmap::testing::TempDir tmp("run");
  const fs::path out = tmp / "run";
  const fs::path rec = ctxmap::testing::demo_recording();
  PipelineConfig config;  // built-in segmenter, SLAM, oracle VLM
  RunOptions quiet;
  quiet.quiet = true;
  const auto first = run_pipeline(rec, out, config, quiet);
  ASSERT_EQ(redone(first),
            (std::vector<std::string>{"slam", "segment", "cluster", "reason", "fuse", "eval"}));
  for (const char* f : {"semantic_map.ply", "semantic_map.csv", "objects.json", "semantic_map.png",
                        "movability_map.png", "metrics.json", "metrics.md", "run_summary.json",
                        "semantic_map_vs_gt.png"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  const auto& eval = first.back().summary;
  // Measured 84.2 / 95.7 / 74.9 (docs/results.md); the bars here only catch a broken chain.
  EXPECT_GT(eval.at("miou").get<double>(), 0.7);
  EXPECT_GT(eval.at("macc").get<double>(), 0.8);
  EXPECT_GT(eval.at("pq").get<double>(), 0.5);

  EXPECT_TRUE(redone(run_pipeline(rec, out, config, quiet)).empty());

  // A truncated artifact is not trusted: its stage is redone. The stages are deterministic, so
  // the file comes back as it was and the stages after it, whose inputs are then unchanged, are
  // not redone.
  const std::string clusters = io::read_file(out / "clusters.json");
  { std::ofstream(out / "clusters.json") << clusters.substr(0, clusters.size() / 2); }
  EXPECT_EQ(redone(run_pipeline(rec, out, config, quiet)), (std::vector<std::string>{"cluster"}));
  EXPECT_EQ(io::read_file(out / "clusters.json"), clusters);
  // A missing one too.
  fs::remove(out / "semantic_map.csv");
  EXPECT_EQ(redone(run_pipeline(rec, out, config, quiet)), (std::vector<std::string>{"fuse"}));
  EXPECT_TRUE(fs::exists(out / "semantic_map.csv"));
  // An interrupted stage (no manifest) is redone; later stages whose inputs come out the same
  // are not.
  fs::remove(out / "stages" / "reason.json");
  EXPECT_EQ(redone(run_pipeline(rec, out, config, quiet)), (std::vector<std::string>{"reason"}));
  // A changed section redoes its stage and whatever its outputs change.
  config.fusion.tolerance_cells = 2;
  EXPECT_EQ(redone(run_pipeline(rec, out, config, quiet)),
            (std::vector<std::string>{"fuse", "eval"}));
}

}  // namespace
}  // namespace ctxmap::pipeline
