#include "ctxmap/pipeline/run.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <functional>
#include <iostream>
#include <map>

#include "ctxmap/core/error.hpp"
#include "ctxmap/io/atomic_write.hpp"
#include "ctxmap/io/poses_csv.hpp"
#include "ctxmap/io/recording.hpp"
#include "ctxmap/pipeline/eval_stage.hpp"
#include "ctxmap/pipeline/fusion_stage.hpp"
#include "ctxmap/pipeline/perception_stage.hpp"
#include "ctxmap/pipeline/reasoning_stage.hpp"
#include "ctxmap/pipeline/slam_stage.hpp"
#include "ctxmap/reasoning/sha256.hpp"
#include "ctxmap/slam/input.hpp"

namespace ctxmap::pipeline {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

template <class T>
std::string section_yaml(const T& section) {
  return YAML::Dump(core::to_yaml(section));
}

// Relative path -> SHA-256 of the contents; "missing" for an absent file.
std::map<std::string, std::string> hash_files(const fs::path& base,
                                              const std::vector<fs::path>& files) {
  std::map<std::string, std::string> out;
  for (const auto& f : files) {
    const fs::path p = f.is_absolute() ? f : base / f;
    std::error_code ec;
    out[f.string()] =
        fs::is_regular_file(p, ec) ? reasoning::sha256_hex(io::read_file(p)) : "missing";
  }
  return out;
}

// Every regular file under `dir` (relative to `base`), sorted: a stage's per-frame artifacts.
std::vector<fs::path> files_under(const fs::path& base, const std::string& dir) {
  std::vector<fs::path> out;
  std::error_code ec;
  if (!fs::is_directory(base / dir, ec)) return out;
  for (const auto& e : fs::recursive_directory_iterator(base / dir))
    if (e.is_regular_file()) out.push_back(fs::relative(e.path(), base));
  std::sort(out.begin(), out.end());
  return out;
}

struct Stage {
  std::string name;
  std::string config;                     // the stage's configuration, as YAML
  std::vector<fs::path> inputs;           // relative to the run directory, or absolute
  std::vector<std::string> input_dirs;    // every file below them (listed when the stage comes up)
  std::vector<std::string> output_files;  // relative to the run directory
  std::vector<std::string> output_dirs;   // every file below them is an output too
  std::function<json()> run;
};

bool up_to_date(const fs::path& out, const Stage& stage, const std::string& config_sha,
                const std::map<std::string, std::string>& inputs) {
  const fs::path manifest = out / "stages" / (stage.name + ".json");
  std::error_code ec;
  if (!fs::exists(manifest, ec)) return false;
  try {
    const json m = json::parse(io::read_file(manifest));
    if (m.value("format", "") != "ctxmap-stage" || m.value("config_sha256", "") != config_sha)
      return false;
    if (m.at("inputs").get<std::map<std::string, std::string>>() != inputs) return false;
    // Every output as it was written: a missing, truncated or edited artifact means redo.
    const auto outputs = m.at("outputs").get<std::map<std::string, std::string>>();
    std::vector<fs::path> files;
    for (const auto& [f, h] : outputs) files.emplace_back(f);
    return hash_files(out, files) == outputs && !outputs.empty();
  } catch (const std::exception&) {
    return false;  // an unreadable manifest is no proof of anything
  }
}

}  // namespace

