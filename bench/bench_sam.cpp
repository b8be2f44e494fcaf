// The SAM segmenter on the demo hall: the reference automatic mask generator's grid against
// laser prompts, per image: decodes, masks, encoder / decoder / whole-segmenter time, and mask
// quality against the ground-truth masks (mean best IoU, perception/mask_quality.hpp). The segment
// stage itself runs, with the true poses, so the numbers are the pipeline's.
//   build/bench/bench_sam [RECORDING] [--truth-only]
// RECORDING: default $CTXMAP_DEMO_RECORDING, else the demo hall recorded into a temp dir;
// --truth-only: only the ground-truth decoder's table (last).
// Models: $CTXMAP_SAM_MODEL_DIR/encoder.onnx and decoder.onnx (a real export; family told apart
// by the encoder, docs/segmentation.md) when set, else the tests' tiny generated models, whose
// masks are discs: their timing and decode counts are real, their mask quality is not a model's.
// With a real model it also runs `ctxmap run --oracle-poses` (oracle VLM) with the built-in
// segmenter and with SAM in both prompt modes, and prints mIoU / mAcc / PQ of each.
// Last, with a decoder that is the ground truth (the instance under a prompt: what a perfect SAM
// would return), how many instances each prompting scheme reaches, over the laser_prompts
// parameters: the mask quality laser prompting can reach at best, against the grid's.
#include <fmt/format.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "ctxmap/core/error.hpp"
#include "ctxmap/io/recording.hpp"
#include "ctxmap/io/true_trajectory.hpp"
#include "ctxmap/perception/amg.hpp"
#include "ctxmap/perception/keyframes.hpp"
#include "ctxmap/perception/laser_points.hpp"
#include "ctxmap/perception/laser_prompts.hpp"
#include "ctxmap/perception/mask_quality.hpp"
#include "ctxmap/pipeline/perception_stage.hpp"
#include "demo_recording.hpp"
#include "run_command.hpp"
#include "temp_dir.hpp"
#include "tiny_sam.hpp"

namespace {

using namespace ctxmap;
namespace fs = std::filesystem;

struct Row {
  std::string mode;
  pipeline::SegmentStageSummary s;
};

Row segment(const io::Recording& rec, const core::Trajectory& poses,
            const perception::SamModelConfig& model, const std::string& mode, const fs::path& run) {
  pipeline::PerceptionConfig config;
  config.segmentation.backend = "sam";
  config.segmentation.sam.model = model;
  config.segmentation.sam.prompts = mode;
  return {mode, pipeline::run_segment_stage(rec, poses, config, run, 0.1)};
}

void print(const std::vector<Row>& rows) {
  fmt::print(
      "| prompts | images | decodes / image | masks / image | encoder ms / image | decoder ms "
      "/ image | segmenter ms / image | mask quality (mean best IoU) |\n|---|---|---|---|---|"
      "---|---|---|\n");
  for (const Row& r : rows) {
    const auto& t = r.s.segmenter;
    const double n = std::max<long>(1, t.images);
    fmt::print("| {} | {} | {:.1f} | {:.1f} | {:.1f} | {:.1f} | {:.1f} | {} |\n", r.mode, t.images,
               t.decodes / n, r.s.masks / n, 1e3 * t.encoder_s / n, 1e3 * t.decoder_s / n,
               1e3 * t.segment_s / n,
               r.s.mask_quality ? fmt::format("{:.3f}", *r.s.mask_quality) : "-");
  }
  if (rows.size() == 2 && rows[1].s.segmenter.decodes > 0)
    fmt::print("\ngrid / laser decodes: {:.1f}x\n",
               double(rows[0].s.segmenter.decodes) / rows[1].s.segmenter.decodes);
}

// mIoU / mAcc / PQ of `ctxmap run --oracle-poses` with a segmentation section.
void pipeline_metrics(const fs::path& rec, const fs::path& dir, const std::string& name,
                      const std::string& segmentation_yaml) {
  const fs::path config = dir / (name + ".yaml");
  std::ofstream(config) << "perception:\n  segmentation:\n" << segmentation_yaml;
  const fs::path out = dir / name;
  const auto r =
      testing::run_command(fmt::format("{} run --recording {} --out {} --config {} "
                                       "--oracle-poses 2>&1",
                                       CTXMAP_BINARY, rec.string(), out.string(), config.string()));
  if (r.code != 0) {
    fmt::print("| {} | failed: {} |\n", name,
               r.out.substr(r.out.rfind('\n', r.out.size() - 2) + 1));
    return;
  }
  const auto m = nlohmann::json::parse(std::ifstream(out / "metrics.json"));
  fmt::print("| {} | {:.2f} | {:.2f} | {:.2f} |\n", name, 100 * m["miou"].get<double>(),
             100 * m["macc"].get<double>(), 100 * m["pq"].get<double>());
}

// A decoder that is the ground truth: a prompt's masks are the pixels of the instance under its
// first point (or of the instance covering most of its box), three copies for multimask. Set
// `truth` before each image (the bench runs one image at a time).
class TruthModel : public perception::PromptableModel {
 public:
  cv::Mat truth;  // 16UC1 instance ids of the image being segmented

