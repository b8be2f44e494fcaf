#pragma once
// The chunk and message compressions of ROS 2 bags: MCAP chunks ("", "zstd", "lz4" = the LZ4
// frame format) and rosbag2's zstd message/file compression.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace ctxmap::bag {

enum class Compression { kNone, kZstd, kLz4 };

std::string to_string(Compression compression);  // "" | "zstd" | "lz4" (MCAP's names)
// "", "none" -> kNone, "zstd", "lz4"; anything else throws core::Error naming it.
Compression compression_from_string(const std::string& name);

std::vector<std::uint8_t> compress(Compression compression, std::span<const std::uint8_t> data);
// expected_size: the decompressed size the container states. A stream that is damaged, or does
// not decompress to exactly expected_size bytes, throws core::Error (what: "zstd: ...").
std::vector<std::uint8_t> decompress(Compression compression, std::span<const std::uint8_t> data,
                                     std::uint64_t expected_size);
// For rosbag2 zstd files/messages, whose decompressed size is not stored beside them: the size
// from the zstd frame header when present, else streamed. max_size bounds memory on bad input.
std::vector<std::uint8_t> zstd_decompress_unknown_size(std::span<const std::uint8_t> data,
                                                       std::uint64_t max_size);

}  // namespace ctxmap::bag
