// The MCAP reader on real rosbag2 bags (../shared/data/rosbag2), on bags from our writer cut
// short or damaged, and under random mutation (only core::Error may escape).
#include "ctxmap/bag/mcap_reader.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cstring>
#include <fstream>

#include "ctxmap/bag/mcap_writer.hpp"
#include "ctxmap/core/error.hpp"
#include "ctxmap/core/rng.hpp"
#include "io/mutation.hpp"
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
// Removes before writing: rewriting a file in place makes ext4 flush it to disk on close, which
// would make the loops below disk-bound.
void write_bytes(const fs::path& p, std::span<const std::uint8_t> b) {
  fs::remove(p);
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
    // The bag's QoS and metadata.yaml's differ in how they spell infinite durations; policies
    // agree.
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

// --- Damage --------------------------------------------------------------------------------------

std::uint64_t first_chunk_offset(const Bytes& file) {
  std::uint64_t pos = 8;
  while (pos + 9 <= file.size() && file[pos] != 0x06) {
    std::uint64_t len;
    std::memcpy(&len, &file[pos + 1], 8);
    pos += 9 + len;
  }
  return pos;
}

TEST(McapReader, TruncatedAtEveryOffsetWarnsAndKeepsTheReadablePrefix) {
  testing::TempDir dir("mcap-trunc");
  const Bytes file = read_bytes(small_bag(dir.path()));
  const auto full = read_all(*open_mcap(dir / "small.mcap"));
  ASSERT_EQ(full.size(), 40u);
  std::size_t previous = 0;
  for (std::size_t cut = 8; cut < file.size(); cut += 3) {
    const fs::path p = dir / "cut.mcap";
    write_bytes(p, std::span(file).first(cut));
    std::unique_ptr<BagReader> r;
    ASSERT_NO_THROW(r = open_mcap(p)) << "cut at " << cut;
    const auto got = read_all(*r);
    ASSERT_FALSE(r->warnings().empty()) << "cut at " << cut;
    EXPECT_FALSE(r->summary().indexed);
    ASSERT_LE(got.size(), full.size());
    // The readable part is a prefix of the bag, growing with the cut.
    EXPECT_TRUE(std::equal(got.begin(), got.end(), full.begin())) << "cut at " << cut;
    EXPECT_GE(got.size(), previous) << "cut at " << cut;
    EXPECT_EQ(r->summary().message_count, got.size()) << "cut at " << cut;
    previous = got.size();
    const std::string w = r->warnings().back();
    if (w.find("truncated") != std::string::npos) {
      EXPECT_NE(w.find(std::to_string(got.size()) + " messages read"), std::string::npos) << w;
    }
  }
  EXPECT_EQ(previous, full.size());  // cut inside the summary: every message is still there
  write_bytes(dir / "tiny.mcap", std::span(file).first(5));
  EXPECT_THROW(open_mcap(dir / "tiny.mcap"), core::Error);
}

TEST(McapReader, FlippedByteInAChunkIsACrcErrorNamingFileAndOffset) {
  testing::TempDir dir("mcap-flip");
  Bytes file = read_bytes(small_bag(dir.path()));
  const std::uint64_t chunk = first_chunk_offset(file);
  file[chunk + 9 + 40 + 60] ^= 0x10;  // inside the first message's payload
  const fs::path p = dir / "flip.mcap";
  write_bytes(p, file);
  try {
    read_all(*open_mcap(p));
    FAIL() << "no error";
  } catch (const core::Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("flip.mcap"), std::string::npos) << what;
    EXPECT_NE(what.find("uncompressed_crc"), std::string::npos) << what;
    EXPECT_NE(what.find("byte offset " + std::to_string(chunk)), std::string::npos) << what;
  }
}

