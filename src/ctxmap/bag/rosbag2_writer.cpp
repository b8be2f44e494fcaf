#include "ctxmap/bag/rosbag2_writer.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <limits>
#include <optional>
#include <set>

#include "ctxmap/bag/rosbag2_metadata.hpp"
#include "ctxmap/bag/sqlite_db.hpp"
#include "ctxmap/core/error.hpp"
#include "ctxmap/io/atomic_write.hpp"

namespace fs = std::filesystem;

namespace ctxmap::bag {

namespace {

// rosbag2's sqlite3 schema version of Jazzy, and its tables as that plugin creates them.
constexpr int kDbSchemaVersion = 4;
constexpr const char* kCreateTables =
    "CREATE TABLE schema(schema_version INTEGER PRIMARY KEY,ros_distro TEXT NOT NULL);"
    "CREATE TABLE metadata(id INTEGER PRIMARY KEY,metadata_version INTEGER NOT NULL,"
    "metadata TEXT NOT NULL);"
    "CREATE TABLE topics(id INTEGER PRIMARY KEY,name TEXT NOT NULL,type TEXT NOT NULL,"
    "serialization_format TEXT NOT NULL,offered_qos_profiles TEXT NOT NULL,"
    "type_description_hash TEXT NOT NULL);"
    "CREATE TABLE message_definitions(id INTEGER PRIMARY KEY,topic_type TEXT NOT NULL,"
    "encoding TEXT NOT NULL,encoded_message_definition TEXT NOT NULL,"
    "type_description_hash TEXT NOT NULL);"
    "CREATE TABLE messages(id INTEGER PRIMARY KEY,topic_id INTEGER NOT NULL,"
    "timestamp INTEGER NOT NULL, data BLOB NOT NULL);"
    "CREATE INDEX timestamp_idx ON messages (timestamp ASC);";

// The profile rosbag2 records for a reliable, volatile publisher, in its version-8 notation
// (policies as rmw enum numbers: history unknown, reliable, volatile, automatic liveliness;
// infinite durations as RMW_DURATION_INFINITE).
constexpr const char* kDefaultQos =
    "- history: 3\n  depth: 0\n  reliability: 1\n  durability: 2\n  deadline:\n"
    "    sec: 9223372036\n    nsec: 854775807\n  lifespan:\n    sec: 9223372036\n"
    "    nsec: 854775807\n  liveliness: 1\n  liveliness_lease_duration:\n    sec: 9223372036\n"
    "    nsec: 854775807\n  avoid_ros_namespace_conventions: false";

// Commit often enough that a transaction's page cache stays small, rarely enough that the
// per-commit cost vanishes: a few thousand messages or 64 MiB.
constexpr std::size_t kMessagesPerTransaction = 4096;
constexpr std::size_t kBytesPerTransaction = std::size_t{64} << 20;

void fsync_file(const fs::path& file) {
  const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0 || ::fsync(fd) != 0) {
    const int err = errno;
    if (fd >= 0) ::close(fd);
    throw core::Error(std::string("cannot flush to disk: ") + std::strerror(err),
                      {file.string(), 0, ""});
  }
  ::close(fd);
}

fs::path bag_dir(const fs::path& dir) {
  fs::path d = dir;
  if (!d.has_filename()) d = d.parent_path();  // "bag/" names the directory bag
  if (d.filename().empty() || d.filename() == "." || d.filename() == "..")
    throw core::Error("a bag directory needs a name", {dir.string(), 0, ""});
  return d;
}

class SqliteBagWriter final : public BagWriter {
 public:
  SqliteBagWriter(const fs::path& dir, Compression compression, bool overwrite)
      : staging_(dir),
        overwrite_(overwrite),
        compression_(compression),
        file_name_(dir.filename().string() + "_0.db3"),
        db_(std::make_unique<sqlite::Db>(staging_.path() / file_name_, sqlite::Db::Mode::kCreate,
                                         (dir / file_name_).string())) {
    // No journal on disk: the bag lives under a temporary name until close(), so a crash half-way
    // leaves nothing to recover; fsync happens once, at close().
    db_->exec("PRAGMA journal_mode=MEMORY; PRAGMA synchronous=OFF;");
    db_->exec(kCreateTables);
    auto schema = db_->prepare("INSERT INTO schema (schema_version, ros_distro) VALUES (?, ?)");
    schema.bind(1, std::int64_t{kDbSchemaVersion});
    schema.bind(2, std::string(kRosbag2WrittenDistro));
    schema.step();
    insert_.emplace(
        db_->prepare("INSERT INTO messages (timestamp, topic_id, data) VALUES (?, ?, ?)"));
  }

