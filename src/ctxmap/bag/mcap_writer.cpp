#include "ctxmap/bag/mcap_writer.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <map>

#include "ctxmap/bag/compression.hpp"
#include "ctxmap/bag/crc32.hpp"
#include "ctxmap/bag/mcap_records.hpp"
#include "ctxmap/core/error.hpp"
#include "ctxmap/io/atomic_write.hpp"

namespace ctxmap::bag {
namespace {

using namespace mcap;  // NOLINT: the record types are this file's vocabulary

core::ErrorLocation where(const std::filesystem::path& file) {
  return core::ErrorLocation{file.string(), 0, ""};
}

class McapWriter final : public BagWriter {
 public:
  McapWriter(std::filesystem::path path, const WriterOptions& options, bool overwrite)
      : path_(std::move(path)), options_(options), overwrite_(overwrite) {
    if (options_.storage != Storage::kMcap)
      throw core::Error(
          "create_mcap: the options ask for " + to_string(options_.storage) + " storage",
          where(path_));
    if (options_.chunk_bytes == 0) throw core::Error("chunk_bytes must be above 0", where(path_));
    if (!overwrite_ && std::filesystem::exists(path_))
      throw core::Error("exists already (pass overwrite to replace it)", where(path_));
    if (path_.has_parent_path()) std::filesystem::create_directories(path_.parent_path());
    temp_ = io::sibling_temp_path(path_, "tmp");
    out_ = std::fopen(temp_.c_str(), "wb");
    if (!out_)
      throw core::Error(std::string("cannot create: ") + std::strerror(errno), where(temp_));
    emit(kMagic);
    std::vector<std::uint8_t> rec;
    append_record(rec, Header{"ros2", "ctxmap"});
    emit(rec);
  }

  ~McapWriter() override {
    if (out_) std::fclose(out_);
    if (!closed_) {
      std::error_code ec;
      std::filesystem::remove(temp_, ec);
    }
  }

  std::size_t add_topic(const std::string& name, const std::string& type, const std::string& schema,
                        const std::string& offered_qos) override;
  void write(std::size_t topic, std::int64_t log_time_ns,
             std::span<const std::uint8_t> cdr) override;
  void close() override;

 private:
  void emit(std::span<const std::uint8_t> bytes) {
    if (!out_) throw core::Error("the writer is closed", where(path_));
    if (bytes.empty()) return;
    if (std::fwrite(bytes.data(), 1, bytes.size(), out_) != bytes.size())
      throw core::Error(std::string("write failed: ") + std::strerror(errno), where(temp_));
    crc_.update(bytes);
    pos_ += bytes.size();
  }
  void flush_chunk();
  void write_summary();

  std::filesystem::path path_;
  std::filesystem::path temp_;
  WriterOptions options_;
  bool overwrite_ = false;
  bool closed_ = false;
  std::FILE* out_ = nullptr;
  Crc32 crc_;  // of everything written since the last reset (data section, then summary)
  std::uint64_t pos_ = 0;

  std::vector<Schema> schemas_;
  std::vector<Channel> channels_;  // channel id = index + 1
  std::vector<std::uint32_t> sequence_;
  std::vector<std::uint64_t> channel_counts_;
  std::vector<ChunkIndex> chunk_indexes_;
  Statistics stats_;

