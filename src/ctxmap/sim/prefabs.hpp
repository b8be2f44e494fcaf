#pragma once
// Built-in object models for intralogistics halls, built from the same primitives a scene file can
// use. The object frame has its origin on the floor at the footprint centre, x forward, z up.

#include <optional>
#include <string>
#include <vector>

#include "ctxmap/sim/scene.hpp"

namespace ctxmap::sim {

struct PrefabModel {
  std::vector<PartSpec> parts;
  // Where an object carried on it stands; build_prefab always fills it in.
  std::optional<core::Vec3> load_point;
  int label_part = -1;  // part that gets the object's labels
  std::string label_face = "+x";
};

// scale multiplies the model's extents; color (non-zero) replaces its main colour.
// Throws core::Error listing the known names when the name is unknown.
PrefabModel build_prefab(const std::string& name, const std::array<double, 3>& scale,
                         const Rgb& color);
std::vector<std::string> prefab_names();

}  // namespace ctxmap::sim
