#include "ctxmap/sim/scene_generator.hpp"

#include <gtest/gtest.h>

#include <map>
#include <set>

#include "ctxmap/core/error.hpp"
#include "ctxmap/sim/footprint_geometry.hpp"
#include "ctxmap/sim/recorder.hpp"
#include "ctxmap/sim/scene_placer.hpp"
#include "ctxmap/sim/scene_validation.hpp"
#include "ctxmap/sim/scene_writer.hpp"
#include "ctxmap/sim/world.hpp"
#include "temp_dir.hpp"

namespace ctxmap::sim {
namespace {

GeneratedScene generate(std::uint64_t seed, double sx, double sy, const std::string& style,
                        const std::string& robot = "default") {
  SceneGeneratorOptions o;
  o.seed = seed, o.size_x = sx, o.size_y = sy, o.style = style, o.robot = robot;
  return generate_hall(o);
}

std::string error_of(const SceneGeneratorOptions& o) {
  try {
    generate_hall(o);
  } catch (const core::Error& e) {
    return e.what();
  }
  return "";
}

TEST(SceneGenerator, SameOptionsGiveTheSameBytes) {
  const std::string a = write_scene_yaml(generate(7, 40, 30, "mixed", "random").scene);
  const std::string b = write_scene_yaml(generate(7, 40, 30, "mixed", "random").scene);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, write_scene_yaml(generate(8, 40, 30, "mixed", "random").scene));
}

TEST(SceneGenerator, TheRobotHasItsOwnRandomStream) {
  // Drawing a random robot must not move a single object.
  const Scene plain = generate(5, 40, 30, "mixed").scene;
  const Scene robot = generate(5, 40, 30, "mixed", "random").scene;
  ASSERT_EQ(plain.objects.size(), robot.objects.size());
  for (std::size_t i = 0; i < plain.objects.size(); ++i) {
    EXPECT_EQ(plain.objects[i].pose.x, robot.objects[i].pose.x);
    EXPECT_EQ(plain.objects[i].pose.y, robot.objects[i].pose.y);
  }
}

TEST(SceneGenerator, EveryStyleAndSizePassesValidationAndTheReader) {
  const std::pair<double, double> sizes[] = {{12, 10}, {40, 30}, {60, 25}, {25, 45}};
  for (const std::string style : {"warehouse", "lab", "yard", "mixed"})
    for (const auto& [sx, sy] : sizes)
      for (std::uint64_t seed = 1; seed <= 3; ++seed) {
        SCOPED_TRACE(style + " " + std::to_string(sx) + "x" + std::to_string(sy) + " seed " +
                     std::to_string(seed));
        const GeneratedScene g = generate(seed, sx, sy, style, seed == 2 ? "random" : "default");
        EXPECT_TRUE(validate_generated_scene(g.scene, g.aisles, g.blocked).empty());
        EXPECT_GT(g.scene.objects.size(), 3u);
        EXPECT_GE(g.scene.route.waypoints.size(), 3u);
        const Scene back = parse_scene(write_scene_yaml(g.scene), "generated.yaml");
        EXPECT_EQ(back.objects.size(), g.scene.objects.size());
        EXPECT_NO_THROW(World world(back));
      }
}

TEST(SceneGenerator, TheBigWarehouseHasHundredsOfObjectsAndALongRoute) {
  const GeneratedScene g = generate(1, 100, 60, "warehouse");
  EXPECT_GE(g.scene.objects.size(), 300u);
  EXPECT_GE(g.route_length, 800.0);
  EXPECT_GE(g.aisles.size(), 15u);
  int shelves = 0;
  for (const auto& o : g.scene.objects) shelves += o.class_name == "shelf";
  EXPECT_GT(shelves, static_cast<int>(g.scene.objects.size()) / 3);  // racks dominate
}

TEST(SceneGenerator, StylesHoldWhatTheySay) {
  std::map<std::string, std::map<std::string, int>> count;
  for (const std::string style : {"warehouse", "lab", "yard"})
    for (std::uint64_t seed = 1; seed <= 3; ++seed)
      for (const auto& o : generate(seed, 40, 30, style).scene.objects)
        ++count[style][o.class_name];
  EXPECT_GT(count["warehouse"]["shelf"], 2 * count["lab"]["shelf"]);
  EXPECT_GT(count["lab"]["tool cabinet"] + count["lab"]["conveyor"],
            2 * (count["warehouse"]["tool cabinet"] + count["warehouse"]["conveyor"]));
  EXPECT_GT(count["yard"]["pallet jack"] + count["yard"]["forklift"],
            count["warehouse"]["pallet jack"] + count["warehouse"]["forklift"]);
}

// Free width between the rack faces either side of each aisle, measured on the shelves.
TEST(SceneGenerator, AisleWidthsAreMeasuredBetweenTheRacks) {
  int measured = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const GeneratedScene g = generate(seed, 60, 40, "warehouse");
    const Footprints f = object_footprints(g.scene.objects);
    for (const AisleSpec& a : g.aisles) {
      double below = -1e9, above = 1e9;
      for (std::size_t i = 0; i < f.boxes.size(); ++i) {
        if (g.scene.objects[i].class_name != "shelf") continue;
        const Box2& b = f.boxes[i];
        if (b.center.x() < a.x0 || b.center.x() > a.x1) continue;
        const double half_y =
            std::abs(std::sin(b.yaw)) * b.half.x() + std::abs(std::cos(b.yaw)) * b.half.y();
        if (b.center.y() < a.y)
          below = std::max(below, b.center.y() + half_y);
        else
          above = std::min(above, b.center.y() - half_y);
      }
      ASSERT_LT(above - below, 100.0) << "racks on both sides of the aisle at y " << a.y;
      // Positions are rounded to millimetres.
      EXPECT_GE(above - below, 1.4 - 0.0015);
      EXPECT_LE(above - below, 4.0 + 0.0015);
      EXPECT_NEAR(above - below, a.width, 0.0015);
      ++measured;
    }
  }
  EXPECT_GT(measured, 10);
}

