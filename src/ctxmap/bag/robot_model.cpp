#include "ctxmap/bag/robot_model.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <cstdlib>

namespace ctxmap::bag {
namespace {

const ImportExtrinsic* configured_extrinsic(const ImportConfig& c, const std::string& frame) {
  for (const auto& e : c.extrinsics)
    if (e.frame == frame) return &e;
  return nullptr;
}

// frame in base_link: the config's import.extrinsics entry first (an explicit choice), then the
// frame tree; `what` names the sensor in the error.
Eigen::Isometry3d base_from(const std::string& frame, const std::string& what,
                            const TransformTree& tree, const ImportConfig& c,
                            std::vector<std::string>& notes) {
  if (const auto* e = configured_extrinsic(c, frame)) {
    notes.push_back(fmt::format("{}: extrinsic of '{}' from import.extrinsics", what, frame));
    return e->pose.to_iso3();
  }
  if (frame.empty())
    throw core::Error(
        fmt::format("{}: the message has no frame_id, so its pose on the robot is "
                    "unknown (give it with import.extrinsics: [{{frame: ..., pose: "
                    "{{x: ..}}}}] and the frame_id)",
                    what));
  if (frame == c.base_frame) {
    notes.push_back(fmt::format("{}: frame '{}' is the base frame", what, frame));
    return Eigen::Isometry3d::Identity();
  }
  std::string error;
  const auto t = tree.lookup(c.base_frame, frame, 0, &error);
  if (!t)
    throw core::Error(
        fmt::format("{}: no transform {} -> {} in /tf_static ({}); give it with import.extrinsics: "
                    "[{{frame: {}, pose: {{x: .., y: .., z: .., roll: .., pitch: .., yaw: ..}}}}]",
                    what, c.base_frame, frame, error, frame));
  notes.push_back(fmt::format("{}: extrinsic {} -> {} from /tf_static", what, c.base_frame, frame));
  return *t;
}

// LaserScan carries float32: 0.05f is 0.05000000074505806 as a double. The shortest decimal that
// reads back to the same float (0.05) is what the driver meant, and what the recording shows.
double decimal(float f) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, f);
  *r.ptr = '\0';
  return std::strtod(buf, nullptr);
}

// LaserScan angles are float32 roundings of what the driver computed in double, nearly always a
// whole number of degrees or a short decimal of one (0.25, 0.5, 135, 0.3333?). The double with
// the fewest decimals in degrees that rounds to the same float32 recovers that value; with none
// within four decimals, the shortest decimal in radians. Either lies within the float's own
// rounding interval, so nothing the bag states is contradicted, and a recording exported as a
// bag imports with its calibration's angles again.
double laser_angle(float f) {
  const double degrees = static_cast<double>(f) * 180.0 / M_PI;
  double scale = 1.0;
  for (int decimals = 0; decimals <= 4; ++decimals, scale *= 10.0) {
    const double d = std::round(degrees * scale) / scale * (M_PI / 180.0);
    if (static_cast<float>(d) == f) return d;
  }
  return decimal(f);
}

core::CameraModel camera_from_config(const ImportCamera& c) {
  core::CameraModel m;
  m.width = c.width;
  m.height = c.height;
  m.fx = c.fx;
  m.fy = c.fy;
  m.cx = c.cx;
  m.cy = c.cy;
  m.distortion = {c.k1, c.k2, c.p1, c.p2, c.k3};
  return m;
}

