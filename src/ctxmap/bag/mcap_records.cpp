#include "ctxmap/bag/mcap_records.hpp"

#include <bit>
#include <cstring>

#include "ctxmap/core/error.hpp"

namespace ctxmap::bag::mcap {

static_assert(std::endian::native == std::endian::little,
              "the MCAP primitives load little-endian integers with memcpy");

std::string op_name(std::uint8_t op) {
  static const char* const kNames[] = {
      "Header",     "Footer",       "Schema",        "Channel",       "Message",
      "Chunk",      "MessageIndex", "ChunkIndex",    "Attachment",    "AttachmentIndex",
      "Statistics", "Metadata",     "MetadataIndex", "SummaryOffset", "DataEnd"};
  if (op >= 1 && op <= 15) return kNames[op - 1];
  static const char* const kHex = "0123456789abcdef";
  return std::string("unknown opcode 0x") + kHex[op >> 4] + kHex[op & 15];
}

std::uint64_t load_u64(const std::uint8_t* p) {
  std::uint64_t v;
  std::memcpy(&v, p, 8);
  return v;
}
std::uint32_t load_u32(const std::uint8_t* p) {
  std::uint32_t v;
  std::memcpy(&v, p, 4);
  return v;
}

// --- FieldReader ---------------------------------------------------------------------------------

void FieldReader::need(std::uint64_t n, const char* field) const {
  const std::uint64_t left = data_.size() - pos_;
  if (n > left)
    throw core::Error(std::string(record_) + "." + field + ": needs " + std::to_string(n) +
                      " bytes, " + std::to_string(left) + " left in the record");
}
std::uint8_t FieldReader::u8(const char* field) {
  need(1, field);
  return data_[pos_++];
}
std::uint16_t FieldReader::u16(const char* field) {
  need(2, field);
  const auto v = static_cast<std::uint16_t>(data_[pos_] | (data_[pos_ + 1] << 8));
  pos_ += 2;
  return v;
}
std::uint32_t FieldReader::u32(const char* field) {
  need(4, field);
  const std::uint32_t v = load_u32(data_.data() + pos_);
  pos_ += 4;
  return v;
}
std::uint64_t FieldReader::u64(const char* field) {
  need(8, field);
  const std::uint64_t v = load_u64(data_.data() + pos_);
  pos_ += 8;
  return v;
}
std::span<const std::uint8_t> FieldReader::bytes(std::uint64_t size, const char* field) {
  need(size, field);
  const auto out = data_.subspan(pos_, size);
  pos_ += size;
  return out;
}
std::span<const std::uint8_t> FieldReader::u32_prefixed(const char* field) {
  const std::uint32_t n = u32(field);
  return bytes(n, field);
}
std::span<const std::uint8_t> FieldReader::u64_prefixed(const char* field) {
  const std::uint64_t n = u64(field);
  return bytes(n, field);
}
std::string FieldReader::string(const char* field) {
  const auto b = u32_prefixed(field);
  return {reinterpret_cast<const char*>(b.data()), b.size()};
}
std::map<std::string, std::string> FieldReader::string_map(const char* field) {
  FieldReader inner(u32_prefixed(field), record_);
  std::map<std::string, std::string> m;
  while (!inner.rest().empty()) {
    std::string key = inner.string(field);
    m[std::move(key)] = inner.string(field);
  }
  return m;
}
std::map<std::uint16_t, std::uint64_t> FieldReader::u16_u64_map(const char* field) {
  FieldReader inner(u32_prefixed(field), record_);
  std::map<std::uint16_t, std::uint64_t> m;
  while (!inner.rest().empty()) {
    const std::uint16_t key = inner.u16(field);
    m[key] = inner.u64(field);
  }
  return m;
}

// --- FieldWriter ---------------------------------------------------------------------------------

void FieldWriter::string(const std::string& s) {
  u32(static_cast<std::uint32_t>(s.size()));
  out_.insert(out_.end(), s.begin(), s.end());
}
void FieldWriter::u32_prefixed(std::span<const std::uint8_t> b) {
  u32(static_cast<std::uint32_t>(b.size()));
  bytes(b);
}
void FieldWriter::string_map(const std::map<std::string, std::string>& m) {
  std::vector<std::uint8_t> inner;
  FieldWriter w(inner);
  for (const auto& [k, v] : m) {
    w.string(k);
    w.string(v);
  }
  u32_prefixed(inner);
}
void FieldWriter::u16_u64_map(const std::map<std::uint16_t, std::uint64_t>& m) {
  u32(static_cast<std::uint32_t>(m.size() * 10));
  for (const auto& [k, v] : m) {
    u16(k);
    u64(v);
  }
}

// --- Parsing -------------------------------------------------------------------------------------

Header parse_header(std::span<const std::uint8_t> c) {
  FieldReader r(c, "Header");
  Header h;
  h.profile = r.string("profile");
  h.library = r.string("library");
  return h;
}
Footer parse_footer(std::span<const std::uint8_t> c) {
  FieldReader r(c, "Footer");
  Footer f;
  f.summary_start = r.u64("summary_start");
  f.summary_offset_start = r.u64("summary_offset_start");
  f.summary_crc = r.u32("summary_crc");
  return f;
}
Schema parse_schema(std::span<const std::uint8_t> c) {
  FieldReader r(c, "Schema");
  Schema s;
  s.id = r.u16("id");
  s.name = r.string("name");
  s.encoding = r.string("encoding");
  const auto d = r.u32_prefixed("data");
  s.data.assign(d.begin(), d.end());
  return s;
}
Channel parse_channel(std::span<const std::uint8_t> c) {
  FieldReader r(c, "Channel");
  Channel ch;
  ch.id = r.u16("id");
  ch.schema_id = r.u16("schema_id");
  ch.topic = r.string("topic");
  ch.message_encoding = r.string("message_encoding");
  ch.metadata = r.string_map("metadata");
  return ch;
}
Message parse_message(std::span<const std::uint8_t> c) {
  FieldReader r(c, "Message");
  Message m;
  m.channel_id = r.u16("channel_id");
  m.sequence = r.u32("sequence");
  m.log_time = r.u64("log_time");
  m.publish_time = r.u64("publish_time");
  m.data = r.rest();  // the payload is the rest of the record: Message is never extended
  return m;
}
Chunk parse_chunk(std::span<const std::uint8_t> c) {
  FieldReader r(c, "Chunk");
  Chunk ch;
  ch.message_start_time = r.u64("message_start_time");
  ch.message_end_time = r.u64("message_end_time");
  ch.uncompressed_size = r.u64("uncompressed_size");
  ch.uncompressed_crc = r.u32("uncompressed_crc");
  ch.compression = r.string("compression");
  ch.records = r.u64_prefixed("records");
  return ch;
}
MessageIndex parse_message_index(std::span<const std::uint8_t> c) {
  FieldReader r(c, "MessageIndex");
  MessageIndex mi;
  mi.channel_id = r.u16("channel_id");
  FieldReader entries(r.u32_prefixed("records"), "MessageIndex");
  // Sized by the bytes present, not by a count a header claims.
  mi.records.reserve(entries.rest().size() / 16);
  while (!entries.rest().empty()) {
    const std::uint64_t t = entries.u64("records.log_time");
    mi.records.emplace_back(t, entries.u64("records.offset"));
  }
  return mi;
}
ChunkIndex parse_chunk_index(std::span<const std::uint8_t> c) {
  FieldReader r(c, "ChunkIndex");
  ChunkIndex ci;
  ci.message_start_time = r.u64("message_start_time");
  ci.message_end_time = r.u64("message_end_time");
  ci.chunk_start_offset = r.u64("chunk_start_offset");
  ci.chunk_length = r.u64("chunk_length");
  ci.message_index_offsets = r.u16_u64_map("message_index_offsets");
  ci.message_index_length = r.u64("message_index_length");
  ci.compression = r.string("compression");
  ci.compressed_size = r.u64("compressed_size");
  ci.uncompressed_size = r.u64("uncompressed_size");
  return ci;
}
Attachment parse_attachment(std::span<const std::uint8_t> c) {
  FieldReader r(c, "Attachment");
  Attachment a;
  a.log_time = r.u64("log_time");
  a.create_time = r.u64("create_time");
  a.name = r.string("name");
  a.content_type = r.string("content_type");
  a.data = r.u64_prefixed("data");
  a.crc = r.u32("crc");
  return a;
}
AttachmentIndex parse_attachment_index(std::span<const std::uint8_t> c) {
  FieldReader r(c, "AttachmentIndex");
  AttachmentIndex a;
  a.offset = r.u64("offset");
  a.length = r.u64("length");
  a.log_time = r.u64("log_time");
  a.create_time = r.u64("create_time");
  a.data_size = r.u64("data_size");
  a.name = r.string("name");
  a.content_type = r.string("content_type");
  return a;
}
Statistics parse_statistics(std::span<const std::uint8_t> c) {
  FieldReader r(c, "Statistics");
  Statistics s;
  s.message_count = r.u64("message_count");
  s.schema_count = r.u16("schema_count");
  s.channel_count = r.u32("channel_count");
  s.attachment_count = r.u32("attachment_count");
  s.metadata_count = r.u32("metadata_count");
  s.chunk_count = r.u32("chunk_count");
  s.message_start_time = r.u64("message_start_time");
  s.message_end_time = r.u64("message_end_time");
  s.channel_message_counts = r.u16_u64_map("channel_message_counts");
  return s;
}
Metadata parse_metadata(std::span<const std::uint8_t> c) {
  FieldReader r(c, "Metadata");
  Metadata m;
  m.name = r.string("name");
  m.metadata = r.string_map("metadata");
  return m;
}
MetadataIndex parse_metadata_index(std::span<const std::uint8_t> c) {
  FieldReader r(c, "MetadataIndex");
  MetadataIndex m;
  m.offset = r.u64("offset");
  m.length = r.u64("length");
  m.name = r.string("name");
  return m;
}
SummaryOffset parse_summary_offset(std::span<const std::uint8_t> c) {
  FieldReader r(c, "SummaryOffset");
  SummaryOffset s;
  s.group_opcode = r.u8("group_opcode");
  s.group_start = r.u64("group_start");
  s.group_length = r.u64("group_length");
  return s;
}
DataEnd parse_data_end(std::span<const std::uint8_t> c) {
  FieldReader r(c, "DataEnd");
  return DataEnd{r.u32("data_section_crc")};
}

Record parse_record(std::uint8_t op, std::span<const std::uint8_t> c) {
  switch (static_cast<Op>(op)) {
    case Op::kHeader:
      return parse_header(c);
    case Op::kFooter:
      return parse_footer(c);
    case Op::kSchema:
      return parse_schema(c);
    case Op::kChannel:
      return parse_channel(c);
    case Op::kMessage:
      return parse_message(c);
    case Op::kChunk:
      return parse_chunk(c);
    case Op::kMessageIndex:
      return parse_message_index(c);
    case Op::kChunkIndex:
      return parse_chunk_index(c);
    case Op::kAttachment:
      return parse_attachment(c);
    case Op::kAttachmentIndex:
      return parse_attachment_index(c);
    case Op::kStatistics:
      return parse_statistics(c);
    case Op::kMetadata:
      return parse_metadata(c);
    case Op::kMetadataIndex:
      return parse_metadata_index(c);
    case Op::kSummaryOffset:
      return parse_summary_offset(c);
    case Op::kDataEnd:
      return parse_data_end(c);
  }
  return Unknown{op, c};
}

bool next_record(std::span<const std::uint8_t> buffer, std::uint64_t& pos, RecordView& out) {
  if (pos >= buffer.size()) return false;
  const std::uint64_t left = buffer.size() - pos;
  if (left < kRecordPrefix)
    throw core::Error("record at byte " + std::to_string(pos) + ": " + std::to_string(left) +
                      " bytes left, less than an opcode and length");
  const std::uint8_t op = buffer[pos];
  const std::uint64_t length = load_u64(buffer.data() + pos + 1);
  if (length > left - kRecordPrefix)
    throw core::Error(op_name(op) + " record at byte " + std::to_string(pos) + " states " +
                      std::to_string(length) + " bytes, only " +
                      std::to_string(left - kRecordPrefix) + " follow");
  out.op = op;
  out.offset = pos;
  out.content = buffer.subspan(pos + kRecordPrefix, length);
  pos += kRecordPrefix + length;
  return true;
}

// --- Serialization -------------------------------------------------------------------------------

namespace {

struct ContentWriter {
  FieldWriter& w;
  void operator()(const Header& h) {
    w.string(h.profile);
    w.string(h.library);
  }
  void operator()(const Footer& f) {
    w.u64(f.summary_start);
    w.u64(f.summary_offset_start);
    w.u32(f.summary_crc);
  }
  void operator()(const Schema& s) {
    w.u16(s.id);
    w.string(s.name);
    w.string(s.encoding);
    w.u32_prefixed(s.data);
  }
  void operator()(const Channel& c) {
    w.u16(c.id);
    w.u16(c.schema_id);
    w.string(c.topic);
    w.string(c.message_encoding);
    w.string_map(c.metadata);
  }
  void operator()(const Message& m) {
    w.u16(m.channel_id);
    w.u32(m.sequence);
    w.u64(m.log_time);
    w.u64(m.publish_time);
    w.bytes(m.data);
  }
  void operator()(const Chunk& c) {
    w.u64(c.message_start_time);
    w.u64(c.message_end_time);
    w.u64(c.uncompressed_size);
    w.u32(c.uncompressed_crc);
    w.string(c.compression);
    w.u64(c.records.size());
    w.bytes(c.records);
  }
  void operator()(const MessageIndex& m) {
    w.u16(m.channel_id);
    w.u32(static_cast<std::uint32_t>(m.records.size() * 16));
    for (const auto& [t, o] : m.records) {
      w.u64(t);
      w.u64(o);
    }
  }
  void operator()(const ChunkIndex& c) {
    w.u64(c.message_start_time);
    w.u64(c.message_end_time);
    w.u64(c.chunk_start_offset);
    w.u64(c.chunk_length);
    w.u16_u64_map(c.message_index_offsets);
    w.u64(c.message_index_length);
    w.string(c.compression);
    w.u64(c.compressed_size);
    w.u64(c.uncompressed_size);
  }
  void operator()(const Attachment& a) {
    w.u64(a.log_time);
    w.u64(a.create_time);
    w.string(a.name);
    w.string(a.content_type);
    w.u64(a.data.size());
    w.bytes(a.data);
    w.u32(a.crc);
  }
  void operator()(const AttachmentIndex& a) {
    w.u64(a.offset);
    w.u64(a.length);
    w.u64(a.log_time);
    w.u64(a.create_time);
    w.u64(a.data_size);
    w.string(a.name);
    w.string(a.content_type);
  }
  void operator()(const Statistics& s) {
    w.u64(s.message_count);
    w.u16(s.schema_count);
    w.u32(s.channel_count);
    w.u32(s.attachment_count);
    w.u32(s.metadata_count);
    w.u32(s.chunk_count);
    w.u64(s.message_start_time);
    w.u64(s.message_end_time);
    w.u16_u64_map(s.channel_message_counts);
  }
  void operator()(const Metadata& m) {
    w.string(m.name);
    w.string_map(m.metadata);
  }
  void operator()(const MetadataIndex& m) {
    w.u64(m.offset);
    w.u64(m.length);
    w.string(m.name);
  }
  void operator()(const SummaryOffset& s) {
    w.u8(s.group_opcode);
    w.u64(s.group_start);
    w.u64(s.group_length);
  }
  void operator()(const DataEnd& d) { w.u32(d.data_section_crc); }
  void operator()(const Unknown& u) { w.bytes(u.content); }
};

}  // namespace

std::vector<std::uint8_t> content_of(const Record& record) {
  std::vector<std::uint8_t> out;
  FieldWriter w(out);
  std::visit(ContentWriter{w}, record);
  return out;
}

Op opcode_of(const Record& record) {
  if (const auto* u = std::get_if<Unknown>(&record)) return static_cast<Op>(u->op);
  // The variant's alternatives are in opcode order, Header = 1.
  return static_cast<Op>(record.index() + 1);
}

void append_record(std::vector<std::uint8_t>& out, const Record& record,
                   std::span<const std::uint8_t> extra) {
  const std::vector<std::uint8_t> content = content_of(record);
  FieldWriter w(out);
  w.u8(static_cast<std::uint8_t>(opcode_of(record)));
  w.u64(content.size() + extra.size());
  w.bytes(content);
  w.bytes(extra);
}

void append_message(std::vector<std::uint8_t>& out, std::uint16_t channel_id,
                    std::uint32_t sequence, std::uint64_t log_time, std::uint64_t publish_time,
                    std::span<const std::uint8_t> data) {
  FieldWriter w(out);
  w.u8(static_cast<std::uint8_t>(Op::kMessage));
  w.u64(22 + data.size());
  w.u16(channel_id);
  w.u32(sequence);
  w.u64(log_time);
  w.u64(publish_time);
  w.bytes(data);
}

std::vector<std::uint8_t> chunk_prefix(const Chunk& c, std::uint64_t records_size) {
  std::vector<std::uint8_t> out;
  FieldWriter w(out);
  w.u8(static_cast<std::uint8_t>(Op::kChunk));
  w.u64(8 + 8 + 8 + 4 + 4 + c.compression.size() + 8 + records_size);
  w.u64(c.message_start_time);
  w.u64(c.message_end_time);
  w.u64(c.uncompressed_size);
  w.u32(c.uncompressed_crc);
  w.string(c.compression);
  w.u64(records_size);
  return out;
}

}  // namespace ctxmap::bag::mcap
