#pragma once
// A ROS bag, whatever holds it: an MCAP file, a rosbag2 sqlite3 directory (metadata.yaml and its
// .db3 files) or a ROS 1 .bag. Readers stream messages as raw payloads; ros_messages.hpp and
// message_decode.hpp turn the payloads of the types ctxmap reads into plain structs.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "ctxmap/bag/compression.hpp"

namespace ctxmap::bag {

enum class Storage { kMcap, kSqlite3, kRos1 };
std::string to_string(Storage storage);  // "mcap", "sqlite3", "ros1"

// How message payloads are serialized: ROS 2 CDR (XCDR1 with its 4-byte encapsulation header) or
// ROS 1's own serialization.
enum class Encoding { kCdr, kRos1 };

struct TopicInfo {
  std::string name;  // "/scan"
  // ROS 2 spelling "sensor_msgs/msg/LaserScan"; ROS 1 bags report "sensor_msgs/LaserScan".
  std::string type;
  Encoding encoding = Encoding::kCdr;
  // What the bag states ("cdr", "ros1", ...). A topic whose message_encoding is neither "cdr" nor
  // "ros1" is listed but its payloads are never decoded.
  std::string message_encoding = "cdr";
  std::string schema_encoding;  // "ros2msg", "ros1msg", or "" when the bag carries no schema
  std::string schema;           // the message definition text, "" when absent
  std::string offered_qos;      // rosbag2 offered_qos_profiles (YAML), "" when absent
  std::uint64_t message_count = 0;
  std::uint64_t bytes = 0;  // sum of payload sizes
};

struct BagSummary {
  Storage storage = Storage::kMcap;
  std::vector<std::filesystem::path> files;  // every file read (split bags: several)
  std::int64_t start_ns = 0;                 // first and last log time
  std::int64_t end_ns = 0;
  std::uint64_t message_count = 0;
  std::vector<TopicInfo> topics;  // MessageView::topic indexes this
  // False when the counts come from a scan of a bag without an index or summary (they are still
  // the counts of what could be read).
  bool indexed = true;
  std::vector<std::string> warnings;  // e.g. "bag.mcap: no summary (recorder crashed?); ..."
};

struct MessageView {
  std::size_t topic = 0;  // index into BagSummary::topics
  std::int64_t log_time_ns = 0;
  std::int64_t publish_time_ns = 0;
  std::span<const std::uint8_t> data;  // serialized payload; valid only during the callback
};

class BagReader {
 public:
  virtual ~BagReader() = default;
  virtual const BagSummary& summary() const = 0;
  // Calls visit for every message on the given topics (every topic when empty), in log-time order
  // (equal times in file order; an MCAP file without chunk indexes: file order). Stops when visit
  // returns false. Streams: memory stays bounded by a chunk (or a few), whatever the bag's length.
  // Damage met on the way (bad CRC, a truncated end) throws core::Error naming the file and
  // offset, unless the rest can be read, in which case it is added to warnings().
  virtual void read(const std::vector<std::size_t>& topics,
                    const std::function<bool(const MessageView&)>& visit) = 0;
  // Warnings from open() and from every read() so far.
  virtual std::vector<std::string> warnings() const = 0;
};

// Opens a bag by its content, never by its name: an MCAP file (magic \x89MCAP0\r\n), a ROS 1 bag
// ("#ROSBAG V2.0"), a rosbag2 directory (metadata.yaml) or a single rosbag2 .db3 file (SQLite
// header). Throws core::Error naming the path for anything else.
std::unique_ptr<BagReader> open_bag(const std::filesystem::path& path);

// The files a bag consists of, absolute and sorted: the file itself, or every file below a
// rosbag2 directory. Throws core::Error naming the path when it is neither.
std::vector<std::filesystem::path> bag_files(const std::filesystem::path& path);

struct WriterOptions {
  Storage storage = Storage::kMcap;  // kMcap or kSqlite3 (ROS 1 bags are only read)
  Compression compression = Compression::kNone;
  std::size_t chunk_bytes = 4u << 20;  // MCAP: uncompressed chunk size that closes a chunk
};

// Writes a ROS 2 bag (CDR payloads). Output appears under its name only at close(): the writer
// works on a temporary path beside it and renames, so an error never leaves half a bag.
class BagWriter {
 public:
  virtual ~BagWriter() = default;  // without close(): the temporary output is removed
  // type in ROS 2 spelling; schema the ros2msg definition (with its dependencies, MCAP style).
  // offered_qos: rosbag2 QoS YAML, "" for the default (reliable, volatile; latched topics pass
  // a transient-local profile).
  virtual std::size_t add_topic(const std::string& name, const std::string& type,
                                const std::string& schema, const std::string& offered_qos) = 0;
  virtual void write(std::size_t topic, std::int64_t log_time_ns,
                     std::span<const std::uint8_t> cdr) = 0;
  virtual void close() = 0;
};

// out: the .mcap file, or the rosbag2 directory for sqlite3 (holding metadata.yaml and
// <name>_0.db3). An existing out is an error unless overwrite.
std::unique_ptr<BagWriter> create_bag(const std::filesystem::path& out,
                                      const WriterOptions& options, bool overwrite = false);

}  // namespace ctxmap::bag
