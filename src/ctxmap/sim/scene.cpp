#include "ctxmap/sim/scene.hpp"

#include <algorithm>
#include <fstream>
#include <map>
#include <numbers>
#include <set>
#include <sstream>

#include "ctxmap/core/error.hpp"
#include "ctxmap/core/semantics.hpp"
#include "ctxmap/sim/prefabs.hpp"

namespace ctxmap::sim {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// Reports a semantic error at the YAML node that holds the offending value.
[[noreturn]] void fail_at(const YAML::Node& node, const std::string& file, const std::string& field,
                          const std::string& message) {
  core::YamlReader::fail(node, file, field, message);
}

YAML::Node child_or(const YAML::Node& parent, const std::string& key) {
  if (parent && parent.IsMap() && parent[key]) return parent[key];
  return parent;
}

void check_positive(double value, const YAML::Node& node, const std::string& file,
                    const std::string& field) {
  if (!(value > 0)) fail_at(node, file, field, "must be greater than 0");
}

void validate_objects(Scene& scene, const YAML::Node& root, const std::string& file) {
  const YAML::Node objects = root["objects"];
  std::set<int> ids;
  std::map<std::string, std::size_t> names;
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    ObjectSpec& o = scene.objects[i];
    const YAML::Node node = objects[i];
    const std::string path = "objects[" + std::to_string(i) + "]";
    if (o.id < 1 || o.id > 65535)
      fail_at(child_or(node, "id"), file, path + ".id", "must be in 1..65535");
    if (!ids.insert(o.id).second)
      fail_at(child_or(node, "id"), file, path + ".id",
              "duplicate instance id " + std::to_string(o.id));
    if (o.name.empty()) o.name = o.class_name + "_" + std::to_string(o.id);
    if (!names.emplace(o.name, i).second)
      fail_at(child_or(node, "name"), file, path + ".name",
              "duplicate object name '" + o.name + "'");
    if (o.class_name.empty())
      fail_at(child_or(node, "class"), file, path + ".class", "must not be empty");
    const auto m = core::parse_movability(o.movability);
    if (!m || *m == core::Movability::kUnknown)
      fail_at(child_or(node, "movability"), file, path + ".movability",
              "'" + o.movability + "' is not one of: immovable, movable, mobile");
    if (!o.prefab.empty()) {
      const auto known = prefab_names();
      if (std::find(known.begin(), known.end(), o.prefab) == known.end()) {
        std::string list;
        for (const auto& n : known) list += (list.empty() ? "" : ", ") + n;
        fail_at(child_or(node, "prefab"), file, path + ".prefab",
                "unknown prefab '" + o.prefab + "' (known: " + list + ")");
      }
    } else if (o.parts.empty()) {
      fail_at(node, file, path, "needs a prefab or at least one part");
    }
    for (double s : o.scale)
      if (!(s > 0)) fail_at(child_or(node, "scale"), file, path + ".scale", "must be positive");
    for (std::size_t k = 0; k < o.parts.size(); ++k) {
      const PartSpec& p = o.parts[k];
      const YAML::Node pn = node["parts"][k];
      const std::string pp = path + ".parts[" + std::to_string(k) + "]";
      for (double s : p.size)
        if (!(s > 0)) fail_at(child_or(pn, "size"), file, pp + ".size", "extents must be positive");
      if (p.radius < 0)
        fail_at(child_or(pn, "radius"), file, pp + ".radius", "must not be negative");
    }
  }
  // Carriers must exist and must not form a loop (a pallet on itself would never be placed).
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const ObjectSpec& o = scene.objects[i];
    if (o.on.empty()) continue;
    const YAML::Node node = child_or(objects[i], "on");
    const std::string path = "objects[" + std::to_string(i) + "].on";
    if (!names.count(o.on)) fail_at(node, file, path, "no object named '" + o.on + "'");
    std::set<std::string> chain{o.name};
    for (std::string cur = o.on; !cur.empty(); cur = scene.objects[names.at(cur)].on)
      if (!chain.insert(cur).second) fail_at(node, file, path, "carriers form a loop");
  }
}

void validate_lasers(const Scene& scene, const YAML::Node& robot, const std::string& file) {
  const RobotSpec& r = scene.robot;
  if (r.lasers.empty()) fail_at(robot, file, "robot.lasers", "at least one laser is needed");
  std::set<std::string> sensor_names{r.camera.name};
  for (std::size_t i = 0; i < r.lasers.size(); ++i) {
    const LaserSimSpec& l = r.lasers[i];
    const YAML::Node ln = robot["lasers"] ? robot["lasers"][i] : robot;
    const std::string path = "robot.lasers[" + std::to_string(i) + "]";
    if (!sensor_names.insert(l.name).second)
      fail_at(ln, file, path + ".name", "duplicate sensor name");
    check_positive(l.fov_deg, child_or(ln, "fov_deg"), file, path + ".fov_deg");
    if (l.fov_deg > 360) fail_at(child_or(ln, "fov_deg"), file, path + ".fov_deg", "at most 360");
    check_positive(l.resolution_deg, child_or(ln, "resolution_deg"), file,
                   path + ".resolution_deg");
    if (!(l.range_max > l.range_min && l.range_min >= 0))
      fail_at(child_or(ln, "range_max"), file, path + ".range_max",
              "needs 0 <= range_min < range_max");
    if (l.noise_std < 0)
      fail_at(child_or(ln, "noise_std"), file, path + ".noise_std", "must not be negative");
    if (l.dropout_prob < 0 || l.dropout_prob > 1)
      fail_at(child_or(ln, "dropout_prob"), file, path + ".dropout_prob", "must be in 0..1");
  }
}

