#pragma once
// `ctxmap bag info`: what a bag holds, in the manner of `ros2 bag info` (storage, files, size,
// duration, start and end, message count, per topic type, count, rate, bytes, serialization),
// then which topics an import would use for each role and why, or what stops it.
#include <string>
#include <vector>

#include "ctxmap/bag/bag.hpp"
#include "ctxmap/bag/import_config.hpp"

namespace ctxmap::bag {

std::string bag_info_text(const BagSummary& bag, const std::vector<std::string>& warnings,
                          const ImportConfig& config);

// "2026-12-16T12:00:00.123456789Z" (UTC) for nanoseconds since the epoch.
std::string iso_time(std::int64_t ns);
// "1.5 KiB", "12.0 MiB".
std::string human_bytes(std::uint64_t bytes);

}  // namespace ctxmap::bag
