#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "commands.hpp"
#include "ctxmap/bag/export.hpp"
#include "ctxmap/core/error.hpp"
#include "ctxmap/io/atomic_write.hpp"
#include "ctxmap/io/recording.hpp"
#include "ctxmap/pipeline/config.hpp"
#include "ctxmap/sim/recorder.hpp"
#include "ctxmap/sim/scene.hpp"

namespace ctxmap::app {
namespace {

namespace fs = std::filesystem;

// The recording behind `simulate --bag` without --out: removed however the command ends.
class TemporaryRecording {
 public:
  explicit TemporaryRecording(const fs::path& bag) : path_(io::sibling_temp_path(bag, "rec")) {}
  ~TemporaryRecording() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TemporaryRecording(const TemporaryRecording&) = delete;
  TemporaryRecording& operator=(const TemporaryRecording&) = delete;
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

}  // namespace

void register_simulate(CLI::App& app) {
  struct Args {
    std::string scene, out, config, bag;
    BagOptionArgs bag_options;
    std::uint64_t seed = 0;
    bool force = false;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = app.add_subcommand(
      "simulate",
      "Record a scene with the built-in simulator (images, two lasers, odometry, ground truth)");
  cmd->add_option("--scene", args->scene, "scene file (YAML, docs/scenes.md)")->required();
  cmd->add_option("--out", args->out, "recording directory to create");
  cmd->add_option("--bag", args->bag,
                  "also (or, without --out, only) write the recording as a ROS 2 bag, as "
                  "export-bag does; without --out the recording is simulated into a temporary "
                  "directory beside the bag and removed");
  auto* seed = cmd->add_option("--seed", args->seed, "noise seed (default: the scene's)");
  cmd->add_option("--config", args->config, "pipeline configuration (its simulate section)");
  add_bag_options(*cmd, args->bag_options);
  cmd->add_flag("--force", args->force, "replace an existing output directory (and bag)");
  cmd->callback([args, seed] {
    if (args->out.empty() && args->bag.empty())
      throw core::Error("give --out (a recording), --bag (a ROS 2 bag) or both");
    // Bad bag options and an existing bag fail before minutes of simulation, not after.
    const bag::ExportOptions bag_options = args->bag_options.parse();
    std::error_code ec;
    if (!args->bag.empty() && !args->force && fs::exists(fs::symlink_status(args->bag, ec)))
      throw core::Error("already exists (pass --force to replace it)", {args->bag, 0, ""});
    std::ifstream in(args->scene);
    if (!in) throw core::Error("cannot open scene file", {args->scene, 0, ""});
    std::stringstream text;
    text << in.rdbuf();
    const sim::Scene scene = sim::parse_scene(text.str(), args->scene);
    std::optional<TemporaryRecording> temporary;
    if (args->out.empty()) temporary.emplace(args->bag);
    sim::SimulateOptions options;
    options.out = temporary ? temporary->path() : fs::path(args->out);
    if (seed->count() > 0) options.seed = args->seed;
    options.overwrite = args->force;
    options.scene_text = text.str();
    if (!args->config.empty()) options.config = pipeline::load_config(args->config).simulate;
    const sim::SimulateSummary s = sim::simulate(scene, options);
    if (!args->out.empty())
      std::cout << fmt::format(
          "simulate: wrote {}: {} frames ({} images), route {:.1f} m over {:.1f} s, {:.1f} s "
          "wall\n",
          args->out, s.frames, s.images, s.route_length_m, s.duration_s, s.wall_s);
    if (args->bag.empty()) return;
    bag::export_bag(io::Recording::open(options.out), args->bag, bag_options, args->force);
    std::cout << fmt::format(
        "simulate: wrote bag {} ({}): {} frames ({} images), route {:.1f} m over {:.1f} s, {} "
        "bytes\n",
        args->bag, args->bag_options.storage, s.frames, s.images, s.route_length_m, s.duration_s,
        bag_bytes(args->bag));
  });
}

}  // namespace ctxmap::app
