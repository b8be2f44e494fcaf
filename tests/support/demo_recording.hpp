#pragma once
// The demo hall recording shared by tests: ctest records it once (fixture record_demo_hall) and
// passes its path in CTXMAP_DEMO_RECORDING; a test program run by hand records a private copy.

#include <cstdlib>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "ctxmap/sim/recorder.hpp"
#include "ctxmap/sim/scene.hpp"

namespace ctxmap::testing {

inline std::string demo_scene_path() {
  return CTXMAP_SOURCE_DIR "/scenes/demo_hall.yaml";
}

// Records a scene of scenes/ into a private temporary directory, removed at exit: for small scenes
// a test needs whole (the demo hall is shared through ctest's fixture instead).
inline std::filesystem::path private_recording(const std::string& scene_file) {
  std::random_device rd;
  const auto dir = std::filesystem::temp_directory_path() /
                   ("ctxmap-test-" + std::to_string(rd()) + std::to_string(rd()));
  sim::SimulateOptions o;
  o.out = dir;
  sim::simulate(sim::load_scene(CTXMAP_SOURCE_DIR "/scenes/" + scene_file), o);
  static std::vector<std::filesystem::path> made;
  static struct Cleanup {
    ~Cleanup() {
      std::error_code ec;
      for (const auto& p : made) std::filesystem::remove_all(p, ec);
    }
  } cleanup;
  made.push_back(dir);
  return dir;
}

inline std::filesystem::path demo_recording() {
  static const std::filesystem::path path = [] {
    if (const char* env = std::getenv("CTXMAP_DEMO_RECORDING");
        env && std::filesystem::exists(std::filesystem::path(env) / "recording.yaml"))
      return std::filesystem::path(env);
    std::random_device rd;
    const auto dir = std::filesystem::temp_directory_path() /
                     ("ctxmap-test-demo-" + std::to_string(rd()) + std::to_string(rd()));
    sim::SimulateOptions o;
    o.out = dir;
    sim::simulate(sim::load_scene(demo_scene_path()), o);
    // Removed at exit: the copy is private to this process.
    static struct Cleanup {
      std::filesystem::path p;
      ~Cleanup() {
        std::error_code ec;
        std::filesystem::remove_all(p, ec);
      }
    } cleanup{dir};
    return dir;
  }();
  return path;
}

}  // namespace ctxmap::testing
