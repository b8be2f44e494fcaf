#include "ctxmap/pipeline/perception_stage.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <tbb/parallel_for.h>

#include <chrono>
#include <map>

#include "ctxmap/core/error.hpp"
#include "ctxmap/core/progress.hpp"
#include "ctxmap/io/atomic_write.hpp"
#include "ctxmap/io/poses_csv.hpp"
#include "ctxmap/perception/correspondence.hpp"
#include "ctxmap/perception/laser_points.hpp"
#include "ctxmap/perception/mask_io.hpp"
#include "ctxmap/perception/mask_quality.hpp"

namespace ctxmap::pipeline {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string stem(int index) { return fmt::format("{:06d}", index); }

int majority(const std::map<int, int>& votes) {
  int best = -1, count = 0;
  for (const auto& [id, n] : votes)
    if (n > count) best = id, count = n;
  return best;
}

struct KeyframeResult {
  perception::FrameMasks masks;
  std::vector<association::Observation> observations;
  std::string correspondences_csv;
  std::optional<perception::MaskQuality> quality;
  perception::CorrespondenceStats before, after;
};

}  // namespace

void write_observations(const fs::path& path, const std::vector<association::Observation>& obs) {
  json list = json::array();
  for (const auto& o : obs) {
    json pts = json::array();
    for (const auto& p : o.points) pts.push_back({p.x(), p.y()});
    list.push_back({{"id", o.id}, {"frame", o.frame}, {"mask", o.mask}, {"gt_instance", o.gt_instance},
                    {"points", pts}});
  }
  const json doc = {{"format", "ctxmap-observations"}, {"format_version", 1}, {"observations", list}};
  io::write_file_atomic(path, doc.dump() + "\n");
}

std::vector<association::Observation> read_observations(const fs::path& path) {
  json doc;
  try {
    doc = json::parse(io::read_file(path));
  } catch (const json::exception& e) {
    throw core::Error(std::string("not valid JSON: ") + e.what(), {path.string(), 0, ""});
  }
  if (doc.value("format", "") != "ctxmap-observations" || doc.value("format_version", 0) != 1)
    throw core::Error("not a ctxmap-observations file of format_version 1", {path.string(), 0, "format"});
  std::vector<association::Observation> out;
  try {
    for (const auto& o : doc.at("observations")) {
      association::Observation ob;
      ob.id = o.at("id").get<int>();
      ob.frame = o.at("frame").get<int>();
      ob.mask = o.at("mask").get<int>();
      ob.gt_instance = o.at("gt_instance").get<int>();
      for (const auto& p : o.at("points")) ob.points.emplace_back(p.at(0).get<double>(), p.at(1).get<double>());
      out.push_back(std::move(ob));
    }
  } catch (const json::exception& e) {
    throw core::Error(std::string("malformed observation: ") + e.what(),
                      {path.string(), 0, "observations[" + std::to_string(out.size()) + "]"});
  }
  return out;
}

