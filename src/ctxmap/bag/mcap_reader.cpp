#include "ctxmap/bag/mcap_reader.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <map>
#include <optional>
#include <queue>

#include "ctxmap/bag/compression.hpp"
#include "ctxmap/bag/crc32.hpp"
#include "ctxmap/bag/mcap_records.hpp"
#include "ctxmap/core/error.hpp"

namespace ctxmap::bag {
namespace {

using namespace mcap;  // NOLINT: the record types are this file's vocabulary

core::ErrorLocation where(const std::string& file) {
  return core::ErrorLocation{file, 0, ""};
}

constexpr std::uint64_t kFooterRecord = kRecordPrefix + kFooterContent;
constexpr std::uint64_t kMessageFraming = kRecordPrefix + 22;  // opcode, length, fixed fields
constexpr std::uint64_t kPiece = 1u << 20;  // records not kept are streamed in pieces this big

// pread on a file descriptor: chunks are read where they lie, never the whole file.
class File {
 public:
  explicit File(const std::filesystem::path& path) : name_(path.string()) {
    fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd_ < 0)
      throw core::Error(std::string("cannot open: ") + std::strerror(errno), where(name_));
    struct stat st {};
    if (::fstat(fd_, &st) != 0) {
      ::close(fd_);
      throw core::Error(std::string("cannot stat: ") + std::strerror(errno), where(name_));
    }
    size_ = static_cast<std::uint64_t>(st.st_size);
  }
  ~File() { ::close(fd_); }
  File(const File&) = delete;
  File& operator=(const File&) = delete;

  std::uint64_t size() const { return size_; }
  const std::string& name() const { return name_; }
  bool fits(std::uint64_t offset, std::uint64_t n) const {
    return offset <= size_ && n <= size_ - offset;
  }
  // The caller checks fits() first, so no buffer is ever sized beyond the file.
  void read(std::uint64_t offset, std::uint64_t n, std::vector<std::uint8_t>& out) const {
    if (!fits(offset, n))
      throw core::Error("read of " + std::to_string(n) + " bytes at byte " +
                            std::to_string(offset) + " passes the end of the file (" +
                            std::to_string(size_) + " bytes)",
                        where(name_));
    out.resize(n);
    std::uint64_t done = 0;
    while (done < n) {
      const ssize_t got =
          ::pread(fd_, out.data() + done, n - done, static_cast<off_t>(offset + done));
      if (got < 0 && errno == EINTR) continue;
      if (got <= 0)
        throw core::Error("read failed at byte " + std::to_string(offset + done) + ": " +
                              (got < 0 ? std::strerror(errno) : "unexpected end of file"),
                          where(name_));
      done += static_cast<std::uint64_t>(got);
    }
  }

 private:
  std::string name_;
  int fd_ = -1;
  std::uint64_t size_ = 0;
};

// One message of a loaded chunk, its payload inside the chunk's records.
struct Entry {
  std::uint64_t log_time = 0;
  std::uint64_t publish_time = 0;
  std::size_t topic = 0;
  std::size_t data_offset = 0;
  std::size_t data_size = 0;
};

struct LoadedChunk {
  std::uint64_t file_offset = 0;
  std::vector<std::uint8_t> raw;           // the Chunk record as read
  std::vector<std::uint8_t> decompressed;  // empty for uncompressed chunks
  std::span<const std::uint8_t> records;
  std::vector<Entry> entries;  // stable-sorted by log time
  std::size_t next = 0;
};

// Which topics a read delivers; topics met only inside chunks (absent from the summary) count as
// wanted when every topic is.
struct Filter {
  std::vector<bool> topics;
  bool all = true;
  bool operator()(std::size_t t) const { return all || (t < topics.size() && topics[t]); }
};

// The running data-section CRC of a read that covers the file in order from byte 0.
struct DataCrc {
  Crc32 crc;
  std::uint64_t pos = 0;
  bool live = true;
};

class McapReader final : public BagReader {
 public:
  explicit McapReader(const std::filesystem::path& path) : file_(path) {
    summary_.storage = Storage::kMcap;
    summary_.files = {path};
    check_magic();
    if (open_indexed()) return;
    summary_.indexed = false;
    scan(nullptr, Filter{}, true);
  }

