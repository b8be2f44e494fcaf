#pragma once
// `ctxmap export-bag`: a ctxmap recording (docs/recording-format.md) as a ROS 2 bag that
// Foxglove, RViz and `ros2 bag play` replay. Topic and frame names are those of conventions.hpp;
// what each topic holds is listed in docs/ros2.md, Export.
#include <cstddef>
#include <filesystem>
#include <string>

#include "ctxmap/bag/bag.hpp"
#include "ctxmap/bag/compression.hpp"
#include "ctxmap/io/recording.hpp"

namespace ctxmap::bag {

struct ExportOptions {
  Storage storage = Storage::kMcap;  // kMcap or kSqlite3
  // MCAP: chunk compression (none, zstd, lz4); sqlite3: rosbag2 message compression (none, zstd).
  Compression compression = Compression::kNone;
  // true (--images jpeg): sensor_msgs/CompressedImage carrying the recording's image files
  // unchanged (JPEG or PNG, lossless); false (--images raw): decoded sensor_msgs/Image bgr8.
  bool jpeg_images = true;
  std::size_t chunk_bytes = 4u << 20;  // MCAP: uncompressed size that closes a chunk
};

// The command-line spellings; anything else throws core::Error naming the value and the choices.
Storage export_storage_from_string(const std::string& name);          // mcap | sqlite3
Compression export_compression_from_string(const std::string& name);  // none | zstd | lz4
bool jpeg_images_from_string(const std::string& name);                // jpeg -> true, raw -> false
// Throws core::Error for a combination no writer supports (a ROS 1 bag, lz4 in sqlite3).
void validate(const ExportOptions& options);
WriterOptions writer_options(const ExportOptions& options);

// Adds the bag's topics to writer and writes every message, in header-stamp order (the latched
// /tf_static and ground-truth strings first, at the first stamp); log time = header stamp. Does
// not close writer. Throws core::Error on a recording file that cannot be read.
void export_bag(const io::Recording& recording, BagWriter& writer, const ExportOptions& options);

// The writer of options.storage (create_mcap, create_rosbag2_sqlite) + the above + close. An
// existing out is refused unless overwrite; on any error nothing is left under out (the writer
// works on a temporary path and renames at close).
void export_bag(const io::Recording& recording, const std::filesystem::path& out,
                const ExportOptions& options, bool overwrite);

}  // namespace ctxmap::bag
