#pragma once
// rosbag2 bags: a bag directory (metadata.yaml and the storage files it lists, sqlite3 or MCAP,
// split bags included, zstd message or file compression) or a single .db3 without metadata.yaml.
#include <filesystem>
#include <functional>
#include <memory>

#include "ctxmap/bag/bag.hpp"

namespace ctxmap::bag {

using OpenMcapFile = std::function<std::unique_ptr<BagReader>(const std::filesystem::path&)>;

// path: a directory holding metadata.yaml, or one SQLite file (topics and counts from its
// tables). A directory whose storage_identifier is "mcap" opens each listed file with
// open_mcap_file (which may be empty when only sqlite3 bags are expected: an MCAP bag then throws).
// Counts, sizes and times in summary() come from the data; where metadata.yaml says otherwise a
// warning says so. Topics metadata.yaml lists that the data lacks are listed with count 0.
// File compression: every file is decompressed to a temporary directory (under the system temp
// directory) first, removed when the reader is destroyed. Errors: core::Error naming
// metadata.yaml (line, key) or the storage file at fault.
std::unique_ptr<BagReader> open_rosbag2(const std::filesystem::path& path,
                                        OpenMcapFile open_mcap_file);

}  // namespace ctxmap::bag
