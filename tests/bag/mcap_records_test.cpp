// The MCAP record serializer and parser: every record type round trips, extra bytes after the
// known fields are ignored, every truncation is a core::Error naming the field, and random
// mutations of records only ever raise core::Error.
#include "ctxmap/bag/mcap_records.hpp"

#include <gtest/gtest.h>

#include "ctxmap/bag/crc32.hpp"
#include "ctxmap/core/error.hpp"
#include "ctxmap/core/rng.hpp"
#include "io/mutation.hpp"

namespace ctxmap::bag::mcap {
namespace {

using Bytes = std::vector<std::uint8_t>;

const Bytes kPayload = {1, 2, 3, 250, 0, 7};

std::vector<Record> every_record() {
  return {
      Header{"ros2", "ctxmap"},
      Footer{1234, 5678, 0xDEADBEEF},
      Schema{3, "sensor_msgs/msg/LaserScan", "ros2msg", Bytes{'f', 'l', 'o'}},
      Channel{7, 3, "/scan", "cdr", {{"offered_qos_profiles", "- history: 1"}, {"k", ""}}},
      Message{7, 42, 1'700'000'000'000'000'001, 1'700'000'000'000'000'000, kPayload},
      Chunk{10, 20, 6, 0x1234, "zstd", kPayload},
      MessageIndex{7, {{10, 0}, {20, 31}, {15, 62}}},
      ChunkIndex{10, 20, 28, 164, {{1, 192}, {7, 300}}, 34, "lz4", 115, 400},
      Attachment{5, 6, "calib.yaml", "text/yaml", kPayload, 99},
      AttachmentIndex{100, 200, 5, 6, 6, "calib.yaml", "text/yaml"},
      Statistics{10, 2, 3, 1, 4, 5, 100, 200, {{1, 6}, {2, 4}}},
      Metadata{"rosbag2", {{"serialized_metadata", "x: 1"}}},
      MetadataIndex{300, 40, "rosbag2"},
      SummaryOffset{0x08, 394, 86},
      DataEnd{670025892},
  };
}

TEST(McapRecords, Crc32OfTheCheckString) {
  const std::string check = "123456789";
  const auto* p = reinterpret_cast<const std::uint8_t*>(check.data());
  EXPECT_EQ(crc32({p, check.size()}), 0xCBF43926u);
  Crc32 split;  // incremental over uneven pieces gives the same value
  split.update({p, 3});
  split.update({p + 3, 6});
  EXPECT_EQ(split.value(), 0xCBF43926u);
  EXPECT_EQ(crc32({}), 0u);
  Crc32 joined;  // append(): the CRC of a piece stands in for its bytes
  joined.update({p, 4});
  joined.append(crc32({p + 4, 5}), 5);
  EXPECT_EQ(joined.value(), 0xCBF43926u);
  const std::vector<std::uint8_t> big(100000, 0x5A);
  Crc32 a;
  a.update({p, 9});
  a.update(big);
  Crc32 b;
  b.update({p, 9});
  b.append(crc32(big), big.size());
  EXPECT_EQ(a.value(), b.value());
}

TEST(McapRecords, EveryRecordTypeRoundTrips) {
  for (const Record& rec : every_record()) {
    Bytes buf;
    append_record(buf, rec);
    std::uint64_t pos = 0;
    RecordView v;
    ASSERT_TRUE(next_record(buf, pos, v));
    EXPECT_EQ(pos, buf.size());
    EXPECT_EQ(v.op, static_cast<std::uint8_t>(opcode_of(rec)));
    const Record back = parse_record(v.op, v.content);
    EXPECT_EQ(back.index(), rec.index()) << op_name(v.op);
    EXPECT_EQ(content_of(back), content_of(rec)) << op_name(v.op);
  }
  const Record m = parse_record(0x05, content_of(every_record()[4]));
  EXPECT_EQ(std::get<Message>(m).log_time, 1'700'000'000'000'000'001u);
  EXPECT_EQ(Bytes(std::get<Message>(m).data.begin(), std::get<Message>(m).data.end()), kPayload);
  const Record c = parse_record(0x04, content_of(every_record()[3]));
  EXPECT_EQ(std::get<Channel>(c).metadata.at("offered_qos_profiles"), "- history: 1");
}

TEST(McapRecords, MessageFastPathWritesTheSameBytes) {
  Bytes a, b;
  append_record(a, Message{7, 42, 11, 10, kPayload});
  append_message(b, 7, 42, 11, 10, kPayload);
  EXPECT_EQ(a, b);
  Bytes c;
  const Chunk chunk{10, 20, 6, 0x1234, "zstd", kPayload};
  append_record(c, chunk);
  Bytes d = chunk_prefix(chunk, kPayload.size());
  d.insert(d.end(), kPayload.begin(), kPayload.end());
  EXPECT_EQ(c, d);
}

TEST(McapRecords, BytesAfterTheKnownFieldsAreIgnored) {
  const Bytes extra = {9, 9, 9, 9};
  for (const Record& rec : every_record()) {
    if (std::holds_alternative<Message>(rec)) continue;  // its payload runs to the record's end
    Bytes content = content_of(rec);
    const Bytes plain = content;
    content.insert(content.end(), extra.begin(), extra.end());
    EXPECT_EQ(content_of(parse_record(static_cast<std::uint8_t>(opcode_of(rec)), content)), plain)
        << op_name(static_cast<std::uint8_t>(opcode_of(rec)));
  }
}

TEST(McapRecords, EveryTruncationThrowsNamingTheRecord) {
  for (const Record& rec : every_record()) {
    const Bytes content = content_of(rec);
    const auto op = static_cast<std::uint8_t>(opcode_of(rec));
    const std::size_t fixed = std::holds_alternative<Message>(rec) ? 22 : content.size();
    for (std::size_t n = 0; n < fixed; ++n) {
      try {
        parse_record(op, std::span(content).first(n));
        ADD_FAILURE() << op_name(op) << " parsed from " << n << " of " << content.size()
                      << " bytes";
      } catch (const core::Error& e) {
        EXPECT_EQ(std::string(e.what()).rfind(op_name(op) + ".", 0), 0u) << e.what();
      }
    }
  }
}

TEST(McapRecords, UnknownOpcodesAreSkippedByLength) {
  Bytes buf = {0x42, 3, 0, 0, 0, 0, 0, 0, 0, 'a', 'b', 'c'};
  append_record(buf, DataEnd{5});
  std::uint64_t pos = 0;
  RecordView v;
  ASSERT_TRUE(next_record(buf, pos, v));
  EXPECT_TRUE(std::holds_alternative<Unknown>(parse_record(v.op, v.content)));
  EXPECT_EQ(op_name(v.op), "unknown opcode 0x42");
  ASSERT_TRUE(next_record(buf, pos, v));
  EXPECT_EQ(std::get<DataEnd>(parse_record(v.op, v.content)).data_section_crc, 5u);
  EXPECT_FALSE(next_record(buf, pos, v));
}

TEST(McapRecords, LengthPastTheBufferIsAnError) {
  Bytes buf;
  append_record(buf, Header{"ros2", "ctxmap"});
  buf.pop_back();
  std::uint64_t pos = 0;
  RecordView v;
  EXPECT_THROW(next_record(buf, pos, v), core::Error);
  Bytes huge = {0x05, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 0xFF, 1};
  pos = 0;
  EXPECT_THROW(next_record(huge, pos, v), core::Error);
  Bytes short_prefix = {0x05, 1, 0};
  pos = 0;
  EXPECT_THROW(next_record(short_prefix, pos, v), core::Error);
}

TEST(McapRecords, FuzzedRecordsOnlyThrowCoreError) {
  Bytes all;
  for (const Record& rec : every_record()) append_record(all, rec);
  const std::string seed(all.begin(), all.end());
  core::Rng rng(5);
  int errors = 0;
  for (int i = 0; i < 2000; ++i) {
    const std::string m = io::test::mutate(seed, rng);
    const std::span<const std::uint8_t> buf(reinterpret_cast<const std::uint8_t*>(m.data()),
                                            m.size());
    try {
      std::uint64_t pos = 0;
      RecordView v;
      while (next_record(buf, pos, v)) parse_record(v.op, v.content);
    } catch (const core::Error&) {
      ++errors;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "iteration " << i << ": non-core exception: " << e.what();
    }
  }
  EXPECT_GT(errors, 0);
}

}  // namespace
}  // namespace ctxmap::bag::mcap
