#pragma once
// How the built-in recorder renders and stores a scene. The robot, its sensors and its route are
// part of the scene file (docs/scenes.md); these are the recorder's own choices.

#include <string>

#include "ctxmap/core/config_fields.hpp"

namespace ctxmap::sim {

struct RecorderConfig {
  std::string image_format = "jpg";  // storage of RGB images
  int jpeg_quality = 92;
  std::string scan_format = "binary";
  int threads = 0;  // 0 = all hardware threads
};

template <class V>
void visit_fields(V& v, RecorderConfig& c) {
  v.choice("image_format", c.image_format, {"jpg", "png"}, "how RGB images are stored");
  v.field("jpeg_quality", c.jpeg_quality, "JPEG quality when image_format is jpg",
          core::in_range(1, 100));
  v.choice("scan_format", c.scan_format, {"binary", "csv"}, "how laser scans are stored");
  v.field("threads", c.threads, "worker threads for rendering; 0 = all hardware threads",
          core::at_least(0));
}

}  // namespace ctxmap::sim
