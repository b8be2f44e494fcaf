#include "ctxmap/sim/recorder.hpp"

#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <chrono>
#include <cmath>
#include <numbers>
#include <thread>

#include "ctxmap/core/progress.hpp"
#include "ctxmap/core/rng.hpp"
#include "ctxmap/sim/camera_renderer.hpp"
#include "ctxmap/sim/laser_simulator.hpp"
#include "ctxmap/sim/odometry.hpp"
#include "ctxmap/sim/route.hpp"

namespace ctxmap::sim {

core::Calibration simulated_calibration(const RobotSpec& robot) {
  core::Calibration c;
  c.camera_name = robot.camera.name;
  c.camera = core::CameraModel::from_fov(robot.camera.width, robot.camera.height,
                                         robot.camera.hfov_deg * std::numbers::pi / 180.0);
  const auto& d = robot.camera.distortion;
  c.camera.distortion = {d[0], d[1], d[2], d[3], d[4]};
  c.base_to_camera = robot.camera.pose;
  for (const auto& l : robot.lasers) c.lasers.push_back(to_laser_spec(l));
  return c;
}

std::vector<io::GtObject> ground_truth_objects(const World& world) {
  std::vector<io::GtObject> out;
  for (const ObjectInfo& o : world.objects()) {
    io::GtObject g;
    g.id = o.id;
    g.name = o.name;
    g.class_name = o.class_name;
    g.movability = o.movability;
    g.aliases = o.aliases;
    g.carrier_id = o.carrier_id;
    g.pose = o.pose;
    g.box_center = o.box_center;
    g.box_size = o.box_size;
    g.box_yaw = o.pose.theta;
    g.footprint = o.footprint;
    out.push_back(std::move(g));
  }
  return out;
}

namespace {

io::RecordingInfo recording_info(const Scene& scene, const SimulateOptions& options) {
  io::RecordingInfo info;
  info.name = scene.name;
  info.calibration = simulated_calibration(scene.robot);
  info.laser_rate_hz = scene.robot.laser_rate_hz;
  info.camera_rate_hz = scene.robot.camera_rate_hz;
  info.scan_format = options.config.scan_format;
  info.image_format = options.config.image_format;
  info.jpeg_quality = options.config.jpeg_quality;
  return info;
}

// Frames run at the laser rate; a frame carries an image when a camera exposure falls on it.
struct Timeline {
  double dt = 0.0;
  std::vector<core::Pose2> truth, odom;
  std::vector<bool> has_image;
};

Timeline plan_frames(const Route& route, const RobotSpec& robot, std::uint64_t seed) {
  Timeline tl;
  tl.dt = 1.0 / robot.laser_rate_hz;
  const int frame_count = static_cast<int>(std::floor(route.duration() / tl.dt + 1e-9)) + 1;
  tl.truth.resize(frame_count);
  tl.odom.resize(frame_count);
  tl.has_image.assign(frame_count, false);
  OdometrySimulator odometry(robot.odometry, seed);
  double next_image_t = 0.0;
  for (int k = 0; k < frame_count; ++k) {
    const double t = k * tl.dt;
    tl.truth[k] = route.pose_at(t);
    tl.odom[k] = k == 0 ? odometry.pose() : odometry.step(tl.truth[k - 1], tl.truth[k]);
    if (t + 1e-9 >= next_image_t) {
      tl.has_image[k] = true;
      next_image_t += 1.0 / robot.camera_rate_hz;
    }
  }
  return tl;
}

}  // namespace

SimulateSummary simulate(const Scene& scene, const SimulateOptions& options) {
  const auto wall_start = std::chrono::steady_clock::now();
  core::validate(options.config, "simulate");  // a config built in code fails as a file would
  const std::uint64_t seed = options.seed.value_or(scene.seed);
  const RobotSpec& robot = scene.robot;
  const World world(scene);
  const Route route(scene.route);

  const io::RecordingInfo info = recording_info(scene, options);
  // Constructed before any work so that an existing output directory fails at once.
  io::RecordingWriter writer(options.out, info, /*with_ground_truth=*/true, options.overwrite);

  const Timeline timeline = plan_frames(route, robot, seed);
  const int frame_count = static_cast<int>(timeline.truth.size());
  const double dt = timeline.dt;
  const std::vector<core::Pose2>& truth = timeline.truth;
  const std::vector<core::Pose2>& odom = timeline.odom;
  const std::vector<bool>& has_image = timeline.has_image;

  const core::Calibration& calib = info.calibration;
  const CameraRenderer renderer(world, calib.camera);
  std::vector<LaserSimulator> lasers;
  for (const auto& l : robot.lasers) lasers.emplace_back(world, l);
  const core::Iso3 base_from_optical = robot.camera.pose.to_iso3() * core::body_from_optical();
  constexpr std::int64_t kStartStampNs = 1'700'000'000'000'000'000LL;

  core::Progress progress("simulate", frame_count);
  const int threads = options.config.threads > 0
                          ? options.config.threads
                          : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
  tbb::parallel_for(0, frame_count, [&](int k) {
    io::FrameData frame;
    frame.stamp_ns = kStartStampNs + static_cast<std::int64_t>(std::llround(k * dt * 1e9));
    frame.odom = odom[k];
    frame.gt_pose = truth[k];
    const core::Iso3 world_from_base = truth[k].to_iso3();
    for (std::size_t i = 0; i < lasers.size(); ++i) {
      core::Rng rng(seed, 0x1000000ULL + static_cast<std::uint64_t>(k) * 64 + i);
      SimulatedScan s = lasers[i].scan(world_from_base * robot.lasers[i].pose.to_iso3(), rng);
      frame.scans.push_back(std::move(s.ranges));
      frame.gt_beams.push_back(std::move(s.ids));
    }
    if (has_image[k]) {
      const int samples = robot.camera.motion_blur_samples;
      std::vector<cv::Mat> colors;
      RenderedView centre = renderer.render(world_from_base * base_from_optical);
      if (samples <= 1) {
        colors.push_back(centre.color);
      } else {
        // Motion blur: average renders spread over the exposure centred on the frame time.
        for (int s = 0; s < samples; ++s) {
          const double t = k * dt + robot.camera.exposure_s * ((s + 0.5) / samples - 0.5);
          colors.push_back(renderer.render(route.pose_at(t).to_iso3() * base_from_optical).color);
        }
      }
      core::Rng rng(seed, 0x2000000ULL + static_cast<std::uint64_t>(k));
      frame.image = renderer.finish(colors, robot.camera, rng);
      frame.gt_mask = centre.mask;
    }
    writer.write_frame(k, frame);
    progress.tick();
  });
  writer.set_objects(ground_truth_objects(world));
  if (!options.scene_text.empty()) writer.write_gt_file("scene.yaml", options.scene_text);
  writer.commit();
  progress.finish();

  SimulateSummary summary;
  summary.frames = frame_count;
  for (bool b : has_image) summary.images += b;
  summary.route_length_m = route.length();
  summary.duration_s = route.duration();
  summary.wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return summary;
}

}  // namespace ctxmap::sim
