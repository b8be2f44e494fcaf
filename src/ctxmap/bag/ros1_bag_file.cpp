// C++17 (cmake/ctxmap_ros1.cmake): includes librosbag.
#include "ctxmap/bag/ros1_bag_file.hpp"

#include <rosbag/bag.h>
#include <rosbag/exceptions.h>
#include <rosbag/view.h>

#include <algorithm>
#include <fstream>
#include <unordered_map>

#include "ctxmap/core/error.hpp"

namespace ctxmap::bag::ros1 {
namespace {

// librosbag copies each payload into stream.advance(size); this stream hands it a reused buffer,
// so reading a message neither allocates per message nor reads its record header twice.
class PayloadStream {
 public:
  explicit PayloadStream(std::vector<std::uint8_t>& buffer) : buffer_(buffer) {}
  std::uint8_t* advance(std::uint32_t size) {
    // A corrupt record header can claim any size; no single ROS 1 message needs a GiB.
    if (size > kMaxPayload)
      throw rosbag::BagFormatException("message record claims " + std::to_string(size) + " bytes");
    buffer_.resize(size);
    return buffer_.data();
  }

 private:
  static constexpr std::uint32_t kMaxPayload = 1u << 30;
  std::vector<std::uint8_t>& buffer_;
};

std::string header_field(const rosbag::ConnectionInfo& connection, const std::string& key) {
  if (!connection.header) return "";
  const auto it = connection.header->find(key);
  return it == connection.header->end() ? "" : it->second;
}

// One line, whatever librosbag's message holds.
[[noreturn]] void rethrow_as_error(const std::string& path, const std::exception& e) {
  std::string what = e.what();
  std::replace(what.begin(), what.end(), '\n', ' ');
  if (what.rfind("Error reading from file", 0) == 0) what += " (the file ends early: truncated?)";
  throw core::Error("ROS 1 bag: " + what, core::ErrorLocation{path, 0, ""});
}

}  // namespace

struct Ros1BagFile::Impl {
  std::string path;
  rosbag::Bag bag;
  std::vector<Ros1Topic> topics;
  std::unordered_map<std::string, std::size_t> topic_index;
  std::uint64_t message_count = 0;
  std::int64_t start_ns = 0, end_ns = 0;
  std::vector<std::uint8_t> buffer;

  void open();
  void add_connection(const rosbag::ConnectionInfo& connection);
};

void Ros1BagFile::Impl::add_connection(const rosbag::ConnectionInfo& connection) {
  auto [it, inserted] = topic_index.emplace(connection.topic, topics.size());
  if (inserted) {
    Ros1Topic topic;
    topic.name = connection.topic;
    topic.datatype = connection.datatype;
    topic.md5sum = connection.md5sum;
    topic.message_definition = connection.msg_def;
    topics.push_back(std::move(topic));
  }
  Ros1Topic& topic = topics[it->second];
  if (topic.datatype != connection.datatype)
    throw core::Error(
        "ROS 1 bag: topic carries both " + topic.datatype + " and " + connection.datatype,
        core::ErrorLocation{path, 0, topic.name});
  const std::string callerid = header_field(connection, "callerid");
  if (!callerid.empty()) topic.callerids.push_back(callerid);
  if (header_field(connection, "latching") == "1") topic.latching = true;
}

// librosbag also reads the 1.x formats, trusting their length fields; only 2.0 is accepted here.
void check_version_line(const std::string& path) {
  static const std::string kMagic = "#ROSBAG V2.0\n";
  std::ifstream in(path, std::ios::binary);
  std::string line(kMagic.size(), '\0');
  in.read(line.data(), static_cast<std::streamsize>(line.size()));
  if (!in) throw core::Error("not a ROS 1 bag (too short for its version line)", {path, 0, ""});
  if (line != kMagic) {
    line = line.substr(0, line.find('\n'));
    for (char& c : line)
      if (c < 0x20 || c > 0x7e) c = '?';
    throw core::Error("not a ROS 1 bag of format 2.0 (starts with \"" + line + "\")",
                      {path, 0, ""});
  }
}

void Ros1BagFile::Impl::open() {
  check_version_line(path);
  try {
    bag.open(path, rosbag::bagmode::Read);
  } catch (const rosbag::BagUnindexedException&) {
    throw core::Error("ROS 1 bag has no index (its recorder did not close it); `rosbag reindex " +
                          path + "` rebuilds it",
                      core::ErrorLocation{path, 0, ""});
  }
  rosbag::View view(bag);
  for (const rosbag::ConnectionInfo* connection : view.getConnections())
    add_connection(*connection);
  // One pass over the index for counts and times, reading each record header for its size.
  for (const rosbag::MessageInstance& m : view) {
    Ros1Topic& topic = topics[topic_index.at(m.getTopic())];
    ++topic.message_count;
    topic.bytes += m.size();
    ++message_count;
  }
  if (message_count > 0) {
    start_ns = static_cast<std::int64_t>(view.getBeginTime().toNSec());
    end_ns = static_cast<std::int64_t>(view.getEndTime().toNSec());
  }
}

Ros1BagFile::Ros1BagFile(const std::string& path) : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  try {
    impl_->open();
  } catch (const core::Error&) {
    throw;
  } catch (const std::exception& e) {
    rethrow_as_error(path, e);
  }
}

Ros1BagFile::~Ros1BagFile() = default;

const std::string& Ros1BagFile::path() const {
  return impl_->path;
}
const std::vector<Ros1Topic>& Ros1BagFile::topics() const {
  return impl_->topics;
}
std::uint64_t Ros1BagFile::message_count() const {
  return impl_->message_count;
}
std::int64_t Ros1BagFile::start_ns() const {
  return impl_->start_ns;
}
std::int64_t Ros1BagFile::end_ns() const {
  return impl_->end_ns;
}

void Ros1BagFile::for_each_message(const std::vector<std::size_t>& topics, const Ros1Visit& visit) {
  std::vector<std::string> names;
  for (const std::size_t t : topics) {
    if (t >= impl_->topics.size())
      throw core::Error("ROS 1 bag has no topic #" + std::to_string(t),
                        core::ErrorLocation{impl_->path, 0, ""});
    names.push_back(impl_->topics[t].name);
  }
  try {
    const auto view = names.empty()
                          ? std::make_unique<rosbag::View>(impl_->bag)
                          : std::make_unique<rosbag::View>(impl_->bag, rosbag::TopicQuery(names));
    PayloadStream stream(impl_->buffer);
    for (const rosbag::MessageInstance& m : *view) {
      impl_->buffer.clear();  // an empty payload never calls advance()
      m.write(stream);
      const std::size_t topic = impl_->topic_index.at(m.getTopic());
      if (!visit(topic, static_cast<std::int64_t>(m.getTime().toNSec()), impl_->buffer.data(),
                 impl_->buffer.size()))
        return;
    }
  } catch (const ros::Exception& e) {  // rosbag::BagException and its kin
    rethrow_as_error(impl_->path, e);
  }
}

}  // namespace ctxmap::bag::ros1
