#include "ctxmap/sim/scene.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <set>

#include "ctxmap/core/error.hpp"
#include "ctxmap/sim/prefabs.hpp"
#include "ctxmap/sim/world.hpp"
#include "sim_test_util.hpp"

namespace ctxmap::sim {
namespace {

std::string error_of(const std::string& yaml) {
  try {
    parse_scene(yaml, "bad.yaml");
  } catch (const core::Error& e) {
    return e.what();
  }
  return "";
}

TEST(Scene, ParsesTheSimpleScene) {
  const Scene s = parse_scene(testing::simple_scene_yaml(), "simple.yaml");
  EXPECT_EQ(s.name, "simple");
  ASSERT_EQ(s.objects.size(), 2u);
  EXPECT_EQ(s.objects[0].name, "box_1");  // default name: class and id
  EXPECT_EQ(s.robot.lasers.size(), 2u);   // the default robot's two corner lasers
  EXPECT_EQ(s.robot.camera.width, 160);
  EXPECT_EQ(s.route.waypoints.size(), 2u);
  EXPECT_FALSE(s.route.waypoints[0].has_yaw);
}

TEST(Scene, DemoHallHasTheRequiredVariety) {
  const Scene s = load_scene(CTXMAP_SOURCE_DIR "/scenes/demo_hall.yaml");
  std::set<std::string> classes, movabilities;
  for (const auto& o : s.objects) {
    classes.insert(o.class_name);
    movabilities.insert(o.movability);
  }
  EXPECT_GE(s.objects.size(), 18u);
  EXPECT_GE(classes.size(), 13u);
  EXPECT_EQ(movabilities.size(), 3u);
  // The contextual cases: a pallet on the floor and one on a pallet jack.
  bool floor_pallet = false, carried_pallet = false;
  for (const auto& o : s.objects) {
    if (o.class_name != "pallet") continue;
    if (o.on.empty() && o.movability == "movable") floor_pallet = true;
    if (!o.on.empty() && o.movability == "mobile") carried_pallet = true;
  }
  EXPECT_TRUE(floor_pallet);
  EXPECT_TRUE(carried_pallet);
}

TEST(Scene, EveryShippedSceneLoadsAndBuilds) {
  for (const auto& entry : std::filesystem::directory_iterator(CTXMAP_SOURCE_DIR "/scenes")) {
    if (entry.path().extension() != ".yaml") continue;
    const Scene s = load_scene(entry.path().string());
    const World world(s);
    EXPECT_EQ(world.objects().size(), s.objects.size()) << entry.path();
  }
}

TEST(Scene, ErrorsNameFileLineAndField) {
  // Unknown key (a typo) on line 3.
  std::string e =
      error_of("name: x\nhall:\n  size_xx: 3\nroute: {waypoints: [{x: 0, y: 0}, {x: 1, y: 0}]}\n");
  EXPECT_NE(e.find("bad.yaml:3"), std::string::npos) << e;
  EXPECT_NE(e.find("hall.size_xx"), std::string::npos) << e;
  // Wrong type.
  e = error_of("name: x\nhall: {size_x: wide}\n");
  EXPECT_NE(e.find("bad.yaml:2"), std::string::npos) << e;
  EXPECT_NE(e.find("hall.size_x"), std::string::npos) << e;
  EXPECT_NE(e.find("number"), std::string::npos) << e;
  // Bad movability names the object's field.
  e = error_of(
      "name: x\nobjects:\n  - {id: 1, class: box, movability: flying, prefab: box}\n"
      "route: {waypoints: [{x: 0, y: 0}, {x: 1, y: 0}]}\n");
  EXPECT_NE(e.find("bad.yaml:3"), std::string::npos) << e;
  EXPECT_NE(e.find("objects[0].movability"), std::string::npos) << e;
  // Missing required field.
  e = error_of("name: x\nobjects:\n  - {class: box, movability: movable, prefab: box}\n");
  EXPECT_NE(e.find("objects[0].id"), std::string::npos) << e;
  EXPECT_NE(e.find("required"), std::string::npos) << e;
  // YAML syntax error carries the line.
  e = error_of("name: x\nhall: {size_x: 3\n  size_y: [\n");
  EXPECT_NE(e.find("bad.yaml:"), std::string::npos) << e;
  EXPECT_NE(e.find("syntax"), std::string::npos) << e;
}

TEST(Scene, RejectsInconsistentObjects) {
  const std::string route = "route: {waypoints: [{x: 0, y: 0}, {x: 1, y: 0}]}\n";
  EXPECT_NE(error_of("name: x\nobjects:\n  - {id: 1, class: a, movability: movable, prefab: box}\n"
                     "  - {id: 1, class: b, movability: movable, prefab: box}\n" +
                     route)
                .find("duplicate instance id"),
            std::string::npos);
  EXPECT_NE(
      error_of("name: x\nobjects:\n  - {id: 1, class: a, movability: movable, prefab: crate}\n" +
               route)
          .find("unknown prefab"),
      std::string::npos);
  EXPECT_NE(error_of("name: x\nobjects:\n  - {id: 1, class: a, movability: movable, prefab: box, "
                     "on: nothing}\n" +
                     route)
                .find("no object named"),
            std::string::npos);
  EXPECT_NE(error_of("name: x\nobjects:\n"
                     "  - {id: 1, name: a, class: a, movability: movable, prefab: box, on: b}\n"
                     "  - {id: 2, name: b, class: b, movability: movable, prefab: box, on: a}\n" +
                     route)
                .find("loop"),
            std::string::npos);
  EXPECT_NE(error_of("name: x\nobjects:\n  - {id: 1, class: a, movability: movable}\n" + route)
                .find("needs a prefab or at least one part"),
            std::string::npos);
  EXPECT_NE(
      error_of("name: x\nroute: {waypoints: [{x: 0, y: 0}]}\n").find("at least two waypoints"),
      std::string::npos);
}

TEST(Scene, NegativeSensorNoiseNamesTheField) {
  const std::string route = "route: {waypoints: [{x: 0, y: 0}, {x: 1, y: 0}]}\n";
  std::string e = error_of("name: x\nrobot:\n  camera: {noise_std: -1}\n" + route);
  EXPECT_NE(e.find("bad.yaml:3: robot.camera.noise_std"), std::string::npos) << e;
  e = error_of("name: x\nrobot:\n  camera: {vignetting: 1.5}\n" + route);
  EXPECT_NE(e.find("robot.camera.vignetting"), std::string::npos) << e;
  e = error_of("name: x\nrobot:\n  odometry:\n    translation_noise: -0.1\n" + route);
  EXPECT_NE(e.find("bad.yaml:4: robot.odometry.translation_noise"), std::string::npos) << e;
}

TEST(Scene, CarriedObjectsStandOnTheirCarrier) {
  const Scene s = parse_scene(R"(name: stack
objects:
  - {id: 1, name: jack, class: pallet jack, movability: mobile, prefab: pallet_jack, pose: {x: 3, y: 2, yaw: 0.5}}
  - {id: 2, class: pallet, movability: mobile, prefab: euro_pallet, on: jack}
route: {waypoints: [{x: 0, y: 0}, {x: 1, y: 0}]}
)",
                              "stack.yaml");
  const World world(s);
  ASSERT_EQ(world.objects().size(), 2u);
  const ObjectInfo& pallet = world.objects()[1];
  EXPECT_EQ(pallet.carrier_id, 1);
  EXPECT_NEAR(pallet.pose.x, 3.0, 1e-9);
  EXPECT_NEAR(pallet.pose.y, 2.0, 1e-9);
  EXPECT_NEAR(pallet.pose.theta, 0.5, 1e-9);
  // The pallet's bottom rests on the forks (0.09 m), so its box centre is above half its height.
  EXPECT_NEAR(pallet.box_center.z(), 0.09 + 0.5 * 0.144, 1e-6);
}

TEST(Prefabs, EveryPrefabBuildsAndHasPositiveExtents) {
  for (const auto& name : prefab_names()) {
    const PrefabModel m = build_prefab(name, {1, 1, 1}, {0, 0, 0});
    EXPECT_FALSE(m.parts.empty()) << name;
    for (const auto& p : m.parts)
      for (double s : p.size) EXPECT_GT(s, 0) << name;
  }
  EXPECT_THROW(build_prefab("spaceship", {1, 1, 1}, {0, 0, 0}), core::Error);
}

}  // namespace
}  // namespace ctxmap::sim
