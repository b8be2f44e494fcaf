#include "ctxmap/io/recording_layout.hpp"

#include <fmt/format.h>

namespace ctxmap::io::layout {

std::string frame_stem(int index) {
  return fmt::format("{:06d}", index);
}

std::string image_path(int index, const std::string& ext) {
  return "images/" + frame_stem(index) + "." + ext;
}

std::string scan_path(const std::string& laser, int index, const std::string& format) {
  return "scans/" + laser + "/" + frame_stem(index) + (format == "csv" ? ".csv" : ".scan");
}

std::string mask_path(int index) {
  return std::string(kGtMasksDir) + "/" + frame_stem(index) + ".png";
}

std::string beams_path(const std::string& laser, int index) {
  return std::string(kGtBeamsDir) + "/" + laser + "/" + frame_stem(index) + ".beams";
}

}  // namespace ctxmap::io::layout
