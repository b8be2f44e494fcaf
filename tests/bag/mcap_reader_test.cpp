// The MCAP reader on real rosbag2 bags (../shared/data/rosbag2), on bags from our writer cut
// short or damaged, and under random mutation (only core::Error may escape).
#include "ctxmap/bag/mcap_reader.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <fstream>

#include "ctxmap/bag/mcap_writer.hpp"
#include "ctxmap/core/error.hpp"
#include "ctxmap/core/rng.hpp"
#include "temp_dir.hpp"

namespace ctxmap::bag {
namespace {

namespace fs = std::filesystem;
using Bytes = std::vector<std::uint8_t>;

const fs::path kBags = fs::path(CTXMAP_SHARED_DATA_DIR) / "rosbag2";

Bytes read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return Bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}
void write_bytes(const fs::path& p, std::span<const std::uint8_t> b) {
  std::ofstream(p, std::ios::binary)
      .write(reinterpret_cast<const char*>(b.data()), static_cast<std::streamsize>(b.size()));
}

struct Got {
  std::size_t topic;
  std::int64_t log_time;
  Bytes data;
  bool operator==(const Got&) const = default;
};
std::vector<Got> read_all(BagReader& r, const std::vector<std::size_t>& topics = {}) {
  std::vector<Got> out;
  r.read(topics, [&](const MessageView& v) {
    out.push_back(Got{v.topic, v.log_time_ns, Bytes(v.data.begin(), v.data.end())});
    return true;
  });
  return out;
}

// A small bag of our writer: two topics, several chunks.
fs::path small_bag(const fs::path& dir, Compression c = Compression::kNone) {
  const fs::path p = dir / "small.mcap";
  auto w = create_mcap(p, WriterOptions{Storage::kMcap, c, 600}, true);
  const std::size_t a = w->add_topic("/a", "std_msgs/msg/String", "string data", "");
  const std::size_t b = w->add_topic("/b", "std_msgs/msg/String", "string data", "");
  for (int i = 0; i < 40; ++i) {
    const Bytes payload(50 + i, static_cast<std::uint8_t>(i));
    w->write(i % 3 == 0 ? b : a, 1000 + i * 10, payload);
  }
  w->close();
  return p;
}

// --- Real bags -----------------------------------------------------------------------------------

void check_against_metadata(const fs::path& bag, const fs::path& metadata_yaml) {
  const YAML::Node info = YAML::LoadFile(metadata_yaml.string())["rosbag2_bagfile_information"];
  const auto reader = open_mcap(bag);
  const BagSummary& s = reader->summary();
  EXPECT_TRUE(s.indexed);
  EXPECT_TRUE(reader->warnings().empty());
  EXPECT_EQ(s.message_count, info["message_count"].as<std::uint64_t>());
  EXPECT_EQ(s.start_ns, info["starting_time"]["nanoseconds_since_epoch"].as<std::int64_t>());
  EXPECT_EQ(s.end_ns - s.start_ns, info["duration"]["nanoseconds"].as<std::int64_t>());
  std::map<std::string, std::uint64_t> want_counts;
  for (const auto& t : info["topics_with_message_count"]) {
    const auto md = t["topic_metadata"];
    const auto it = std::find_if(s.topics.begin(), s.topics.end(), [&](const TopicInfo& ti) {
      return ti.name == md["name"].as<std::string>();
    });
    ASSERT_NE(it, s.topics.end()) << md["name"].as<std::string>();
    EXPECT_EQ(it->type, md["type"].as<std::string>());
    EXPECT_EQ(it->message_encoding, md["serialization_format"].as<std::string>());
    EXPECT_EQ(it->encoding, Encoding::kCdr);
    EXPECT_EQ(it->schema_encoding, "ros2msg");
    EXPECT_FALSE(it->schema.empty());
    // The bag's QoS and metadata.yaml's differ in how they spell infinite durations; policies agree.
    const std::string qos = md["offered_qos_profiles"].as<std::string>();
    for (const std::string key : {"reliability: ", "durability: ", "history: "}) {
      const auto at = qos.find(key);
      ASSERT_NE(at, std::string::npos);
      EXPECT_NE(it->offered_qos.find(qos.substr(at, key.size() + 1)), std::string::npos) << key;
    }
    EXPECT_EQ(it->message_count, t["message_count"].as<std::uint64_t>());
    want_counts[it->name] = t["message_count"].as<std::uint64_t>();
  }
  // Every message read, in log-time order, each a CDR payload (4-byte encapsulation header).
  std::map<std::string, std::uint64_t> counts, bytes;
  std::int64_t last = 0;
  reader->read({}, [&](const MessageView& v) {
    EXPECT_GE(v.log_time_ns, last);
    last = v.log_time_ns;
    EXPECT_GE(v.data.size(), 4u);
    ++counts[s.topics[v.topic].name];
    bytes[s.topics[v.topic].name] += v.data.size();
    return true;
  });
  for (const auto& [name, n] : want_counts) EXPECT_EQ(counts[name], n) << name;
  for (const TopicInfo& t : s.topics) EXPECT_EQ(t.bytes, bytes[t.name]) << t.name;
}

TEST(McapReader, TalkerZstdBagMatchesItsMetadata) {
  if (!fs::exists(kBags / "talker_mcap")) GTEST_SKIP() << "no " << kBags << " (shared data absent)";
  check_against_metadata(kBags / "talker_mcap/talker.mcap", kBags / "talker_mcap/metadata.yaml");
}

TEST(McapReader, CdrTestUncompressedBagMatchesItsMetadata) {
  if (!fs::exists(kBags / "cdr_test_mcap"))
    GTEST_SKIP() << "no " << kBags << " (shared data absent)";
  check_against_metadata(kBags / "cdr_test_mcap/cdr_test_0.mcap",
                         kBags / "cdr_test_mcap/metadata.yaml");
}

TEST(McapReader, OnlyTopicsBagListsItsTopics) {
  const fs::path bag = kBags / "only_topics_mcap/only_topics.mcap";
  if (!fs::exists(bag)) GTEST_SKIP() << "no " << bag << " (shared data absent)";
  const auto reader = open_mcap(bag);
  const BagSummary& s = reader->summary();
  EXPECT_EQ(s.topics.size(), 3u);
  std::uint64_t n = 0;
  for (const TopicInfo& t : s.topics) n += t.message_count;
  EXPECT_EQ(n, s.message_count);
  EXPECT_EQ(read_all(*reader).size(), s.message_count);
}

TEST(McapReader, TopicFilterReadsOnlyThoseTopics) {
  const fs::path bag = kBags / "talker_mcap/talker.mcap";
  if (!fs::exists(bag)) GTEST_SKIP() << "no " << bag << " (shared data absent)";
  const auto reader = open_mcap(bag);
  const auto& topics = reader->summary().topics;
  const auto t = static_cast<std::size_t>(
      std::find_if(topics.begin(), topics.end(), [](const auto& x) { return x.name == "/topic"; }) -
      topics.begin());
  const auto got = read_all(*reader, {t});
  EXPECT_EQ(got.size(), 10u);
  for (const Got& g : got) EXPECT_EQ(g.topic, t);
}

}  // namespace
}  // namespace ctxmap::bag
