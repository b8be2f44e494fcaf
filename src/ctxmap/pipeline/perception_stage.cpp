#include "ctxmap/pipeline/perception_stage.hpp"

#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>

#include "ctxmap/association/footprint.hpp"
#include "ctxmap/association/stray_points.hpp"
#include "ctxmap/core/error.hpp"
#include "ctxmap/core/progress.hpp"
#include "ctxmap/io/atomic_write.hpp"
#include "ctxmap/io/map_server.hpp"
#include "ctxmap/io/poses_csv.hpp"
#include "ctxmap/perception/correspondence.hpp"
#include "ctxmap/perception/laser_points.hpp"
#include "ctxmap/perception/mask_io.hpp"
#include "ctxmap/perception/mask_quality.hpp"
#include "ctxmap/perception/mask_reach.hpp"
#include "ctxmap/perception/see_over.hpp"
#include "ctxmap/pipeline/ground_truth.hpp"
#include "ctxmap/slam/map_export.hpp"

namespace ctxmap::pipeline {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string stem(int index) {
  return fmt::format("{:06d}", index);
}

// The most frequent known instance (>= 0; ties: the smaller id), or -1 when none is known.
int majority(const std::vector<int>& instances) {
  std::map<int, int> votes;
  for (int id : instances)
    if (id >= 0) ++votes[id];
  int best = -1, count = 0;
  for (const auto& [id, n] : votes)
    if (n > count) best = id, count = n;
  return best;
}

struct KeyframeResult {
  int frame = 0;
  // The masks as their file's text: full-size bitmaps of every keyframe held until the end would
  // cost hundreds of MB.
  std::string masks_json;
  int mask_count = 0;
  std::vector<association::Observation> observations;
  std::string correspondences_csv;
  std::optional<perception::MaskQuality> quality;
  perception::CorrespondenceStats before, after;
};

// A point of the SLAM map, with its ground-truth instance when the recording has one (-1 if not).
struct MapPoint {
  core::Vec2 p;
  int laser = 0;
  int gt_instance = -1;
};

std::vector<MapPoint> labelled_map_points(const io::Recording& rec, const core::Trajectory& poses,
                                          const fs::path& path) {
  std::vector<MapPoint> out;
  std::vector<core::Vec2> xy;
  for (const auto& g : slam::read_gm_points(path)) {
    out.push_back({g.p, g.laser, -1});
    xy.push_back(g.p);
  }
  const auto& gt = rec.ground_truth();
  if (gt && gt->poses.size() == poses.size() && !poses.empty()) {
    const auto labels = label_map_points(rec, poses, xy);
    for (std::size_t i = 0; i < out.size(); ++i)
      out[i].gt_instance = labels[i].void_point ? 0 : labels[i].instance;
  }
  return out;
}

// The map points within `range` of the camera, into base_link at their laser's height, as points
// with laser = -1 and beam = their index in `map`.
void append_map_points(const std::vector<MapPoint>& map, const core::Pose2& pose,
                       const core::Calibration& calib, double range,
                       std::vector<perception::LaserPoint>& points) {
  const core::Pose2 base_from_map = pose.inverse();
  const core::Vec2 eye(calib.base_to_camera.x, calib.base_to_camera.y);
  for (std::size_t i = 0; i < map.size(); ++i) {
    const core::Vec2 b = base_from_map.apply(map[i].p);
    if ((b - eye).norm() > range) continue;
    const auto laser = static_cast<std::size_t>(map[i].laser);
    const double z = laser < calib.lasers.size() ? calib.lasers[laser].extrinsics.z : 0.0;
    perception::LaserPoint lp;
    lp.laser = -1;
    lp.beam = static_cast<int>(i);
    lp.p_base = core::Vec3(b.x(), b.y(), z);
    lp.gt_instance = map[i].gt_instance;
    points.push_back(lp);
  }
}

// A mask's points that fall apart in the map (groups linked by steps up to split_gap) are pieces:
// separate observations of the same mask, so that association and reasoning can tell a pallet
// jack from the load on it, a box from the box beside it, an object from the wall its mask bled
// onto. Groups smaller than split_keep of the largest are strays and go; a mask that is one group
// stays one observation (the cluster stage drops its strays).
std::vector<association::Observation> split_into_pieces(association::Observation whole,
                                                        const std::vector<int>& gt,
                                                        const std::vector<int>& columns,
                                                        const PerceptionConfig& config) {
  if (!splits_masks(config) || !(config.split_gap > 0)) return {std::move(whole)};
  const auto groups =
      association::kept_groups(whole.points, config.split_gap, config.split_keep, 0.0);
  if (groups.size() < 2) return {std::move(whole)};
  std::vector<association::Observation> pieces;
  for (const auto& g : groups) {
    association::Observation piece = whole;
    piece.points.clear();
    piece.columns = {std::numeric_limits<int>::max(), std::numeric_limits<int>::min()};
    std::vector<int> piece_gt;
    for (std::size_t i : g) {
      piece.points.push_back(whole.points[i]);
      piece_gt.push_back(gt[i]);
      piece.columns = {std::min(piece.columns[0], columns[i]),
                       std::max(piece.columns[1], columns[i])};
    }
    piece.gt_instance = majority(piece_gt);
    pieces.push_back(std::move(piece));
  }
  return pieces;
}

}  // namespace