void build_camera(const CameraInput& cam, const TransformTree& tree, const ImportConfig& c,
                  RobotModel& model) {
  auto& cal = model.calibration;
  const bool any = !cam.image_topic.empty() || cam.info;
  if (c.camera.given()) {
    cal.camera = camera_from_config(c.camera);
    model.notes.push_back("camera: intrinsics from import.camera");
  } else if (cam.info) {
    cal.camera = camera_from_info(*cam.info, cam.info_topic);
    model.notes.push_back(fmt::format("camera: intrinsics from {} ({}x{}, model '{}')",
                                      cam.info_topic, cal.camera.width, cal.camera.height,
                                      cam.info->distortion_model));
  } else if (!cam.image_topic.empty()) {
    throw core::Error(fmt::format(
        "camera {}: no CameraInfo in the bag; give the intrinsics with import.camera (width, "
        "height, fx, fy, cx, cy) or name the CameraInfo topic with import.camera_info_topic",
        cam.image_topic));
  }
  if (!any) {
    // The recording format requires a camera; a plausible one stands in, and no frame has an image.
    cal.camera = core::CameraModel::from_fov(640, 480, 1.2);
    cal.camera_name = "none";
    model.notes.push_back("camera: none in the bag (a placeholder calibration, no images)");
    return;
  }
  model.has_camera = true;
  const std::string frame =
      cam.info && !cam.info->header.frame_id.empty() ? cam.info->header.frame_id : cam.image_frame;
  const std::string what = "camera " + (cam.info_topic.empty() ? cam.image_topic : cam.info_topic);
  // ROS camera frames are optical (z forward, x right, y down); ours is the body frame.
  const Eigen::Isometry3d base_from_optical = base_from(frame, what, tree, c, model.notes);
  const Eigen::Isometry3d base_from_body = base_from_optical * core::body_from_optical().inverse();
  cal.base_to_camera = core::XyzRpy::from_iso3(base_from_body);
  // "camera_optical_frame" -> "camera": the name of the camera, not of its optical frame.
  std::string name = frame.empty() ? "camera" : frame;
  const std::string suffix = "_optical_frame";
  if (name.size() > suffix.size() && name.ends_with(suffix))
    name.resize(name.size() - suffix.size());
  cal.camera_name = name;
}

}  // namespace

void laser_geometry(const LaserScan& first, const std::string& topic,
                    const Eigen::Isometry3d& base_from_laser, core::LaserSpec& spec,
                    LaserConversion& conv) {
  const std::size_t n = first.ranges.size();
  const double inc = laser_angle(first.angle_increment);
  if (n == 0) throw core::Error(fmt::format("laser {}: the first scan has no ranges", topic));
  if (!std::isfinite(inc) || inc == 0.0 || !std::isfinite(first.angle_min))
    throw core::Error(fmt::format("laser {}: angle_increment {} / angle_min {} is not usable",
                                  topic, first.angle_increment, first.angle_min));
  if (!(first.range_max > first.range_min) || !(first.range_min >= 0.0f) ||
      !std::isfinite(first.range_max))
    throw core::Error(
        fmt::format("laser {}: range_min {} and range_max {} (need 0 <= range_min "
                    "< range_max)",
                    topic, first.range_min, first.range_max));
  conv.beams = n;
  conv.negative_increment = inc < 0.0;
  // Upside down: the laser's z axis points down in base_link. The same beams seen from the
  // upright frame (rotated by pi about x) have mirrored angles.
  Eigen::Isometry3d upright = base_from_laser;
  conv.flipped = base_from_laser.linear().col(2).z() < 0.0;
  const double s = conv.flipped ? -1.0 : 1.0;
  if (conv.flipped) upright = base_from_laser * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX());
  const double amin = laser_angle(first.angle_min);
  const double a_first = s * amin;
  const double a_last = s * (amin + static_cast<double>(n - 1) * inc);
  conv.reverse = s * inc < 0.0;
  spec.angle_increment = std::abs(inc);
  spec.angle_min = std::min(a_first, a_last);
  spec.angle_max = spec.angle_min + static_cast<double>(n - 1) * spec.angle_increment;
  // The driver's own angle_max (its decimal) when it agrees with the beam count, so a bag
  // round trip keeps the calibration's numbers; the value derived from the count otherwise.
  const double stated_max = std::max(s * amin, s * laser_angle(first.angle_max));
  if (std::isfinite(stated_max) &&
      std::min(s * amin, s * laser_angle(first.angle_max)) == spec.angle_min) {
    core::LaserSpec stated = spec;
    stated.angle_max = stated_max;
    if (stated.beam_count() == static_cast<int>(n)) spec.angle_max = stated_max;
  }
  spec.range_min = decimal(first.range_min);
  spec.range_max = decimal(first.range_max);
  spec.extrinsics = core::XyzRpy::from_iso3(upright);
  if (spec.beam_count() != static_cast<int>(n))
    throw core::Error(fmt::format("laser {}: {} ranges do not fit angle_increment {}", topic, n,
                                  first.angle_increment));
}