  std::unique_ptr<Embedding> encode(const cv::Mat& bgr) const override {
    auto e = std::make_unique<TruthEmbedding>();
    e->image_size = bgr.size();
    e->truth = truth;
    return e;
  }
  std::vector<perception::PromptMasks> decode(const Embedding& embedding,
                                              const std::vector<perception::Prompt>& prompts,
                                              bool multimask) const override {
    const cv::Mat& gt = static_cast<const TruthEmbedding&>(embedding).truth;
    std::vector<perception::PromptMasks> out;
    for (const auto& p : prompts) {
      int id = 0;
      if (!p.points.empty()) {
        const int u = std::clamp(static_cast<int>(std::lround(p.points[0].x())), 0, gt.cols - 1);
        const int v = std::clamp(static_cast<int>(std::lround(p.points[0].y())), 0, gt.rows - 1);
        id = gt.at<std::uint16_t>(v, u);
      } else if (p.box) {
        std::map<int, int> count;
        const cv::Rect box = cv::Rect(*p.box) & cv::Rect(0, 0, gt.cols, gt.rows);
        for (int y = box.y; y < box.y + box.height; ++y)
          for (int x = box.x; x < box.x + box.width; ++x)
            if (const int i = gt.at<std::uint16_t>(y, x)) ++count[i];
        for (const auto& [i, n] : count)
          if (!id || n > count[id]) id = i;
      }
      // Logits +-10: inside the instance (the floor and walls, id 0, are one region too).
      cv::Mat inside = gt == id;
      cv::Mat logits;
      inside.convertTo(logits, CV_32F, 20.0 / 255.0, -10.0);
      perception::PromptMasks pm;
      for (int k = 0; k < (multimask ? 3 : 1); ++k) {
        pm.logits.push_back(logits);
        pm.iou_predictions.push_back(1.0f);
      }
      out.push_back(std::move(pm));
    }
    return out;
  }

 private:
  struct TruthEmbedding : Embedding {
    cv::Mat truth;
  };
};

// The ground truth keeping only the instances with a kept scan point in this frame: the objects
// that can label map points (what stands only above or below the scan plane never reaches the 2D
// map, whatever its mask).
cv::Mat scanned_truth(const cv::Mat& gt, const std::vector<perception::ProjectedPoint>& projected) {
  std::set<int> seen;
  for (const auto& p : projected) {
    if (p.point.laser < 0 || !p.kept) continue;
    const int u = static_cast<int>(std::floor(p.pixel.x() + 0.5));
    const int v = static_cast<int>(std::floor(p.pixel.y() + 0.5));
    if (u >= 0 && v >= 0 && u < gt.cols && v < gt.rows) seen.insert(gt.at<std::uint16_t>(v, u));
  }
  cv::Mat out = gt.clone();
  out.forEach<std::uint16_t>([&](std::uint16_t& id, const int*) {
    if (!seen.count(id)) id = 0;
  });
  return out;
}

struct Coverage {
  double visible = 0.0;  // mean best IoU over visible instances
  double scanned = 0.0;  // over the instances the scan sees
  double decodes = 0.0;  // per image
};

// With the ground truth as the decoder: prompted by the grid (laser == nullptr) or by the laser.
Coverage truth_coverage(const io::Recording& rec, const core::Trajectory& poses,
                        const perception::LaserPromptConfig* laser) {
  TruthModel model;
  const perception::AmgConfig amg;
  const perception::ProjectionConfig projection;
  const int min_area = perception::SegmenterConfig{}.min_area;
  std::vector<perception::MaskQuality> quality, scanned;
  perception::AmgStats stats;
  const auto keyframes = perception::select_keyframes(rec, poses, perception::KeyframeConfig{});
  for (std::size_t f : keyframes) {
    model.truth = rec.load_gt_mask(f);
    const cv::Mat image = rec.load_image(f);
    perception::AmgStats s;
    std::vector<perception::Mask> masks;
    const auto projected =
        perception::project_points(perception::laser_points(rec, f), rec.calibration(), projection);
    if (laser) {
      const auto prompts = perception::laser_prompts(projected, rec.calibration(), *laser);
      masks = perception::masks_from_prompts(model, image, prompts, amg, &s);
    } else {
      masks = perception::generate_masks(model, image, amg, &s);
    }
    stats += s;
    quality.push_back(perception::evaluate_mask_quality(masks, model.truth, min_area));
    scanned.push_back(
        perception::evaluate_mask_quality(masks, scanned_truth(model.truth, projected), min_area));
  }
  return {perception::aggregate(quality).mean_best_iou,
          perception::aggregate(scanned).mean_best_iou,
          double(stats.decodes) / std::max<std::size_t>(1, keyframes.size())};
}

void truth_table(const io::Recording& rec, const core::Trajectory& poses) {
  fmt::print(
      "\nWith the ground truth as the decoder (a perfect SAM): mean best IoU over the visible "
      "instances, and over those the scan sees\n\n| prompts | decodes / image | mean best IoU, "
      "visible | mean best IoU, scanned |\n|---|---|---|---|\n");
  const auto row = [](const std::string& name, const Coverage& c) {
    fmt::print("| {} | {:.1f} | {:.3f} | {:.3f} |\n", name, c.decodes, c.visible, c.scanned);
  };
  row("grid 32 x 32", truth_coverage(rec, poses, nullptr));
  struct Variant {
    std::string name;
    perception::LaserPromptConfig config;
  };
  std::vector<Variant> variants;
  const perception::LaserPromptConfig d;
  variants.push_back({"laser, defaults", d});
  for (int n : {1, 5}) {
    auto c = d;
    c.points_per_segment = n;
    variants.push_back({fmt::format("laser, points_per_segment {}", n), c});
  }
  for (double g : {0.1, 0.4}) {
    auto c = d;
    c.segment_gap = g;
    variants.push_back({fmt::format("laser, segment_gap {}", g), c});
  }
  for (double l : {1.5, 6.0}) {
    auto c = d;
    c.max_segment_length = l;
    variants.push_back({fmt::format("laser, max_segment_length {}", l), c});
  }
  for (int m : {3, 6}) {
    auto c = d;
    c.min_points = m;
    variants.push_back({fmt::format("laser, min_points {}", m), c});
  }
  {
    auto c = d;
    c.box = true;
    variants.push_back({"laser, box on", c});
  }
  for (const Variant& v : variants) row(v.name, truth_coverage(rec, poses, &v.config));
}

}  // namespace