TEST(SceneGenerator, CarriedLoadsAreMobilePalletsOnJacksAndForklifts) {
  int on_jack = 0, on_forklift = 0;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const Scene s = generate(seed, 40, 30, "yard").scene;
    std::map<std::string, std::string> prefab;
    for (const auto& o : s.objects) prefab[o.name] = o.prefab;
    for (const auto& o : s.objects) {
      if (o.on.empty()) continue;
      const std::string& carrier = prefab.at(o.on);
      if (carrier != "pallet_jack" && carrier != "forklift") continue;
      EXPECT_EQ(o.class_name, "pallet");
      EXPECT_EQ(o.movability, "mobile");
      (carrier == "forklift" ? on_forklift : on_jack)++;
    }
  }
  EXPECT_GT(on_jack, 0);
  EXPECT_GT(on_forklift, 0);
}

TEST(SceneGenerator, ObjectsTouchOftenButNeverIntersect) {
  const Scene s = generate(2, 40, 30, "mixed").scene;
  const Footprints f = object_footprints(s.objects);
  int touching = 0;
  for (std::size_t i = 0; i < f.boxes.size(); ++i)
    for (std::size_t j = i + 1; j < f.boxes.size(); ++j) {
      if (f.stack[i] == f.stack[j]) continue;
      const double d = overlap_depth(f.boxes[i], f.boxes[j]);
      EXPECT_LE(d, 0.003) << s.objects[i].name << " / " << s.objects[j].name;
      touching += d > -0.005;
    }
  EXPECT_GT(touching, static_cast<int>(s.objects.size()) / 4);
}

TEST(SceneGenerator, LAndUShapedHallsKeepTheRouteInTheReachablePart) {
  std::set<std::string> shapes;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    const GeneratedScene g = generate(seed, 70, 40, "mixed");
    shapes.insert(g.shape);
    if (g.shape == "rectangle") continue;
    ASSERT_FALSE(g.blocked.empty());
    EXPECT_FALSE(g.scene.hall.walls.empty());
    for (const auto& w : g.scene.route.waypoints)
      for (const Box2& b : g.blocked) EXPECT_GT(distance_to_box(b, {w.x, w.y}), 0.5);
  }
  EXPECT_TRUE(shapes.count("L"));
  EXPECT_TRUE(shapes.count("U"));
}

