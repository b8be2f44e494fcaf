// The SAM backend's bad inputs through the CLI: ONNX Runtime missing at run time, a model file
// missing or with the wrong contract. Each is one error line before any image is processed, a
// non-zero exit, and no masks left in the run directory.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "ctxmap/perception/onnx_session.hpp"
#include "demo_recording.hpp"
#include "run_command.hpp"
#include "temp_dir.hpp"
#include "tiny_sam.hpp"

namespace {

namespace fs = std::filesystem;
using ctxmap::testing::TempDir;

struct SamCliRun {
  TempDir dir{"sam-cli"};
  fs::path config = dir / "sam.yaml";
  fs::path encoder = dir / "encoder.onnx";
  fs::path decoder = dir / "decoder.onnx";
  fs::path run = dir / "run";
  SamCliRun() {
    ctxmap::test::write_tiny_sam_encoder(encoder);
    ctxmap::test::write_tiny_sam_decoder(decoder);
    write_config(encoder, decoder);
  }
  void write_config(const fs::path& enc, const fs::path& dec) const {
    std::ofstream(config) << "perception:\n  segmentation:\n    backend: sam\n    sam:\n"
                          << "      encoder: " << enc.string()
                          << "\n      decoder: " << dec.string() << "\n      prompts: laser\n";
  }
  ctxmap::testing::CommandResult segment(const std::string& env = {}) const {
    return ctxmap::testing::run_command(env + " " + CTXMAP_BINARY +
                                        " segment --oracle-poses --recording " +
                                        ctxmap::testing::demo_recording().string() + " --run " +
                                        run.string() + " --config " + config.string() + " 2>&1");
  }
};

int lines(const std::string& s) {
  std::istringstream in(s);
  int n = 0;
  for (std::string line; std::getline(in, line);) n += !line.empty();
  return n;
}

TEST(SamCli, OnnxRuntimeMissingAtRunTimeIsOneLineAndNoMasks) {
  if (!ctxmap::perception::built_with_onnxruntime()) GTEST_SKIP() << "built without ONNX Runtime";
  const SamCliRun s;
  const auto r = s.segment("CTXMAP_ONNXRUNTIME_LIBRARY=/nonexistent/libonnxruntime.so.1");
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.out.find("ONNX Runtime not found: tried /nonexistent/libonnxruntime.so.1"),
            std::string::npos)
      << r.out;
  EXPECT_EQ(lines(r.out), 1) << r.out;
  EXPECT_FALSE(fs::exists(s.run / "masks"));
  EXPECT_FALSE(fs::exists(s.run / "observations.json"));
}

TEST(SamCli, AModelWithTheWrongContractOrNoFileIsOneLineAndNoMasks) {
  if (!ctxmap::perception::built_with_onnxruntime()) GTEST_SKIP() << "built without ONNX Runtime";
  const SamCliRun s;
  const fs::path bad = s.dir / "renamed.onnx";
  ctxmap::test::write_tiny_sam_decoder(bad, {}, {.rename = {{"orig_im_size", "image_size"}}});
  s.write_config(s.encoder, bad);
  auto r = s.segment();
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.out.find(bad.string() + ": no input 'orig_im_size'"), std::string::npos) << r.out;
  EXPECT_EQ(lines(r.out), 1) << r.out;
  EXPECT_FALSE(fs::exists(s.run / "masks"));

  s.write_config(s.dir / "nowhere.onnx", s.decoder);
  r = s.segment();
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.out.find("nowhere.onnx: no such model file"), std::string::npos) << r.out;
  EXPECT_EQ(lines(r.out), 1) << r.out;
  EXPECT_FALSE(fs::exists(s.run / "masks"));

  // A config naming no model at all is caught when the config is read.
  std::ofstream(s.config) << "perception:\n  segmentation:\n    backend: sam\n";
  r = s.segment();
  EXPECT_NE(r.code, 0);
  EXPECT_NE(r.out.find("backend sam needs sam.encoder and sam.decoder"), std::string::npos)
      << r.out;
}

// The whole pipeline on the tiny models' masks (discs around laser points): every stage after
// segment consumes them as it consumes any segmenter's.
TEST(SamCli, TheWholePipelineRunsOnSamMasks) {
  if (!ctxmap::perception::built_with_onnxruntime()) GTEST_SKIP() << "built without ONNX Runtime";
  const SamCliRun s;
  const auto r = ctxmap::testing::run_command(
      std::string(CTXMAP_BINARY) + " run --oracle-poses --recording " +
      ctxmap::testing::demo_recording().string() + " --out " + s.run.string() + " --config " +
      s.config.string() + " 2>&1");
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* f : {"masks", "observations.json", "clusters.json", "semantic_map.ply",
                        "objects.json", "metrics.json"})
    EXPECT_TRUE(fs::exists(s.run / f)) << f;
  const auto metrics = nlohmann::json::parse(std::ifstream(s.run / "perception_metrics.json"));
  EXPECT_EQ(metrics["model"]["prompts"], "laser");
  EXPECT_GT(metrics["model"]["decodes_per_image"].get<double>(), 0.0);
  EXPECT_LE(metrics["model"]["decodes_per_image"].get<double>(), 102.4);
}

}  // namespace