TEST(McapReader, DamagedMessageIndexFailsTheDataSectionCrc) {
  testing::TempDir dir("mcap-datacrc");
  Bytes file = read_bytes(small_bag(dir.path()));
  const std::uint64_t chunk = first_chunk_offset(file);
  std::uint64_t len;
  std::memcpy(&len, &file[chunk + 1], 8);
  const std::uint64_t index = chunk + 9 + len;
  ASSERT_EQ(file[index], 0x07);
  file[index + 9 + 2 + 4 + 1] ^= 0x01;  // a log time in the first message index
  write_bytes(dir / "d.mcap", file);
  const auto r = open_mcap(dir / "d.mcap");
  try {
    read_all(*r);
    FAIL() << "no error";
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("data section CRC"), std::string::npos) << e.what();
  }
}

TEST(McapReader, UnknownCompressionIsAnErrorNamingIt) {
  testing::TempDir dir("mcap-comp");
  Bytes file = read_bytes(small_bag(dir.path(), Compression::kZstd));
  const std::uint64_t chunk = first_chunk_offset(file);
  const std::uint64_t name = chunk + 9 + 28 + 4;
  ASSERT_EQ(std::string(file.begin() + name, file.begin() + name + 4), "zstd");
  file[name + 3] = 'x';
  write_bytes(dir / "c.mcap", file);
  try {
    read_all(*open_mcap(dir / "c.mcap"));
    FAIL() << "no error";
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("unknown compression 'zstx'"), std::string::npos)
        << e.what();
  }
}

TEST(McapReader, FileWithoutSummaryIsScannedWithAWarning) {
  testing::TempDir dir("mcap-nosum");
  const Bytes file = read_bytes(small_bag(dir.path()));
  const auto full = read_all(*open_mcap(dir / "small.mcap"));
  // Keep the data section through DataEnd, then a Footer that states no summary.
  std::uint64_t pos = 8;
  while (file[pos] != 0x0F) {
    std::uint64_t len;
    std::memcpy(&len, &file[pos + 1], 8);
    pos += 9 + len;
  }
  Bytes cut(file.begin(), file.begin() + static_cast<std::ptrdiff_t>(pos + 13));
  const Bytes footer = {0x02, 20, 0, 0, 0, 0, 0, 0, 0};
  cut.insert(cut.end(), footer.begin(), footer.end());
  cut.insert(cut.end(), 20, 0);
  const Bytes magic = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};
  cut.insert(cut.end(), magic.begin(), magic.end());
  write_bytes(dir / "n.mcap", cut);
  const auto r = open_mcap(dir / "n.mcap");
  EXPECT_FALSE(r->summary().indexed);
  ASSERT_EQ(r->warnings().size(), 1u);
  EXPECT_NE(r->warnings()[0].find("no summary"), std::string::npos);
  EXPECT_EQ(r->summary().message_count, 40u);
  EXPECT_EQ(r->summary().topics.size(), 2u);
  EXPECT_EQ(read_all(*r), full);
}

TEST(McapReader, FuzzedFilesOnlyThrowCoreError) {
  testing::TempDir dir("mcap-fuzz");
  std::vector<std::string> seeds;
  for (const Compression c : {Compression::kNone, Compression::kZstd, Compression::kLz4}) {
    const Bytes b = read_bytes(small_bag(dir.path(), c));
    seeds.emplace_back(b.begin(), b.end());
  }
  core::Rng rng(13);
  int errors = 0;
  for (int i = 0; i < 500; ++i) {
    const std::string m = io::test::mutate(seeds[i % seeds.size()], rng);
    write_bytes(dir / "f.mcap",
                std::span(reinterpret_cast<const std::uint8_t*>(m.data()), m.size()));
    try {
      const auto r = open_mcap(dir / "f.mcap");
      std::size_t n = 0;
      r->read({}, [&](const MessageView& v) {
        n += v.data.size();
        return true;
      });
    } catch (const core::Error&) {
      ++errors;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "iteration " << i << ": non-core exception: " << e.what();
    }
  }
  EXPECT_GT(errors, 0);  // the mutations do reach the checks
}

}  // namespace
}  // namespace ctxmap::bag