std::vector<StageReport> run_pipeline(const fs::path& recording_dir, const fs::path& out,
                                      const PipelineConfig& config, const RunOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const io::Recording rec = io::Recording::open(recording_dir);
  const bool has_gt = rec.ground_truth() && !rec.ground_truth()->poses.empty();
  if (options.oracle_poses && !has_gt)
    throw core::Error("oracle poses need a recording with ground truth",
                      {recording_dir.string(), 0, ""});
  fs::create_directories(out / "stages");
  const std::vector<fs::path> rec_files = {recording_dir / "recording.yaml",
                                           recording_dir / "frames.csv"};
  auto with = [](std::vector<fs::path> a, const std::vector<fs::path>& b) {
    a.insert(a.end(), b.begin(), b.end());
    return a;
  };

  std::vector<Stage> stages;
  stages.push_back({"slam",
                    section_yaml(config.slam) + section_yaml(config.map) +
                        (options.oracle_poses ? "poses: oracle\n" : "poses: slam\n"),
                    rec_files,
                    {},
                    {"poses.csv", "gm_points.csv", "map.yaml", "map.pgm"},
                    {},
                    [&] {
                      SlamStageOptions o;
                      o.slam = config.slam;
                      o.grid = config.map;
                      if (has_gt) {
                        core::Trajectory gt;
                        for (std::size_t i = 0; i < rec.frames().size(); ++i)
                          gt.push_back({rec.frames()[i].index, rec.frames()[i].stamp_ns,
                                        rec.ground_truth()->poses[i]});
                        o.ground_truth = gt;
                      }
                      if (options.oracle_poses) o.source = PoseSource::kOracle;
                      const auto s = run_slam_stage(slam::frames_from_recording(rec), o, out);
                      return json{{"frames", s.frames},
                                  {"integrated", s.integrated},
                                  {"gm_points", s.gm_points},
                                  {"source", s.source}};
                    }});
  stages.push_back(
      {"segment",
       section_yaml(config.perception),
       with(rec_files, {"poses.csv", "gm_points.csv"}),
       {},
       {"keyframes.csv", "observations.json"},
       {"masks", "correspondences"},
       [&] {
         std::vector<slam::LaserFrame> frames(rec.frames().size());
         for (std::size_t i = 0; i < frames.size(); ++i) {
           frames[i].index = rec.frames()[i].index;
           frames[i].stamp_ns = rec.frames()[i].stamp_ns;
         }
         const auto poses = poses_for_frames(frames, io::read_trajectory(out / "poses.csv"),
                                             (out / "poses.csv").string());
         const auto s = run_segment_stage(rec, poses, config.perception, out);
         json j = {
             {"keyframes", s.keyframes}, {"masks", s.masks}, {"observations", s.observations}};
         if (s.mask_quality) {
           j["mask_quality"] = *s.mask_quality;
           j["correspondence_filter"] = *s.correspondence_after;
         }
         return j;
       }});
  stages.push_back({"cluster",
                    section_yaml(config.association),
                    {"observations.json", "map.yaml", "map.pgm"},
                    {},
                    {"clusters.json"},
                    {},
                    [&] {
                      const auto s = run_cluster_stage(config.association, out);
                      json j = {{"observations", s.observations}, {"clusters", s.clusters}};
                      if (s.metrics) {
                        j["purity"] = s.metrics->purity;
                        j["instances_recovered"] = s.metrics->instances_recovered;
                      }
                      return j;
                    }});
  stages.push_back({"reason",
                    section_yaml(config.reasoning),
                    with(rec_files, {"clusters.json", "observations.json"}),
                    {"masks"},
                    {"reasoning.jsonl", "reasoning_summary.json"},
                    {},
                    [&] {
                      const auto s = run_reason_stage(rec, config.reasoning, out);
                      return json{{"objects", s.objects},       {"answered", s.answered},
                                  {"unknown", s.unknown},       {"failed", s.failed},
                                  {"cache_hits", s.cache_hits}, {"requests", s.requests}};
                    }});
  const bool truth_attributes =
      options.oracle_fusion && config.reasoning.backend.backend == "oracle";
  stages.push_back(
      {"fuse",
       section_yaml(config.fusion) + (options.oracle_fusion ? "oracle: true\n" : "") +
           (truth_attributes ? "truth attributes: true\n" : ""),
       options.oracle_fusion
           ? with(rec_files, {"gm_points.csv", "clusters.json", "observations.json",
                              "reasoning.jsonl", "map.yaml", "map.pgm", "poses.csv"})
           : std::vector<fs::path>{"gm_points.csv", "clusters.json", "observations.json",
                                   "reasoning.jsonl", "map.yaml", "map.pgm"},
       {},
       {"semantic_map.ply", "semantic_map.csv", "objects.json", "semantic_map.png",
        "movability_map.png"},
       {},
       [&] {
         const auto s = run_fuse_stage(config.fusion, out, options.oracle_fusion ? &rec : nullptr,
                                       truth_attributes);
         return json{
             {"points", s.points}, {"labelled_points", s.labelled_points}, {"objects", s.objects}};
       }});
  if (has_gt)
    stages.push_back({"eval",
                      section_yaml(config.eval),
                      with(rec_files, {"semantic_map.csv", "poses.csv", "map.yaml", "map.pgm"}),
                      {},
                      {"metrics.json", "metrics.md", "semantic_map_gt.csv",
                       "semantic_map_vs_gt.png", "movability_map_vs_gt.png"},
                      {},
                      [&] {
                        const json m = run_eval_stage(rec, config.eval, out).metrics;
                        return json{{"miou", m.at("miou")},
                                    {"macc", m.at("macc")},
                                    {"pq", m.at("pq")},
                                    {"sq", m.at("sq")},
                                    {"rq", m.at("rq")}};
                      }});

  std::vector<StageReport> reports;
  for (std::size_t k = 0; k < stages.size(); ++k) {
    const Stage& stage = stages[k];
    const std::string config_sha = reasoning::sha256_hex(stage.config);
    std::vector<fs::path> input_files = stage.inputs;
    for (const auto& d : stage.input_dirs) {
      const auto files = files_under(out, d);
      input_files.insert(input_files.end(), files.begin(), files.end());
    }
    const auto inputs = hash_files(out, input_files);
    StageReport report;
    report.name = stage.name;
    const fs::path manifest = out / "stages" / (stage.name + ".json");
    if (up_to_date(out, stage, config_sha, inputs)) {
      report.skipped = true;
      report.summary = json::parse(io::read_file(manifest)).value("summary", json::object());
      if (!options.quiet)
        std::cout << fmt::format("[{}/{}] {:<8} unchanged, skipped\n", k + 1, stages.size(),
                                 stage.name);
      reports.push_back(std::move(report));
      continue;
    }
    // The old manifest goes first: a stage interrupted half-way must not look complete.
    std::error_code ec;
    fs::remove(manifest, ec);
    const auto t0 = std::chrono::steady_clock::now();
    report.summary = stage.run();
    report.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::vector<fs::path> outputs(stage.output_files.begin(), stage.output_files.end());
    for (const auto& d : stage.output_dirs) {
      const auto files = files_under(out, d);
      outputs.insert(outputs.end(), files.begin(), files.end());
    }
    const json m = {{"format", "ctxmap-stage"}, {"format_version", 1},
                    {"stage", stage.name},      {"config_sha256", config_sha},
                    {"inputs", inputs},         {"outputs", hash_files(out, outputs)},
                    {"wall_s", report.wall_s},  {"summary", report.summary}};
    io::write_file_atomic(manifest, m.dump(2) + "\n");
    if (!options.quiet)
      std::cout << fmt::format("[{}/{}] {:<8} {:.2f} s  {}\n", k + 1, stages.size(), stage.name,
                               report.wall_s, report.summary.dump());
    reports.push_back(std::move(report));
  }
  json summary = {
      {"format", "ctxmap-run-summary"},
      {"format_version", 1},
      {"recording", recording_dir.string()},
      {"wall_s", std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()}};
  json list = json::array();
  for (const auto& r : reports)
    list.push_back(
        {{"stage", r.name}, {"skipped", r.skipped}, {"wall_s", r.wall_s}, {"summary", r.summary}});
  summary["stages"] = list;
  io::write_file_atomic(out / "run_summary.json", summary.dump(2) + "\n");
  return reports;
}

}  // namespace ctxmap::pipeline
