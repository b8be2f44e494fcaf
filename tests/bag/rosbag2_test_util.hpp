#pragma once
// Shared pieces of the rosbag2 tests: where the real bags are, reading a whole bag into plain
// values, and an in-memory BagReader standing in for the MCAP reader of another module.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>
#include <vector>

#include "ctxmap/bag/bag.hpp"

namespace ctxmap::bag::test {

namespace fs = std::filesystem;

inline fs::path shared_rosbag2_dir() {
  return fs::path(CTXMAP_SHARED_DATA_DIR) / "rosbag2";
}

#define CTXMAP_REQUIRE_SHARED_ROSBAG2()                                                \
  do {                                                                                 \
    if (!std::filesystem::is_directory(::ctxmap::bag::test::shared_rosbag2_dir()))     \
      GTEST_SKIP() << "no real bags at " << ::ctxmap::bag::test::shared_rosbag2_dir(); \
  } while (0)

struct Message {
  std::string topic;
  std::int64_t log_time_ns = 0;
  std::vector<std::uint8_t> data;
  bool operator==(const Message&) const = default;
};

inline std::vector<Message> read_all(BagReader& reader,
                                     const std::vector<std::size_t>& topics = {}) {
  std::vector<Message> out;
  reader.read(topics, [&](const MessageView& m) {
    out.push_back({reader.summary().topics.at(m.topic).name, m.log_time_ns,
                   std::vector<std::uint8_t>(m.data.begin(), m.data.end())});
    return true;
  });
  return out;
}

inline const TopicInfo* find_topic(const BagSummary& s, const std::string& name) {
  for (const auto& t : s.topics)
    if (t.name == name) return &t;
  return nullptr;
}

inline std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline void spit(const fs::path& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out << bytes;
}

inline std::vector<std::uint8_t> bytes_of(const std::string& s) {
  return {s.begin(), s.end()};
}

// Messages held in memory, as a BagReader: what open_rosbag2 gets from open_mcap_file in tests.
class VectorReader final : public BagReader {
 public:
  VectorReader(std::vector<TopicInfo> topics, std::vector<std::pair<std::size_t, Message>> messages,
               fs::path file) {
    summary_.storage = Storage::kMcap;
    summary_.files = {file};
    summary_.topics = std::move(topics);
    messages_ = std::move(messages);
    for (const auto& [t, m] : messages_) {
      summary_.topics[t].message_count++;
      summary_.topics[t].bytes += m.data.size();
      if (summary_.message_count++ == 0) summary_.start_ns = summary_.end_ns = m.log_time_ns;
      summary_.start_ns = std::min(summary_.start_ns, m.log_time_ns);
      summary_.end_ns = std::max(summary_.end_ns, m.log_time_ns);
    }
  }
  const BagSummary& summary() const override { return summary_; }
  std::vector<std::string> warnings() const override { return {}; }
  void read(const std::vector<std::size_t>& topics,
            const std::function<bool(const MessageView&)>& visit) override {
    for (const auto& [t, m] : messages_) {
      if (!topics.empty() && std::find(topics.begin(), topics.end(), t) == topics.end()) continue;
      if (!visit({t, m.log_time_ns, m.log_time_ns, m.data})) return;
    }
  }

 private:
  BagSummary summary_;
  std::vector<std::pair<std::size_t, Message>> messages_;
};

}  // namespace ctxmap::bag::test
