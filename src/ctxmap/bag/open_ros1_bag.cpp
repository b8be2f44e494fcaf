// C++20: the name keeps this file out of the C++17 ros1_*.cpp glob (cmake/ctxmap_ros1.cmake).
#include <utility>

#include "ctxmap/bag/ros1_bag.hpp"
#include "ctxmap/bag/ros1_bag_file.hpp"
#include "ctxmap/core/error.hpp"

namespace ctxmap::bag {
namespace {

TopicInfo to_topic_info(const ros1::Ros1Topic& topic) {
  TopicInfo info;
  info.name = topic.name;
  info.type = topic.datatype;
  info.encoding = Encoding::kRos1;
  info.message_encoding = "ros1";
  info.schema_encoding = "ros1msg";
  info.schema = topic.message_definition;
  info.message_count = topic.message_count;
  info.bytes = topic.bytes;
  return info;
}

class Ros1BagReader : public BagReader {
 public:
  explicit Ros1BagReader(const std::filesystem::path& path) : file_(path.string()) {
    summary_.storage = Storage::kRos1;
    summary_.files = {path};
    summary_.start_ns = file_.start_ns();
    summary_.end_ns = file_.end_ns();
    summary_.message_count = file_.message_count();
    for (const ros1::Ros1Topic& topic : file_.topics())
      summary_.topics.push_back(to_topic_info(topic));
  }

  const BagSummary& summary() const override { return summary_; }

  void read(const std::vector<std::size_t>& topics,
            const std::function<bool(const MessageView&)>& visit) override {
    file_.for_each_message(topics, [&](std::size_t topic, std::int64_t time_ns,
                                       const std::uint8_t* data, std::size_t size) {
      MessageView view;
      view.topic = topic;
      view.log_time_ns = time_ns;
      // ROS 1 bags record one time per message, when the recorder received it.
      view.publish_time_ns = time_ns;
      view.data = std::span<const std::uint8_t>(data, size);
      return visit(view);
    });
  }

  std::vector<std::string> warnings() const override { return summary_.warnings; }

 private:
  ros1::Ros1BagFile file_;
  BagSummary summary_;
};

}  // namespace

std::unique_ptr<BagReader> open_ros1_bag(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw core::Error(std::filesystem::exists(path, ec) ? "not a file, expected a ROS 1 bag"
                                                        : "no such ROS 1 bag",
                      core::ErrorLocation{path.string(), 0, ""});
  return std::make_unique<Ros1BagReader>(path);
}

}  // namespace ctxmap::bag
