// Figures written for a person to look at, not checked by any test: the semantic and movability
// map palettes with every class of the demo scenes, and the VLM composite of docs/reasoning.md.
//   build/bench/figures semantic OUT_DIR                     semantic.png, movability.png, ...
//   build/bench/figures composite RECORDING OUT.jpg [ID]     ID: ground-truth instance (16)
// scripts/figures runs both on the demo hall.
#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "ctxmap/core/error.hpp"
#include "ctxmap/fusion/semantic_map.hpp"
#include "ctxmap/io/recording.hpp"
#include "ctxmap/reasoning/composite.hpp"
#include "ctxmap/viz/map_figure.hpp"
#include "ctxmap/viz/semantic_figure.hpp"

namespace {

using namespace ctxmap;
namespace fs = std::filesystem;

// An 8 x 5 m hall at 5 cm: free inside a wall, unknown around it.
io::MapServerMap hall() {
  io::MapServerMap m;
  m.resolution = 0.05;
  m.origin = {-1.0, -1.0, 0.0};
  m.image = cv::Mat(100, 160, CV_8UC1, cv::Scalar(205));
  m.image(cv::Rect(8, 8, 144, 84)).setTo(0);
  m.image(cv::Rect(10, 10, 140, 80)).setTo(254);
  return m;
}

// A short row of points per class, each class its own instance, so the palette and the legend
// can be judged at once; the first row is labelled wrongly on purpose.
std::vector<fusion::SemanticPoint> every_class() {
  const std::vector<std::pair<const char*, core::Movability>> classes = {
      {"pallet", core::Movability::kMovable},
      {"box", core::Movability::kMovable},
      {"container", core::Movability::kMovable},
      {"forklift", core::Movability::kMobile},
      {"pallet jack", core::Movability::kMobile},
      {"tool cabinet", core::Movability::kMobile},
      {"amr", core::Movability::kMobile},
      {"person", core::Movability::kMobile},
      {"shelf", core::Movability::kImmovable},
      {"charging station", core::Movability::kImmovable},
      {"transfer station", core::Movability::kImmovable},
      {"conveyor", core::Movability::kImmovable},
      {"barrier", core::Movability::kImmovable},
      {"wall", core::Movability::kImmovable},
      {fusion::kUnlabeled, core::Movability::kUnknown}};
  std::vector<fusion::SemanticPoint> pts;
  int instance = 1;
  for (const auto& [name, movability] : classes) {
    const double x = -0.3 + 0.45 * (instance - 1);
    for (int i = 0; i < 12; ++i) {
      fusion::SemanticPoint p;
      p.p = {x, 0.2 + 0.1 * i};
      p.class_name = name;
      p.instance = movability == core::Movability::kUnknown ? 0 : instance;
      p.movability = movability;
      pts.push_back(p);
    }
    ++instance;
  }
  return pts;
}

void semantic(const fs::path& dir) {
  fs::create_directories(dir);
  viz::SemanticFigureOptions o;
  o.title = "semantic map";
  o.absent_from_gt = {"person"};
  o.wrong_instances = {1};
  const auto pts = every_class();
  const cv::Mat sem = viz::render_semantic_map(hall(), pts, o);
  o.title = "movability map";
  const cv::Mat mov = viz::render_movability_map(hall(), pts, o);
  viz::write_png(dir / "semantic.png", sem);
  viz::write_png(dir / "movability.png", mov);
  viz::write_png(dir / "side_by_side.png",
                 viz::side_by_side(sem, mov, "by class", "by movability"));
  std::cout << "figures: semantic.png, movability.png, side_by_side.png -> " << dir << "\n";
}

// The largest ground-truth mask of `instance` that does not touch the image border: the whole
// object in view, large enough for a readable close-up.
void composite(const fs::path& recording, const fs::path& out, int instance) {
  const io::Recording rec = io::Recording::open(recording);
  std::size_t best_row = 0;
  int best_area = 0;
  for (std::size_t row = 0; row < rec.frames().size(); ++row) {
    if (rec.frames()[row].image.empty()) continue;
    const cv::Mat gt = rec.load_gt_mask(row);
    if (gt.empty()) continue;
    const cv::Mat mask = gt == instance;
    const int area = cv::countNonZero(mask);
    if (area == 0) continue;
    const cv::Rect box = cv::boundingRect(mask);
    const bool inside =
        box.x > 2 && box.y > 2 && box.br().x < gt.cols - 2 && box.br().y < gt.rows - 2;
    if (inside && area > best_area) {
      best_area = area;
      best_row = row;
    }
  }
  if (best_area == 0)
    throw core::Error(fmt::format("instance {} is never fully in view", instance));
  const cv::Mat mask = rec.load_gt_mask(best_row) == instance;
  const cv::Mat image =
      reasoning::render_composite(rec.load_image(best_row), mask, cv::boundingRect(mask), {});
  const std::string jpeg = reasoning::encode_jpeg(image, reasoning::CompositeConfig{}.jpeg_quality);
  std::ofstream(out, std::ios::binary) << jpeg;
  std::cout << fmt::format("figures: frame {}, mask {} px, composite {}x{}, {} bytes -> {}\n",
                           rec.frames()[best_row].index, best_area, image.cols, image.rows,
                           jpeg.size(), out.string());
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  try {
    if (args.size() == 2 && args[0] == "semantic") {
      semantic(args[1]);
    } else if ((args.size() == 3 || args.size() == 4) && args[0] == "composite") {
      composite(args[1], args[2], args.size() == 4 ? std::stoi(args[3]) : 16);
    } else {
      std::cerr << "usage: figures semantic OUT_DIR | figures composite RECORDING OUT.jpg [ID]\n";
      return 2;
    }
  } catch (const std::exception& e) {
    std::cerr << "figures: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
