#include "ctxmap/sim/scene_writer.hpp"

#include <gtest/gtest.h>

#include "ctxmap/core/config_fields.hpp"
#include "ctxmap/core/error.hpp"
#include "ctxmap/core/rng.hpp"
#include "ctxmap/sim/recorder.hpp"
#include "ctxmap/sim/robot_generator.hpp"
#include "ctxmap/sim/scene_generator.hpp"

namespace ctxmap::sim {
namespace {

using core::Vec2;

// Every field of a scene, as the config writer sees it: equal text means equal scenes.
std::string all_fields(const Scene& s) {
  YAML::Emitter e;
  e.SetDoublePrecision(17);
  e << core::to_yaml(s);
  std::string text = e.c_str();
  for (const auto& w : s.route.waypoints) text += w.has_yaw ? "Y" : "-";
  return text;
}

void expect_round_trip(const Scene& scene) {
  const std::string text = write_scene_yaml(scene, "a header\nof two lines");
  const Scene back = parse_scene(text, "written.yaml");
  EXPECT_EQ(all_fields(back), all_fields(scene)) << text;
  EXPECT_EQ(write_scene_yaml(back, "a header\nof two lines"), text);
}

TEST(SceneWriter, GeneratedHallsRoundTrip) {
  for (const std::string robot : {"default", "random"}) {
    SceneGeneratorOptions o;
    o.seed = 11, o.robot = robot;
    expect_round_trip(generate_hall(o).scene);
  }
}

TEST(SceneWriter, ShippedScenesRoundTrip) {
  for (const char* name : {"demo_hall", "aisle_hall", "parallax_test"})
    expect_round_trip(load_scene(std::string(CTXMAP_SOURCE_DIR "/scenes/") + name + ".yaml"));
}

TEST(SceneWriter, OddTextAndHandBuiltPartsSurvive) {
  Scene s;
  s.name = "yes";  // a YAML boolean unless quoted
  ObjectSpec o;
  o.id = 3, o.name = "a: \"quoted\" name", o.class_name = "crate", o.movability = "movable";
  PartSpec p;
  p.size = {0.5, 0.25, 1e-3};
  p.pose.roll = 0.1;
  p.labels.push_back({.text = "LINE 1|LINE 2", .face = "-y"});
  o.parts.push_back(p);
  s.objects.push_back(o);
  s.robot.camera.pose.x = 0.0;  // differs from the default robot's camera, not from zero
  s.route.waypoints = {{.x = 1, .y = 1}, {.x = 2, .y = 1, .has_yaw = true, .yaw = 0.0}};
  expect_round_trip(s);
}

TEST(SceneWriter, ARobotFileReadsLikeASceneRobotSection) {
  core::Rng rng(3);
  Scene s;
  s.robot = random_robot(rng);
  const std::string text = write_scene_yaml(s);
  const std::string robot_part =
      text.substr(text.find("robot:"), text.find("\nroute:") - text.find("robot:"));
  const RobotSpec r = parse_robot_section(robot_part, "robot.yaml");
  Scene back;
  back.robot = r;
  EXPECT_EQ(all_fields(back), all_fields(s));
  try {
    parse_robot_section("robot: {lasers: []}\n", "robot.yaml");
    ADD_FAILURE() << "a robot without lasers was accepted";
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("robot.lasers"), std::string::npos) << e.what();
  }
  EXPECT_THROW(parse_robot_section("robot: {}\nroute: {}\n", "robot.yaml"), core::Error);
  EXPECT_THROW(parse_robot_section("[1, 2]", "robot.yaml"), core::Error);
}

// Bounded fuzz: mutated robot files either parse or fail with core::Error, never otherwise.
TEST(SceneWriter, RobotFileParserSurvivesMutations) {
  core::Rng rng(17);
  Scene s;
  s.robot = random_robot(rng);
  std::string base = write_scene_yaml(s);
  base = base.substr(base.find("robot:"), base.find("\nroute:") - base.find("robot:"));
  const std::string alphabet = "{}[]:,- \n0123456789.eabrxyz#'\"";
  for (int i = 0; i < 400; ++i) {
    std::string t = base;
    const int edits = 1 + static_cast<int>(rng.uniform() * 4);
    for (int k = 0; k < edits && !t.empty(); ++k) {
      const std::size_t at = static_cast<std::size_t>(rng.uniform() * t.size());
      const char c = alphabet[static_cast<std::size_t>(rng.uniform() * alphabet.size())];
      if (rng.bernoulli(0.5))
        t[at] = c;
      else
        t.erase(at, 1 + static_cast<std::size_t>(rng.uniform() * 8));
    }
    try {
      parse_robot_section(t, "fuzz.yaml");
    } catch (const core::Error&) {
    }
  }
}

TEST(RandomRobot, StaysWithinItsRanges) {
  int one = 0, two = 0;
  for (std::uint64_t seed = 1; seed <= 60; ++seed) {
    core::Rng rng(seed, 3);
    const RobotSpec r = random_robot(rng);
    ASSERT_TRUE(r.lasers.size() == 1 || r.lasers.size() == 2);
    (r.lasers.size() == 1 ? one : two)++;
    const core::Vec2 half = robot_half_extent(r);
    EXPECT_DOUBLE_EQ(half.x(), 0.45);  // sensors sit on the default base
    EXPECT_DOUBLE_EQ(half.y(), 0.3);
    for (const auto& l : r.lasers) {
      EXPECT_GE(l.pose.z, 0.1);
      EXPECT_LE(l.pose.z, 0.3);
      EXPECT_GE(l.fov_deg, 180);
      EXPECT_LE(l.fov_deg, 270);
      EXPECT_GE(l.resolution_deg, 0.25);
      EXPECT_LE(l.resolution_deg, 0.5);
    }
    const CameraSimSpec& c = r.camera;
    EXPECT_GE(c.pose.z, 0.5);
    EXPECT_LE(c.pose.z, 1.8);
    EXPECT_GE(c.pose.pitch, 0.0);
    EXPECT_LE(c.pose.pitch, 25 * M_PI / 180 + 1e-9);
    EXPECT_GE(c.hfov_deg, 60);
    EXPECT_LE(c.hfov_deg, 110);
    EXPECT_TRUE((c.width == 640 && c.height == 480) || (c.width == 800 && c.height == 600) ||
                (c.width == 960 && c.height == 540));
    EXPECT_GE(c.distortion[0], -0.3);
    EXPECT_LE(c.distortion[0], 0.0);
    EXPECT_GE(c.distortion[1], 0.0);
    EXPECT_LE(c.distortion[1], 0.05);
    // The renderer undistorts every pixel: the image corner must map back onto itself.
    const core::CameraModel model = simulated_calibration(r).camera;
    const Vec2 corner(c.width - 0.5, c.height - 0.5);
    const auto again = model.project(model.pixel_ray(corner.x(), corner.y()));
    ASSERT_TRUE(again.has_value());
    EXPECT_LT((*again - corner).norm(), 0.05) << "k1 " << c.distortion[0] << " hfov " << c.hfov_deg;
    Scene s;
    s.name = "r";
    s.robot = r;
    s.route.waypoints = {{.x = 1, .y = 1}, {.x = 2, .y = 1}};
    EXPECT_NO_THROW(parse_scene(write_scene_yaml(s), "r.yaml"));
  }
  EXPECT_GT(one, 10);
  EXPECT_GT(two, 10);
}

}  // namespace
}  // namespace ctxmap::sim
