#pragma once
// Shared by the Export* tests: a BagWriter that keeps everything it is given in memory, and small
// simulated recordings to export (made once per test program, removed at exit).
#include <cstdint>
#include <filesystem>
#include <map>
#include <span>
#include <string>
#include <vector>

#include "ctxmap/bag/bag.hpp"
#include "ctxmap/bag/cdr_messages.hpp"
#include "ctxmap/sim/recorder.hpp"
#include "ctxmap/sim/scene.hpp"
#include "small_scene.hpp"
#include "temp_dir.hpp"

namespace ctxmap::testing {

class CapturingWriter : public bag::BagWriter {
 public:
  struct Topic {
    std::string name, type, schema, qos;
  };
  struct Message {
    std::size_t topic = 0;
    std::int64_t log_time_ns = 0;
    std::vector<std::uint8_t> data;
  };

  std::size_t add_topic(const std::string& name, const std::string& type, const std::string& schema,
                        const std::string& offered_qos) override {
    topics.push_back({name, type, schema, offered_qos});
    return topics.size() - 1;
  }
  void write(std::size_t topic, std::int64_t log_time_ns,
             std::span<const std::uint8_t> cdr) override {
    if (topic >= topics.size()) throw std::logic_error("write on a topic never added");
    messages.push_back({topic, log_time_ns, {cdr.begin(), cdr.end()}});
  }
  void close() override { closed = true; }

  const Topic* find(const std::string& name) const {
    for (const Topic& t : topics)
      if (t.name == name) return &t;
    return nullptr;
  }
  // The messages of one topic, decoded, in the order written.
  template <class T>
  std::vector<T> decoded(const std::string& name) const {
    std::vector<T> out;
    for (const Message& m : messages)
      if (topics[m.topic].name == name) {
        T message;
        bag::cdr::decode(m.data, message);
        out.push_back(std::move(message));
      }
    return out;
  }
  std::map<std::string, std::size_t> counts() const {
    std::map<std::string, std::size_t> out;
    for (const Message& m : messages) ++out[topics[m.topic].name];
    return out;
  }

  std::vector<Topic> topics;
  std::vector<Message> messages;
  bool closed = false;
};

// The small scene recorded once per image format ("jpg" or "png"); kept until the program exits.
inline const std::filesystem::path& small_recording(const std::string& image_format = "jpg") {
  static TempDir dir("export");
  static std::map<std::string, std::filesystem::path> made;
  auto it = made.find(image_format);
  if (it != made.end()) return it->second;
  sim::SimulateOptions o;
  o.out = dir / ("small_" + image_format);
  o.config.image_format = image_format;
  o.scene_text = kSmallSceneYaml;
  sim::simulate(sim::parse_scene(kSmallSceneYaml, "small.yaml"), o);
  return made.emplace(image_format, o.out).first->second;
}

}  // namespace ctxmap::testing