  const BagSummary& summary() const override { return summary_; }
  std::vector<std::string> warnings() const override { return summary_.warnings; }

  void read(const std::vector<std::size_t>& topics,
            const std::function<bool(const MessageView&)>& visit) override {
    Filter wanted{std::vector<bool>(summary_.topics.size(), false), topics.empty()};
    for (const std::size_t t : topics)
      if (t < wanted.topics.size()) wanted.topics[t] = true;
    if (indexed_)
      read_indexed(wanted, visit);
    else
      scan(&visit, wanted, false);
  }

 private:
  [[noreturn]] void fail(std::uint64_t offset, const std::string& what) const {
    throw core::Error(what + " (at byte offset " + std::to_string(offset) + ")",
                      where(file_.name()));
  }
  void warn(const std::string& w) {
    if (std::find(summary_.warnings.begin(), summary_.warnings.end(), w) == summary_.warnings.end())
      summary_.warnings.push_back(w);
  }
  // Runs a parser, turning its error into one naming this file and the record's offset.
  template <typename F>
  auto at(std::uint64_t offset, F&& f) const {
    try {
      return f();
    } catch (const core::Error& e) {
      if (!e.location().file.empty()) throw;
      fail(offset, e.message());
    }
  }

  void check_magic() {
    std::vector<std::uint8_t> head;
    if (!file_.fits(0, 8))
      throw core::Error("not an MCAP file: shorter than its magic", where(file_.name()));
    file_.read(0, 8, head);
    if (!std::equal(head.begin(), head.end(), std::begin(kMagic)))
      throw core::Error("not an MCAP file: no leading magic \\x89MCAP0\\r\\n", where(file_.name()));
  }

  bool open_indexed();
  std::optional<Footer> read_footer();
  void load_summary(const Footer& footer, std::uint64_t footer_offset);
  void add_schema(Schema s) {
    if (s.id != 0) schemas_.try_emplace(s.id, std::move(s));
  }
  std::size_t add_channel(const Channel& c, std::uint64_t offset);
  void count_from_message_indexes();
  void count_by_loading_chunks();
  void load_chunk(const ChunkIndex& ci, LoadedChunk& out, const Filter& wanted, DataCrc* crc);
  void decode_chunk(std::uint64_t offset, std::span<const std::uint8_t> content, LoadedChunk& out);
  void collect_entries(std::uint64_t offset, LoadedChunk& out, const Filter& wanted);
  void read_indexed(const Filter& wanted, const std::function<bool(const MessageView&)>& visit);
  void crc_range(DataCrc& crc, std::uint64_t end);
  void finish_data_crc(DataCrc& crc);
  void scan(const std::function<bool(const MessageView&)>* visit, const Filter& wanted,
            bool counting);
  bool scan_record(std::uint8_t op, std::uint64_t pos, std::uint64_t length, Crc32& crc,
                   const std::function<bool(const MessageView&)>* visit, const Filter& wanted,
                   bool counting, std::uint64_t& messages);
  bool deliver(const Entry& e, std::span<const std::uint8_t> records,
               const std::function<bool(const MessageView&)>& visit) const {
    MessageView v;
    v.topic = e.topic;
    v.log_time_ns = static_cast<std::int64_t>(e.log_time);
    v.publish_time_ns = static_cast<std::int64_t>(e.publish_time);
    v.data = records.subspan(e.data_offset, e.data_size);
    return visit(v);
  }
  void count(const Entry& e) {
    TopicInfo& t = summary_.topics[e.topic];
    ++t.message_count;
    t.bytes += e.data_size;
    const auto time = static_cast<std::int64_t>(e.log_time);
    if (summary_.message_count == 0 || time < summary_.start_ns) summary_.start_ns = time;
    if (summary_.message_count == 0 || time > summary_.end_ns) summary_.end_ns = time;
    ++summary_.message_count;
  }