void validate_camera_and_rates(const Scene& scene, const YAML::Node& robot,
                               const std::string& file) {
  const RobotSpec& r = scene.robot;
  const YAML::Node cam = child_or(robot, "camera");
  if (r.camera.width < 8 || r.camera.height < 8 || r.camera.width > 8192 || r.camera.height > 8192)
    fail_at(child_or(cam, "width"), file, "robot.camera.width",
            "image size must be 8..8192 pixels");
  if (!(r.camera.hfov_deg > 1 && r.camera.hfov_deg < 170))
    fail_at(child_or(cam, "hfov_deg"), file, "robot.camera.hfov_deg",
            "must be in (1, 170) degrees");
  if (r.camera.motion_blur_samples < 1)
    fail_at(child_or(cam, "motion_blur_samples"), file, "robot.camera.motion_blur_samples",
            "must be >= 1");
  check_positive(r.laser_rate_hz, child_or(robot, "laser_rate_hz"), file, "robot.laser_rate_hz");
  check_positive(r.camera_rate_hz, child_or(robot, "camera_rate_hz"), file, "robot.camera_rate_hz");
  if (r.camera_rate_hz > r.laser_rate_hz)
    fail_at(child_or(robot, "camera_rate_hz"), file, "robot.camera_rate_hz",
            "must not exceed laser_rate_hz (frames run at the laser rate)");
  auto not_negative = [&](double v, const YAML::Node& parent, const std::string& section,
                          const std::string& key) {
    if (!(v >= 0))
      fail_at(child_or(parent, key), file, "robot." + section + "." + key, "must not be negative");
  };
  not_negative(r.camera.noise_std, cam, "camera", "noise_std");
  not_negative(r.camera.exposure_s, cam, "camera", "exposure_s");
  if (!(r.camera.vignetting >= 0 && r.camera.vignetting <= 1))
    fail_at(child_or(cam, "vignetting"), file, "robot.camera.vignetting", "must be in 0..1");
  const YAML::Node odo = child_or(robot, "odometry");
  const OdometryNoiseSpec& n = r.odometry;
  not_negative(n.scale_error_std, odo, "odometry", "scale_error_std");
  not_negative(n.translation_noise, odo, "odometry", "translation_noise");
  not_negative(n.rotation_noise, odo, "odometry", "rotation_noise");
  not_negative(n.heading_drift_noise, odo, "odometry", "heading_drift_noise");
}

void validate(Scene& scene, const YAML::Node& root, const std::string& file) {
  const YAML::Node hall = child_or(root, "hall");
  check_positive(scene.hall.size_x, child_or(hall, "size_x"), file, "hall.size_x");
  check_positive(scene.hall.size_y, child_or(hall, "size_y"), file, "hall.size_y");
  check_positive(scene.hall.height, child_or(hall, "height"), file, "hall.height");

  validate_objects(scene, root, file);
  const YAML::Node robot = child_or(root, "robot");
  validate_lasers(scene, robot, file);
  validate_camera_and_rates(scene, robot, file);

  const YAML::Node route = child_or(root, "route");
  check_positive(scene.route.speed, child_or(route, "speed"), file, "route.speed");
  check_positive(scene.route.turn_rate, child_or(route, "turn_rate"), file, "route.turn_rate");
  if (scene.route.waypoints.size() < 2)
    fail_at(route, file, "route.waypoints", "at least two waypoints are needed");
}

}  // namespace

std::vector<LaserSimSpec> default_lasers() {
  // Two 270-degree scanners on opposite corners of a 0.9 x 0.6 m base cover 360 degrees together.
  LaserSimSpec front;
  front.name = "laser_front_left";
  front.pose.x = 0.42, front.pose.y = 0.27, front.pose.z = 0.12, front.pose.yaw = 45 * kDeg;
  LaserSimSpec rear = front;
  rear.name = "laser_rear_right";
  rear.pose.x = -0.42, rear.pose.y = -0.27, rear.pose.yaw = -135 * kDeg;
  return {front, rear};
}

CameraSimSpec default_camera() {
  CameraSimSpec c;
  c.pose.x = 0.30, c.pose.y = 0.0, c.pose.z = 1.0, c.pose.pitch = 6 * kDeg;
  return c;
}

Scene parse_scene(const std::string& yaml_text, const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::ParserException& e) {
    throw core::Error("YAML syntax error: " + e.msg, {path, e.mark.line + 1, ""});
  }
  if (!root.IsMap()) throw core::Error("a scene file must be a YAML mapping", {path, 1, ""});
  Scene scene;
  core::read_yaml(root, scene, path);
  validate(scene, root, path);
  return scene;
}

RobotSpec parse_robot_section(const std::string& yaml_text, const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::ParserException& e) {
    throw core::Error("YAML syntax error: " + e.msg, {path, e.mark.line + 1, ""});
  }
  if (!root.IsMap() || !root["robot"])
    throw core::Error("a robot file must be a mapping with a robot: section", {path, 1, "robot"});
  for (const auto& kv : root) {
    const std::string key = kv.first.Scalar();
    if (key != "robot") fail_at(kv.first, path, key, "unknown key (only robot: belongs here)");
  }
  Scene scene;
  core::read_yaml(root["robot"], scene.robot, path, "robot");
  validate_lasers(scene, root["robot"], path);
  validate_camera_and_rates(scene, root["robot"], path);
  return scene.robot;
}

Scene load_scene(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw core::Error("cannot open scene file", {path, 0, ""});
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_scene(ss.str(), path);
}

}  // namespace ctxmap::sim
