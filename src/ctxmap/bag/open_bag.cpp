#include <algorithm>
#include <array>
#include <cstring>
#include <fstream>

#include "ctxmap/bag/bag.hpp"
#include "ctxmap/bag/mcap_reader.hpp"
#include "ctxmap/bag/mcap_writer.hpp"
#include "ctxmap/bag/ros1_bag.hpp"
#include "ctxmap/bag/rosbag2_reader.hpp"
#include "ctxmap/bag/rosbag2_writer.hpp"
#include "ctxmap/core/error.hpp"

namespace ctxmap::bag {

namespace fs = std::filesystem;

namespace {

bool starts_with(const std::array<char, 16>& head, std::size_t n, const char* magic,
                 std::size_t magic_size) {
  return n >= magic_size && std::memcmp(head.data(), magic, magic_size) == 0;
}

}  // namespace

std::unique_ptr<BagReader> open_bag(const fs::path& path) {
  std::error_code ec;
  if (fs::is_directory(path, ec)) {
    if (!fs::exists(path / "metadata.yaml", ec))
      throw core::Error("is a directory without metadata.yaml, not a rosbag2 bag",
                        {path.string(), 0, ""});
    return open_rosbag2(path, [](const fs::path& file) { return open_mcap(file); });
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw core::Error("cannot open the bag", {path.string(), 0, ""});
  std::array<char, 16> head{};
  in.read(head.data(), head.size());
  const auto n = static_cast<std::size_t>(in.gcount());
  // The storage is told by the content: a renamed or extension-less bag opens all the same.
  if (starts_with(head, n, "\x89MCAP0\r\n", 8)) return open_mcap(path);
  if (starts_with(head, n, "#ROSBAG V2.0\n", 13)) return open_ros1_bag(path);
  if (starts_with(head, n, "#ROSBAG V", 9))
    throw core::Error("a ROS 1 bag of a format other than 2.0 (ctxmap reads 2.0)",
                      {path.string(), 0, ""});
  if (starts_with(head, n, "SQLite format 3\0", 16))
    return open_rosbag2(path, [](const fs::path& file) { return open_mcap(file); });
  throw core::Error(
      "not a bag: neither MCAP, a ROS 1 bag (#ROSBAG V2.0), a rosbag2 .db3 (SQLite) nor a "
      "rosbag2 directory",
      {path.string(), 0, ""});
}

std::vector<fs::path> bag_files(const fs::path& bag) {
  std::error_code ec;
  if (!fs::is_directory(bag, ec)) {
    if (!fs::is_regular_file(bag, ec))
      throw core::Error("no such bag (expected a file or a rosbag2 directory)",
                        {bag.string(), 0, ""});
    return {fs::absolute(bag)};
  }
  std::vector<fs::path> files;
  for (const auto& entry : fs::recursive_directory_iterator(bag))
    if (entry.is_regular_file()) files.push_back(fs::absolute(entry.path()));
  std::sort(files.begin(), files.end());
  return files;
}

std::unique_ptr<BagWriter> create_bag(const fs::path& out, const WriterOptions& options,
                                      bool overwrite) {
  switch (options.storage) {
    case Storage::kMcap:
      return create_mcap(out, options, overwrite);
    case Storage::kSqlite3:
      return create_rosbag2_sqlite(out, options, overwrite);
    case Storage::kRos1:
      break;
  }
  throw core::Error("ctxmap reads ROS 1 bags but writes ROS 2 bags only (mcap or sqlite3)",
                    {out.string(), 0, ""});
}

}  // namespace ctxmap::bag
