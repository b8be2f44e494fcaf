#pragma once
// Writes a rosbag2 sqlite3 bag as rosbag2 of Jazzy does: the directory `dir` holding
// `<dirname>_0.db3` (schema, metadata, topics, message_definitions and messages tables, the
// timestamp index) and metadata.yaml (version 8), playable with `ros2 bag play dir`.
#include <filesystem>
#include <memory>

#include "ctxmap/bag/bag.hpp"

namespace ctxmap::bag {

// The ROS distribution the written bags claim (schema table, metadata.yaml ros_distro): the
// rosbag2 whose sqlite3 layout they follow.
inline constexpr const char* kRosbag2WrittenDistro = "jazzy";

// options.compression: kNone, or kZstd as rosbag2's `--compression-mode message
// --compression-format zstd` (each payload one zstd frame). kLz4 throws core::Error: rosbag2 has
// no lz4 compressor. The bag is written under a temporary name beside dir and renamed at close();
// an existing dir is an error (core::Error naming it) unless overwrite. Equal input gives
// byte-identical files.
std::unique_ptr<BagWriter> create_rosbag2_sqlite(const std::filesystem::path& dir,
                                                 const WriterOptions& options, bool overwrite);

}  // namespace ctxmap::bag
