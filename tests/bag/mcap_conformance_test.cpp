// The MCAP conformance suite's expectations (../shared/data/rosbag2/conformance/*.json, from
// foxglove/mcap; their .mcap files are not kept). Each JSON lists a file's records field by field,
// with the offsets, lengths and CRCs its writer produced. The test rebuilds the file from those
// records with our serializer, laid out as the suite's writer does (chunk contents unpadded,
// every other record but Chunk and DataEnd followed by the suite's 3 "pad" bytes when the variant
// has "pad"), and checks that:
//  - our bytes give the JSON's CRCs and offsets (the serializer is byte-exact),
//  - our parser turns those bytes back into exactly the JSON's records and fields,
//  - our reader returns the JSON's messages, in log-time order,
// and that our writer's record order matches the suite's for a chunked, indexed file.
#include <gtest/gtest.h>

#include <deque>
#include <fstream>
#include <nlohmann/json.hpp>

#include "ctxmap/bag/compression.hpp"
#include "ctxmap/bag/crc32.hpp"
#include "ctxmap/bag/mcap_reader.hpp"
#include "ctxmap/bag/mcap_records.hpp"
#include "ctxmap/bag/mcap_writer.hpp"
#include "temp_dir.hpp"

namespace ctxmap::bag::mcap {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using Bytes = std::vector<std::uint8_t>;

const fs::path kDir = fs::path(CTXMAP_SHARED_DATA_DIR) / "rosbag2" / "conformance";
// Found from the suite's CRCs: the extra data its writer appends under the "pad" feature.
const Bytes kPad = {0x01, 0xFF, 0xFF};

std::uint64_t num(const json& v) {
  return std::stoull(v.get<std::string>());
}
Bytes bytes_of(const json& v) {
  Bytes b;
  for (const auto& x : v) b.push_back(static_cast<std::uint8_t>(num(x)));
  return b;
}
std::map<std::uint16_t, std::uint64_t> u16_map(const json& v) {
  std::map<std::uint16_t, std::uint64_t> m;
  for (const auto& [k, x] : v.items()) m[static_cast<std::uint16_t>(std::stoul(k))] = num(x);
  return m;
}

// JSON record -> our record. Message data lives in `storage` (records hold views).
Record from_json(const json& r, std::vector<Bytes>& storage) {
  json f;
  for (const auto& kv : r["fields"]) f[kv[0].get<std::string>()] = kv[1];
  const std::string type = r["type"];
  const auto u16 = [&](const char* k) { return static_cast<std::uint16_t>(num(f[k])); };
  const auto u32 = [&](const char* k) { return static_cast<std::uint32_t>(num(f[k])); };
  const auto u64 = [&](const char* k) { return num(f[k]); };
  if (type == "Header") return Header{f["profile"], f["library"]};
  if (type == "Footer")
    return Footer{u64("summary_start"), u64("summary_offset_start"), u32("summary_crc")};
  if (type == "Schema") return Schema{u16("id"), f["name"], f["encoding"], bytes_of(f["data"])};
  if (type == "Channel")
    return Channel{u16("id"), u16("schema_id"), f["topic"], f["message_encoding"],
                   f["metadata"].get<std::map<std::string, std::string>>()};
  if (type == "Message") {
    storage.push_back(bytes_of(f["data"]));
    return Message{u16("channel_id"), u32("sequence"), u64("log_time"), u64("publish_time"),
                   storage.back()};
  }
  if (type == "DataEnd") return DataEnd{u32("data_section_crc")};
  if (type == "Statistics")
    return Statistics{
        u64("message_count"),      u16("schema_count"),     u32("channel_count"),
        u32("attachment_count"),   u32("metadata_count"),   u32("chunk_count"),
        u64("message_start_time"), u64("message_end_time"), u16_map(f["channel_message_counts"])};
  if (type == "ChunkIndex")
    return ChunkIndex{u64("message_start_time"),
                      u64("message_end_time"),
                      u64("chunk_start_offset"),
                      u64("chunk_length"),
                      u16_map(f["message_index_offsets"]),
                      u64("message_index_length"),
                      f["compression"],
                      u64("compressed_size"),
                      u64("uncompressed_size")};
  if (type == "SummaryOffset")
    return SummaryOffset{static_cast<std::uint8_t>(num(f["group_opcode"])), u64("group_start"),
                         u64("group_length")};
  ADD_FAILURE() << "record type " << type << " not handled by this test";
  return Unknown{};
}

json strs(const Bytes& b) {
  json a = json::array();
  for (const auto x : b) a.push_back(std::to_string(x));
  return a;
}
json strs(const std::map<std::uint16_t, std::uint64_t>& m) {
  json o = json::object();
  for (const auto& [k, v] : m) o[std::to_string(k)] = std::to_string(v);
  return o;
}
std::string s(std::uint64_t v) {
  return std::to_string(v);
}

// Our parsed record -> the suite's JSON form (fields sorted by name, numbers as strings).
json to_json(const Record& rec) {
  const std::string type = op_name(static_cast<std::uint8_t>(opcode_of(rec)));
  std::map<std::string, json> f;
  if (const auto* h = std::get_if<Header>(&rec))
    f = {{"library", h->library}, {"profile", h->profile}};
  if (const auto* x = std::get_if<Footer>(&rec))
    f = {{"summary_crc", s(x->summary_crc)},
         {"summary_offset_start", s(x->summary_offset_start)},
         {"summary_start", s(x->summary_start)}};
  if (const auto* x = std::get_if<Schema>(&rec))
    f = {{"data", strs(x->data)}, {"encoding", x->encoding}, {"id", s(x->id)}, {"name", x->name}};
  if (const auto* x = std::get_if<Channel>(&rec))
    f = {{"id", s(x->id)},
         {"message_encoding", x->message_encoding},
         {"metadata", x->metadata},
         {"schema_id", s(x->schema_id)},
         {"topic", x->topic}};
  if (const auto* x = std::get_if<Message>(&rec))
    f = {{"channel_id", s(x->channel_id)},
         {"data", strs(Bytes(x->data.begin(), x->data.end()))},
         {"log_time", s(x->log_time)},
         {"publish_time", s(x->publish_time)},
         {"sequence", s(x->sequence)}};
  if (const auto* x = std::get_if<DataEnd>(&rec))
    f = {{"data_section_crc", s(x->data_section_crc)}};
  if (const auto* x = std::get_if<Statistics>(&rec))
    f = {{"attachment_count", s(x->attachment_count)},
         {"channel_count", s(x->channel_count)},
         {"channel_message_counts", strs(x->channel_message_counts)},
         {"chunk_count", s(x->chunk_count)},
         {"message_count", s(x->message_count)},
         {"message_end_time", s(x->message_end_time)},
         {"message_start_time", s(x->message_start_time)},
         {"metadata_count", s(x->metadata_count)},
         {"schema_count", s(x->schema_count)}};
  if (const auto* x = std::get_if<ChunkIndex>(&rec))
    f = {{"chunk_length", s(x->chunk_length)},
         {"chunk_start_offset", s(x->chunk_start_offset)},
         {"compressed_size", s(x->compressed_size)},
         {"compression", x->compression},
         {"message_end_time", s(x->message_end_time)},
         {"message_index_length", s(x->message_index_length)},
         {"message_index_offsets", strs(x->message_index_offsets)},
         {"message_start_time", s(x->message_start_time)},
         {"uncompressed_size", s(x->uncompressed_size)}};
  if (const auto* x = std::get_if<SummaryOffset>(&rec))
    f = {{"group_length", s(x->group_length)},
         {"group_opcode", s(x->group_opcode)},
         {"group_start", s(x->group_start)}};
  json fields = json::array();
  for (const auto& [k, v] : f) fields.push_back(json::array({k, v}));
  return json{{"type", type}, {"fields", fields}};
}

bool has_feature(const json& spec, const std::string& f) {
  const auto& v = spec["meta"]["variant"]["features"];
  return std::find(v.begin(), v.end(), f) != v.end();
}

// Lays the JSON's records out as the suite's writer does; every offset, length and CRC the JSON
// states is compared with what our bytes give.
Bytes build(const json& spec, const std::string& name) {
  const bool chunked = has_feature(spec, "ch");
  const bool indexed = has_feature(spec, "mx");
  const Bytes pad = has_feature(spec, "pad") ? kPad : Bytes{};
  std::deque<Bytes> storage;
  std::vector<Bytes> keep;
  Bytes out(std::begin(kMagic), std::end(kMagic));
  Bytes chunk;
  std::map<std::uint16_t, MessageIndex> index;
  ChunkIndex measured;  // where our chunk and its indexes landed
  std::map<std::uint8_t, std::pair<std::uint64_t, std::uint64_t>> groups;
  std::uint64_t summary_start = 0, summary_offset_start = 0;
  bool in_data = true;
  std::size_t messages = 0;
  for (const json& r : spec["records"]) {
    std::vector<Bytes> st;
    const Record rec = from_json(r, st);
    for (auto& b : st) storage.push_back(std::move(b));
    const std::string type = r["type"];
    const std::uint8_t op = static_cast<std::uint8_t>(opcode_of(rec));
    if (in_data && chunked && (type == "Schema" || type == "Channel" || type == "Message")) {
      if (const auto* m = std::get_if<Message>(&rec)) {
        Message copy = *m;
        copy.data = storage.back();
        index[m->channel_id].channel_id = m->channel_id;
        index[m->channel_id].records.emplace_back(m->log_time, chunk.size());
        if (messages++ == 0) measured.message_start_time = measured.message_end_time = m->log_time;
        measured.message_start_time = std::min(measured.message_start_time, m->log_time);
        measured.message_end_time = std::max(measured.message_end_time, m->log_time);
        append_record(chunk, copy);
      } else {
        append_record(chunk, rec);
      }
      continue;
    }
    if (type == "DataEnd") {
      if (!chunk.empty()) {
        measured.chunk_start_offset = out.size();
        append_record(out, Chunk{measured.message_start_time, measured.message_end_time,
                                 chunk.size(), crc32(chunk), "", chunk});
        measured.chunk_length = out.size() - measured.chunk_start_offset;
        for (const auto& [ch, mi] : index) {
          if (!indexed) break;
          measured.message_index_offsets[ch] = out.size();
          append_record(out, mi, pad);
        }
        measured.message_index_length =
            out.size() - measured.chunk_start_offset - measured.chunk_length;
      }
      EXPECT_EQ(std::get<DataEnd>(rec).data_section_crc, crc32(out)) << name << ": data CRC";
      append_record(out, rec);
      in_data = false;
      continue;
    }
    if (type == "Footer") {
      const Footer& f = std::get<Footer>(rec);
      EXPECT_EQ(f.summary_start, summary_start) << name;
      EXPECT_EQ(f.summary_offset_start, summary_offset_start) << name;
      const std::size_t crc_from = summary_start ? summary_start : out.size();
      append_record(out, Footer{summary_start, summary_offset_start, 0});
      out.resize(out.size() - 4);
      const std::uint32_t crc = crc32(std::span(out).subspan(crc_from));
      EXPECT_EQ(f.summary_crc, crc) << name << ": summary CRC";
      FieldWriter(out).u32(crc);
      out.insert(out.end(), std::begin(kMagic), std::end(kMagic));
      continue;
    }
    if (!in_data && summary_start == 0) summary_start = out.size();
    if (type == "SummaryOffset" && summary_offset_start == 0) summary_offset_start = out.size();
    if (const auto* ci = std::get_if<ChunkIndex>(&rec)) {
      EXPECT_EQ(ci->chunk_start_offset, measured.chunk_start_offset) << name;
      EXPECT_EQ(ci->chunk_length, measured.chunk_length) << name;
      EXPECT_EQ(ci->message_index_offsets, measured.message_index_offsets) << name;
      EXPECT_EQ(ci->message_index_length, measured.message_index_length) << name;
      EXPECT_EQ(ci->uncompressed_size, chunk.size()) << name;
    }
    if (const auto* so = std::get_if<SummaryOffset>(&rec)) {
      EXPECT_EQ(so->group_start, groups[so->group_opcode].first) << name << " group " << +op;
      EXPECT_EQ(so->group_length, groups[so->group_opcode].second) << name;
    }
    const std::uint64_t at = out.size();
    append_record(out, rec, pad);
    if (!in_data && type != "SummaryOffset") {
      auto& g = groups[op];
      if (g.second == 0) g.first = at;
      g.second += out.size() - at;
    }
  }
  return out;
}

// Every record of a file, chunk contents in place of their Chunk, message indexes left out: the
// suite's form.
std::vector<json> parse_all(const Bytes& file) {
  std::vector<json> out;
  const auto body = std::span<const std::uint8_t>(file).subspan(8, file.size() - 16);
  std::uint64_t pos = 0;
  RecordView r;
  while (next_record(body, pos, r)) {
    const Record rec = parse_record(r.op, r.content);
    if (const auto* c = std::get_if<Chunk>(&rec)) {
      const Bytes inner =
          decompress(compression_from_string(c->compression), c->records, c->uncompressed_size);
      std::uint64_t ipos = 0;
      RecordView ir;
      while (next_record(inner, ipos, ir)) out.push_back(to_json(parse_record(ir.op, ir.content)));
    } else if (!std::holds_alternative<MessageIndex>(rec)) {
      out.push_back(to_json(rec));
    }
  }
  return out;
}

std::vector<std::pair<std::string, json>> suite() {
  std::vector<std::pair<std::string, json>> out;
  if (!fs::is_directory(kDir)) return out;
  for (const auto& e : fs::directory_iterator(kDir))
    if (e.path().extension() == ".json")
      out.emplace_back(e.path().filename().string(), json::parse(std::ifstream(e.path())));
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  return out;
}

#define SKIP_WITHOUT_SUITE(s) \
  if (s.empty()) GTEST_SKIP() << "no conformance JSON in " << kDir << " (shared data absent)"

TEST(McapConformance, RebuiltFilesGiveTheSuitesOffsetsAndCrcs) {
  const auto s = suite();
  SKIP_WITHOUT_SUITE(s);
  EXPECT_GE(s.size(), 3u);
  for (const auto& [name, spec] : s) {
    const Bytes file = build(spec, name);
    const Footer f = parse_footer(std::span(file).subspan(file.size() - 8 - 20, 20));
    EXPECT_NE(f.summary_crc, 0u) << name;
  }
}

TEST(McapConformance, ParserYieldsExactlyTheSuitesRecords) {
  const auto s = suite();
  SKIP_WITHOUT_SUITE(s);
  for (const auto& [name, spec] : s) {
    const std::vector<json> got = parse_all(build(spec, name));
    ASSERT_EQ(got.size(), spec["records"].size()) << name;
    for (std::size_t i = 0; i < got.size(); ++i)
      EXPECT_EQ(got[i], spec["records"][i]) << name << " record " << i;
  }
}

TEST(McapConformance, ReaderReturnsTheSuitesMessages) {
  const auto s = suite();
  SKIP_WITHOUT_SUITE(s);
  testing::TempDir dir("mcap-conf");
  for (const auto& [name, spec] : s) {
    const Bytes file = build(spec, name);
    const fs::path path = dir / (name + ".mcap");
    std::ofstream(path, std::ios::binary)
        .write(reinterpret_cast<const char*>(file.data()),
               static_cast<std::streamsize>(file.size()));
    std::vector<std::tuple<std::uint64_t, std::uint64_t, Bytes>> want;
    for (const json& r : spec["records"]) {
      if (r["type"] != "Message") continue;
      std::vector<Bytes> st;
      const Message m = std::get<Message>(from_json(r, st));
      want.emplace_back(m.log_time, m.publish_time, st.back());
    }
    // Indexed files come in log-time order (equal times in file order), others in file order.
    if (has_feature(spec, "chx"))
      std::stable_sort(want.begin(), want.end(), [](const auto& a, const auto& b) {
        return std::get<0>(a) < std::get<0>(b);
      });
    const auto reader = open_mcap(path);
    ASSERT_EQ(reader->summary().topics.size(), 1u) << name;
    const TopicInfo& t = reader->summary().topics[0];
    EXPECT_EQ(t.name, "example");
    EXPECT_EQ(t.type, "Example");
    EXPECT_EQ(t.schema_encoding, "c");
    EXPECT_EQ(t.message_encoding, "a");
    EXPECT_EQ(t.message_count, want.size()) << name;
    EXPECT_EQ(t.bytes, 3 * want.size()) << name;
    EXPECT_EQ(reader->summary().indexed, has_feature(spec, "chx")) << name;
    std::vector<std::tuple<std::uint64_t, std::uint64_t, Bytes>> got;
    reader->read({}, [&](const MessageView& v) {
      got.emplace_back(v.log_time_ns, v.publish_time_ns, Bytes(v.data.begin(), v.data.end()));
      return true;
    });
    EXPECT_EQ(got, want) << name;
  }
}

// Our writer on the suite's one-message content gives the record sequence of the suite's file
// with chunks, message and chunk indexes, repeated schemas and channels, statistics and summary
// offsets (chunk contents in place, message indexes left out, as the suite lists them).
TEST(McapConformance, WriterRecordOrderMatchesTheSuite) {
  const auto s = suite();
  SKIP_WITHOUT_SUITE(s);
  const auto it = std::find_if(s.begin(), s.end(), [](const auto& e) {
    return e.first == "OneMessage-ch-chx-mx-pad-rch-rsh-st-sum.json";
  });
  ASSERT_NE(it, s.end());
  testing::TempDir dir("mcap-conf");
  auto w = create_mcap(dir / "one.mcap", WriterOptions{});
  const std::size_t t = w->add_topic("example", "Example", "456", "");
  const Bytes payload = {1, 2, 3};
  w->write(t, 2, payload);
  w->close();
  std::ifstream in(dir / "one.mcap", std::ios::binary);
  const Bytes file((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::vector<json> got = parse_all(file);
  const json& want = it->second["records"];
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i]["type"], want[i]["type"]) << "record " << i;
    if (want[i]["type"] == "SummaryOffset") {  // the same groups, in the same order
      EXPECT_EQ(got[i]["fields"][1], want[i]["fields"][1]) << "record " << i;
    }
  }
}

}  // namespace
}  // namespace ctxmap::bag::mcap