  File file_;
  BagSummary summary_;
  std::map<std::uint16_t, Schema> schemas_;
  std::map<std::uint16_t, std::size_t> channel_topic_;  // channel id -> index in summary_.topics
  std::vector<ChunkIndex> chunks_;                      // message_start_time order
  std::optional<Statistics> statistics_;
  bool indexed_ = false;
};

std::size_t McapReader::add_channel(const Channel& c, std::uint64_t offset) {
  if (const auto it = channel_topic_.find(c.id); it != channel_topic_.end()) return it->second;
  TopicInfo t;
  t.name = c.topic;
  t.message_encoding = c.message_encoding;
  t.encoding = c.message_encoding == "ros1" ? Encoding::kRos1 : Encoding::kCdr;
  if (c.schema_id != 0) {
    const auto s = schemas_.find(c.schema_id);
    if (s == schemas_.end())
      fail(offset, "Channel " + std::to_string(c.id) + " ('" + c.topic + "') refers to schema " +
                       std::to_string(c.schema_id) + ", which no Schema record before it defines");
    t.type = s->second.name;
    t.schema_encoding = s->second.encoding;
    t.schema.assign(s->second.data.begin(), s->second.data.end());
  }
  if (const auto q = c.metadata.find("offered_qos_profiles"); q != c.metadata.end())
    t.offered_qos = q->second;
  summary_.topics.push_back(std::move(t));
  channel_topic_[c.id] = summary_.topics.size() - 1;
  return summary_.topics.size() - 1;
}

std::optional<Footer> McapReader::read_footer() {
  if (file_.size() < 8 + kFooterRecord + 8) return std::nullopt;
  std::vector<std::uint8_t> tail;
  const std::uint64_t footer_offset = file_.size() - 8 - kFooterRecord;
  file_.read(footer_offset, kFooterRecord + 8, tail);
  if (!std::equal(std::begin(kMagic), std::end(kMagic), tail.begin() + kFooterRecord))
    return std::nullopt;
  if (tail[0] != static_cast<std::uint8_t>(Op::kFooter) || load_u64(&tail[1]) != kFooterContent)
    return std::nullopt;
  return parse_footer(std::span(tail).subspan(kRecordPrefix, kFooterContent));
}

bool McapReader::open_indexed() {
  const auto footer = read_footer();
  if (!footer) {
    warn(file_.name() +
         ": no footer (a recorder that crashed?); reading the data section "
         "sequentially");
    return false;
  }
  if (footer->summary_start == 0) {
    warn(file_.name() + ": no summary section; reading the data section sequentially");
    return false;
  }
  load_summary(*footer, file_.size() - 8 - kFooterRecord);
  if (statistics_ && statistics_->chunk_count != chunks_.size()) {
    warn(file_.name() + ": the summary indexes " + std::to_string(chunks_.size()) + " of " +
         std::to_string(statistics_->chunk_count) +
         " chunks; reading the data section sequentially");
    return false;
  }
  // Messages outside chunks cannot be indexed: a summary without chunk indexes says nothing about
  // where the messages are, unless its statistics say there are none.
  if (chunks_.empty() && !(statistics_ && statistics_->message_count == 0)) return false;
  std::stable_sort(chunks_.begin(), chunks_.end(), [](const ChunkIndex& a, const ChunkIndex& b) {
    return a.message_start_time != b.message_start_time
               ? a.message_start_time < b.message_start_time
               : a.chunk_start_offset < b.chunk_start_offset;
  });
  const bool all_indexed = std::all_of(chunks_.begin(), chunks_.end(), [](const ChunkIndex& c) {
    return !c.message_index_offsets.empty();
  });
  // A summary without the Channel records its indexes refer to (the spec asks for them, not every
  // writer has them): the channels are found inside the chunks.
  const bool channels_known = std::all_of(chunks_.begin(), chunks_.end(), [&](const ChunkIndex& c) {
    return std::all_of(c.message_index_offsets.begin(), c.message_index_offsets.end(),
                       [&](const auto& kv) { return channel_topic_.count(kv.first) > 0; });
  });
  if (all_indexed && channels_known)
    count_from_message_indexes();
  else
    count_by_loading_chunks();
  indexed_ = true;
  return true;
}

void McapReader::load_summary(const Footer& footer, std::uint64_t footer_offset) {
  if (footer.summary_start < 8 || footer.summary_start > footer_offset)
    fail(footer_offset, "Footer: summary_start " + std::to_string(footer.summary_start) +
                            " lies outside the file's records");
  std::vector<std::uint8_t> bytes;
  file_.read(footer.summary_start, footer_offset - footer.summary_start + kRecordPrefix + 16,
             bytes);
  if (footer.summary_crc != 0) {
    const std::uint32_t crc = crc32(bytes);
    if (crc != footer.summary_crc)
      fail(footer_offset, "Footer: summary CRC mismatch (stored " +
                              std::to_string(footer.summary_crc) + ", computed " +
                              std::to_string(crc) + ")");
  }
  const auto summary =
      std::span<const std::uint8_t>(bytes).first(footer_offset - footer.summary_start);
  std::uint64_t pos = 0;
  RecordView r;
  while (at(footer.summary_start + pos, [&] { return next_record(summary, pos, r); })) {
    const std::uint64_t offset = footer.summary_start + r.offset;
    switch (static_cast<Op>(r.op)) {
      case Op::kSchema:
        add_schema(at(offset, [&] { return parse_schema(r.content); }));
        break;
      case Op::kChannel: {
        const Channel c = at(offset, [&] { return parse_channel(r.content); });
        add_channel(c, offset);
        break;
      }
      case Op::kStatistics:
        statistics_ = at(offset, [&] { return parse_statistics(r.content); });
        break;
      case Op::kChunkIndex:
        chunks_.push_back(at(offset, [&] { return parse_chunk_index(r.content); }));
        break;
      default:  // attachment and metadata indexes, summary offsets, unknown opcodes
        break;
    }
  }
}

void McapReader::count_from_message_indexes() {
  std::vector<std::uint8_t> bytes;
  std::vector<std::pair<std::uint64_t, std::size_t>> offsets;  // (offset in chunk, topic)
  for (const ChunkIndex& ci : chunks_) {
    const std::uint64_t start = ci.chunk_start_offset + ci.chunk_length;
    if (ci.chunk_start_offset > file_.size() || !file_.fits(start, ci.message_index_length))
      fail(ci.chunk_start_offset,
           "ChunkIndex: the chunk's message indexes lie past the file's end");
    file_.read(start, ci.message_index_length, bytes);
    offsets.clear();
    std::uint64_t pos = 0;
    RecordView r;
    while (at(start + pos, [&] { return next_record(bytes, pos, r); })) {
      if (r.op != static_cast<std::uint8_t>(Op::kMessageIndex)) continue;
      const MessageIndex mi = at(start + r.offset, [&] { return parse_message_index(r.content); });
      const auto ch = channel_topic_.find(mi.channel_id);
      if (ch == channel_topic_.end())
        fail(start + r.offset, "MessageIndex: channel " + std::to_string(mi.channel_id) +
                                   " has no Channel record in the summary");
      for (const auto& [time, offset] : mi.records) {
        if (offset >= ci.uncompressed_size)
          fail(start + r.offset,
               "MessageIndex: offset " + std::to_string(offset) + " lies outside its chunk");
        offsets.emplace_back(offset, ch->second);
        count(Entry{time, time, ch->second, 0, 0});
      }
    }
    std::sort(offsets.begin(), offsets.end());
    for (std::size_t i = 0; i < offsets.size(); ++i) {
      const std::uint64_t end =
          i + 1 < offsets.size() ? offsets[i + 1].first : ci.uncompressed_size;
      const std::uint64_t gap = end - offsets[i].first;
      summary_.topics[offsets[i].second].bytes += gap > kMessageFraming ? gap - kMessageFraming : 0;
    }
  }
  if (statistics_ && statistics_->message_count > 0) {
    summary_.start_ns = static_cast<std::int64_t>(statistics_->message_start_time);
    summary_.end_ns = static_cast<std::int64_t>(statistics_->message_end_time);
  }
}

void McapReader::count_by_loading_chunks() {
  for (const ChunkIndex& ci : chunks_) {
    LoadedChunk chunk;
    load_chunk(ci, chunk, Filter{}, nullptr);
    for (const Entry& e : chunk.entries) count(e);
  }
}

void McapReader::load_chunk(const ChunkIndex& ci, LoadedChunk& out, const Filter& wanted,
                            DataCrc* crc) {
  const std::uint64_t off = ci.chunk_start_offset;
  if (off < 8 || ci.chunk_length < kRecordPrefix || !file_.fits(off, ci.chunk_length))
    fail(off, "ChunkIndex: a chunk of " + std::to_string(ci.chunk_length) +
                  " bytes at this offset lies outside the file");
  out.file_offset = off;
  file_.read(off, ci.chunk_length, out.raw);
  if (out.raw[0] != static_cast<std::uint8_t>(Op::kChunk) ||
      load_u64(&out.raw[1]) != ci.chunk_length - kRecordPrefix)
    fail(off, "ChunkIndex points at a " + op_name(out.raw[0]) +
                  " record, not a Chunk of its chunk_length");
  if (crc && crc->live && off >= crc->pos) {
    crc_range(*crc, off);
    crc->crc.update(out.raw);
    crc->pos = off + ci.chunk_length;
  } else if (crc) {
    crc->live = false;  // chunks out of file order: the data CRC cannot be followed
  }
  decode_chunk(off, std::span<const std::uint8_t>(out.raw).subspan(kRecordPrefix), out);
  collect_entries(off, out, wanted);
  if (!std::is_sorted(out.entries.begin(), out.entries.end(),
                      [](const Entry& a, const Entry& b) { return a.log_time < b.log_time; }))
    std::stable_sort(out.entries.begin(), out.entries.end(),
                     [](const Entry& a, const Entry& b) { return a.log_time < b.log_time; });
}

void McapReader::decode_chunk(std::uint64_t off, std::span<const std::uint8_t> content,
                              LoadedChunk& out) {
  const Chunk c = at(off, [&] { return parse_chunk(content); });
  out.decompressed.clear();
  if (c.compression.empty()) {
    if (c.records.size() != c.uncompressed_size)
      fail(off, "Chunk: uncompressed, but records hold " + std::to_string(c.records.size()) +
                    " bytes and uncompressed_size says " + std::to_string(c.uncompressed_size));
    out.records = c.records;
  } else if (c.compression == "zstd" || c.compression == "lz4") {
    const Compression comp = c.compression == "zstd" ? Compression::kZstd : Compression::kLz4;
    out.decompressed = at(off, [&] { return decompress(comp, c.records, c.uncompressed_size); });
    out.records = out.decompressed;
  } else {
    fail(off, "Chunk: unknown compression '" + c.compression + "' (ctxmap reads '', zstd, lz4)");
  }
  if (c.uncompressed_crc != 0) {
    const std::uint32_t crc = crc32(out.records);
    if (crc != c.uncompressed_crc)
      fail(off, "Chunk: uncompressed_crc mismatch (stored " + std::to_string(c.uncompressed_crc) +
                    ", computed " + std::to_string(crc) + ")");
  }
}

void McapReader::collect_entries(std::uint64_t off, LoadedChunk& out, const Filter& wanted) {
  out.entries.clear();
  out.next = 0;
  const auto records = out.records;
  std::uint64_t pos = 0;
  RecordView r;
  const auto inner = [&](auto&& f) {
    try {
      return f();
    } catch (const core::Error& e) {
      if (!e.location().file.empty()) throw;
      fail(off, "Chunk, record at byte " + std::to_string(pos) + " of its records: " + e.message());
    }
  };
  while (inner([&] { return next_record(records, pos, r); })) {
    switch (static_cast<Op>(r.op)) {
      case Op::kSchema:
        add_schema(inner([&] { return parse_schema(r.content); }));
        break;
      case Op::kChannel: {
        const Channel c = inner([&] { return parse_channel(r.content); });
        add_channel(c, off);
        break;
      }
      case Op::kMessage: {
        const Message m = inner([&] { return parse_message(r.content); });
        const auto ch = channel_topic_.find(m.channel_id);
        if (ch == channel_topic_.end())
          fail(off, "Chunk: a Message on channel " + std::to_string(m.channel_id) +
                        " comes before any Channel record of that id");
        if (wanted(ch->second))
          out.entries.push_back(Entry{m.log_time, m.publish_time, ch->second,
                                      static_cast<std::size_t>(m.data.data() - records.data()),
                                      m.data.size()});
        break;
      }
      default:  // Chunks hold only Schema, Channel and Message; skip anything newer by length
        break;
    }
  }
}

void McapReader::read_indexed(const Filter& wanted,
                              const std::function<bool(const MessageView&)>& visit) {
  struct Head {
    std::uint64_t time;
    std::uint64_t file_offset;
    LoadedChunk* chunk;
  };
  const auto later = [](const Head& a, const Head& b) {
    return a.time != b.time ? a.time > b.time : a.file_offset > b.file_offset;
  };
  std::priority_queue<Head, std::vector<Head>, decltype(later)> heap(later);
  std::vector<std::unique_ptr<LoadedChunk>> active;  // the chunks whose time ranges overlap
  DataCrc crc;
  DataCrc* crcp = wanted.all ? &crc : nullptr;
  std::size_t next = 0;
  for (;;) {
    while (next < chunks_.size() &&
           (heap.empty() || chunks_[next].message_start_time <= heap.top().time)) {
      const ChunkIndex& ci = chunks_[next++];
      const bool skip = !wanted.all && !ci.message_index_offsets.empty() &&
                        std::none_of(ci.message_index_offsets.begin(),
                                     ci.message_index_offsets.end(), [&](const auto& kv) {
                                       const auto t = channel_topic_.find(kv.first);
                                       return t != channel_topic_.end() && wanted(t->second);
                                     });
      if (skip) continue;
      auto chunk = std::make_unique<LoadedChunk>();
      load_chunk(ci, *chunk, wanted, crcp);
      if (chunk->entries.empty()) continue;
      heap.push(Head{chunk->entries[0].log_time, ci.chunk_start_offset, chunk.get()});
      active.push_back(std::move(chunk));
    }
    if (heap.empty()) break;
    const Head h = heap.top();
    heap.pop();
    LoadedChunk& c = *h.chunk;
    if (!deliver(c.entries[c.next], c.records, visit)) return;
    if (++c.next < c.entries.size()) {
      heap.push(Head{c.entries[c.next].log_time, h.file_offset, h.chunk});
    } else {
      std::erase_if(active, [&](const auto& p) { return p.get() == h.chunk; });
    }
  }
  if (crcp) finish_data_crc(crc);
}

void McapReader::crc_range(DataCrc& crc, std::uint64_t end) {
  std::vector<std::uint8_t> piece;
  while (crc.pos < end) {
    const std::uint64_t n = std::min(kPiece, end - crc.pos);
    file_.read(crc.pos, n, piece);
    crc.crc.update(piece);
    crc.pos += n;
  }
}

void McapReader::finish_data_crc(DataCrc& crc) {
  if (!crc.live) return;
  std::vector<std::uint8_t> prefix;
  for (;;) {
    const std::uint64_t pos = crc.pos;
    if (!file_.fits(pos, kRecordPrefix)) return;
    file_.read(pos, kRecordPrefix, prefix);
    const std::uint64_t length = load_u64(&prefix[1]);
    if (!file_.fits(pos + kRecordPrefix, length)) return;
    if (prefix[0] == static_cast<std::uint8_t>(Op::kFooter)) return;
    if (prefix[0] == static_cast<std::uint8_t>(Op::kDataEnd)) {
      std::vector<std::uint8_t> content;
      file_.read(pos + kRecordPrefix, std::min<std::uint64_t>(length, 64), content);
      const DataEnd d = at(pos, [&] { return parse_data_end(content); });
      if (d.data_section_crc != 0 && d.data_section_crc != crc.crc.value())
        fail(pos, "DataEnd: data section CRC mismatch (stored " +
                      std::to_string(d.data_section_crc) + ", computed " +
                      std::to_string(crc.crc.value()) + ")");
      return;
    }
    crc_range(crc, pos + kRecordPrefix + length);
  }
}

void McapReader::scan(const std::function<bool(const MessageView&)>* visit, const Filter& wanted,
                      bool counting) {
  Crc32 crc;
  crc.update(kMagic);
  std::uint64_t pos = 8;
  std::uint64_t messages = 0;
  std::vector<std::uint8_t> prefix;
  const auto truncated = [&](const std::string& why) {
    warn(file_.name() + ": truncated (a recorder that crashed?): " + why +
         "; the readable part ends at byte " + std::to_string(pos) + ", " +
         std::to_string(messages) + " messages read");
  };
  for (bool first = true;; first = false) {
    if (!file_.fits(pos, kRecordPrefix)) {
      truncated("the file ends at byte " + std::to_string(file_.size()) + " without a DataEnd");
      return;
    }
    file_.read(pos, kRecordPrefix, prefix);
    const std::uint8_t op = prefix[0];
    const std::uint64_t length = load_u64(&prefix[1]);
    if (!file_.fits(pos + kRecordPrefix, length)) {
      truncated("a " + op_name(op) + " record at byte " + std::to_string(pos) + " states " +
                std::to_string(length) + " bytes, the file ends at byte " +
                std::to_string(file_.size()));
      return;
    }
    if (first && op != static_cast<std::uint8_t>(Op::kHeader))
      fail(pos, "the first record is a " + op_name(op) + ", not a Header");
    if (op == static_cast<std::uint8_t>(Op::kFooter)) return;  // a writer without DataEnd
    if (op == static_cast<std::uint8_t>(Op::kDataEnd)) {
      std::vector<std::uint8_t> content;
      file_.read(pos + kRecordPrefix, std::min<std::uint64_t>(length, 64), content);
      const DataEnd d = at(pos, [&] { return parse_data_end(content); });
      if (d.data_section_crc != 0 && d.data_section_crc != crc.value())
        fail(pos, "DataEnd: data section CRC mismatch (stored " +
                      std::to_string(d.data_section_crc) + ", computed " +
                      std::to_string(crc.value()) + ")");
      return;
    }
    crc.update(prefix);
    if (!scan_record(op, pos, length, crc, visit, wanted, counting, messages)) return;
    pos += kRecordPrefix + length;
  }
}

bool McapReader::scan_record(std::uint8_t op, std::uint64_t pos, std::uint64_t length, Crc32& crc,
                             const std::function<bool(const MessageView&)>* visit,
                             const Filter& wanted, bool counting, std::uint64_t& messages) {
  const auto take = [&](const Entry& e, std::span<const std::uint8_t> records) {
    ++messages;
    if (counting) {
      count(e);
      return true;
    }
    return !wanted(e.topic) || deliver(e, records, *visit);
  };
  const std::uint64_t content_at = pos + kRecordPrefix;
  switch (static_cast<Op>(op)) {
    case Op::kChunk: {
      LoadedChunk c;
      file_.read(content_at, length, c.raw);
      crc.update(c.raw);
      decode_chunk(pos, c.raw, c);
      collect_entries(pos, c, Filter{});  // file order: no sort without an index
      for (const Entry& e : c.entries)
        if (!take(e, c.records)) return false;
      return true;
    }
    case Op::kMessage:
    case Op::kSchema:
    case Op::kChannel: {
      std::vector<std::uint8_t> content;
      file_.read(content_at, length, content);
      crc.update(content);
      if (op == static_cast<std::uint8_t>(Op::kSchema)) {
        add_schema(at(pos, [&] { return parse_schema(content); }));
      } else if (op == static_cast<std::uint8_t>(Op::kChannel)) {
        const Channel ch = at(pos, [&] { return parse_channel(content); });
        add_channel(ch, pos);
      } else {
        const Message m = at(pos, [&] { return parse_message(content); });
        const auto ch = channel_topic_.find(m.channel_id);
        if (ch == channel_topic_.end())
          fail(pos, "a Message on channel " + std::to_string(m.channel_id) +
                        " comes before any Channel record of that id");
        return take(Entry{m.log_time, m.publish_time, ch->second, 22, m.data.size()}, content);
      }
      return true;
    }
    default: {  // attachments, metadata, message indexes, unknown opcodes: CRC only, streamed
      DataCrc piecewise{crc, content_at, true};
      crc_range(piecewise, content_at + length);
      crc = piecewise.crc;
      return true;
    }
  }
}

}  // namespace

std::unique_ptr<BagReader> open_mcap(const std::filesystem::path& path) {
  return std::make_unique<McapReader>(path);
}

}  // namespace ctxmap::bag
