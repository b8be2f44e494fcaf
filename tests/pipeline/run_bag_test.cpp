// `ctxmap run --bag`: the import stage in front of the others, under the same resume rules, and a
// bag round trip (recording -> export-bag -> run --bag) that gives the recording's metrics.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "ctxmap/bag/export.hpp"
#include "ctxmap/core/error.hpp"
#include "ctxmap/io/atomic_write.hpp"
#include "ctxmap/io/recording.hpp"
#include "ctxmap/pipeline/import_stage.hpp"
#include "ctxmap/pipeline/run.hpp"
#include "ctxmap/sim/recorder.hpp"
#include "ctxmap/sim/scene.hpp"
#include "demo_recording.hpp"
#include "reasoning/fake_vlm_server.hpp"
#include "redone.hpp"
#include "small_scene.hpp"
#include "temp_dir.hpp"

namespace ctxmap::pipeline {
namespace {

namespace fs = std::filesystem;

RunOptions quiet() {
  RunOptions o;
  o.quiet = true;
  return o;
}

fs::path small_bag(const fs::path& dir, bool jpeg_images) {
  sim::SimulateOptions o;
  o.out = dir / "small_rec";
  o.scene_text = ctxmap::testing::kSmallSceneYaml;
  if (!fs::exists(o.out))
    sim::simulate(sim::parse_scene(ctxmap::testing::kSmallSceneYaml, "small.yaml"), o);
  bag::ExportOptions e;
  e.jpeg_images = jpeg_images;
  const fs::path bag = dir / "small.mcap";
  bag::export_bag(io::Recording::open(o.out), bag, e, /*overwrite=*/true);
  return bag;
}

TEST(RunOnBag, WithoutGroundTruthEveryStageButEvalRunsThenResumes) {
  ctxmap::testing::TempDir tmp("run_bag");
  const fs::path bag = small_bag(tmp.path(), true);
  const fs::path out = tmp / "run";
  PipelineConfig config;
  config.importer.ground_truth = false;  // as a real robot's bag: no /ground_truth topics used
  // Without ground truth the oracle cannot answer, which the run says before any stage after
  // the import works for nothing.
  try {
    run_pipeline_on_bag(bag, out, config, quiet());
    ADD_FAILURE() << "the oracle backend ran without ground truth";
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("reasoning.backend.backend"), std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(fs::exists(out / "poses.csv"));
  // A VLM (the loopback fake) answers instead.
  reasoning::testing::FakeVlmServer vlm;
  for (int k = 0; k < 200; ++k)
    vlm.push({.body = R"({"object_class": "pallet", "movability": "movable",)"
                      R"( "short_explanation": "seen"})"});
  config.reasoning.backend.backend = "openai";
  config.reasoning.backend.model = "gpt-test";
  config.reasoning.backend.base_url = vlm.openai_base_url();
  const auto first = run_pipeline_on_bag(bag, out, config, quiet());
  // The import is done already (the failed run did it).
  EXPECT_EQ(redone(first),
            (std::vector<std::string>{"slam", "segment", "cluster", "reason", "fuse"}));
  EXPECT_EQ(first.front().name, "import");
  ASSERT_EQ(first.back().name, "eval");
  EXPECT_TRUE(first.back().skipped);
  EXPECT_NE(first.back().summary.at("skipped").get<std::string>().find("no ground truth"),
            std::string::npos);
  EXPECT_FALSE(fs::exists(out / "metrics.json"));
  EXPECT_TRUE(fs::exists(out / "semantic_map.csv"));
  EXPECT_TRUE(fs::exists(out / kImportReportFile));
  const io::Recording rec = io::Recording::open(out / kImportedRecordingDir);
  EXPECT_FALSE(rec.ground_truth() && !rec.ground_truth()->poses.empty());
  EXPECT_GT(rec.frames().size(), 5u);

  // Nothing changed: nothing is redone, the import included.
  EXPECT_TRUE(redone(run_pipeline_on_bag(bag, out, config, quiet())).empty());
  // Another bag at the same path (raw images now): imported again, and the stages that read
  // images see new files.
  small_bag(tmp.path(), false);
  const auto after = redone(run_pipeline_on_bag(bag, out, config, quiet()));
  ASSERT_FALSE(after.empty());
  EXPECT_EQ(after.front(), "import");
  EXPECT_NE(std::find(after.begin(), after.end(), "segment"), after.end());
  // The import section is an input of the import stage.
  config.importer.ground_truth = true;
  const auto with_gt = run_pipeline_on_bag(bag, out, config, quiet());
  EXPECT_EQ(redone(with_gt).front(), "import");
  EXPECT_EQ(with_gt.back().name, "eval");
  EXPECT_FALSE(with_gt.back().skipped);
  EXPECT_TRUE(fs::exists(out / "metrics.json"));
}

TEST(RunOnBag, DemoHallRoundTripGivesTheRecordingsMetrics) {
  ctxmap::testing::TempDir tmp("run_bag_demo");
  const fs::path rec = ctxmap::testing::demo_recording();
  bag::ExportOptions e;
  e.compression = bag::Compression::kZstd;
  bag::export_bag(io::Recording::open(rec), tmp / "demo.mcap", e, false);
  const PipelineConfig config;  // built-in segmenter, SLAM, oracle VLM
  const auto direct = run_pipeline(rec, tmp / "direct", config, quiet()).back().summary;
  const auto via_bag =
      run_pipeline_on_bag(tmp / "demo.mcap", tmp / "bag", config, quiet()).back().summary;
  for (const char* m : {"miou", "macc", "pq", "sq", "rq"}) {
    // To 2 decimals of the percentages metrics.md prints.
    EXPECT_EQ(std::lround(direct.at(m).get<double>() * 1e4),
              std::lround(via_bag.at(m).get<double>() * 1e4))
        << m << ": " << direct.at(m) << " vs " << via_bag.at(m);
  }
}

}  // namespace
}  // namespace ctxmap::pipeline