int main(int argc, char** argv) {
  try {
    std::vector<std::string> args(argv + 1, argv + argc);
    const bool truth_only = std::erase(args, "--truth-only") > 0;
    const fs::path rec_dir = !args.empty() ? fs::path(args[0]) : testing::demo_recording();
    const io::Recording rec = io::Recording::open(rec_dir);
    const core::Trajectory poses = io::true_trajectory(rec);
    if (truth_only) {
      truth_table(rec, poses);
      return 0;
    }
    testing::TempDir tmp("bench-sam");
    perception::SamModelConfig model;
    const char* dir = std::getenv("CTXMAP_SAM_MODEL_DIR");
    const bool real = dir && *dir;
    if (real) {
      model.encoder = (fs::path(dir) / "encoder.onnx").string();
      model.decoder = (fs::path(dir) / "decoder.onnx").string();
    } else {
      model.encoder = (tmp / "encoder.onnx").string();
      model.decoder = (tmp / "decoder.onnx").string();
      test::write_tiny_sam_encoder(model.encoder);
      test::write_tiny_sam_decoder(model.decoder);
    }
    fmt::print("ONNX Runtime {}; models: {}\n\n", perception::onnxruntime_version(),
               real ? std::string(dir) : "tiny (tests/support/tiny_sam.hpp), masks are discs");
    std::vector<Row> rows;
    for (const char* mode : {"grid", "laser"})
      rows.push_back(segment(rec, poses, model, mode, tmp / (std::string("run_") + mode)));
    print(rows);
    if (!real)
      fmt::print(
          "\n(set CTXMAP_SAM_MODEL_DIR to a directory with encoder.onnx and decoder.onnx "
          "for a real model and the pipeline's metrics)\n");
    if (rec.ground_truth() && rec.ground_truth()->has_masks) truth_table(rec, poses);
    if (!real) return 0;
    fmt::print("\n| segmenter | mIoU | mAcc | PQ |\n|---|---|---|---|\n");
    pipeline_metrics(rec_dir, tmp.path(), "graph", "    backend: graph\n");
    for (const char* mode : {"grid", "laser"})
      pipeline_metrics(rec_dir, tmp.path(), std::string("sam_") + mode,
                       fmt::format("    backend: sam\n    sam:\n      encoder: {}\n      decoder: "
                                   "{}\n      prompts: {}\n",
                                   model.encoder, model.decoder, mode));
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "bench_sam: " << e.what() << "\n";
    return 1;
  }
}