core::CameraModel camera_from_info(const CameraInfo& info, const std::string& topic) {
  core::CameraModel m;
  if (info.width == 0 || info.height == 0)
    throw core::Error(
        fmt::format("CameraInfo {}: zero image size ({}x{})", topic, info.width, info.height));
  if (!(info.k[0] > 0.0) || !(info.k[4] > 0.0))
    throw core::Error(
        fmt::format("CameraInfo {}: focal length fx {} fy {} (K[0], K[4]) must be "
                    "> 0 (an uncalibrated camera? give import.camera)",
                    topic, info.k[0], info.k[4]));
  if (info.binning_x > 1 || info.binning_y > 1)
    throw core::Error(fmt::format("CameraInfo {}: binning {}x{} is not supported", topic,
                                  info.binning_x, info.binning_y));
  m.width = static_cast<int>(info.width);
  m.height = static_cast<int>(info.height);
  m.fx = info.k[0];
  m.fy = info.k[4];
  m.cx = info.k[2];
  m.cy = info.k[5];
  const auto& d = info.d;
  auto coef = [&](std::size_t i) { return i < d.size() ? d[i] : 0.0; };
  const std::string& model = info.distortion_model;
  const bool all_zero = std::all_of(d.begin(), d.end(), [](double v) { return v == 0.0; });
  if (model == "plumb_bob" || model == "rational_polynomial") {
    // plumb_bob: k1, k2, p1, p2, k3; rational_polynomial adds the denominator k4, k5, k6. Further
    // coefficients (OpenCV's thin-prism and tilt terms) are not in the camera model.
    const std::size_t known = model == "plumb_bob" ? 5 : 8;
    for (std::size_t i = known; i < d.size(); ++i)
      if (d[i] != 0.0)
        throw core::Error(
            fmt::format("CameraInfo {}: distortion '{}' with D[{}] = {} (the camera model reads {} "
                        "coefficients: k1, k2, p1, p2, k3{})",
                        topic, model, i, d[i], known, known == 8 ? ", k4, k5, k6" : ""));
    m.distortion = {coef(0), coef(1), coef(2), coef(3), coef(4)};
    if (known == 8) {
      m.distortion.k4 = coef(5);
      m.distortion.k5 = coef(6);
      m.distortion.k6 = coef(7);
    }
  } else if (model == "equidistant") {
    throw core::Error(
        fmt::format("CameraInfo {}: distortion model 'equidistant' (fisheye) is "
                    "not supported by the camera model (plumb_bob)",
                    topic));
  } else if (!all_zero) {
    throw core::Error(
        fmt::format("CameraInfo {}: distortion model '{}' is not read (plumb_bob, "
                    "rational_polynomial)",
                    topic, model));
  }
  return m;
}

RobotModel build_robot_model(const std::vector<LaserInput>& lasers, const CameraInput& camera,
                             const TransformTree& tree, const ImportConfig& config) {
  RobotModel model;
  std::vector<std::string> frames;
  for (const auto& in : lasers) {
    const std::string& frame = in.first.header.frame_id;
    for (std::size_t k = 0; k < frames.size(); ++k)
      if (frames[k] == frame)
        throw core::Error(
            fmt::format("lasers {} and {} share the frame '{}' (one laser twice?): "
                        "pick one with import.laser_topics",
                        lasers[k].topic, in.topic, frame));
    frames.push_back(frame);
    const Eigen::Isometry3d t = base_from(frame, "laser " + in.topic, tree, config, model.notes);
    core::LaserSpec spec;
    spec.name = in.name;
    LaserConversion conv;
    laser_geometry(in.first, in.topic, t, spec, conv);
    if (conv.flipped)
      model.notes.push_back(
          fmt::format("laser {}: mounted upside down; stored upright, beams "
                      "mirrored",
                      in.topic));
    if (conv.negative_increment)
      model.notes.push_back(
          fmt::format("laser {}: negative angle_increment; beams reversed", in.topic));
    model.calibration.lasers.push_back(spec);
    model.lasers.push_back(conv);
  }
  build_camera(camera, tree, config, model);
  return model;
}

}  // namespace ctxmap::bag
