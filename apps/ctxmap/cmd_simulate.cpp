#include <fmt/format.h>

#include <fstream>
#include <iostream>
#include <sstream>

#include "commands.hpp"
#include "ctxmap/core/error.hpp"
#include "ctxmap/pipeline/config.hpp"
#include "ctxmap/sim/recorder.hpp"
#include "ctxmap/sim/scene.hpp"

namespace ctxmap::app {

void register_simulate(CLI::App& app) {
  struct Args {
    std::string scene, out, config;
    std::uint64_t seed = 0;
    bool force = false;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = app.add_subcommand(
      "simulate",
      "Record a scene with the built-in simulator (images, two lasers, odometry, ground truth)");
  cmd->add_option("--scene", args->scene, "scene file (YAML, docs/scenes.md)")->required();
  cmd->add_option("--out", args->out, "recording directory to create")->required();
  auto* seed = cmd->add_option("--seed", args->seed, "noise seed (default: the scene's)");
  cmd->add_option("--config", args->config, "pipeline configuration (its simulate section)");
  cmd->add_flag("--force", args->force, "replace an existing output directory");
  cmd->callback([args, seed] {
    std::ifstream in(args->scene);
    if (!in) throw core::Error("cannot open scene file", {args->scene, 0, ""});
    std::stringstream text;
    text << in.rdbuf();
    const sim::Scene scene = sim::parse_scene(text.str(), args->scene);
    sim::SimulateOptions options;
    options.out = args->out;
    if (seed->count() > 0) options.seed = args->seed;
    options.overwrite = args->force;
    options.scene_text = text.str();
    if (!args->config.empty()) options.config = pipeline::load_config(args->config).simulate;
    const sim::SimulateSummary s = sim::simulate(scene, options);
    std::cout << fmt::format(
        "simulate: wrote {}: {} frames ({} images), route {:.1f} m over {:.1f} s, {:.1f} s wall\n",
        args->out, s.frames, s.images, s.route_length_m, s.duration_s, s.wall_s);
  });
}

}  // namespace ctxmap::app
