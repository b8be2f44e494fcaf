#pragma once
// Writes a ROS 2 MCAP bag as `ros2 bag record` and the mcap CLI do, so indexed readers
// (@mcap/core, Foxglove, ros2 bag play) open it: Header (profile "ros2"), Schema ("ros2msg") and
// Channel ("cdr", offered_qos_profiles) records, messages in chunks of WriterOptions::chunk_bytes
// compressed per WriterOptions::compression, one MessageIndex per channel after each chunk,
// DataEnd with the data-section CRC, a summary (Schema, Channel, Statistics, ChunkIndex groups),
// SummaryOffset records and the Footer with the summary CRC. The bytes depend only on the calls
// made: no clock, no host name.
#include <filesystem>
#include <memory>

#include "ctxmap/bag/bag.hpp"

namespace ctxmap::bag {

// The profile rosbag2 states for a topic recorded with default QoS (reliable, volatile), used
// when add_topic's offered_qos is "".
const std::string& default_offered_qos();

// path: the .mcap file. It appears only at close() (written beside it under a temporary name,
// then renamed); an existing path is an error unless overwrite. Throws core::Error naming path.
std::unique_ptr<BagWriter> create_mcap(const std::filesystem::path& path,
                                       const WriterOptions& options, bool overwrite = false);

}  // namespace ctxmap::bag