TEST(SceneGenerator, ValidationCatchesIntersectionsBlockedRoutesAndSkippedAisles) {
  GeneratedScene g = generate(3, 40, 30, "warehouse");
  ASSERT_TRUE(validate_generated_scene(g.scene, g.aisles, g.blocked).empty());
  ASSERT_FALSE(g.aisles.empty());
  Scene s = g.scene;
  // An object on the route.
  ObjectSpec extra = make_object("container");
  extra.id = 60000, extra.name = "in_the_way";
  const auto& w0 = s.route.waypoints[0];
  const auto& w1 = s.route.waypoints[1];
  extra.pose = {0.5 * (w0.x + w1.x), 0.5 * (w0.y + w1.y), 0.0};
  s.objects.push_back(extra);
  auto problems = validate_generated_scene(s, g.aisles, g.blocked);
  ASSERT_FALSE(problems.empty());
  EXPECT_NE(problems.front().find("route"), std::string::npos) << problems.front();
  // Two objects on top of each other.
  s = g.scene;
  extra.pose = s.objects[0].pose;
  s.objects.push_back(extra);
  problems = validate_generated_scene(s, g.aisles, g.blocked);
  ASSERT_FALSE(problems.empty());
  EXPECT_NE(problems.front().find("intersect"), std::string::npos) << problems.front();
  // A route that leaves out an aisle.
  s = g.scene;
  s.route.waypoints.resize(2);
  problems = validate_generated_scene(s, g.aisles, g.blocked);
  ASSERT_FALSE(problems.empty());
  EXPECT_NE(problems.back().find("aisle"), std::string::npos) << problems.back();
}

// The validation works on footprint rectangles: each must be the bounding rectangle of the
// model the simulator builds (not just its size: a charger's base plate reaches behind it).
TEST(SceneGenerator, FootprintRectanglesBoundTheModels) {
  for (const std::string kind :
       {"shelf", "pallet", "box", "container", "pallet_jack", "forklift", "barrier",
        "charging_station", "transfer_station", "conveyor", "tool_cabinet", "amr", "person"}) {
    Scene s;
    s.name = "one";
    ObjectSpec o = make_object(kind);
    o.id = 1, o.name = "o";
    o.scale = {1.1, 0.9, 1.0};
    o.pose = {3.0, 2.0, 0.7};
    s.objects.push_back(o);
    const World world(s);
    const Box2 box = object_footprints(s.objects).boxes[0];
    double reach[4] = {-1e9, -1e9, -1e9, -1e9};  // how far the model gets to each side
    for (const core::Vec2& p : world.objects()[0].footprint) {
      EXPECT_LE(distance_to_box(box, p), 1e-6) << kind;
      const core::Vec2 d = p - box.center;
      const double u = d.x() * std::cos(box.yaw) + d.y() * std::sin(box.yaw);
      const double v = -d.x() * std::sin(box.yaw) + d.y() * std::cos(box.yaw);
      reach[0] = std::max(reach[0], u), reach[1] = std::max(reach[1], -u);
      reach[2] = std::max(reach[2], v), reach[3] = std::max(reach[3], -v);
    }
    EXPECT_NEAR(reach[0], box.half.x(), 1e-6) << kind;
    EXPECT_NEAR(reach[1], box.half.x(), 1e-6) << kind;
    EXPECT_NEAR(reach[2], box.half.y(), 1e-6) << kind;
    EXPECT_NEAR(reach[3], box.half.y(), 1e-6) << kind;
  }
}

TEST(SceneGenerator, BadOptionsNameTheOption) {
  SceneGeneratorOptions o;
  o.style = "castle";
  EXPECT_NE(error_of(o).find("--style"), std::string::npos);
  o = {};
  o.size_x = 5;
  EXPECT_NE(error_of(o).find("--size"), std::string::npos);
  o = {};
  o.robot = "fancy";
  EXPECT_NE(error_of(o).find("--robot"), std::string::npos);
}

TEST(SceneGenerator, ATinyGeneratedHallSimulates) {
  GeneratedScene g = generate(4, 12, 10, "mixed", "random");
  // A short stretch of the route and a small image keep the test fast.
  g.scene.route.waypoints.resize(3);
  g.scene.robot.camera.width = 96, g.scene.robot.camera.height = 72;
  testing::TempDir dir("gen-sim");
  SimulateOptions options;
  options.out = dir.path() / "rec";
  const SimulateSummary summary = simulate(g.scene, options);
  EXPECT_GT(summary.frames, 10);
  EXPECT_GT(summary.route_length_m, 1.0);
  EXPECT_TRUE(std::filesystem::exists(options.out / "gt" / "objects.yaml"));
}

}  // namespace
}  // namespace ctxmap::sim
