#pragma once
// The scene file of the built-in recorder (docs/scenes.md): a hall, objects built from boxes,
// cylinders and spheres (or from built-in prefabs), the robot's sensors and its route.

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

#include "ctxmap/core/config_fields.hpp"
#include "ctxmap/core/geometry.hpp"

namespace ctxmap::sim {

using Rgb = std::array<double, 3>;  // 0..255

struct LabelSpec {
  std::string text;
  std::string face = "+x";  // face of the part carrying it: +x -x +y -y +z
  double width = 1.0;       // [m] of the label plate on the face
  double height = 0.25;     // [m]
  double offset_u = 0.0;    // [m] shift of the plate centre along the face's horizontal axis
  double offset_v = 0.0;    // [m] shift along the face's vertical axis
  Rgb text_color{20, 20, 20};
  Rgb background{250, 250, 245};
};

struct PartSpec {
  std::string shape = "box";                  // box | cylinder | sphere
  core::XyzRpy pose;                          // part centre in the object frame
  std::array<double, 3> size{0.1, 0.1, 0.1};  // box: extents; cylinder: [2r, 2r, length along z]
  double radius = 0.0;                        // cylinder/sphere; 0 = take it from size
  Rgb color{128, 128, 128};
  std::string texture = "plain";  // plain | wood | noise | stripes | checker | metal
  double texture_scale = 1.0;     // pattern period scale
  std::vector<LabelSpec> labels;
};

struct PlanarPose {
  double x = 0.0, y = 0.0, yaw = 0.0;
};

struct ObjectSpec {
  int id = 0;  // instance id, 1..65535, unique
  std::string name;
  std::string class_name;
  std::string movability;  // immovable | movable | mobile
  std::vector<std::string> aliases;
  std::string prefab;                    // optional built-in model (docs/scenes.md lists them)
  std::array<double, 3> scale{1, 1, 1};  // prefab size multipliers (x, y, z)
  Rgb color{0, 0, 0};                    // prefab main colour; (0,0,0) = the prefab's own
  PlanarPose pose;                // in the world, or in the carrier's load frame when `on` is set
  std::string on;                 // name of the object it stands on (pallet on a pallet jack)
  std::vector<PartSpec> parts;    // added to the prefab's parts, or the whole model without one
  std::vector<LabelSpec> labels;  // put on the prefab's label face
};

struct WallSpec {  // interior walls and pillars, part of the structure (instance 0)
  std::array<double, 2> from{0, 0};
  std::array<double, 2> to{1, 0};
  double thickness = 0.2;
  double height = 0.0;  // 0 = hall height
  Rgb color{0, 0, 0};   // (0,0,0) = hall wall colour
};

struct MarkingSpec {  // painted floor line
  std::array<double, 2> from{0, 0};
  std::array<double, 2> to{1, 0};
  double width = 0.1;
  Rgb color{230, 190, 30};
};

struct LightingSpec {
  double ambient = 0.5;
  double diffuse = 0.55;
  std::array<double, 3> direction{0.35, 0.55, 1.0};  // towards the light, world frame
};

struct HallSpec {
  double size_x = 20.0;  // inner extent [m], the hall spans [0, size_x] x [0, size_y]
  double size_y = 15.0;
  double height = 5.0;
  double wall_thickness = 0.3;
  Rgb wall_color{205, 200, 190};
  Rgb floor_color{150, 150, 148};
  Rgb ceiling_color{225, 225, 225};
  std::vector<WallSpec> walls;
  std::vector<MarkingSpec> markings;
  LightingSpec lighting;
};

struct LaserSimSpec {
  std::string name;
  core::XyzRpy pose;  // in base_link
  double fov_deg = 270.0;
  double resolution_deg = 0.5;
  double range_min = 0.05;
  double range_max = 25.0;
  double noise_std = 0.01;      // [m] Gaussian range noise
  double dropout_prob = 0.002;  // chance a beam returns nothing (NaN)
};

struct CameraSimSpec {
  std::string name = "camera";
  int width = 640;
  int height = 480;
  double hfov_deg = 80.0;
  core::XyzRpy pose;  // camera body frame (x forward, z up) in base_link
  std::array<double, 5> distortion{0, 0, 0, 0, 0};  // k1 k2 p1 p2 k3
  double noise_std = 2.0;                           // pixel noise, grey levels
  double vignetting = 0.2;                          // brightness loss at the image corners
  int motion_blur_samples = 1;                      // > 1 averages renders over the exposure
  double exposure_s = 0.02;
};

struct OdometryNoiseSpec {
  double scale_error_std = 0.01;      // systematic translation scale error, drawn once per run
  double translation_noise = 0.01;    // [m/sqrt(m)] random walk along the motion
  double rotation_noise = 0.02;       // [rad/sqrt(rad)] of turning
  double heading_drift_noise = 0.01;  // [rad/sqrt(m)] heading random walk while driving
  double heading_bias = 0.005;        // [rad/m] systematic heading drift
};

std::vector<LaserSimSpec> default_lasers();
CameraSimSpec default_camera();

struct RobotSpec {
  std::vector<LaserSimSpec> lasers = default_lasers();
  CameraSimSpec camera = default_camera();
  OdometryNoiseSpec odometry;
  double laser_rate_hz = 10.0;
  double camera_rate_hz = 2.0;
};

struct WaypointSpec {
  double x = 0.0, y = 0.0;
  bool has_yaw = false;  // after arriving, turn in place to `yaw`
  double yaw = 0.0;
  double pause_s = 0.0;  // standing still after arriving (and turning)
};

struct RouteSpec {
  double speed = 0.4;      // [m/s] while driving
  double turn_rate = 0.5;  // [rad/s] while turning in place
  double start_yaw = 0.0;
  std::vector<WaypointSpec> waypoints;
};

struct Scene {
  std::string name;
  std::uint64_t seed = 1;
  HallSpec hall;
  std::vector<ObjectSpec> objects;
  RobotSpec robot;
  RouteSpec route;
};

// Loads and validates a scene; every error names the file, line and field.
Scene load_scene(const std::string& path);
// Same, from text (path only names the source in errors).
Scene parse_scene(const std::string& yaml_text, const std::string& path);
// A file holding only a `robot:` section as in a scene (ctxmap generate-scene --robot FILE), read
// and checked as the scene reader does.
RobotSpec parse_robot_section(const std::string& yaml_text, const std::string& path);

template <class V>
void visit_fields(V& v, LabelSpec& s) {
  v.required("text", s.text, "text printed on the plate; '|' starts a new line");
  v.choice("face", s.face, {"+x", "-x", "+y", "-y", "+z"}, "face of the part carrying it");
  v.field("width", s.width, "plate width [m]");
  v.field("height", s.height, "plate height [m]");
  v.field("offset_u", s.offset_u, "plate shift along the face's horizontal axis [m]");
  v.field("offset_v", s.offset_v, "plate shift along the face's vertical axis [m]");
  v.field("text_color", s.text_color, "RGB 0..255");
  v.field("background", s.background, "RGB 0..255");
}

template <class V>
void visit_fields(V& v, PartSpec& s) {
  v.choice("shape", s.shape, {"box", "cylinder", "sphere"}, "primitive");
  v.field("pose", s.pose, "part centre in the object frame");
  v.field("size", s.size, "box extents; cylinder [2r, 2r, length along local z] [m]");
  v.field("radius", s.radius, "cylinder/sphere radius [m]; 0 = from size");
  v.field("color", s.color, "RGB 0..255");
  v.choice("texture", s.texture, {"plain", "wood", "noise", "stripes", "checker", "metal"},
           "surface pattern");
  v.field("texture_scale", s.texture_scale, "pattern period multiplier");
  v.list("labels", s.labels, "text plates on the part's faces");
}

template <class V>
void visit_fields(V& v, PlanarPose& p) {
  v.field("x", p.x, "[m]");
  v.field("y", p.y, "[m]");
  v.field("yaw", p.yaw, "[rad]");
}

template <class V>
void visit_fields(V& v, ObjectSpec& s) {
  v.required("id", s.id, "instance id 1..65535");
  v.field("name", s.name, "unique name; defaults to class and id");
  v.required("class", s.class_name, "semantic class");
  v.required("movability", s.movability, "immovable | movable | mobile");
  v.field("aliases", s.aliases, "other class names that count as correct");
  v.field("prefab", s.prefab, "built-in model");
  v.field("scale", s.scale, "prefab size multipliers (x, y, z)");
  v.field("color", s.color, "prefab main colour RGB; [0,0,0] = its own");
  v.field("pose", s.pose, "pose in the world (or on the carrier)");
  v.field("on", s.on, "name of the carrier object it stands on");
  v.list("parts", s.parts, "primitives (added to the prefab's)");
  v.list("labels", s.labels, "text plates on the prefab's label face");
}

template <class V>
void visit_fields(V& v, WallSpec& s) {
  v.required("from", s.from, "start [x, y] of the wall's centre line [m]");
  v.required("to", s.to, "end [x, y] [m]");
  v.field("thickness", s.thickness, "[m]");
  v.field("height", s.height, "[m]; 0 = hall height");
  v.field("color", s.color, "RGB; [0,0,0] = hall wall colour");
}

template <class V>
void visit_fields(V& v, MarkingSpec& s) {
  v.required("from", s.from, "[x, y] [m]");
  v.required("to", s.to, "[x, y] [m]");
  v.field("width", s.width, "[m]");
  v.field("color", s.color, "RGB 0..255");
}

template <class V>
void visit_fields(V& v, LightingSpec& s) {
  v.field("ambient", s.ambient, "light from all directions, 0..1");
  v.field("diffuse", s.diffuse, "directional light strength, 0..1");
  v.field("direction", s.direction, "direction towards the light, world frame");
}

template <class V>
void visit_fields(V& v, HallSpec& s) {
  v.field("size_x", s.size_x, "inner length along x [m]");
  v.field("size_y", s.size_y, "inner width along y [m]");
  v.field("height", s.height, "[m]");
  v.field("wall_thickness", s.wall_thickness, "[m]");
  v.field("wall_color", s.wall_color, "RGB 0..255");
  v.field("floor_color", s.floor_color, "RGB 0..255");
  v.field("ceiling_color", s.ceiling_color, "RGB 0..255");
  v.list("walls", s.walls, "interior walls and pillars");
  v.list("markings", s.markings, "painted floor lines");
  v.section("lighting", s.lighting, "lighting");
}

template <class V>
void visit_fields(V& v, LaserSimSpec& s) {
  v.required("name", s.name, "sensor name");
  v.field("pose", s.pose, "laser frame in base_link");
  v.field("fov_deg", s.fov_deg, "field of view, centred on the laser's x axis [deg]");
  v.field("resolution_deg", s.resolution_deg, "angle between beams [deg]");
  v.field("range_min", s.range_min, "[m]");
  v.field("range_max", s.range_max, "[m]");
  v.field("noise_std", s.noise_std, "Gaussian range noise [m]");
  v.field("dropout_prob", s.dropout_prob, "chance a beam returns nothing");
}

template <class V>
void visit_fields(V& v, CameraSimSpec& s) {
  v.field("name", s.name, "sensor name");
  v.field("width", s.width, "[px]");
  v.field("height", s.height, "[px]");
  v.field("hfov_deg", s.hfov_deg, "horizontal field of view [deg]");
  v.field("pose", s.pose, "camera body frame (x forward, z up) in base_link");
  v.field("distortion", s.distortion, "k1 k2 p1 p2 k3 (radial-tangential)");
  v.field("noise_std", s.noise_std, "pixel noise [grey levels]");
  v.field("vignetting", s.vignetting, "brightness loss at the corners, 0..1");
  v.field("motion_blur_samples", s.motion_blur_samples, "renders averaged over the exposure");
  v.field("exposure_s", s.exposure_s, "exposure time for motion blur [s]");
}

template <class V>
void visit_fields(V& v, OdometryNoiseSpec& s) {
  v.field("scale_error_std", s.scale_error_std, "systematic translation scale error (per run)");
  v.field("translation_noise", s.translation_noise, "[m/sqrt(m)] random walk along the motion");
  v.field("rotation_noise", s.rotation_noise, "[rad/sqrt(rad)] while turning");
  v.field("heading_drift_noise", s.heading_drift_noise, "[rad/sqrt(m)] while driving");
  v.field("heading_bias", s.heading_bias, "[rad/m] systematic heading drift");
}

template <class V>
void visit_fields(V& v, RobotSpec& s) {
  v.list("lasers", s.lasers, "2D laser scanners; default: two 270-degree corner lasers");
  v.section("camera", s.camera, "forward RGB camera");
  v.section("odometry", s.odometry, "wheel odometry noise");
  v.field("laser_rate_hz", s.laser_rate_hz, "scan (= frame) rate [Hz]");
  v.field("camera_rate_hz", s.camera_rate_hz, "image rate [Hz], at most the laser rate");
}

template <class V>
void visit_fields(V& v, WaypointSpec& s) {
  v.required("x", s.x, "[m]");
  v.required("y", s.y, "[m]");
  if constexpr (std::is_same_v<V, core::YamlReader>) {
    // yaw is optional and has no neutral value, so its presence is what matters.
    double yaw = std::numeric_limits<double>::quiet_NaN();
    v.field("yaw", yaw, "");
    if (!std::isnan(yaw)) {
      s.has_yaw = true;
      s.yaw = yaw;
    }
  } else {
    v.field("yaw", s.yaw, "heading to turn to after arriving [rad] (optional)");
  }
  v.field("pause_s", s.pause_s, "standing still after arriving [s]");
}

template <class V>
void visit_fields(V& v, RouteSpec& s) {
  v.field("speed", s.speed, "driving speed [m/s]");
  v.field("turn_rate", s.turn_rate, "turning speed in place [rad/s]");
  v.field("start_yaw", s.start_yaw, "heading at the first waypoint [rad]");
  v.list("waypoints", s.waypoints, "route; the robot turns in place, then drives straight");
}

template <class V>
void visit_fields(V& v, Scene& s) {
  v.required("name", s.name, "scene name");
  v.field("seed", s.seed, "default noise seed (ctxmap simulate --seed overrides)");
  v.section("hall", s.hall, "the building");
  v.list("objects", s.objects, "object instances");
  v.section("robot", s.robot, "sensors and odometry");
  v.section("route", s.route, "the robot's path");
}

}  // namespace ctxmap::sim
