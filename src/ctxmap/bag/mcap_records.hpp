#pragma once
// The records of the MCAP container (https://mcap.dev/spec): their fields, their little-endian
// serialization and a bounds-checked parser. Parsers take a record's content (the bytes after
// opcode and length) and ignore bytes after the fields they know, as the spec asks of readers, so
// records extended by a later spec version still parse. Views (spans) point into the caller's
// buffer. Every overrun throws core::Error naming the record and field; callers add file and
// offset.
#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <variant>
#include <vector>

namespace ctxmap::bag::mcap {

inline constexpr std::uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};
inline constexpr std::size_t kRecordPrefix = 9;  // opcode + uint64 content length
inline constexpr std::size_t kFooterContent = 20;

enum class Op : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kAttachment = 0x09,
  kAttachmentIndex = 0x0A,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};
std::string op_name(std::uint8_t op);  // "Chunk", or "unknown opcode 0x42"

struct Header {
  std::string profile;
  std::string library;
};
struct Footer {
  std::uint64_t summary_start = 0;
  std::uint64_t summary_offset_start = 0;
  std::uint32_t summary_crc = 0;
};
struct Schema {
  std::uint16_t id = 0;
  std::string name;
  std::string encoding;
  std::vector<std::uint8_t> data;
};
struct Channel {
  std::uint16_t id = 0;
  std::uint16_t schema_id = 0;
  std::string topic;
  std::string message_encoding;
  std::map<std::string, std::string> metadata;
};
struct Message {
  std::uint16_t channel_id = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time = 0;
  std::uint64_t publish_time = 0;
  std::span<const std::uint8_t> data;
};
struct Chunk {
  std::uint64_t message_start_time = 0;
  std::uint64_t message_end_time = 0;
  std::uint64_t uncompressed_size = 0;
  std::uint32_t uncompressed_crc = 0;
  std::string compression;
  std::span<const std::uint8_t> records;  // compressed
};
struct MessageIndex {
  std::uint16_t channel_id = 0;
  std::vector<std::pair<std::uint64_t, std::uint64_t>> records;  // (log_time, offset in chunk)
};
struct ChunkIndex {
  std::uint64_t message_start_time = 0;
  std::uint64_t message_end_time = 0;
  std::uint64_t chunk_start_offset = 0;
  std::uint64_t chunk_length = 0;
  std::map<std::uint16_t, std::uint64_t> message_index_offsets;
  std::uint64_t message_index_length = 0;
  std::string compression;
  std::uint64_t compressed_size = 0;
  std::uint64_t uncompressed_size = 0;
};
struct Attachment {
  std::uint64_t log_time = 0;
  std::uint64_t create_time = 0;
  std::string name;
  std::string content_type;
  std::span<const std::uint8_t> data;
  std::uint32_t crc = 0;
};
struct AttachmentIndex {
  std::uint64_t offset = 0;
  std::uint64_t length = 0;
  std::uint64_t log_time = 0;
  std::uint64_t create_time = 0;
  std::uint64_t data_size = 0;
  std::string name;
  std::string content_type;
};
struct Statistics {
  std::uint64_t message_count = 0;
  std::uint16_t schema_count = 0;
  std::uint32_t channel_count = 0;
  std::uint32_t attachment_count = 0;
  std::uint32_t metadata_count = 0;
  std::uint32_t chunk_count = 0;
  std::uint64_t message_start_time = 0;
  std::uint64_t message_end_time = 0;
  std::map<std::uint16_t, std::uint64_t> channel_message_counts;
};
struct Metadata {
  std::string name;
  std::map<std::string, std::string> metadata;
};
struct MetadataIndex {
  std::uint64_t offset = 0;
  std::uint64_t length = 0;
  std::string name;
};
struct SummaryOffset {
  std::uint8_t group_opcode = 0;
  std::uint64_t group_start = 0;
  std::uint64_t group_length = 0;
};
struct DataEnd {
  std::uint32_t data_section_crc = 0;
};

// A record of an opcode this parser does not know: skipped by its length.
struct Unknown {
  std::uint8_t op = 0;
  std::span<const std::uint8_t> content;
};

using Record = std::variant<Header, Footer, Schema, Channel, Message, Chunk, MessageIndex,
                            ChunkIndex, Attachment, AttachmentIndex, Statistics, Metadata,
                            MetadataIndex, SummaryOffset, DataEnd, Unknown>;

// --- Parsing -------------------------------------------------------------------------------------

