#pragma once
// One rosbag2 sqlite3 storage file (.db3): topics from its `topics` table (and message definitions
// from `message_definitions` when the file has it), counts, sizes and times from `messages`, and a
// streamed read in log-time order. metadata.yaml and split bags are rosbag2_reader.hpp's business.
#include <filesystem>
#include <memory>
#include <string>

#include "ctxmap/bag/bag.hpp"

namespace ctxmap::bag {

// name: what errors and BagSummary::files call the file ("" = file), e.g. the .db3.zstd that a
// temporary file was decompressed from. Payloads are returned as stored (rosbag2_reader.hpp undoes
// message-mode compression). The file is never written to, nor anything beside it.
// Throws core::Error naming the file: missing, not an SQLite database, corrupt, no `topics` or
// `messages` table, a message whose topic_id is not in `topics`.
std::unique_ptr<BagReader> open_rosbag2_db3(const std::filesystem::path& file,
                                            const std::string& name = "");

}  // namespace ctxmap::bag