  std::size_t add_topic(const std::string& name, const std::string& type, const std::string& schema,
                        const std::string& offered_qos) override;
  void write(std::size_t topic, std::int64_t log_time_ns,
             std::span<const std::uint8_t> cdr) override;
  void close() override;

 private:
  struct Topic {
    std::string name, type, qos;
    std::int64_t id = 0;
    std::uint64_t count = 0;
  };
  void commit() {
    if (in_transaction_ == 0) return;
    db_->exec("COMMIT");
    in_transaction_ = 0;
    bytes_in_transaction_ = 0;
  }
  Rosbag2Metadata metadata() const;
  void check_open(const char* what) const {
    // After close(), or after a close() that failed half-way (the database is gone then).
    if (closed_ || !db_)
      throw core::Error(std::string(what) + " on a closed writer",
                        {staging_.target().string(), 0, ""});
  }

  io::StagingDir staging_;  // declared first: removed (when not committed) after the db closes
  bool overwrite_;
  Compression compression_;
  std::string file_name_;
  std::unique_ptr<sqlite::Db> db_;
  std::optional<sqlite::Statement> insert_;
  std::vector<Topic> topics_;
  std::set<std::string> defined_types_;
  std::size_t in_transaction_ = 0;
  std::size_t bytes_in_transaction_ = 0;
  std::int64_t start_ns_ = std::numeric_limits<std::int64_t>::max();
  std::int64_t end_ns_ = std::numeric_limits<std::int64_t>::min();
  std::uint64_t count_ = 0;
  bool closed_ = false;
};

std::size_t SqliteBagWriter::add_topic(const std::string& name, const std::string& type,
                                       const std::string& schema, const std::string& offered_qos) {
  check_open("add_topic");
  for (std::size_t i = 0; i < topics_.size(); ++i) {
    if (topics_[i].name != name) continue;
    if (topics_[i].type == type) return i;
    throw core::Error("topic " + name + " added as " + topics_[i].type + " and as " + type,
                      {staging_.target().string(), 0, ""});
  }
  Topic t{name, type, offered_qos.empty() ? kDefaultQos : offered_qos, 0, 0};
  auto s = db_->prepare(
      "INSERT INTO topics (name, type, serialization_format, offered_qos_profiles, "
      "type_description_hash) VALUES (?, ?, 'cdr', ?, '')");
  s.bind(1, t.name);
  s.bind(2, t.type);
  s.bind(3, t.qos);
  s.step();
  t.id = db_->last_insert_rowid();
  if (defined_types_.insert(type).second) {
    // As rosbag2 does for a type it has no definition of: encoding "unknown", empty text.
    auto d = db_->prepare(
        "INSERT INTO message_definitions (topic_type, encoding, encoded_message_definition, "
        "type_description_hash) VALUES (?, ?, ?, '')");
    d.bind(1, type);
    d.bind(2, std::string(schema.empty() ? "unknown" : "ros2msg"));
    d.bind(3, schema);
    d.step();
  }
  topics_.push_back(std::move(t));
  return topics_.size() - 1;
}

void SqliteBagWriter::write(std::size_t topic, std::int64_t log_time_ns,
                            std::span<const std::uint8_t> cdr) {
  check_open("write");
  if (topic >= topics_.size())
    throw core::Error("write to topic index " + std::to_string(topic) + " of " +
                          std::to_string(topics_.size()) + " added",
                      {staging_.target().string(), 0, ""});
  if (in_transaction_ == 0) db_->exec("BEGIN");
  std::vector<std::uint8_t> compressed;
  if (compression_ == Compression::kZstd) compressed = compress(Compression::kZstd, cdr);
  const std::span<const std::uint8_t> stored = compressed.empty() ? cdr : compressed;
  insert_->bind(1, log_time_ns);
  insert_->bind(2, topics_[topic].id);
  insert_->bind(3, stored, /*transient=*/false);  // stepped before the span can go away
  insert_->step();
  insert_->reset();
  ++topics_[topic].count;
  ++count_;
  start_ns_ = std::min(start_ns_, log_time_ns);
  end_ns_ = std::max(end_ns_, log_time_ns);
  ++in_transaction_;
  bytes_in_transaction_ += stored.size();
  if (in_transaction_ >= kMessagesPerTransaction || bytes_in_transaction_ >= kBytesPerTransaction)
    commit();
}

Rosbag2Metadata SqliteBagWriter::metadata() const {
  Rosbag2Metadata m;
  m.storage_identifier = "sqlite3";
  // An empty bag gets what rosbag2 writes for one: the largest time and no duration.
  m.starting_time_ns = count_ > 0 ? start_ns_ : std::numeric_limits<std::int64_t>::max();
  m.duration_ns = count_ > 0 ? end_ns_ - start_ns_ : 0;
  m.message_count = count_;
  for (const Topic& t : topics_) {
    m.topics.push_back({t.name, t.type, "cdr", t.qos, "", t.count});
  }
  if (compression_ == Compression::kZstd) {
    m.compression_format = "zstd";
    m.compression_mode = "MESSAGE";
  }
  m.relative_file_paths = {file_name_};
  m.files = {{file_name_, m.starting_time_ns, m.duration_ns, count_}};
  m.ros_distro = kRosbag2WrittenDistro;
  return m;
}

void SqliteBagWriter::close() {
  if (closed_) return;
  check_open("close");
  commit();
  const Rosbag2Metadata m = metadata();
  {
    // rosbag2 keeps the final metadata in the file too, without the root key.
    auto s = db_->prepare("INSERT INTO metadata (metadata_version, metadata) VALUES (?, ?)");
    s.bind(1, std::int64_t{kRosbag2MetadataVersion});
    s.bind(2, format_rosbag2_metadata(m, /*root_key=*/false));
    s.step();
  }
  insert_.reset();
  const fs::path db_file = db_->path();
  db_.reset();  // closes the database: everything is in the file now
  const fs::path yaml = staging_.path() / "metadata.yaml";
  io::write_file(yaml, format_rosbag2_metadata(m));
  fsync_file(db_file);
  fsync_file(yaml);
  staging_.commit(overwrite_);
  closed_ = true;
}

}  // namespace

std::unique_ptr<BagWriter> create_rosbag2_sqlite(const fs::path& dir, const WriterOptions& options,
                                                 bool overwrite) {
  const fs::path target = bag_dir(dir);
  if (options.compression == Compression::kLz4)
    throw core::Error(
        "a rosbag2 sqlite3 bag cannot be lz4-compressed: rosbag2 has only a zstd compressor "
        "(use zstd or none, or MCAP storage for lz4 chunks)",
        {target.string(), 0, ""});
  if (!overwrite && fs::exists(target))
    throw core::Error("already exists (overwrite to replace it)", {target.string(), 0, ""});
  return std::make_unique<SqliteBagWriter>(target, options.compression, overwrite);
}

}  // namespace ctxmap::bag
