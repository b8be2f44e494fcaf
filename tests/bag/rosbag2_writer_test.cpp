// create_rosbag2_sqlite: round trips through open_rosbag2 (none and zstd message compression),
// split bags, file compression, the layout rosbag2 itself writes, and all-or-nothing output.
#include "ctxmap/bag/rosbag2_writer.hpp"

#include <gtest/gtest.h>
#include <sqlite3.h>
#include <stdlib.h>

#include "ctxmap/bag/rosbag2_metadata.hpp"
#include "ctxmap/bag/rosbag2_reader.hpp"
#include "ctxmap/core/error.hpp"
#include "rosbag2_test_util.hpp"
#include "temp_dir.hpp"

namespace ctxmap::bag {
namespace {

namespace fs = std::filesystem;
using test::Message;
using test::read_all;

const std::string kLatchedQos =
    "- history: 1\n  depth: 1\n  reliability: 1\n  durability: 1\n  deadline:\n    sec: 0\n"
    "    nsec: 0\n  lifespan:\n    sec: 0\n    nsec: 0\n  liveliness: 1\n"
    "  liveliness_lease_duration:\n    sec: 0\n    nsec: 0\n  avoid_ros_namespace_conventions: "
    "false";

struct Written {
  std::vector<Message> messages;  // in the order they were written
};

// Three topics, interleaved, with equal timestamps across topics and payload sizes from 0 bytes
// up; times start at `t0` and step by `step`.
Written write_bag(const fs::path& dir, Compression compression, std::int64_t t0 = 1'000'000'000,
                  std::int64_t step = 10, int count = 300) {
  auto w = create_rosbag2_sqlite(dir, {Storage::kSqlite3, compression}, false);
  const std::size_t scan = w->add_topic("/scan", "sensor_msgs/msg/LaserScan", "float32 x\n", "");
  const std::size_t tf = w->add_topic("/tf_static", "tf2_msgs/msg/TFMessage", "", kLatchedQos);
  const std::size_t odom = w->add_topic("/odom", "nav_msgs/msg/Odometry", "float64 y\n", "");
  EXPECT_EQ(w->add_topic("/scan", "sensor_msgs/msg/LaserScan", "", ""), scan);  // idempotent
  Written out;
  const auto put = [&](std::size_t topic, const std::string& name, std::int64_t t, int i) {
    std::vector<std::uint8_t> data(static_cast<std::size_t>(i * 37 % 5000));
    for (std::size_t k = 0; k < data.size(); ++k) data[k] = static_cast<std::uint8_t>(k * i % 7);
    w->write(topic, t, data);
    out.messages.push_back({name, t, data});
  };
  put(tf, "/tf_static", t0, 1);
  for (int i = 0; i < count; ++i) {
    put(scan, "/scan", t0 + step * i, i);
    if (i % 3 == 0) put(odom, "/odom", t0 + step * i, i + 1);  // same time as the scan
  }
  w->close();
  return out;
}

std::string db3_name(const fs::path& dir) {
  return dir.filename().string() + "_0.db3";
}

std::vector<std::string> entries(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename());
  std::sort(names.begin(), names.end());
  return names;
}

// Rows of one query, each row's columns joined with '|'. Immutable: the shared bags are only read.
std::vector<std::string> query(const fs::path& db_file, const std::string& sql) {
  sqlite3* db = nullptr;
  const std::string uri = "file:" + fs::absolute(db_file).string() + "?immutable=1";
  EXPECT_EQ(sqlite3_open_v2(uri.c_str(), &db, SQLITE_OPEN_READONLY | SQLITE_OPEN_URI, nullptr),
            SQLITE_OK);
  sqlite3_stmt* stmt = nullptr;
  EXPECT_EQ(sqlite3_prepare_v2(db, sql.c_str(), -1, &stmt, nullptr), SQLITE_OK)
      << sqlite3_errmsg(db);
  std::vector<std::string> rows;
  while (stmt && sqlite3_step(stmt) == SQLITE_ROW) {
    std::string row;
    for (int c = 0; c < sqlite3_column_count(stmt); ++c) {
      const auto* text = sqlite3_column_text(stmt, c);
      row += (c ? "|" : "") + std::string(text ? reinterpret_cast<const char*>(text) : "NULL");
    }
    rows.push_back(row);
  }
  sqlite3_finalize(stmt);
  sqlite3_close(db);
  return rows;
}

// What a reader must give back for what was written: log-time order, equal times in write order.
std::vector<Message> in_log_time_order(std::vector<Message> m) {
  std::stable_sort(m.begin(), m.end(), [](const Message& a, const Message& b) {
    return a.log_time_ns < b.log_time_ns;
  });
  return m;
}

void expect_round_trip(Compression compression) {
  testing::TempDir tmp("rosbag2w");
  const fs::path dir = tmp / "run";
  const Written w = write_bag(dir, compression);
  EXPECT_EQ(entries(tmp.path()), std::vector<std::string>{"run"});  // nothing left beside it
  EXPECT_EQ(entries(dir), (std::vector<std::string>{"metadata.yaml", "run_0.db3"}));

  auto reader = open_rosbag2(dir, nullptr);
  const BagSummary& s = reader->summary();
  EXPECT_TRUE(reader->warnings().empty()) << reader->warnings().front();
  EXPECT_EQ(s.message_count, w.messages.size());
  EXPECT_EQ(s.start_ns, 1'000'000'000);
  EXPECT_EQ(s.end_ns, 1'000'000'000 + 10 * 299);
  ASSERT_EQ(s.topics.size(), 3u);
  EXPECT_EQ(s.topics[0].name, "/scan");
  EXPECT_EQ(s.topics[0].message_count, 300u);
  EXPECT_EQ(s.topics[0].schema_encoding, "ros2msg");
  EXPECT_EQ(s.topics[0].schema, "float32 x\n");
  EXPECT_TRUE(
      s.topics[0].offered_qos.starts_with("- history: 3\n  depth: 0\n  reliability: 1\n"
                                          "  durability: 2\n"));
  EXPECT_EQ(s.topics[1].type, "tf2_msgs/msg/TFMessage");
  EXPECT_EQ(s.topics[1].offered_qos, kLatchedQos);
  EXPECT_EQ(s.topics[1].schema, "");  // written without a definition
  EXPECT_EQ(s.topics[2].message_count, 100u);
  EXPECT_EQ(read_all(*reader), in_log_time_order(w.messages));

  const Rosbag2Metadata m = read_rosbag2_metadata(dir / "metadata.yaml");
  EXPECT_EQ(m.version, 8);
  EXPECT_EQ(m.storage_identifier, "sqlite3");
  EXPECT_EQ(m.ros_distro, "jazzy");
  EXPECT_EQ(m.message_count, w.messages.size());
  EXPECT_EQ(m.starting_time_ns, 1'000'000'000);
  EXPECT_EQ(m.duration_ns, 2990);
  EXPECT_EQ(m.relative_file_paths, std::vector<std::string>{"run_0.db3"});
  ASSERT_EQ(m.files.size(), 1u);
  EXPECT_EQ(m.files[0].message_count, w.messages.size());
  EXPECT_EQ(m.files[0].duration_ns, 2990);
}

TEST(Rosbag2Writer, RoundTripUncompressed) {
  expect_round_trip(Compression::kNone);
  testing::TempDir tmp("rosbag2w");
  write_bag(tmp / "plain", Compression::kNone);
  EXPECT_EQ(read_rosbag2_metadata(tmp / "plain/metadata.yaml").compression_mode, "");
  // Stored as given: the payload is the row's blob.
  EXPECT_EQ(query(tmp / "plain/plain_0.db3", "SELECT hex(data) FROM messages WHERE id = 2"),
            std::vector<std::string>{""});  // the first scan is 0 bytes
}

TEST(Rosbag2Writer, RoundTripZstdMessageMode) {
  expect_round_trip(Compression::kZstd);
  testing::TempDir tmp("rosbag2w");
  write_bag(tmp / "z", Compression::kZstd);
  const Rosbag2Metadata m = read_rosbag2_metadata(tmp / "z/metadata.yaml");
  EXPECT_EQ(m.compression_format, "zstd");
  EXPECT_EQ(m.compression_mode, "MESSAGE");
  // Every blob is a zstd frame (magic 28 B5 2F FD), as rosbag2's zstd compressor writes them.
  EXPECT_EQ(query(tmp / "z/z_0.db3",
                  "SELECT COUNT(*) FROM messages WHERE substr(hex(data), 1, 8) != '28B52FFD'"),
            std::vector<std::string>{"0"});
}

TEST(Rosbag2Writer, RefusesLz4WithAReason) {
  testing::TempDir tmp("rosbag2w");
  try {
    create_rosbag2_sqlite(tmp / "bag", {Storage::kSqlite3, Compression::kLz4}, false);
    FAIL() << "lz4 accepted";
  } catch (const core::Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("rosbag2 has only a zstd compressor"), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos);
  }
  EXPECT_TRUE(entries(tmp.path()).empty());
}

// rosbag2's sqlite3 plugin created cdr_test_0.db3: our tables and index must be declared the same.
TEST(Rosbag2Writer, TablesAreTheOnesRosbag2Creates) {
  testing::TempDir tmp("rosbag2w");
  write_bag(tmp / "bag", Compression::kNone);
  const fs::path ours = tmp / "bag/bag_0.db3";
  const std::string schema_sql = "SELECT type, name, sql FROM sqlite_master ORDER BY name";
  EXPECT_EQ(query(ours, "SELECT * FROM schema"), std::vector<std::string>{"4|jazzy"});
  const auto stored = query(ours, "SELECT metadata_version, metadata FROM metadata");
  ASSERT_EQ(stored.size(), 1u);
  EXPECT_TRUE(stored[0].starts_with("8|version: 8\nstorage_identifier: sqlite3\n")) << stored[0];
  // Read back in log-time order straight off the index, without a sort.
  const auto plan = query(ours, "EXPLAIN QUERY PLAN SELECT * FROM messages ORDER BY timestamp, id");
  ASSERT_EQ(plan.size(), 1u);
  EXPECT_TRUE(plan[0].ends_with("|SCAN messages USING INDEX timestamp_idx")) << plan[0];
  const fs::path theirs = test::shared_rosbag2_dir() / "cdr_test_db3/cdr_test_0.db3";
  if (!fs::exists(theirs)) GTEST_SKIP() << "no " << theirs << " to compare the schema with";
  EXPECT_EQ(query(ours, schema_sql), query(theirs, schema_sql));
}

TEST(Rosbag2Writer, EqualInputGivesIdenticalFiles) {
  testing::TempDir tmp("rosbag2w");
  for (const Compression c : {Compression::kNone, Compression::kZstd}) {
    // The same bag name in two places: the name is inside the files.
    write_bag(tmp / "1/bag", c);
    write_bag(tmp / "2/bag", c);
    for (const char* file : {"bag/bag_0.db3", "bag/metadata.yaml"})
      EXPECT_TRUE(test::slurp(tmp / "1" / file) == test::slurp(tmp / "2" / file)) << file;
    fs::remove_all(tmp / "1");
    fs::remove_all(tmp / "2");
  }
}

TEST(Rosbag2Writer, WritesAllOrNothing) {
  testing::TempDir tmp("rosbag2w");
  {
    auto w = create_rosbag2_sqlite(tmp / "bag", {Storage::kSqlite3, Compression::kNone}, false);
    w->write(w->add_topic("/a", "std_msgs/msg/String", "", ""), 1, test::bytes_of("x"));
    EXPECT_THROW(w->write(7, 2, test::bytes_of("y")), core::Error);
    EXPECT_THROW(w->add_topic("/a", "std_msgs/msg/Int32", "", ""), core::Error);
  }  // destroyed without close()
  EXPECT_TRUE(entries(tmp.path()).empty());

  fs::create_directories(tmp / "bag");
  test::spit(tmp / "bag/old.txt", "old");
  EXPECT_THROW(create_rosbag2_sqlite(tmp / "bag", {}, false), core::Error);
  EXPECT_EQ(entries(tmp / "bag"), std::vector<std::string>{"old.txt"});
}

TEST(Rosbag2Writer, OverwriteReplacesTheWholeDirectory) {
  testing::TempDir tmp("rosbag2w");
  fs::create_directories(tmp / "bag");
  test::spit(tmp / "bag/old.txt", "old");
  auto w = create_rosbag2_sqlite(tmp / "bag", {Storage::kSqlite3, Compression::kNone}, true);
  EXPECT_EQ(entries(tmp / "bag"), std::vector<std::string>{"old.txt"});  // untouched until close
  w->write(w->add_topic("/a", "std_msgs/msg/String", "", ""), 5, test::bytes_of("x"));
  w->close();
  EXPECT_EQ(entries(tmp / "bag"), (std::vector<std::string>{"bag_0.db3", "metadata.yaml"}));
  EXPECT_EQ(entries(tmp.path()), std::vector<std::string>{"bag"});
  EXPECT_THROW(w->write(0, 6, test::bytes_of("y")), core::Error);
}

TEST(Rosbag2Writer, AnEmptyBagIsWrittenAsRosbag2WritesOne) {
  testing::TempDir tmp("rosbag2w");
  auto w = create_rosbag2_sqlite(tmp / "empty", {Storage::kSqlite3, Compression::kNone}, false);
  w->add_topic("/a", "std_msgs/msg/String", "", "");
  w->close();
  const Rosbag2Metadata m = read_rosbag2_metadata(tmp / "empty/metadata.yaml");
  EXPECT_EQ(m.message_count, 0u);
  EXPECT_EQ(m.starting_time_ns, std::numeric_limits<std::int64_t>::max());
  auto reader = open_rosbag2(tmp / "empty", nullptr);
  EXPECT_EQ(reader->summary().message_count, 0u);
  EXPECT_TRUE(read_all(*reader).empty());
}

// Two bags written separately become one split bag: both .db3 in one directory, metadata.yaml
// listing both, as `ros2 bag record --max-bag-size` leaves them.
fs::path merge_into_split_bag(const fs::path& a, const fs::path& b) {
  Rosbag2Metadata m = read_rosbag2_metadata(a / "metadata.yaml");
  const Rosbag2Metadata mb = read_rosbag2_metadata(b / "metadata.yaml");
  fs::rename(b / db3_name(b), a / db3_name(b));
  m.relative_file_paths.push_back(db3_name(b));
  m.files.push_back(mb.files.at(0));
  m.message_count += mb.message_count;
  for (std::size_t i = 0; i < m.topics.size(); ++i)
    m.topics[i].message_count += mb.topics[i].message_count;
  const std::int64_t end =
      std::max(m.starting_time_ns + m.duration_ns, mb.starting_time_ns + mb.duration_ns);
  m.starting_time_ns = std::min(m.starting_time_ns, mb.starting_time_ns);
  m.duration_ns = end - m.starting_time_ns;
  test::spit(a / "metadata.yaml", format_rosbag2_metadata(m));
  return a;
}

TEST(Rosbag2Writer, SplitBagsReadInLogTimeOrderAcrossFiles) {
  testing::TempDir tmp("rosbag2w");
  // Consecutive files (what a size split gives) and overlapping ones (files from two recorders).
  for (const std::int64_t second_start : {1'000'000'000 + 3000, 1'000'000'005}) {
    SCOPED_TRACE(second_start);
    const Written a = write_bag(tmp / "a", Compression::kZstd, 1'000'000'000, 10, 300);
    const Written b = write_bag(tmp / "b", Compression::kZstd, second_start, 10, 200);
    const fs::path split = merge_into_split_bag(tmp / "a", tmp / "b");
    auto reader = open_rosbag2(split, nullptr);
    EXPECT_TRUE(reader->warnings().empty()) << reader->warnings().front();
    EXPECT_EQ(reader->summary().files,
              (std::vector<fs::path>{split / "a_0.db3", split / "b_0.db3"}));
    EXPECT_EQ(reader->summary().topics.size(), 3u);
    std::vector<Message> expected = a.messages;
    expected.insert(expected.end(), b.messages.begin(), b.messages.end());
    EXPECT_EQ(reader->summary().message_count, expected.size());
    EXPECT_EQ(reader->summary().topics[0].message_count, 500u);
    EXPECT_EQ(read_all(*reader), in_log_time_order(expected));
    // One topic only, and stopping half-way, across both files.
    const auto odom = read_all(*reader, {2});
    EXPECT_EQ(odom.size(), 100u + 67u);
    int seen = 0;
    reader->read({}, [&](const MessageView&) { return ++seen < 450; });
    EXPECT_EQ(seen, 450);
    reader.reset();
    fs::remove_all(tmp / "a");
    fs::remove_all(tmp / "b");
  }
}

// rosbag2's --compression-mode file: each storage file zstd-compressed whole, `<name>.db3.zstd`.
void compress_files(const fs::path& dir) {
  Rosbag2Metadata m = read_rosbag2_metadata(dir / "metadata.yaml");
  for (auto& p : m.relative_file_paths) {
    const std::string raw = test::slurp(dir / p);
    const auto z = compress(Compression::kZstd, test::bytes_of(raw));
    test::spit(dir / (p + ".zstd"), std::string(z.begin(), z.end()));
    fs::remove(dir / p);
    p += ".zstd";
  }
  for (auto& f : m.files) f.path += ".zstd";
  m.compression_format = "zstd";
  m.compression_mode = "FILE";
  test::spit(dir / "metadata.yaml", format_rosbag2_metadata(m));
}

TEST(Rosbag2Writer, FileModeZstdBagsAreDecompressedToATemporaryDirectory) {
  testing::TempDir tmp("rosbag2w");
  testing::TempDir scratch("rosbag2scratch");
  const Written a = write_bag(tmp / "a", Compression::kNone, 100, 10, 50);
  const Written b = write_bag(tmp / "b", Compression::kNone, 700, 10, 50);
  const fs::path split = merge_into_split_bag(tmp / "a", tmp / "b");
  compress_files(split);
  const char* old_tmpdir = getenv("TMPDIR");
  const std::string saved = old_tmpdir ? old_tmpdir : "";
  setenv("TMPDIR", scratch.path().c_str(), 1);
  {
    auto reader = open_rosbag2(split, nullptr);
    EXPECT_EQ(reader->summary().files,
              (std::vector<fs::path>{split / "a_0.db3.zstd", split / "b_0.db3.zstd"}));
    std::vector<Message> expected = a.messages;
    expected.insert(expected.end(), b.messages.begin(), b.messages.end());
    EXPECT_EQ(read_all(*reader), in_log_time_order(expected));
    EXPECT_EQ(entries(scratch.path()).size(), 1u);  // the decompressed files, while open
  }
  EXPECT_TRUE(entries(scratch.path()).empty());  // and gone with the reader
  // A damaged compressed file: the error names it, and no temporary file stays behind.
  test::spit(split / "b_0.db3.zstd", test::slurp(split / "b_0.db3.zstd").substr(0, 3000));
  try {
    open_rosbag2(split, nullptr);
    ADD_FAILURE() << "a truncated .db3.zstd opened";
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find((split / "b_0.db3.zstd").string() + ": zstd"),
              std::string::npos)
        << e.what();
  }
  EXPECT_TRUE(entries(scratch.path()).empty());
  if (old_tmpdir)
    setenv("TMPDIR", saved.c_str(), 1);
  else
    unsetenv("TMPDIR");
}

TEST(Rosbag2Writer, ADamagedCompressedMessageNamesFileAndTime) {
  testing::TempDir tmp("rosbag2w");
  write_bag(tmp / "z", Compression::kZstd, 100, 10, 20);
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open((tmp / "z/z_0.db3").c_str(), &db), SQLITE_OK);
  ASSERT_EQ(
      sqlite3_exec(
          db, "UPDATE messages SET data = x'28B52FFD0000' WHERE timestamp = 150 AND topic_id = 1",
          nullptr, nullptr, nullptr),
      SQLITE_OK);
  sqlite3_close(db);
  auto reader = open_rosbag2(tmp / "z", nullptr);
  try {
    read_all(*reader);
    ADD_FAILURE() << "a damaged zstd message was read";
  } catch (const core::Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("z_0.db3: message at log time 150 on /scan: zstd"), std::string::npos)
        << what;
  }
}

}  // namespace
}  // namespace ctxmap::bag
