#pragma once
// What an import used, dropped and why: topic by topic, the frames written, the synchronisation
// counts. `ctxmap import` prints text() and writes json() beside the recording
// (<recording>.import_report.json), never inside it: the recording stays exactly the format.
#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace ctxmap::bag {

struct TopicUse {
  std::string topic;
  std::string type;
  std::string role;            // "laser front (primary)", "image", "odometry", "tf_static", ...
  std::uint64_t messages = 0;  // read from the bag
  std::uint64_t used = 0;      // went into the recording (or the robot model)
  std::uint64_t log_time_stamps = 0;             // header stamp 0: the log time used instead
  std::map<std::string, std::uint64_t> dropped;  // reason -> count
};

struct ImportReport {
  std::string bag;
  std::string recording;
  std::string storage;
  std::uint64_t frames = 0;  // rows of frames.csv
  std::uint64_t images = 0;
  double duration_s = 0.0;                              // first to last frame stamp
  std::map<std::string, std::uint64_t> frames_dropped;  // reason -> primary scans not written
  std::vector<std::string> selection;                   // role: topic (why)
  std::vector<std::string> skipped;                     // topics not read, with the reason
  std::vector<std::string> model;                       // where each calibration part came from
  std::vector<TopicUse> topics;
  std::vector<std::string> warnings;
  bool ground_truth = false;

  TopicUse& topic(const std::string& name);  // the entry of that topic (added when absent)
  std::string text() const;
  nlohmann::json json() const;
};

}  // namespace ctxmap::bag
