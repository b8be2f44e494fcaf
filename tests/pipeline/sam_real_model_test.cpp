// A real SAM-family export on the demo hall, when one is given: $CTXMAP_SAM_MODEL_DIR holding
// encoder.onnx and decoder.onnx (SAM ViT-B/L/H, MobileSAM or SAM 2: docs/segmentation.md has the
// export commands). Reports masks and decodes per image, encoder and decoder time, mask quality,
// and the pipeline's metrics with SAM against the built-in segmenter. Skips without a model
// (none can be downloaded where the suite usually runs).

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "ctxmap/perception/onnx_session.hpp"
#include "ctxmap/perception/segmenter.hpp"
#include "ctxmap/pipeline/eval_stage.hpp"
#include "ctxmap/pipeline/perception_stage.hpp"
#include "demo_recording.hpp"
#include "run_command.hpp"
#include "temp_dir.hpp"
#include "true_trajectory.hpp"

namespace ctxmap::pipeline {
namespace {

namespace fs = std::filesystem;
using ctxmap::testing::TempDir;

const char* model_dir() {
  const char* dir = std::getenv("CTXMAP_SAM_MODEL_DIR");
  return dir && *dir ? dir : nullptr;
}

#define SKIP_WITHOUT_REAL_MODEL()                                                          \
  if (!perception::built_with_onnxruntime()) GTEST_SKIP() << "built without ONNX Runtime"; \
  if (!model_dir())                                                                        \
  GTEST_SKIP() << "no real SAM model: set CTXMAP_SAM_MODEL_DIR to a directory with "       \
                  "encoder.onnx and decoder.onnx (docs/segmentation.md)"

perception::SegmenterConfig sam_config(const std::string& prompts) {
  perception::SegmenterConfig c;
  c.backend = "sam";
  c.sam.model.encoder = (fs::path(model_dir()) / "encoder.onnx").string();
  c.sam.model.decoder = (fs::path(model_dir()) / "decoder.onnx").string();
  c.sam.prompts = prompts;
  return c;
}

TEST(SamRealModel, SegmentsTheDemoHallWithLaserPromptsAndTheGrid) {
  SKIP_WITHOUT_REAL_MODEL();
  const io::Recording rec = io::Recording::open(ctxmap::testing::demo_recording());
  const core::Trajectory poses = ctxmap::testing::true_trajectory(rec);
  const TempDir tmp("sam-real");
  PerceptionConfig pc;
  pc.segmentation = sam_config("laser");
  const SegmentStageSummary s =
      run_segment_stage(rec, poses, pc, tmp / "run", EvalStageConfig{}.tolerance_m);
  const auto& t = s.segmenter;
  const double n = std::max<long>(1, t.images);
  std::cout << "laser prompts: " << t.images << " images, " << s.masks / n << " masks, "
            << t.decodes / n << " decodes, encoder " << 1e3 * t.encoder_s / n << " ms, decoder "
            << 1e3 * t.decoder_s / n << " ms per image; mask quality "
            << s.mask_quality.value_or(-1) << "\n";
  EXPECT_EQ(t.encodes, t.images);
  EXPECT_GT(s.masks, 0);
  EXPECT_LE(t.decodes * 10, 1024 * t.images);  // >= 10x fewer than the grid

  // The grid on a few keyframes: the reference's 1,024 decodes per image.
  const auto grid = perception::make_segmenter(sam_config("grid"));
  int images = 0;
  for (std::size_t f = 0; f < rec.frames().size() && images < 3; ++f)
    if (!rec.frames()[f].image.empty()) {
      grid->segment(rec.load_image(f), cv::Mat());
      ++images;
    }
  const auto g = grid->stats();
  std::cout << "grid: " << g.decodes / 3.0 << " decodes, encoder " << 1e3 * g.encoder_s / 3
            << " ms, decoder " << 1e3 * g.decoder_s / 3 << " ms per image\n";
  EXPECT_EQ(g.decodes, 3 * 1024);
}

TEST(SamRealModel, PipelineMetricsAgainstTheBuiltInSegmenter) {
  SKIP_WITHOUT_REAL_MODEL();
  const TempDir tmp("sam-real-run");
  const std::string rec = ctxmap::testing::demo_recording().string();
  for (const std::string backend : {"graph", "sam"}) {
    const fs::path config = tmp / (backend + ".yaml");
    const auto c = sam_config("laser");
    std::ofstream(config) << "perception:\n  segmentation:\n    backend: " << backend
                          << "\n    sam:\n      encoder: " << c.sam.model.encoder
                          << "\n      decoder: " << c.sam.model.decoder
                          << "\n      prompts: laser\n";
    const fs::path out = tmp / backend;
    const auto r = ctxmap::testing::run_command(std::string(CTXMAP_BINARY) + " run --recording " +
                                                rec + " --out " + out.string() + " --config " +
                                                config.string() + " --oracle-poses 2>&1");
    ASSERT_EQ(r.code, 0) << r.out;
    const auto m = nlohmann::json::parse(std::ifstream(out / "metrics.json"));
    std::cout << backend << ": mIoU " << m["miou"] << ", mAcc " << m["macc"] << ", PQ " << m["pq"]
              << "\n";
  }
}

}  // namespace
}  // namespace ctxmap::pipeline
