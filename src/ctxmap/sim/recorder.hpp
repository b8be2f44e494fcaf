#pragma once
// `ctxmap simulate`: drives the robot along the scene's route and writes a recording with ground
// truth for every stage (poses, objects, per-pixel instance masks, per-beam instance ids).

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "ctxmap/core/calibration.hpp"
#include "ctxmap/io/recording.hpp"
#include "ctxmap/sim/recorder_config.hpp"
#include "ctxmap/sim/scene.hpp"
#include "ctxmap/sim/world.hpp"

namespace ctxmap::sim {

struct SimulateOptions {
  std::filesystem::path out;
  std::optional<std::uint64_t> seed;  // overrides the scene's seed
  bool overwrite = false;
  RecorderConfig config;
  std::string scene_text;  // stored as gt/scene.yaml so the recording documents its own world
};

struct SimulateSummary {
  int frames = 0;
  int images = 0;
  double route_length_m = 0.0;
  double duration_s = 0.0;
  double wall_s = 0.0;
};

// The calibration the simulated robot reports (exact: the simulator has no calibration error).
core::Calibration simulated_calibration(const RobotSpec& robot);
// Ground-truth objects as written to gt/objects.yaml.
std::vector<io::GtObject> ground_truth_objects(const World& world);

SimulateSummary simulate(const Scene& scene, const SimulateOptions& options);

}  // namespace ctxmap::sim
