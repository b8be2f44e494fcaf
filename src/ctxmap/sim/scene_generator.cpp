#include "ctxmap/sim/scene_generator.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdlib>

#include "ctxmap/core/error.hpp"
#include "ctxmap/core/rng.hpp"
#include "ctxmap/sim/hall_layout.hpp"
#include "ctxmap/sim/robot_generator.hpp"
#include "ctxmap/sim/route_planner.hpp"
#include "ctxmap/sim/scene_placer.hpp"
#include "ctxmap/sim/scene_validation.hpp"

namespace ctxmap::sim {
namespace {

// Separate random streams per part, so e.g. a different robot leaves the hall as it was.
enum Stream : std::uint64_t { kLayout = 1, kWalls = 2, kRobot = 3, kLooks = 4, kBlocks = 100 };

struct StyleSpec {
  LayoutStyle layout;
  GroupMix walls;
};

StyleSpec style_spec(const std::string& style) {
  StyleSpec s;
  if (style == "warehouse") {
    s.layout = {20.0, 14.0, {6, 1, 0, 0.5}};
    s.walls.weights = {0.7, 0.3, 0.2, 0.1, 0.1, 0.5, 0.3, 0.2, 1.2};
  } else if (style == "lab") {
    s.layout = {12.0, 9.0, {1, 1, 3, 0}};
    s.walls.weights = {0.4, 0.5, 0.6, 0.8, 0.8, 0.4, 0.1, 0.3, 0.5};
  } else if (style == "yard") {
    s.layout = {18.0, 14.0, {0.5, 1, 0, 3}};
    s.walls.weights = {1.5, 0.3, 0.3, 0.1, 0.1, 0.3, 0.6, 0.3, 0.4};
  } else if (style == "mixed") {
    s.layout = {16.0, 11.0, {2, 1, 1, 1}, true};
  } else {
    throw core::Error("--style: '" + style + "' is not one of warehouse, lab, yard, mixed");
  }
  return s;
}

void set_looks(Scene& scene, core::Rng& rng) {
  HallSpec& h = scene.hall;
  h.height = round_to(rng.uniform(5.0, 8.0), 0.1);
  const double tone = rng.uniform(-15, 15);
  h.wall_color = {round_to(205 + tone, 1), round_to(200 + tone, 1), round_to(190 + tone, 1)};
  h.lighting.ambient = round_to(rng.uniform(0.42, 0.58), 0.01);
  h.lighting.diffuse = round_to(rng.uniform(0.45, 0.65), 0.01);
}

void check_options(const SceneGeneratorOptions& o) {
  for (const double s : {o.size_x, o.size_y})
    if (!(s >= kMinHallSize && s <= kMaxHallSize))
      throw core::Error(fmt::format("--size: each side must be {} to {} m (got {}x{})",
                                    kMinHallSize, kMaxHallSize, o.size_x, o.size_y));
  if (o.robot != "default" && o.robot != "random" && o.robot != "given")
    throw core::Error("--robot: '" + o.robot + "' is not one of default, random, or a file");
}

void set_route(Scene& scene, const RoutePlan& plan) {
  scene.route.speed = 0.5;
  scene.route.turn_rate = 0.5;
  for (const core::Vec2& p : plan.points) {
    WaypointSpec w;
    w.x = p.x(), w.y = p.y();
    scene.route.waypoints.push_back(w);
  }
  if (plan.points.size() >= 2) {
    const core::Vec2 d = plan.points[1] - plan.points[0];
    scene.route.start_yaw = round_to(std::atan2(d.y(), d.x()), 1e-6);
  }
}

}  // namespace

GeneratedScene generate_hall(const SceneGeneratorOptions& options) {
  check_options(options);
  const StyleSpec style = style_spec(options.style);
  const std::uint64_t seed = options.seed;
  GeneratedScene out;
  Scene& scene = out.scene;
  scene.name =
      fmt::format("generated_{}_{}x{}_seed{}", options.style, options.size_x, options.size_y, seed);
  scene.seed = seed;
  scene.hall.size_x = options.size_x;
  scene.hall.size_y = options.size_y;
  core::Rng robot_rng(seed, kRobot);
  if (options.robot == "random") scene.robot = random_robot(robot_rng);
  if (options.robot == "given") scene.robot = options.given_robot;
  core::Rng looks(seed, kLooks);
  set_looks(scene, looks);

  core::Rng layout_rng(seed, kLayout);
  HallLayout layout = make_layout(options.size_x, options.size_y, style.layout, layout_rng);
  scene.hall.walls = layout.walls;
  const core::Vec2 half = robot_half_extent(scene.robot);
  ContentParams params;
  params.corridor_clear = half.y() + 0.1;
  Placer placer(layout, 0.002);
  for (std::size_t i = 0; i < layout.blocks.size(); ++i) {
    core::Rng block_rng(seed, kBlocks + i);
    fill_block(placer, layout.blocks[i], params, out.aisles, block_rng);
  }
  core::Rng wall_rng(seed, kWalls);
  fill_wall_bands(placer, layout, style.walls, wall_rng);
  scene.objects = placer.take();
  if (std::getenv("CTXMAP_GEN_DEBUG"))
    for (const HallBlock& b : layout.blocks) {
      std::string ys;
      for (double y : b.corridors_y) ys += fmt::format(" {}", y);
      fmt::print(stderr, "block {},{} {} [{}, {}] x [{}, {}] corridors{}\n", b.ix, b.iy,
                 block_kind_name(b.kind), b.x0, b.x1, b.y0, b.y1, ys);
    }
  const RoutePlan plan = plan_route(layout, half.norm() + 0.1);
  set_route(scene, plan);
  out.blocked = layout.blocked;
  out.shape = layout.shape;
  out.route_length = plan.length;
  const std::vector<std::string> problems =
      validate_generated_scene(scene, out.aisles, out.blocked);
  if (!problems.empty())
    throw core::Error(fmt::format("generated scene fails its checks ({} problems): {}",
                                  problems.size(), problems.front()));
  return out;
}

}  // namespace ctxmap::sim
