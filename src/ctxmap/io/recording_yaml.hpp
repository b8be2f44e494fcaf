#pragma once
// recording.yaml and gt/objects.yaml: reading (schema-checked, errors name file:line:field),
// validation shared by reader and writer, and byte-deterministic writing.

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "ctxmap/io/recording.hpp"
#include "ctxmap/io/recording_limits.hpp"

namespace ctxmap::io {

inline constexpr const char* kRecordingFormatName = "ctxmap-recording";

// Called with the dotted path of the offending field ("calibration.lasers[1].range_max") and a
// message; must throw.
using FieldFailure = std::function<void(const std::string& field, const std::string& message)>;

// The checks Recording::open and RecordingWriter both apply: sizes and focal lengths positive,
// every laser has beams, range_max > range_min >= 0, laser names unique and usable as directory
// names, known storage formats, jpeg_quality 1..100, every number within kMaxMagnitude, angles
// within one turn, at most kMaxBeams beams, images at most kMaxImageSide wide and high.
void validate_recording_info(const RecordingInfo& info, const FieldFailure& fail);
// Ids in 1..65535 and unique, carriers refer to another listed object, box sizes >= 0, poses and
// boxes within kMaxMagnitude.
void validate_objects(const std::vector<GtObject>& objects, const FieldFailure& fail);

// A laser name becomes a directory (scans/<name>/) and a CSV column (scan_<name>), so only
// [A-Za-z0-9_.-] is allowed, not starting with '.'.
bool is_valid_laser_name(const std::string& name);

RecordingInfo read_recording_yaml(const std::filesystem::path& file);
std::string write_recording_yaml(const RecordingInfo& info);

std::vector<GtObject> read_objects_yaml(const std::filesystem::path& file);
std::string write_objects_yaml(const std::vector<GtObject>& objects);

}  // namespace ctxmap::io
