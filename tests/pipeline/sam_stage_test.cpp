// The segment stage with backend sam on the demo hall, with the tests' tiny ONNX models
// (tests/support/tiny_sam.hpp: their masks are discs around each prompt): laser prompts end to
// end, the stage's model figures, and the cluster stage consuming the masks as it consumes any
// other segmenter's.

#include <gtest/gtest.h>

#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "ctxmap/association/observation_io.hpp"
#include "ctxmap/perception/mask_io.hpp"
#include "ctxmap/perception/onnx_session.hpp"
#include "ctxmap/perception/sam_segmenter.hpp"
#include "ctxmap/pipeline/eval_stage.hpp"
#include "ctxmap/pipeline/perception_stage.hpp"
#include "ctxmap/pipeline/slam_stage.hpp"
#include "ctxmap/slam/input.hpp"
#include "demo_recording.hpp"
#include "temp_dir.hpp"
#include "tiny_sam.hpp"
#include "true_trajectory.hpp"

namespace ctxmap::pipeline {
namespace {

namespace fs = std::filesystem;
using ctxmap::testing::TempDir;

TEST(SamStage, LaserPromptedMasksRunEndToEndAndClusteringConsumesThem) {
  if (!perception::built_with_onnxruntime()) GTEST_SKIP() << "built without ONNX Runtime";
  const io::Recording rec = io::Recording::open(ctxmap::testing::demo_recording());
  const core::Trajectory poses = ctxmap::testing::true_trajectory(rec);
  const TempDir tmp("sam-stage");
  PerceptionConfig pc;
  pc.segmentation.backend = "sam";
  auto& model = pc.segmentation.sam.model;
  model.encoder = (tmp / "encoder.onnx").string();
  model.decoder = (tmp / "decoder.onnx").string();
  test::write_tiny_sam_encoder(model.encoder);
  test::write_tiny_sam_decoder(model.decoder);
  pc.segmentation.sam.prompts = "laser";

  const fs::path run = tmp / "run";
  SlamStageOptions so;  // the occupancy grid and map points, as `ctxmap slam --oracle` leaves them
  so.source = PoseSource::kOracle;
  so.ground_truth = poses;
  run_slam_stage(slam::frames_from_recording(rec), so, run);
  const SegmentStageSummary s =
      run_segment_stage(rec, poses, pc, run, EvalStageConfig{}.tolerance_m);
  ASSERT_GT(s.keyframes, 0);
  EXPECT_TRUE(s.segmenter.model);
  EXPECT_EQ(s.segmenter.images, s.keyframes);
  EXPECT_EQ(s.segmenter.encodes, s.keyframes);  // once per image
  const double decodes_per_image = double(s.segmenter.decodes) / s.keyframes;
  // The bar: at least 10x fewer decodes than the grid's 32 x 32 = 1,024.
  EXPECT_GT(decodes_per_image, 0.0);
  EXPECT_LE(decodes_per_image, 102.4);
  EXPECT_GT(s.masks, 0);
  EXPECT_GT(s.observations, 0);
  ASSERT_TRUE(s.mask_quality.has_value());  // against the ground-truth masks, as for any backend

  const auto metrics = nlohmann::json::parse(std::ifstream(run / "perception_metrics.json"));
  EXPECT_EQ(metrics["segmenter"], "sam");
  EXPECT_EQ(metrics["model"]["prompts"], "laser");
  EXPECT_DOUBLE_EQ(metrics["model"]["decodes_per_image"].get<double>(), decodes_per_image);
  // Masks on disk as every backend writes them: discs of the tiny decoder around laser points.
  int stored = 0;
  for (const auto& f : fs::directory_iterator(run / "masks"))
    stored += static_cast<int>(perception::read_frame_masks(f.path()).masks.size());
  EXPECT_EQ(stored, s.masks);

  const ClusterStageSummary c = run_cluster_stage(AssociationConfig{}, run);
  EXPECT_EQ(c.observations, s.observations);
  EXPECT_GT(c.clusters, 0);
  std::cout << "tiny SAM, laser prompts: " << s.keyframes << " keyframes, " << decodes_per_image
            << " decodes and " << double(s.masks) / s.keyframes << " masks per image, mask quality "
            << *s.mask_quality << ", " << c.clusters << " clusters\n";
}

TEST(SamStage, TheGridDecodesTheReferenceCountPerImage) {
  if (!perception::built_with_onnxruntime()) GTEST_SKIP() << "built without ONNX Runtime";
  const io::Recording rec = io::Recording::open(ctxmap::testing::demo_recording());
  const TempDir tmp("sam-grid");
  perception::SegmenterConfig config;
  config.backend = "sam";
  config.sam.model.encoder = (tmp / "encoder.onnx").string();
  config.sam.model.decoder = (tmp / "decoder.onnx").string();
  test::write_tiny_sam_encoder(config.sam.model.encoder);
  test::write_tiny_sam_decoder(config.sam.model.decoder);
  const auto segmenter = perception::make_segmenter(config);
  std::size_t frame = 0;
  while (rec.frames()[frame].image.empty()) ++frame;
  const auto masks = segmenter->segment(rec.load_image(frame), cv::Mat());
  const perception::SegmenterStats stats = segmenter->stats();
  EXPECT_EQ(stats.images, 1);
  EXPECT_EQ(stats.encodes, 1);
  EXPECT_EQ(stats.decodes, 32 * 32);
  std::cout << "tiny SAM, grid: " << masks.size() << " masks; encoder " << stats.encoder_s
            << " s, decoder " << stats.decoder_s << " s, segmenter " << stats.segment_s << " s\n";
  // Of a prompt's three discs only the largest is predicted above pred_iou_thresh 0.88 (0.80,
  // 0.85, 0.95): at most one mask per prompt survives, fewer after NMS.
  EXPECT_GT(masks.size(), 0u);
  EXPECT_LE(masks.size(), 1024u);
  for (const auto& m : masks) EXPECT_FLOAT_EQ(static_cast<float>(m.score), 0.95f);
}

}  // namespace
}  // namespace ctxmap::pipeline
