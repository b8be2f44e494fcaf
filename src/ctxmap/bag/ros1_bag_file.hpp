#pragma once
// A ROS 1 bag (format 2.0) read through Debian's librosbag (rosbag::Bag and rosbag::View), behind
// a C++17 interface without ROS types, so that C++20 code (open_ros1_bag.cpp) can use it without
// the ROS 1 headers. Errors from librosbag (a corrupt, truncated or unindexed bag) are thrown as
// core::Error naming the file.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace ctxmap::bag::ros1 {

// One topic of the bag; its connections (one per publisher) are merged.
struct Ros1Topic {
  std::string name;                    // "/scan"
  std::string datatype;                // "sensor_msgs/LaserScan"
  std::string md5sum;                  // of the message definition, as the connection header states
  std::string message_definition;      // the full text (with dependencies), from the connection
  std::vector<std::string> callerids;  // the publishing nodes, as recorded
  bool latching = false;               // any connection latched (/tf_static)
  std::uint64_t message_count = 0;
  std::uint64_t bytes = 0;  // sum of the payload sizes
};

// Called per message: topic indexes Ros1BagFile::topics(); data is valid only during the call.
// Returning false stops the iteration.
using Ros1Visit = std::function<bool(std::size_t topic, std::int64_t time_ns,
                                     const std::uint8_t* data, std::size_t size)>;

class Ros1BagFile {
 public:
  // Opens and reads the index (counts, sizes, times); throws core::Error naming the file. A bag
  // whose recorder did not close it has no index: the error says that `rosbag reindex` fixes it
  // (librosbag reindexes only by writing the file, which a reader must not do).
  explicit Ros1BagFile(const std::string& path);
  ~Ros1BagFile();
  Ros1BagFile(const Ros1BagFile&) = delete;
  Ros1BagFile& operator=(const Ros1BagFile&) = delete;

  const std::string& path() const;
  const std::vector<Ros1Topic>& topics() const;
  std::uint64_t message_count() const;
  std::int64_t start_ns() const;  // first and last receive time; 0 for an empty bag
  std::int64_t end_ns() const;

  // The messages on the given topics (all when empty), in receive-time order, one at a time:
  // memory holds one chunk and one message, whatever the bag's length.
  void for_each_message(const std::vector<std::size_t>& topics, const Ros1Visit& visit);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ctxmap::bag::ros1