bool splits_masks(const PerceptionConfig& config) {
  if (config.split_masks == "auto") return config.segmentation.backend == "graph";
  return config.split_masks == "on";
}

void write_observations(const fs::path& path, const std::vector<association::Observation>& obs) {
  json list = json::array();
  for (const auto& o : obs) {
    json pts = json::array();
    for (const auto& p : o.points) pts.push_back({p.x(), p.y()});
    json entry = {
        {"id", o.id}, {"frame", o.frame}, {"mask", o.mask}, {"gt_instance", o.gt_instance}};
    if (o.viewpoint.allFinite()) entry["viewpoint"] = {o.viewpoint.x(), o.viewpoint.y()};
    if (o.columns[0] >= 0) entry["columns"] = {o.columns[0], o.columns[1]};
    entry["points"] = std::move(pts);
    list.push_back(std::move(entry));
  }
  const json doc = {
      {"format", "ctxmap-observations"}, {"format_version", 3}, {"observations", list}};
  io::write_file_atomic(path, doc.dump() + "\n");
}

std::vector<association::Observation> read_observations(const fs::path& path) {
  json doc;
  try {
    doc = json::parse(io::read_file(path));
  } catch (const json::exception& e) {
    throw core::Error(std::string("not valid JSON: ") + e.what(), {path.string(), 0, ""});
  }
  // Version 1 had no viewpoints: its observations get regions equal to their footprints. Version
  // 2 had no pieces: every observation is a whole mask.
  const int version = doc.is_object() ? doc.value("format_version", 0) : 0;
  if (!doc.is_object() || doc.value("format", "") != "ctxmap-observations" || version < 1 ||
      version > 3)
    throw core::Error("not a ctxmap-observations file of format_version 1 to 3",
                      {path.string(), 0, "format"});
  std::vector<association::Observation> out;
  try {
    for (const auto& o : doc.at("observations")) {
      association::Observation ob;
      ob.id = o.at("id").get<int>();
      ob.frame = o.at("frame").get<int>();
      ob.mask = o.at("mask").get<int>();
      ob.gt_instance = o.at("gt_instance").get<int>();
      if (o.contains("viewpoint"))
        ob.viewpoint = core::Vec2(o.at("viewpoint").at(0).get<double>(),
                                  o.at("viewpoint").at(1).get<double>());
      if (o.contains("columns")) {
        ob.columns = {o.at("columns").at(0).get<int>(), o.at("columns").at(1).get<int>()};
        if (ob.columns[0] < 0 || ob.columns[1] < ob.columns[0])
          throw core::Error(
              "observation " + std::to_string(ob.id) + ": columns must be 0 <= first <= last",
              {path.string(), 0, "observations[" + std::to_string(out.size()) + "]"});
      }
      for (const auto& p : o.at("points"))
        ob.points.emplace_back(p.at(0).get<double>(), p.at(1).get<double>());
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
  const std::vector<std::size_t> keyframes =
      perception::select_keyframes(rec, poses, config.keyframes);
  const auto segmenter = perception::make_segmenter(config.segmentation);
  const bool has_gt_masks = rec.ground_truth() && rec.ground_truth()->has_masks;
  const core::Calibration& calib = rec.calibration();
  std::vector<MapPoint> map_points;
  if (config.map_points && fs::exists(run / "gm_points.csv"))
    map_points = labelled_map_points(rec, poses, run / "gm_points.csv");

  std::vector<KeyframeResult> results(keyframes.size());
  core::Progress progress("segment", keyframes.size(), "keyframes");
  tbb::parallel_for(std::size_t{0}, keyframes.size(), [&](std::size_t k) {
    const std::size_t f = keyframes[k];
    KeyframeResult& r = results[k];
    const cv::Mat image = rec.load_image(f);
    // Recording::open checks image headers; this guards the pixel lookups below against a file
    // changed since.
    if (image.cols != calib.camera.width || image.rows != calib.camera.height)
      throw core::Error(fmt::format(
          "frame {}: the image is {}x{}, the camera calibration says {}x{}", rec.frames()[f].index,
          image.cols, image.rows, calib.camera.width, calib.camera.height));
    perception::FrameMasks masks;
    const cv::Mat gt = has_gt_masks ? rec.load_gt_mask(f) : cv::Mat();
    masks.frame = rec.frames()[f].index;
    masks.width = image.cols;
    masks.height = image.rows;
    masks.masks = segmenter->segment(image, gt);
    if (!gt.empty())
      r.quality = perception::evaluate_mask_quality(masks.masks, gt, config.segmentation.min_area);

    const core::Pose2& pose = poses[f].pose;
    std::vector<perception::LaserPoint> points = perception::laser_points(rec, f);
    if (config.map_points)
      append_map_points(map_points, pose, calib, config.map_points_range, points);
    auto projected = perception::project_points(points, calib, config.projection);
    if (config.see_over_occluders)
      perception::see_over_occluders(projected, masks.masks, config.projection.depth_margin);
    if (!gt.empty()) {
      // The correspondence figures are about the scan: map points carry no beam labels.
      std::vector<perception::ProjectedPoint> scan;
      for (const auto& p : projected)
        if (p.point.laser >= 0) scan.push_back(p);
      r.before = perception::correspondence_accuracy(scan, gt, calib.camera, false);
      r.after = perception::correspondence_accuracy(scan, gt, calib.camera, true);
    }
    // Each kept point joins the masks holding its pixel, except those whose object stands in front
    // of it (mask_reach.hpp); a mask's points, in the map frame through the frame's pose, are its
    // observation.
    std::vector<std::vector<int>> mask_bottoms;
    if (config.behind_object_margin > 0.0)
      for (const auto& mask : masks.masks) mask_bottoms.push_back(perception::lowest_rows(mask));
    const core::Vec2 viewpoint =
        pose.apply(core::Vec2(calib.base_to_camera.x, calib.base_to_camera.y));
    std::vector<association::Observation> obs(masks.masks.size());
    std::vector<std::vector<int>> point_gt(obs.size()), point_column(obs.size());
    std::string csv = "laser,beam,u,v,depth,kept,mask\n";
    for (const auto& p : projected) {
      if (p.point.laser < 0 && !p.kept) continue;  // a map point the camera does not see
      int first_mask = -1;
      if (p.kept) {
        // Where the floor in front of the point shows depends on the point alone.
        const auto floor = mask_bottoms.empty()
                               ? std::nullopt
                               : perception::floor_pixel_in_front(p.point.p_base, calib,
                                                                  config.behind_object_margin);
        for (std::size_t m = 0; m < obs.size(); ++m) {
          const perception::Mask& mask = masks.masks[m];
          if (mask.bitmap.size() != image.size() || !perception::mask_holds(mask, p.pixel))
            continue;
          if (floor && perception::mask_reaches_below(mask_bottoms[m], floor, 1)) continue;
          if (first_mask < 0) first_mask = static_cast<int>(m);
          obs[m].points.push_back(
              p.point.laser < 0 ? map_points[static_cast<std::size_t>(p.point.beam)].p
                                : pose.apply(core::Vec2(p.point.p_base.x(), p.point.p_base.y())));
          point_gt[m].push_back(p.point.gt_instance);
          point_column[m].push_back(static_cast<int>(std::floor(p.pixel.x() + 0.5)));
        }
      }
      csv += fmt::format("{},{},{:.2f},{:.2f},{:.3f},{},{}\n", p.point.laser, p.point.beam,
                         p.pixel.x(), p.pixel.y(), p.depth, p.kept ? 1 : 0, first_mask);
    }
    for (std::size_t m = 0; m < obs.size(); ++m) {
      if (obs[m].points.empty()) continue;
      obs[m].frame = rec.frames()[f].index;
      obs[m].mask = static_cast<int>(m);
      obs[m].gt_instance = majority(point_gt[m]);
      obs[m].viewpoint = viewpoint;
      for (auto& piece : split_into_pieces(obs[m], point_gt[m], point_column[m], config))
        r.observations.push_back(std::move(piece));
    }
    r.correspondences_csv = std::move(csv);
    r.frame = masks.frame;
    r.mask_count = static_cast<int>(masks.masks.size());
    r.masks_json = perception::frame_masks_to_json(masks);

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
    io::write_file_atomic(run / "masks" / (stem(r.frame) + ".json"), r.masks_json);
    io::write_file_atomic(run / "correspondences" / (stem(r.frame) + ".csv"),
                          r.correspondences_csv);
    s.masks += r.mask_count;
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
  json metrics = {{"format", "ctxmap-perception-metrics"},
                  {"format_version", 1},
                  {"keyframes", s.keyframes},
                  {"masks", s.masks},
                  {"observations", s.observations},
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

association::FreeSpaceGrid free_space_of(const io::MapServerMap& map) {
  association::FreeSpaceGrid g;
  g.origin = map.origin.head<2>();
  g.yaw = map.origin.z();
  g.resolution = map.resolution;
  g.width = map.image.cols;
  g.height = map.image.rows;
  g.free.resize(static_cast<std::size_t>(g.width) * g.height);
  for (int r = 0; r < g.height; ++r) {
    const std::uint8_t* row = map.image.ptr<std::uint8_t>(g.height - 1 - r);  // image row 0 = top
    for (int c = 0; c < g.width; ++c) {
      // map_server's reading of a pixel: occupancy probability from the grey value.
      const double p = map.negate ? row[c] / 255.0 : (255.0 - row[c]) / 255.0;
      g.free[static_cast<std::size_t>(r) * g.width + c] = p < map.free_thresh;
    }
  }
  return g;
}

std::vector<association::Cluster> read_clusters(const fs::path& path, double* resolution) {
  json doc;
  try {
    doc = json::parse(io::read_file(path));
  } catch (const json::exception& e) {
    throw core::Error(std::string("not valid JSON: ") + e.what(), {path.string(), 0, ""});
  }
  if (!doc.is_object() || doc.value("format", "") != "ctxmap-clusters" ||
      doc.value("format_version", 0) != 1)
    throw core::Error("not a ctxmap-clusters file of format_version 1",
                      {path.string(), 0, "format"});
  std::vector<association::Cluster> out;
  try {
    if (resolution) *resolution = doc.value("resolution", 0.05);
    for (const auto& c : doc.at("clusters")) {
      association::Cluster cl;
      cl.id = c.at("id").get<int>();
      cl.gt_instance = c.value("gt_instance", -1);
      for (const auto& m : c.at("members"))
        cl.observations.push_back(m.at("observation").get<int>());
      if (c.contains("footprint"))
        for (const auto& cell : c.at("footprint"))
          cl.footprint.push_back(
              association::cell_key(cell.at(0).get<int>(), cell.at(1).get<int>()));
      std::sort(cl.footprint.begin(), cl.footprint.end());
      out.push_back(std::move(cl));
    }
  } catch (const json::exception& e) {
    throw core::Error(std::string("malformed cluster: ") + e.what(),
                      {path.string(), 0, "clusters[" + std::to_string(out.size()) + "]"});
  }
  return out;
}

ClusterStageSummary run_cluster_stage(const AssociationConfig& config, const fs::path& run) {
  const auto start = std::chrono::steady_clock::now();
  std::vector<association::Observation> observations = read_observations(run / "observations.json");
  // The SLAM stage's occupancy grid, for free-space merging; without it that step is skipped.
  std::optional<association::FreeSpaceGrid> free_space;
  if (fs::exists(run / "map.yaml"))
    free_space = free_space_of(io::read_map_server(run / "map.yaml"));
  // The oracle groups by ground truth but needs footprints like any other clustering, from points
  // cleaned of strays the same way, so the row measures the grouping alone.
  if (config.backend == "oracle")
    for (auto& o : observations) {
      o.points = association::drop_stray_points(o.points, config.clustering.stray_gap,
                                                config.clustering.stray_keep,
                                                config.clustering.max_object_length);
      o.footprint = association::make_footprint(o.points, config.clustering.resolution,
                                                config.clustering.dilation_cells);
    }
  std::vector<association::Cluster> clusters =
      config.backend == "oracle"
          ? association::oracle_clusters(observations, config.clustering.min_points)
          : association::cluster_observations(observations, config.clustering,
                                              free_space ? &*free_space : nullptr);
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
    json cells = json::array();
    for (std::int64_t key : c.footprint)
      cells.push_back({association::cell_x(key), association::cell_y(key)});
    list.push_back({{"id", c.id},
                    {"members", members},
                    {"footprint_cells", c.footprint.size()},
                    {"centroid", {centroid.x(), centroid.y()}},
                    {"gt_instance", c.gt_instance},
                    {"footprint", cells}});
  }
  // footprint: cells (floor(x / resolution), floor(y / resolution)) of the members' points, map
  // frame.
  const json doc = {{"format", "ctxmap-clusters"},
                    {"format_version", 1},
                    {"backend", config.backend},
                    {"iou_threshold", config.clustering.iou_threshold},
                    {"resolution", config.clustering.resolution},
                    {"clusters", list}};
  io::write_file_atomic(run / "clusters.json", doc.dump(2) + "\n");
  ClusterStageSummary s;
  s.observations = static_cast<int>(observations.size());
  s.clusters = static_cast<int>(clusters.size());
  bool labelled = false;
  for (const auto& o : observations) labelled = labelled || o.gt_instance >= 0;
  if (labelled) {
    s.metrics = association::cluster_metrics(clusters, observations);
    const auto& m = *s.metrics;
    const json mj = {{"format", "ctxmap-cluster-metrics"},
                     {"format_version", 1},
                     {"backend", config.backend},
                     {"purity", m.purity},
                     {"completeness", m.completeness},
                     {"clusters", m.clusters},
                     {"true_instances", m.true_instances},
                     {"instances_recovered", m.instances_recovered},
                     {"instances_exactly_one_cluster", m.instances_exactly_one_cluster},
                     {"instances_seen_twice", m.instances_seen_twice}};
    io::write_file_atomic(run / "cluster_metrics.json", mj.dump(2) + "\n");
  }
  s.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return s;
}

}  // namespace ctxmap::pipeline