  std::vector<std::uint8_t> chunk_;  // uncompressed records of the open chunk
  std::map<std::uint16_t, MessageIndex> chunk_index_;
  std::uint64_t chunk_start_ = 0;
  std::uint64_t chunk_end_ = 0;
};

std::size_t McapWriter::add_topic(const std::string& name, const std::string& type,
                                  const std::string& schema, const std::string& offered_qos) {
  if (channels_.size() >= 65535) throw core::Error("more than 65535 topics", where(path_));
  std::uint16_t schema_id = 0;
  for (const Schema& s : schemas_)
    if (s.name == type && std::equal(s.data.begin(), s.data.end(), schema.begin(), schema.end()))
      schema_id = s.id;
  std::vector<std::uint8_t> rec;
  if (schema_id == 0) {
    Schema s;
    s.id = static_cast<std::uint16_t>(schemas_.size() + 1);
    s.name = type;
    s.encoding = "ros2msg";
    s.data.assign(schema.begin(), schema.end());
    schema_id = s.id;
    append_record(rec, s);
    schemas_.push_back(std::move(s));
  }
  Channel c;
  c.id = static_cast<std::uint16_t>(channels_.size() + 1);
  c.schema_id = schema_id;
  c.topic = name;
  c.message_encoding = "cdr";
  c.metadata["offered_qos_profiles"] = offered_qos.empty() ? default_offered_qos() : offered_qos;
  append_record(rec, c);
  // Outside the open chunk: the chunk is written later, after this record, as the spec asks.
  emit(rec);
  channels_.push_back(std::move(c));
  sequence_.push_back(0);
  channel_counts_.push_back(0);
  return channels_.size() - 1;
}

void McapWriter::write(std::size_t topic, std::int64_t log_time_ns,
                       std::span<const std::uint8_t> cdr) {
  if (topic >= channels_.size())
    throw core::Error("write to topic " + std::to_string(topic) + ", but only " +
                          std::to_string(channels_.size()) + " were added",
                      where(path_));
  if (log_time_ns < 0)
    throw core::Error(
        "negative log time " + std::to_string(log_time_ns) + " ns (MCAP times are unsigned)",
        where(path_));
  const auto time = static_cast<std::uint64_t>(log_time_ns);
  const auto channel = static_cast<std::uint16_t>(topic + 1);
  if (chunk_.empty()) {
    chunk_start_ = chunk_end_ = time;
    chunk_.reserve(std::min<std::size_t>(options_.chunk_bytes, std::size_t{64} << 20) + 1024);
  }
  chunk_start_ = std::min(chunk_start_, time);
  chunk_end_ = std::max(chunk_end_, time);
  MessageIndex& index = chunk_index_[channel];
  index.channel_id = channel;
  index.records.emplace_back(time, chunk_.size());
  append_message(chunk_, channel, sequence_[topic]++, time, time, cdr);
  if (stats_.message_count == 0 || time < stats_.message_start_time)
    stats_.message_start_time = time;
  if (stats_.message_count == 0 || time > stats_.message_end_time) stats_.message_end_time = time;
  ++stats_.message_count;
  ++channel_counts_[topic];
  if (chunk_.size() >= options_.chunk_bytes) flush_chunk();
}

void McapWriter::flush_chunk() {
  if (chunk_.empty()) return;
  ChunkIndex ci;
  ci.message_start_time = chunk_start_;
  ci.message_end_time = chunk_end_;
  ci.chunk_start_offset = pos_;
  ci.compression = to_string(options_.compression);
  ci.uncompressed_size = chunk_.size();
  Chunk c;
  c.message_start_time = chunk_start_;
  c.message_end_time = chunk_end_;
  c.uncompressed_size = chunk_.size();
  c.uncompressed_crc = crc32(chunk_);
  c.compression = ci.compression;
  std::vector<std::uint8_t> compressed;
  if (options_.compression != Compression::kNone)
    compressed = compress(options_.compression, chunk_);
  const std::span<const std::uint8_t> records = options_.compression == Compression::kNone
                                                    ? std::span<const std::uint8_t>(chunk_)
                                                    : std::span<const std::uint8_t>(compressed);
  emit(chunk_prefix(c, records.size()));
  emit(records);
  ci.chunk_length = pos_ - ci.chunk_start_offset;
  ci.compressed_size = records.size();
  std::vector<std::uint8_t> rec;
  for (const auto& [channel, index] : chunk_index_) {
    ci.message_index_offsets[channel] = pos_;
    rec.clear();
    append_record(rec, index);
    emit(rec);
  }
  ci.message_index_length = pos_ - ci.chunk_start_offset - ci.chunk_length;
  chunk_indexes_.push_back(std::move(ci));
  ++stats_.chunk_count;
  chunk_.clear();
  chunk_index_.clear();
}

void McapWriter::write_summary() {
  const std::uint64_t summary_start = pos_;
  crc_ = Crc32{};
  std::vector<SummaryOffset> groups;
  std::vector<std::uint8_t> rec;
  const auto group = [&](Op op, const auto& records) {
    if (records.empty()) return;
    const std::uint64_t start = pos_;
    for (const auto& r : records) {
      rec.clear();
      append_record(rec, r);
      emit(rec);
    }
    groups.push_back(SummaryOffset{static_cast<std::uint8_t>(op), start, pos_ - start});
  };
  group(Op::kSchema, schemas_);
  group(Op::kChannel, channels_);
  stats_.schema_count = static_cast<std::uint16_t>(schemas_.size());
  stats_.channel_count = static_cast<std::uint32_t>(channels_.size());
  for (std::size_t i = 0; i < channels_.size(); ++i)
    stats_.channel_message_counts[channels_[i].id] = channel_counts_[i];
  group(Op::kStatistics, std::vector<Statistics>{stats_});
  group(Op::kChunkIndex, chunk_indexes_);
  const std::uint64_t summary_offset_start = pos_;
  for (const SummaryOffset& g : groups) {
    rec.clear();
    append_record(rec, g);
    emit(rec);
  }
  // The summary CRC runs through the Footer's summary_offset_start field.
  rec.clear();
  FieldWriter w(rec);
  w.u8(static_cast<std::uint8_t>(Op::kFooter));
  w.u64(kFooterContent);
  w.u64(summary_start);
  w.u64(summary_offset_start);
  emit(rec);
  rec.clear();
  w.u32(crc_.value());
  emit(rec);
  emit(kMagic);
}

void McapWriter::close() {
  if (closed_ || !out_) throw core::Error("close() called twice", where(path_));
  flush_chunk();
  std::vector<std::uint8_t> rec;
  append_record(rec, DataEnd{crc_.value()});
  emit(rec);
  write_summary();
  const bool flushed = std::fflush(out_) == 0;
  const bool ok = std::fclose(out_) == 0 && flushed;
  out_ = nullptr;
  if (!ok) throw core::Error(std::string("write failed: ") + std::strerror(errno), where(temp_));
  if (!overwrite_ && std::filesystem::exists(path_))
    throw core::Error("exists already (pass overwrite to replace it)", where(path_));
  std::error_code ec;
  std::filesystem::rename(temp_, path_, ec);
  if (ec)
    throw core::Error("cannot rename the finished bag into place: " + ec.message(), where(path_));
  closed_ = true;
}

}  // namespace

const std::string& default_offered_qos() {
  // rosbag2's YAML for reliable (1), volatile (2), history and depth as the recorder leaves them.
  static const std::string qos =
      "- history: 3\n  depth: 0\n  reliability: 1\n  durability: 2\n  deadline:\n    sec: 0\n"
      "    nsec: 0\n  lifespan:\n    sec: 0\n    nsec: 0\n  liveliness: 1\n"
      "  liveliness_lease_duration:\n    sec: 0\n    nsec: 0\n"
      "  avoid_ros_namespace_conventions: false";
  return qos;
}

std::unique_ptr<BagWriter> create_mcap(const std::filesystem::path& path,
                                       const WriterOptions& options, bool overwrite) {
  return std::make_unique<McapWriter>(path, options, overwrite);
}

}  // namespace ctxmap::bag
