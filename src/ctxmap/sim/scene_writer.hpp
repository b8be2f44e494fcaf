#pragma once
// Writes a scene back as the YAML the scene reader takes (docs/scenes.md): one line per object,
// wall, marking and waypoint, only the fields that differ from their defaults, numbers in their
// shortest exact form, so reading the text gives the same scene again.

#include <string>

#include "ctxmap/sim/scene.hpp"

namespace ctxmap::sim {

// `header` (may be empty) is written as comment lines at the top.
std::string write_scene_yaml(const Scene& scene, const std::string& header = "");

}  // namespace ctxmap::sim
