#include "ctxmap/bag/import_report.hpp"

#include <fmt/format.h>

namespace ctxmap::bag {

TopicUse& ImportReport::topic(const std::string& name) {
  for (auto& t : topics)
    if (t.topic == name) return t;
  topics.push_back({});
  topics.back().topic = name;
  return topics.back();
}

std::string ImportReport::text() const {
  std::string s =
      fmt::format("imported {} ({}) -> {}: {} frames over {:.1f} s, {} images{}\n", bag, storage,
                  recording, frames, duration_s, images, ground_truth ? ", with ground truth" : "");
  for (const auto& line : selection) s += "  uses " + line + "\n";
  for (const auto& line : model) s += "  model " + line + "\n";
  for (const auto& t : topics) {
    s += fmt::format("  {} [{}]: {} read, {} used", t.topic, t.role, t.messages, t.used);
    for (const auto& [why, n] : t.dropped) s += fmt::format(", {} {}", n, why);
    if (t.log_time_stamps)
      s += fmt::format(", {} stamped by log time (header stamp 0)", t.log_time_stamps);
    s += "\n";
  }
  for (const auto& [why, n] : frames_dropped) s += fmt::format("  frames dropped: {} {}\n", n, why);
  for (const auto& line : skipped) s += "  skipped " + line + "\n";
  for (const auto& w : warnings) s += "  warning: " + w + "\n";
  return s;
}

nlohmann::json ImportReport::json() const {
  nlohmann::json j;
  j["bag"] = bag;
  j["recording"] = recording;
  j["storage"] = storage;
  j["frames"] = frames;
  j["images"] = images;
  j["duration_s"] = duration_s;
  j["ground_truth"] = ground_truth;
  j["frames_dropped"] = frames_dropped;
  j["selection"] = selection;
  j["model"] = model;
  j["skipped"] = skipped;
  j["warnings"] = warnings;
  j["topics"] = nlohmann::json::array();
  for (const auto& t : topics)
    j["topics"].push_back({{"topic", t.topic},
                           {"type", t.type},
                           {"role", t.role},
                           {"messages", t.messages},
                           {"used", t.used},
                           {"log_time_stamps", t.log_time_stamps},
                           {"dropped", t.dropped}});
  return j;
}

}  // namespace ctxmap::bag
