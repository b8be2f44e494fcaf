#pragma once
// Occupancy maps in the ROS map_server / nav2 map_server format: a YAML file
//
//   image: map.pgm            # relative to the YAML file (or absolute)
//   mode: trinary             # trinary | scale | raw
//   resolution: 0.05          # [m/pixel]
//   origin: [x, y, yaw]       # pose of the image's lower-left pixel corner in the map frame
//   negate: 0
//   occupied_thresh: 0.65
//   free_thresh: 0.196
//
// and an 8-bit greyscale image whose row 0 is the top of the map (highest y). In trinary mode
// 0 = occupied, 254 = free, 205 = unknown.

#include <filesystem>
#include <opencv2/core.hpp>
#include <string>

#include "ctxmap/core/geometry.hpp"

namespace ctxmap::io {

struct MapServerMap {
  std::string image_file;  // as written in the YAML: relative to the YAML's directory or absolute
  double resolution = 0.05;
  core::Vec3 origin = core::Vec3::Zero();  // x [m], y [m], yaw [rad]
  bool negate = false;
  double occupied_thresh = 0.65;
  double free_thresh = 0.196;
  std::string mode = "trinary";
  cv::Mat image;  // 8UC1, row 0 = top
};

// Writes the image as binary PGM (P5) to pgm_path and the YAML to yaml_path, each atomically, the
// image first so the YAML never names an incomplete image. map.image_file is ignored: the YAML
// refers to pgm_path relative to the YAML's directory. Throws core::Error naming the file or field.
void write_map_server(const std::filesystem::path& yaml_path, const std::filesystem::path& pgm_path,
                      const MapServerMap& map);

// Reads the YAML and its image (binary PGM, or anything OpenCV decodes, e.g. PNG; colour images are
// averaged to grey as map_server does). Every error names the file and, where it applies, the line
// and field.
MapServerMap read_map_server(const std::filesystem::path& yaml_path);

// PGM (P5, 8-bit) encoding and decoding; decode errors name `file` and the header field.
std::string encode_pgm(const cv::Mat& image);
cv::Mat decode_pgm(const std::string& bytes, const std::string& file);

}  // namespace ctxmap::io
