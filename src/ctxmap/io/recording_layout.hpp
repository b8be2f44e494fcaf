#pragma once
// Where each file of a recording lives, relative to the recording directory. The writer names
// files this way; readers follow the paths in frames.csv, so converters may use other names for
// images and scans (ground-truth masks and beams are always found by these names).

#include <filesystem>
#include <string>

namespace ctxmap::io::layout {

inline constexpr const char* kRecordingYaml = "recording.yaml";
inline constexpr const char* kFramesCsv = "frames.csv";
inline constexpr const char* kGtDir = "gt";
inline constexpr const char* kGtPosesCsv = "gt/poses.csv";
inline constexpr const char* kGtObjectsYaml = "gt/objects.yaml";
inline constexpr const char* kGtMasksDir = "gt/masks";
inline constexpr const char* kGtBeamsDir = "gt/beams";

// Six digits, zero padded ("000123"); more digits from frame 1000000 on.
std::string frame_stem(int index);
// images/000123.<ext>, ext = jpg | png
std::string image_path(int index, const std::string& ext);
// scans/<laser>/000123.scan (format binary) or .csv (format csv)
std::string scan_path(const std::string& laser, int index, const std::string& format);
// gt/masks/000123.png
std::string mask_path(int index);
// gt/beams/<laser>/000123.beams
std::string beams_path(const std::string& laser, int index);

}  // namespace ctxmap::io::layout
