#pragma once
// Reading image files of a recording (PNG and JPEG) so that a damaged file is an error naming it.
// Decoders are lenient: libjpeg fills a truncated JPEG with grey and only prints "Premature end of
// JPEG file" on stderr, so a cut-off image would otherwise reach the stages as valid data.

#include <filesystem>
#include <opencv2/core.hpp>
#include <string>
#include <string_view>

namespace ctxmap::io {

// Throws core::Error naming `name` unless `bytes` hold a complete PNG (every chunk through IEND) or
// JPEG (its segments and entropy-coded data through the end-of-image marker). Checks structure
// only, not pixels or checksums.
void check_image_complete(std::string_view bytes, const std::string& name);

// Reads, checks (check_image_complete) and decodes an image file with cv::imdecode flags
// (cv::IMREAD_COLOR, cv::IMREAD_UNCHANGED, ...). Throws core::Error naming the file.
cv::Mat read_image_file(const std::filesystem::path& path, int flags);

}  // namespace ctxmap::io
