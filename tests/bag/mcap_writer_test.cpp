// The MCAP writer against our reader (round trips) and against the layout indexed readers expect.
#include "ctxmap/bag/mcap_writer.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "ctxmap/bag/mcap_reader.hpp"
#include "ctxmap/bag/mcap_records.hpp"
#include "ctxmap/core/error.hpp"
#include "ctxmap/core/rng.hpp"
#include "temp_dir.hpp"

namespace ctxmap::bag {
namespace {

namespace fs = std::filesystem;
using Bytes = std::vector<std::uint8_t>;

Bytes read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return Bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

struct Written {
  std::size_t topic;
  std::int64_t time;
  Bytes data;
  bool operator==(const Written&) const = default;
};

// Three topics, many small chunks, log times out of order (jitter of up to 30 ms on a 10 ms
// period), payloads of varying size.
std::vector<Written> write_bag(const fs::path& p, Compression c) {
  auto w = create_mcap(p, WriterOptions{Storage::kMcap, c, 3000}, true);
  std::vector<std::size_t> t;
  t.push_back(w->add_topic("/scan", "sensor_msgs/msg/LaserScan", "float32[] ranges", ""));
  t.push_back(w->add_topic("/odom", "nav_msgs/msg/Odometry", "# odom", "- history: 1\n"));
  t.push_back(w->add_topic("/tf", "tf2_msgs/msg/TFMessage", "# tf", ""));
  core::Rng rng(7);
  std::vector<Written> out;
  for (int i = 0; i < 600; ++i) {
    const std::size_t topic = t[rng.next_u64() % 3];
    const std::int64_t time = 1'700'000'000'000'000'000 + std::int64_t{i} * 10'000'000 +
                              static_cast<std::int64_t>(rng.next_u64() % 30'000'000);
    Bytes data(1 + rng.next_u64() % 700);
    for (auto& b : data) b = static_cast<std::uint8_t>(rng.next_u64() % 7);  // compressible
    w->write(topic, time, data);
    out.push_back(Written{topic, time, std::move(data)});
  }
  w->close();
  return out;
}

TEST(McapWriter, RoundTripsEveryCompression) {
  testing::TempDir dir("mcap-rt");
  for (const Compression c : {Compression::kNone, Compression::kZstd, Compression::kLz4}) {
    const fs::path p = dir / ("bag-" + std::to_string(static_cast<int>(c)) + ".mcap");
    std::vector<Written> want = write_bag(p, c);
    const auto r = open_mcap(p);
    const BagSummary& s = r->summary();
    EXPECT_TRUE(r->warnings().empty());
    ASSERT_EQ(s.topics.size(), 3u);
    EXPECT_EQ(s.topics[0].name, "/scan");
    EXPECT_EQ(s.topics[0].type, "sensor_msgs/msg/LaserScan");
    EXPECT_EQ(s.topics[0].schema, "float32[] ranges");
    EXPECT_EQ(s.topics[0].schema_encoding, "ros2msg");
    EXPECT_EQ(s.topics[0].message_encoding, "cdr");
    EXPECT_EQ(s.topics[0].offered_qos, default_offered_qos());
    EXPECT_EQ(s.topics[1].offered_qos, "- history: 1\n");
    EXPECT_EQ(s.message_count, want.size());
    for (std::size_t t = 0; t < 3; ++t) {
      std::uint64_t n = 0, bytes = 0;
      for (const Written& x : want)
        if (x.topic == t) ++n, bytes += x.data.size();
      EXPECT_EQ(s.topics[t].message_count, n);
      EXPECT_EQ(s.topics[t].bytes, bytes);
    }
    std::stable_sort(want.begin(), want.end(),
                     [](const Written& a, const Written& b) { return a.time < b.time; });
    EXPECT_EQ(s.start_ns, want.front().time);
    EXPECT_EQ(s.end_ns, want.back().time);
    std::vector<Written> got;
    r->read({}, [&](const MessageView& v) {
      got.push_back(Written{v.topic, v.log_time_ns, Bytes(v.data.begin(), v.data.end())});
      EXPECT_EQ(v.publish_time_ns, v.log_time_ns);
      return true;
    });
    EXPECT_EQ(got, want) << to_string(c);
    // One topic alone, and a visitor that stops early.
    std::vector<Written> odom;
    r->read({1}, [&](const MessageView& v) {
      odom.push_back(Written{v.topic, v.log_time_ns, Bytes(v.data.begin(), v.data.end())});
      return true;
    });
    std::vector<Written> want_odom;
    std::copy_if(want.begin(), want.end(), std::back_inserter(want_odom),
                 [](const Written& x) { return x.topic == 1; });
    EXPECT_EQ(odom, want_odom);
    int seen = 0;
    r->read({}, [&](const MessageView&) { return ++seen < 5; });
    EXPECT_EQ(seen, 5);
  }
}

TEST(McapWriter, SameCallsGiveTheSameBytes) {
  testing::TempDir dir("mcap-det");
  write_bag(dir / "a.mcap", Compression::kZstd);
  write_bag(dir / "b.mcap", Compression::kZstd);
  EXPECT_EQ(read_bytes(dir / "a.mcap"), read_bytes(dir / "b.mcap"));
}

TEST(McapWriter, OutputAppearsOnlyAtCloseAndNotAtAllWithoutIt) {
  testing::TempDir dir("mcap-tmp");
  {
    auto w = create_mcap(dir / "x.mcap", WriterOptions{});
    const std::size_t t = w->add_topic("/a", "std_msgs/msg/String", "string data", "");
    w->write(t, 1, Bytes(10, 1));
    EXPECT_FALSE(fs::exists(dir / "x.mcap"));
  }
  EXPECT_TRUE(fs::is_empty(dir.path()));  // the temporary file went with the writer
  auto w = create_mcap(dir / "x.mcap", WriterOptions{});
  w->close();
  EXPECT_TRUE(fs::exists(dir / "x.mcap"));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator()), 1);
  EXPECT_THROW(create_mcap(dir / "x.mcap", WriterOptions{}), core::Error);
  EXPECT_NO_THROW(create_mcap(dir / "x.mcap", WriterOptions{}, true));
}

