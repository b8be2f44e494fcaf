#include "ctxmap/bag/rosbag2_db3_file.hpp"

#include <limits>
#include <map>
#include <unordered_map>

#include "ctxmap/bag/sqlite_db.hpp"
#include "ctxmap/core/error.hpp"

namespace fs = std::filesystem;

namespace ctxmap::bag {

namespace {

// A -wal left beside the file holds messages a crashed recorder never checkpointed: only then is
// the file opened in the mode that reads the log (and may create a -shm next to it).
sqlite::Db::Mode open_mode(const fs::path& file, std::vector<std::string>& warnings,
                           const std::string& name) {
  std::error_code ec;
  const fs::path wal = file.string() + "-wal";
  if (fs::is_regular_file(wal, ec) && fs::file_size(wal, ec) > 0 && !ec) {
    warnings.push_back(name + ": has a write-ahead log (" + wal.filename().string() +
                       ", the recorder did not close the bag?); read with it");
    return sqlite::Db::Mode::kRead;
  }
  return sqlite::Db::Mode::kReadImmutable;
}

class Db3Reader final : public BagReader {
 public:
  Db3Reader(const fs::path& file, const std::string& name)
      : name_(name.empty() ? file.string() : name),
        db_(file, open_mode(file, warnings_, name_), name_) {
    summary_.storage = Storage::kSqlite3;
    summary_.files = {name_};
    for (const char* table : {"topics", "messages"}) {
      if (!db_.has_table(table))
        throw core::Error(
            std::string("no '") + table + "' table (not a rosbag2 sqlite3 file, or a damaged one)",
            {name_, 0, ""});
    }
    read_topics();
    read_definitions();
    read_counts();
  }

  const BagSummary& summary() const override { return summary_; }
  std::vector<std::string> warnings() const override { return warnings_; }

  void read(const std::vector<std::size_t>& topics,
            const std::function<bool(const MessageView&)>& visit) override;

 private:
  void read_topics();
  void read_definitions();
  void read_counts();
  std::size_t topic_index(std::int64_t topic_id, std::int64_t row) const {
    const auto it = topic_of_id_.find(topic_id);
    if (it == topic_of_id_.end())
      throw core::Error("messages row " + std::to_string(row) + " has topic_id " +
                            std::to_string(topic_id) + ", which is not in the topics table",
                        {name_, 0, ""});
    return it->second;
  }

  std::string name_;
  std::vector<std::string> warnings_;
  sqlite::Db db_;
  BagSummary summary_;
  std::unordered_map<std::int64_t, std::size_t> topic_of_id_;
  std::vector<std::int64_t> id_of_topic_;
};

void Db3Reader::read_topics() {
  // Schema versions 1 and 2 lack offered_qos_profiles; type_description_hash is not needed here.
  const bool has_qos = db_.has_column("topics", "offered_qos_profiles");
  auto s = db_.prepare(std::string("SELECT id, name, type, serialization_format") +
                       (has_qos ? ", offered_qos_profiles" : "") + " FROM topics ORDER BY id");
  while (s.step()) {
    TopicInfo t;
    t.name = s.column_text(1);
    t.type = s.column_text(2);
    t.message_encoding = s.column_text(3);
    t.encoding = Encoding::kCdr;
    if (has_qos) t.offered_qos = s.column_text(4);
    const std::int64_t id = s.column_int(0);
    topic_of_id_[id] = summary_.topics.size();
    id_of_topic_.push_back(id);
    summary_.topics.push_back(std::move(t));
  }
}

void Db3Reader::read_definitions() {
  if (!db_.has_table("message_definitions")) return;  // before schema version 4 (Iron)
  auto s = db_.prepare(
      "SELECT topic_type, encoding, encoded_message_definition FROM message_definitions "
      "ORDER BY id");
  std::map<std::string, std::pair<std::string, std::string>> by_type;
  while (s.step()) {
    const std::string encoding = s.column_text(1);
    const std::string text = s.column_text(2);
    // rosbag2 stores encoding "unknown" and an empty text for types it found no definition of.
    if (text.empty() || encoding.empty() || encoding == "unknown") continue;
    by_type.emplace(s.column_text(0), std::make_pair(encoding, text));
  }
  for (auto& t : summary_.topics) {
    const auto it = by_type.find(t.type);
    if (it == by_type.end()) continue;
    t.schema_encoding = it->second.first;
    t.schema = it->second.second;
  }
}

void Db3Reader::read_counts() {
  // length() of a blob column reads the size from the row header, not the blob's pages: this is
  // a pass over the table's leaf pages only.
  auto s = db_.prepare(
      "SELECT topic_id, COUNT(*), SUM(LENGTH(data)), MIN(timestamp), MAX(timestamp), MIN(id) "
      "FROM messages GROUP BY topic_id");
  std::int64_t start = std::numeric_limits<std::int64_t>::max();
  std::int64_t end = std::numeric_limits<std::int64_t>::min();
  while (s.step()) {
    TopicInfo& t = summary_.topics[topic_index(s.column_int(0), s.column_int(5))];
    t.message_count = static_cast<std::uint64_t>(s.column_int(1));
    t.bytes = static_cast<std::uint64_t>(s.column_int(2));
    summary_.message_count += t.message_count;
    start = std::min(start, s.column_int(3));
    end = std::max(end, s.column_int(4));
  }
  if (summary_.message_count > 0) {
    summary_.start_ns = start;
    summary_.end_ns = end;
  }
}

void Db3Reader::read(const std::vector<std::size_t>& topics,
                     const std::function<bool(const MessageView&)>& visit) {
  std::string sql = "SELECT topic_id, timestamp, data, id FROM messages";
  if (!topics.empty()) {
    // Filtering in SQL keeps SQLite from reading the blobs of topics nobody asked for. The ids
    // are integers from the file, so splicing them cannot inject anything.
    std::string ids;
    for (const std::size_t t : topics) {
      if (t >= id_of_topic_.size())
        throw core::Error("topic index " + std::to_string(t) + " out of range", {name_, 0, ""});
      ids += (ids.empty() ? "" : ",") + std::to_string(id_of_topic_[t]);
    }
    sql += " WHERE topic_id IN (" + ids + ")";
  }
  // The timestamp index holds (timestamp, rowid) in order, so this streams without a sort.
  sql += " ORDER BY timestamp, id";
  auto s = db_.prepare(sql);
  MessageView m;
  while (s.step()) {
    m.topic = topic_index(s.column_int(0), s.column_int(3));
    m.log_time_ns = s.column_int(1);
    m.publish_time_ns = m.log_time_ns;  // the sqlite3 storage keeps the receive time only
    m.data = s.column_blob(2);
    if (!visit(m)) return;
  }
}

}  // namespace

std::unique_ptr<BagReader> open_rosbag2_db3(const fs::path& file, const std::string& name) {
  return std::make_unique<Db3Reader>(file, name);
}

}  // namespace ctxmap::bag
