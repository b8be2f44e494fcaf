#pragma once
// metadata.yaml of a rosbag2 bag directory (key rosbag2_bagfile_information), as rosbag2 has
// written it from version 1 (Dashing) to 9 (Kilted). Keys a version did not have yet are optional
// here; keys newer than this parser are ignored, so a bag from a later rosbag2 still opens.
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace ctxmap::bag {

// What rosbag2 of Jazzy writes: version 8 (9 adds only the QoS policies as words, which Jazzy's
// reader cannot parse, so writing 8 keeps the bags playable on both).
inline constexpr int kRosbag2MetadataVersion = 8;
inline constexpr int kRosbag2MaxMetadataVersion = 9;

struct Rosbag2TopicMetadata {
  std::string name;
  std::string type;                   // "sensor_msgs/msg/LaserScan"
  std::string serialization_format;   // "cdr"
  std::string offered_qos_profiles;   // YAML text, as stored (a string since version 4)
  std::string type_description_hash;  // version 7 and later; "" when absent
  std::uint64_t message_count = 0;
};

struct Rosbag2FileInfo {
  std::string path;  // relative to the bag directory
  std::int64_t starting_time_ns = 0;
  std::int64_t duration_ns = 0;
  std::uint64_t message_count = 0;
};

struct Rosbag2Metadata {
  int version = kRosbag2MetadataVersion;
  std::string storage_identifier;  // "sqlite3" or "mcap"
  std::int64_t duration_ns = 0;
  std::int64_t starting_time_ns = 0;
  std::uint64_t message_count = 0;
  std::vector<Rosbag2TopicMetadata> topics;  // topics_with_message_count
  std::string compression_format;            // "" or "zstd"
  std::string compression_mode;              // "", "NONE", "MESSAGE" or "FILE" (any case)
  std::vector<std::string> relative_file_paths;
  std::vector<Rosbag2FileInfo> files;  // version 5 and later
  std::map<std::string, std::string> custom_data;
  std::string ros_distro;  // version 8 and later
};

// Parses the text of a metadata.yaml; source names the file in errors. Any problem (YAML syntax,
// a missing required key, a value of the wrong type or out of range, a version outside 1..9)
// throws core::Error with the file, the line and the dotted key.
Rosbag2Metadata parse_rosbag2_metadata(const std::string& text, const std::string& source);
Rosbag2Metadata read_rosbag2_metadata(const std::filesystem::path& file);

// The YAML text rosbag2 writes for this metadata (always version kRosbag2MetadataVersion's keys,
// in rosbag2's order), deterministic for equal input. root_key false gives the mapping without
// the rosbag2_bagfile_information key, as the sqlite3 storage keeps it in its metadata table.
std::string format_rosbag2_metadata(const Rosbag2Metadata& metadata, bool root_key = true);

}  // namespace ctxmap::bag