SegmentStageSummary run_segment_stage(const io::Recording& rec, const core::Trajectory& poses,
                                      const PerceptionConfig& config, const fs::path& run) {
  const auto start = std::chrono::steady_clock::now();
  if (poses.size() != rec.frames().size())
    throw core::Error(fmt::format("{} poses for {} frames", poses.size(), rec.frames().size()));
  const std::vector<std::size_t> keyframes = perception::select_keyframes(rec, poses, config.keyframes);
  const auto segmenter = perception::make_segmenter(config.segmentation);
  const bool has_gt_masks = rec.ground_truth() && rec.ground_truth()->has_masks;
  const core::Calibration& calib = rec.calibration();

  std::vector<KeyframeResult> results(keyframes.size());
  core::Progress progress("segment", keyframes.size(), "keyframes");
  tbb::parallel_for(std::size_t{0}, keyframes.size(), [&](std::size_t k) {
    const std::size_t f = keyframes[k];
    KeyframeResult& r = results[k];
    const cv::Mat image = rec.load_image(f);
    const cv::Mat gt = has_gt_masks ? rec.load_gt_mask(f) : cv::Mat();
    r.masks.frame = rec.frames()[f].index;
    r.masks.width = image.cols;
    r.masks.height = image.rows;
    r.masks.masks = segmenter->segment(image, gt);
    if (!gt.empty()) r.quality = perception::evaluate_mask_quality(r.masks.masks, gt, config.segmentation.min_area);

    const auto projected = perception::project_points(perception::laser_points(rec, f), calib, config.projection);
    if (!gt.empty()) {
      r.before = perception::correspondence_accuracy(projected, gt, calib.camera, false);
      r.after = perception::correspondence_accuracy(projected, gt, calib.camera, true);
    }
    // Each kept point joins the masks holding its pixel; a mask's points, in the map frame through
    // the frame's pose, are its observation.
    const core::Pose2& pose = poses[f].pose;
    std::vector<association::Observation> obs(r.masks.masks.size());
    std::vector<std::map<int, int>> votes(obs.size());
    std::string csv = "laser,beam,u,v,depth,kept,mask\n";
    for (const auto& p : projected) {
      const int u = static_cast<int>(std::lround(p.pixel.x())), v = static_cast<int>(std::lround(p.pixel.y()));
      int first_mask = -1;
      if (p.kept) {
        for (std::size_t m = 0; m < obs.size(); ++m) {
          const cv::Mat& bm = r.masks.masks[m].bitmap;
          if (bm.at<std::uint8_t>(v, u) == 0) continue;
          if (first_mask < 0) first_mask = static_cast<int>(m);
          obs[m].points.push_back(pose.apply(core::Vec2(p.point.p_base.x(), p.point.p_base.y())));
          if (p.point.gt_instance >= 0) ++votes[m][p.point.gt_instance];
        }
      }
      csv += fmt::format("{},{},{:.2f},{:.2f},{:.3f},{},{}\n", p.point.laser, p.point.beam, p.pixel.x(),
                         p.pixel.y(), p.depth, p.kept ? 1 : 0, first_mask);
    }
    for (std::size_t m = 0; m < obs.size(); ++m) {
      if (obs[m].points.empty()) continue;
      obs[m].frame = rec.frames()[f].index;
      obs[m].mask = static_cast<int>(m);
      obs[m].gt_instance = majority(votes[m]);
      r.observations.push_back(std::move(obs[m]));
    }
    r.correspondences_csv = std::move(csv);
    progress.tick();
  });
  progress.finish();

  fs::create_directories(run / "masks");
  fs::create_directories(run / "correspondences");
  core::Trajectory kf_poses;
  std::vector<association::Observation> observations;
  SegmentStageSummary s;
  std::vector<perception::MaskQuality> qualities;
  perception::CorrespondenceStats before, after;
  for (std::size_t k = 0; k < keyframes.size(); ++k) {
    KeyframeResult& r = results[k];
    kf_poses.push_back(poses[keyframes[k]]);
    perception::write_frame_masks(run / "masks" / (stem(r.masks.frame) + ".json"), r.masks);
    io::write_file_atomic(run / "correspondences" / (stem(r.masks.frame) + ".csv"), r.correspondences_csv);
    s.masks += static_cast<int>(r.masks.masks.size());
    for (auto& o : r.observations) {
      o.id = static_cast<int>(observations.size());
      observations.push_back(std::move(o));
    }
    if (r.quality) qualities.push_back(*r.quality);
    before.points += r.before.points, before.agree += r.before.agree;
    after.points += r.after.points, after.agree += r.after.agree;
  }
  io::write_poses_csv(run / "keyframes.csv", kf_poses);
  write_observations(run / "observations.json", observations);
  s.keyframes = static_cast<int>(keyframes.size());
  s.observations = static_cast<int>(observations.size());
  json metrics = {{"format", "ctxmap-perception-metrics"}, {"format_version", 1},
                  {"keyframes", s.keyframes}, {"masks", s.masks}, {"observations", s.observations},
                  {"segmenter", config.segmentation.backend}};
  if (!qualities.empty()) {
    s.mask_quality = perception::aggregate(qualities).mean_best_iou;
    s.correspondence_before = before.accuracy();
    s.correspondence_after = after.accuracy();
    metrics["mask_quality_mean_best_iou"] = *s.mask_quality;
    metrics["correspondence_accuracy_no_filter"] = *s.correspondence_before;
    metrics["correspondence_accuracy_filter"] = *s.correspondence_after;
  }
  io::write_file_atomic(run / "perception_metrics.json", metrics.dump(2) + "\n");
  s.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return s;
}

ClusterStageSummary run_cluster_stage(const AssociationConfig& config, const fs::path& run) {
  const auto start = std::chrono::steady_clock::now();
  std::vector<association::Observation> observations = read_observations(run / "observations.json");
  std::vector<association::Cluster> clusters =
      config.backend == "oracle" ? association::oracle_clusters(observations, config.clustering.min_points)
                                 : association::cluster_observations(observations, config.clustering);
  json list = json::array();
  for (const auto& c : clusters) {
    json members = json::array();
    core::Vec2 sum = core::Vec2::Zero();
    std::size_t n = 0;
    for (int id : c.observations) {
      const auto& o = observations.at(id);
      members.push_back({{"observation", id}, {"frame", o.frame}, {"mask", o.mask}});
      for (const auto& p : o.points) sum += p, ++n;
    }
    const core::Vec2 centroid = n ? core::Vec2(sum / double(n)) : core::Vec2::Zero();
    list.push_back({{"id", c.id}, {"members", members}, {"footprint_cells", c.footprint.size()},
                    {"centroid", {centroid.x(), centroid.y()}}, {"gt_instance", c.gt_instance}});
  }
  const json doc = {{"format", "ctxmap-clusters"}, {"format_version", 1}, {"backend", config.backend},
                    {"iou_threshold", config.clustering.iou_threshold}, {"clusters", list}};
  io::write_file_atomic(run / "clusters.json", doc.dump(2) + "\n");
  ClusterStageSummary s;
  s.observations = static_cast<int>(observations.size());
  s.clusters = static_cast<int>(clusters.size());
  bool labelled = false;
  for (const auto& o : observations) labelled = labelled || o.gt_instance >= 0;
  if (labelled) {
    s.metrics = association::cluster_metrics(clusters, observations);
    const auto& m = *s.metrics;
    const json mj = {{"format", "ctxmap-cluster-metrics"}, {"format_version", 1}, {"backend", config.backend},
                     {"purity", m.purity}, {"completeness", m.completeness}, {"clusters", m.clusters},
                     {"true_instances", m.true_instances}, {"instances_recovered", m.instances_recovered},
                     {"instances_exactly_one_cluster", m.instances_exactly_one_cluster},
                     {"instances_seen_twice", m.instances_seen_twice}};
    io::write_file_atomic(run / "cluster_metrics.json", mj.dump(2) + "\n");
  }
  s.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return s;
}

}  // namespace ctxmap::pipeline