TEST(McapWriter, RejectsBadCalls) {
  testing::TempDir dir("mcap-bad");
  auto w = create_mcap(dir / "x.mcap", WriterOptions{});
  const std::size_t t = w->add_topic("/a", "std_msgs/msg/String", "string data", "");
  EXPECT_THROW(w->write(t + 1, 1, Bytes(1)), core::Error);
  EXPECT_THROW(w->write(t, -5, Bytes(1)), core::Error);
  WriterOptions sqlite;
  sqlite.storage = Storage::kSqlite3;
  EXPECT_THROW(create_mcap(dir / "y.mcap", sqlite), core::Error);
}

// What ros2 bag record and the mcap CLI write, and what an indexed reader (@mcap/core) relies
// on: the Header profile, a MessageIndex per channel right after each chunk, the summary groups
// and the offsets that point at them.
TEST(McapWriter, LayoutIsWhatIndexedReadersExpect) {
  using namespace mcap;
  testing::TempDir dir("mcap-layout");
  write_bag(dir / "l.mcap", Compression::kLz4);
  const Bytes file = read_bytes(dir / "l.mcap");
  const auto body = std::span<const std::uint8_t>(file).subspan(8, file.size() - 16);
  std::vector<std::pair<std::uint64_t, Record>> records;
  std::uint64_t pos = 0;
  RecordView r;
  while (next_record(body, pos, r))
    records.emplace_back(r.offset + 8, parse_record(r.op, r.content));
  const auto& header = std::get<Header>(records.front().second);
  EXPECT_EQ(header.profile, "ros2");
  EXPECT_EQ(header.library, "ctxmap");
  const Footer footer = std::get<Footer>(records.back().second);
  std::vector<ChunkIndex> chunk_indexes;
  std::vector<SummaryOffset> offsets;
  std::map<std::uint64_t, std::uint8_t> op_at;
  std::size_t chunks = 0;
  for (std::size_t i = 0; i < records.size(); ++i) {
    const auto& [off, rec] = records[i];
    op_at[off] = static_cast<std::uint8_t>(opcode_of(rec));
    if (std::holds_alternative<Chunk>(rec)) {
      ++chunks;
      EXPECT_EQ(std::get<Chunk>(rec).compression, "lz4");
      EXPECT_TRUE(std::holds_alternative<MessageIndex>(records[i + 1].second));
    }
    if (const auto* c = std::get_if<Channel>(&rec)) {
      EXPECT_EQ(c->message_encoding, "cdr");
      EXPECT_EQ(c->metadata.count("offered_qos_profiles"), 1u);
    }
    if (const auto* s = std::get_if<Schema>(&rec)) {
      EXPECT_EQ(s->encoding, "ros2msg");
    }
    if (const auto* c = std::get_if<ChunkIndex>(&rec)) chunk_indexes.push_back(*c);
    if (const auto* s = std::get_if<SummaryOffset>(&rec)) offsets.push_back(*s);
  }
  EXPECT_GT(chunks, 20u);
  EXPECT_EQ(chunk_indexes.size(), chunks);
  EXPECT_EQ(op_at.at(footer.summary_start), 0x03);  // the summary opens with the Schema group
  EXPECT_EQ(op_at.at(footer.summary_offset_start), 0x0E);
  for (const ChunkIndex& ci : chunk_indexes) {
    EXPECT_EQ(op_at.at(ci.chunk_start_offset), 0x06);
    for (const auto& [ch, at] : ci.message_index_offsets) EXPECT_EQ(op_at.at(at), 0x07) << ch;
  }
  ASSERT_EQ(offsets.size(), 4u);
  const std::uint8_t order[] = {0x03, 0x04, 0x0B, 0x08};
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(offsets[i].group_opcode, order[i]);
    EXPECT_EQ(op_at.at(offsets[i].group_start), order[i]);
  }
  const auto& stats =
      std::get<Statistics>(std::find_if(records.begin(), records.end(), [](const auto& x) {
                             return std::holds_alternative<Statistics>(x.second);
                           })->second);
  EXPECT_EQ(stats.message_count, 600u);
  EXPECT_EQ(stats.channel_count, 3u);
  EXPECT_EQ(stats.schema_count, 3u);
  EXPECT_EQ(stats.chunk_count, chunks);
}

}  // namespace
}  // namespace ctxmap::bag