Header parse_header(std::span<const std::uint8_t> content);
Footer parse_footer(std::span<const std::uint8_t> content);
Schema parse_schema(std::span<const std::uint8_t> content);
Channel parse_channel(std::span<const std::uint8_t> content);
Message parse_message(std::span<const std::uint8_t> content);
Chunk parse_chunk(std::span<const std::uint8_t> content);
MessageIndex parse_message_index(std::span<const std::uint8_t> content);
ChunkIndex parse_chunk_index(std::span<const std::uint8_t> content);
Attachment parse_attachment(std::span<const std::uint8_t> content);
AttachmentIndex parse_attachment_index(std::span<const std::uint8_t> content);
Statistics parse_statistics(std::span<const std::uint8_t> content);
Metadata parse_metadata(std::span<const std::uint8_t> content);
MetadataIndex parse_metadata_index(std::span<const std::uint8_t> content);
SummaryOffset parse_summary_offset(std::span<const std::uint8_t> content);
DataEnd parse_data_end(std::span<const std::uint8_t> content);
Record parse_record(std::uint8_t op, std::span<const std::uint8_t> content);

// One record inside a buffer (a chunk's records, the summary section).
struct RecordView {
  std::uint8_t op = 0;
  std::uint64_t offset = 0;  // of the opcode, within the buffer
  std::span<const std::uint8_t> content;
};
// Reads the record at pos and advances pos past it; false at the end of the buffer. A record
// whose stated length runs past the buffer throws core::Error (offsets relative to the buffer).
bool next_record(std::span<const std::uint8_t> buffer, std::uint64_t& pos, RecordView& out);

// --- Serialization -------------------------------------------------------------------------------

// The content bytes of a record (without opcode and length).
std::vector<std::uint8_t> content_of(const Record& record);
Op opcode_of(const Record& record);
// Appends opcode, length and content; extra (conformance "pad" data, future fields) goes after
// the content and is counted in the length.
void append_record(std::vector<std::uint8_t>& out, const Record& record,
                   std::span<const std::uint8_t> extra = {});
// The fast path of writers: a Message record without copying its payload twice.
void append_message(std::vector<std::uint8_t>& out, std::uint16_t channel_id,
                    std::uint32_t sequence, std::uint64_t log_time, std::uint64_t publish_time,
                    std::span<const std::uint8_t> data);
// A Chunk record's bytes up to (and including) the records length; the compressed records follow.
std::vector<std::uint8_t> chunk_prefix(const Chunk& chunk_without_records,
                                       std::uint64_t records_size);

// --- Little-endian primitives --------------------------------------------------------------------

// Reads fields front to back; every read checks the bytes left and throws core::Error naming the
// record and field ("Channel.topic: needs 12 bytes, 3 left").
class FieldReader {
 public:
  FieldReader(std::span<const std::uint8_t> data, const char* record)
      : data_(data), record_(record) {}
  std::uint8_t u8(const char* field);
  std::uint16_t u16(const char* field);
  std::uint32_t u32(const char* field);
  std::uint64_t u64(const char* field);
  std::string string(const char* field);
  std::span<const std::uint8_t> bytes(std::uint64_t size, const char* field);
  std::span<const std::uint8_t> u32_prefixed(const char* field);
  std::span<const std::uint8_t> u64_prefixed(const char* field);
  std::map<std::string, std::string> string_map(const char* field);
  std::map<std::uint16_t, std::uint64_t> u16_u64_map(const char* field);
  std::span<const std::uint8_t> rest() const { return data_.subspan(pos_); }

 private:
  void need(std::uint64_t n, const char* field) const;
  std::span<const std::uint8_t> data_;
  const char* record_;
  std::size_t pos_ = 0;
};

class FieldWriter {
 public:
  explicit FieldWriter(std::vector<std::uint8_t>& out) : out_(out) {}
  void u8(std::uint8_t v) { out_.push_back(v); }
  void u16(std::uint16_t v) { le(v, 2); }
  void u32(std::uint32_t v) { le(v, 4); }
  void u64(std::uint64_t v) { le(v, 8); }
  void string(const std::string& s);
  void bytes(std::span<const std::uint8_t> b) { out_.insert(out_.end(), b.begin(), b.end()); }
  void u32_prefixed(std::span<const std::uint8_t> b);
  void string_map(const std::map<std::string, std::string>& m);
  void u16_u64_map(const std::map<std::uint16_t, std::uint64_t>& m);

 private:
  void le(std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) out_.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  std::vector<std::uint8_t>& out_;
};

std::uint64_t load_u64(const std::uint8_t* p);
std::uint32_t load_u32(const std::uint8_t* p);

}  // namespace ctxmap::bag::mcap
