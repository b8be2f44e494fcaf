#pragma once
// An in-memory BagReader for importer tests: topics and CDR payloads (cdr::encode) added in any
// order, read back in log-time order as a real reader streams them.
#include <algorithm>
#include <map>
#include <string>
#include <vector>

#include "ctxmap/bag/bag.hpp"
#include "ctxmap/bag/cdr_messages.hpp"
#include "ctxmap/bag/message_types.hpp"

namespace ctxmap::testing {

class FakeBag : public bag::BagReader {
 public:
  template <class T>
  std::size_t topic(const std::string& name) {
    return raw_topic(name, std::string(bag::MessageType<T>::ros2_name));
  }
  std::size_t raw_topic(const std::string& name, const std::string& type) {
    for (std::size_t i = 0; i < summary_.topics.size(); ++i)
      if (summary_.topics[i].name == name) return i;
    bag::TopicInfo t;
    t.name = name;
    t.type = type;
    summary_.topics.push_back(t);
    return summary_.topics.size() - 1;
  }
  template <class T>
  void add(const std::string& name, std::int64_t log_time_ns, const T& message) {
    add_raw(topic<T>(name), log_time_ns, bag::cdr::encode(message));
  }
  void add_raw(std::size_t topic, std::int64_t log_time_ns, std::vector<std::uint8_t> payload) {
    auto& t = summary_.topics[topic];
    ++t.message_count;
    t.bytes += payload.size();
    ++summary_.message_count;
    messages_.push_back({topic, log_time_ns, std::move(payload), messages_.size()});
    sorted_ = false;
  }

  const bag::BagSummary& summary() const override {
    finish();
    return summary_;
  }
  void read(const std::vector<std::size_t>& topics,
            const std::function<bool(const bag::MessageView&)>& visit) override {
    finish();
    ++reads;
    for (const auto& m : messages_) {
      if (!topics.empty() && std::find(topics.begin(), topics.end(), m.topic) == topics.end())
        continue;
      bag::MessageView v;
      v.topic = m.topic;
      v.log_time_ns = m.log_time_ns;
      v.publish_time_ns = m.log_time_ns;
      v.data = m.payload;
      if (!visit(v)) return;
    }
  }
  std::vector<std::string> warnings() const override { return {}; }

  // f(topic name, payload&) for every message, to corrupt them (fuzz tests).
  template <class F>
  void for_each_payload(F f) {
    for (auto& m : messages_) f(summary_.topics[m.topic].name, m.payload);
  }

  int reads = 0;

 private:
  struct Message {
    std::size_t topic;
    std::int64_t log_time_ns;
    std::vector<std::uint8_t> payload;
    std::size_t order;
  };
  void finish() const {
    if (sorted_) return;
    std::stable_sort(messages_.begin(), messages_.end(), [](const Message& a, const Message& b) {
      return a.log_time_ns < b.log_time_ns;
    });
    if (!messages_.empty()) {
      summary_.start_ns = messages_.front().log_time_ns;
      summary_.end_ns = messages_.back().log_time_ns;
    }
    summary_.files = {"fake.mcap"};
    sorted_ = true;
  }
  mutable bag::BagSummary summary_;
  mutable std::vector<Message> messages_;
  mutable bool sorted_ = true;
};

}  // namespace ctxmap::testing
