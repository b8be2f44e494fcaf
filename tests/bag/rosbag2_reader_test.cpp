// open_rosbag2 against bags written by rosbag2 itself (the shared test resources), single .db3
// files, MCAP bag directories (through a stand-in MCAP reader) and damaged input.
#include "ctxmap/bag/rosbag2_reader.hpp"

#include <gtest/gtest.h>
#include <sqlite3.h>

#include "ctxmap/bag/rosbag2_metadata.hpp"
#include "ctxmap/bag/rosbag2_writer.hpp"
#include "ctxmap/core/error.hpp"
#include "rosbag2_test_util.hpp"
#include "temp_dir.hpp"

namespace ctxmap::bag {
namespace {

namespace fs = std::filesystem;
using test::find_topic;
using test::Message;
using test::read_all;
using test::shared_rosbag2_dir;

// The text of a std_msgs/String CDR payload: encapsulation header, uint32 length with the NUL.
std::string cdr_string(const std::vector<std::uint8_t>& data) {
  if (data.size() < 8) return "<short>";
  const std::uint32_t n = data[4] | data[5] << 8 | data[6] << 16 | data[7] << 24;
  if (n == 0 || 8 + n > data.size()) return "<bad length>";
  return std::string(data.begin() + 8, data.begin() + 8 + n - 1);
}

// Every message, times never going backwards, counts and times as metadata.yaml states them.
void expect_matches_metadata(BagReader& reader, const fs::path& yaml) {
  const Rosbag2Metadata m = read_rosbag2_metadata(yaml);
  const BagSummary& s = reader.summary();
  EXPECT_EQ(s.storage, Storage::kSqlite3);
  EXPECT_EQ(s.message_count, m.message_count);
  EXPECT_EQ(s.start_ns, m.starting_time_ns);
  EXPECT_EQ(s.end_ns, m.starting_time_ns + m.duration_ns);
  ASSERT_EQ(s.topics.size(), m.topics.size());
  for (const auto& listed : m.topics) {
    const TopicInfo* t = find_topic(s, listed.name);
    ASSERT_NE(t, nullptr) << listed.name;
    EXPECT_EQ(t->type, listed.type);
    EXPECT_EQ(t->message_encoding, listed.serialization_format);
    EXPECT_EQ(t->encoding, Encoding::kCdr);
    EXPECT_EQ(t->message_count, listed.message_count) << listed.name;
    EXPECT_FALSE(t->offered_qos.empty());
  }
  const std::vector<Message> all = read_all(reader);
  ASSERT_EQ(all.size(), m.message_count);
  for (std::size_t i = 1; i < all.size(); ++i)
    EXPECT_LE(all[i - 1].log_time_ns, all[i].log_time_ns);
  EXPECT_EQ(all.front().log_time_ns, s.start_ns);
  EXPECT_EQ(all.back().log_time_ns, s.end_ns);
  for (const auto& listed : m.topics) {
    const auto n =
        std::count_if(all.begin(), all.end(), [&](auto& x) { return x.topic == listed.name; });
    EXPECT_EQ(static_cast<std::uint64_t>(n), listed.message_count) << listed.name;
    std::uint64_t bytes = 0;
    for (const auto& x : all)
      if (x.topic == listed.name) bytes += x.data.size();
    EXPECT_EQ(find_topic(s, listed.name)->bytes, bytes);
  }
  EXPECT_TRUE(reader.warnings().empty()) << reader.warnings().front();
}

TEST(Rosbag2Reader, ReadsTheRealTalkerBag) {
  CTXMAP_REQUIRE_SHARED_ROSBAG2();
  const fs::path dir = shared_rosbag2_dir() / "talker_db3";
  auto reader = open_rosbag2(dir, nullptr);
  expect_matches_metadata(*reader, dir / "metadata.yaml");
  EXPECT_EQ(reader->summary().files, std::vector<fs::path>{dir / "talker.db3"});
  const TopicInfo* topic = find_topic(reader->summary(), "/topic");
  ASSERT_NE(topic, nullptr);
  EXPECT_EQ(topic->bytes, 10u * 24u);
  // The talker demo publishes "Hello, world! <n>" counting from 0.
  const std::size_t index = static_cast<std::size_t>(topic - reader->summary().topics.data());
  const std::vector<Message> strings = read_all(*reader, {index});
  ASSERT_EQ(strings.size(), 10u);
  for (std::size_t i = 0; i < strings.size(); ++i)
    EXPECT_EQ(cdr_string(strings[i].data), "Hello, world! " + std::to_string(i));
}

TEST(Rosbag2Reader, ReadsTheRealCdrTestBagWithItsMessageDefinitions) {
  CTXMAP_REQUIRE_SHARED_ROSBAG2();
  const fs::path dir = shared_rosbag2_dir() / "cdr_test_db3";
  auto reader = open_rosbag2(dir, nullptr);
  expect_matches_metadata(*reader, dir / "metadata.yaml");
  const TopicInfo* arrays = find_topic(reader->summary(), "/array_topic");
  ASSERT_NE(arrays, nullptr);
  EXPECT_EQ(arrays->bytes, 4u * 696u);
  EXPECT_EQ(arrays->schema_encoding, "ros2msg");
  EXPECT_NE(arrays->schema.find("bool[3] bool_values"), std::string::npos) << arrays->schema;
  EXPECT_NE(find_topic(reader->summary(), "/test_topic")->schema.find("float64 float64_value"),
            std::string::npos);
}

TEST(Rosbag2Reader, OpensASingleDb3WithoutMetadataAndWritesNothingBesideIt) {
  CTXMAP_REQUIRE_SHARED_ROSBAG2();
  testing::TempDir tmp("rosbag2");
  // talker.db3 is in WAL mode: a careless read-only open would create -shm/-wal files next to it.
  fs::copy_file(shared_rosbag2_dir() / "talker_db3/talker.db3", tmp / "talker.db3");
  {
    auto reader = open_rosbag2(tmp / "talker.db3", nullptr);
    const BagSummary& s = reader->summary();
    EXPECT_EQ(s.storage, Storage::kSqlite3);
    EXPECT_EQ(s.message_count, 20u);
    ASSERT_EQ(s.topics.size(), 3u);  // the topics table, in id order
    EXPECT_EQ(s.topics[0].name, "/rosout");
    EXPECT_EQ(s.topics[0].type, "rcl_interfaces/msg/Log");
    EXPECT_EQ(s.topics[1].name, "/parameter_events");
    EXPECT_EQ(s.topics[1].message_count, 0u);
    EXPECT_EQ(s.topics[2].message_count, 10u);
    EXPECT_EQ(s.start_ns, 1585866235112411371);
    EXPECT_EQ(s.end_ns, 1585866239643508139);
    EXPECT_EQ(read_all(*reader).size(), 20u);
  }
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(tmp.path())) names.push_back(e.path().filename());
  EXPECT_EQ(names, std::vector<std::string>{"talker.db3"});
}

TEST(Rosbag2Reader, StopsWhenTheVisitorSaysSo) {
  CTXMAP_REQUIRE_SHARED_ROSBAG2();
  auto reader = open_rosbag2(shared_rosbag2_dir() / "cdr_test_db3", nullptr);
  int seen = 0;
  reader->read({}, [&](const MessageView&) { return ++seen < 3; });
  EXPECT_EQ(seen, 3);
}

// A stand-in for the MCAP reader: the messages each file "holds", handed out by path.
test::VectorReader fake_mcap(const fs::path& file, std::vector<std::int64_t> times) {
  std::vector<TopicInfo> topics(2);
  topics[0].name = "/scan";
  topics[0].type = "sensor_msgs/msg/LaserScan";
  topics[1].name = "/odom";
  topics[1].type = "nav_msgs/msg/Odometry";
  std::vector<std::pair<std::size_t, Message>> messages;
  for (const std::int64_t t : times) {
    const std::size_t topic = t % 2;
    messages.push_back({topic, {topics[topic].name, t, test::bytes_of(file.filename().string())}});
  }
  return test::VectorReader(topics, messages, file);
}

TEST(Rosbag2Reader, McapBagDirectoriesGoThroughTheGivenReaderAndMergeInTimeOrder) {
  testing::TempDir tmp("rosbag2");
  const fs::path dir = tmp / "split";
  fs::create_directories(dir);
  Rosbag2Metadata m;
  m.storage_identifier = "mcap";
  m.relative_file_paths = {"split_0.mcap", "split_1.mcap"};
  m.message_count = 6;
  m.topics = {{"/scan", "sensor_msgs/msg/LaserScan", "cdr", "", "", 3},
              {"/odom", "nav_msgs/msg/Odometry", "cdr", "", "", 3}};
  test::spit(dir / "metadata.yaml", format_rosbag2_metadata(m));
  test::spit(dir / "split_0.mcap", "");
  test::spit(dir / "split_1.mcap", "");
  std::vector<fs::path> opened;
  auto reader = open_rosbag2(dir, [&](const fs::path& file) -> std::unique_ptr<BagReader> {
    opened.push_back(file);
    // Overlapping files: only a message-by-message merge gets the order right.
    return std::make_unique<test::VectorReader>(
        fake_mcap(file, opened.size() == 1 ? std::vector<std::int64_t>{10, 13, 14}
                                           : std::vector<std::int64_t>{11, 12, 15}));
  });
  EXPECT_EQ(opened, (std::vector<fs::path>{dir / "split_0.mcap", dir / "split_1.mcap"}));
  EXPECT_EQ(reader->summary().storage, Storage::kMcap);
  EXPECT_EQ(reader->summary().message_count, 6u);
  EXPECT_EQ(reader->summary().topics.size(), 2u);
  EXPECT_TRUE(reader->warnings().empty());
  std::vector<std::int64_t> times;
  std::vector<std::string> from;
  for (const Message& x : read_all(*reader)) {
    times.push_back(x.log_time_ns);
    from.emplace_back(x.data.begin(), x.data.end());
    EXPECT_EQ(x.topic, x.log_time_ns % 2 ? "/odom" : "/scan");
  }
  EXPECT_EQ(times, (std::vector<std::int64_t>{10, 11, 12, 13, 14, 15}));
  EXPECT_EQ(from[1], "split_1.mcap");
  EXPECT_THROW(open_rosbag2(dir, nullptr), core::Error);  // no MCAP reader wired in
}

TEST(Rosbag2Reader, RealMcapBagDirectoriesNameTheirFiles) {
  CTXMAP_REQUIRE_SHARED_ROSBAG2();
  for (const char* name : {"talker_mcap", "cdr_test_mcap"}) {
    const fs::path dir = shared_rosbag2_dir() / name;
    const Rosbag2Metadata m = read_rosbag2_metadata(dir / "metadata.yaml");
    std::vector<fs::path> opened;
    auto reader = open_rosbag2(dir, [&](const fs::path& file) -> std::unique_ptr<BagReader> {
      opened.push_back(file);
      return std::make_unique<test::VectorReader>(fake_mcap(file, {}));
    });
    EXPECT_EQ(opened, std::vector<fs::path>{dir / m.relative_file_paths.at(0)});
    // The stand-in holds none of the listed messages: metadata.yaml's counts disagree, loudly.
    EXPECT_FALSE(reader->warnings().empty());
    for (const auto& listed : m.topics)
      EXPECT_NE(find_topic(reader->summary(), listed.name), nullptr);
  }
}

// core::Error's one line, or a failure when it opens and reads fine.
std::string open_error(const fs::path& path) {
  try {
    auto reader = open_rosbag2(path, nullptr);
    read_all(*reader);
  } catch (const core::Error& e) {
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
    return e.what();
  }
  ADD_FAILURE() << "opened and read " << path;
  return "";
}

// A one-topic bag from our writer, to damage in the tests below.
fs::path small_bag(const fs::path& dir) {
  auto w = create_rosbag2_sqlite(dir, {Storage::kSqlite3, Compression::kNone}, false);
  const std::size_t t = w->add_topic("/chatter", "std_msgs/msg/String", "string data\n", "");
  for (int i = 0; i < 50; ++i) w->write(t, 1000 + i, std::vector<std::uint8_t>(200, i));
  w->close();
  return dir / (dir.filename().string() + "_0.db3");
}

void sql(const fs::path& db_file, const std::string& statement) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(db_file.c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, statement.c_str(), nullptr, nullptr, nullptr), SQLITE_OK)
      << sqlite3_errmsg(db);
  sqlite3_close(db);
}

TEST(Rosbag2Reader, DamagedBagsGiveOneLineErrorsNamingTheFile) {
  testing::TempDir tmp("rosbag2");
  const fs::path db3 = small_bag(tmp / "bag");
  const std::string good = test::slurp(db3);

  fs::rename(db3, tmp / "aside.db3");
  EXPECT_NE(open_error(tmp / "bag").find(db3.string() + ": listed in metadata.yaml but missing"),
            std::string::npos);
  fs::rename(tmp / "aside.db3", db3);

  test::spit(db3, std::string(8192, 'x'));
  EXPECT_NE(open_error(tmp / "bag").find(db3.string()), std::string::npos);
  EXPECT_NE(open_error(db3).find("not a rosbag2 bag"), std::string::npos);  // no SQLite header

  // Cut short at every page boundary and in between: whatever is gone, the answer is an error.
  for (std::size_t keep = 100; keep < good.size(); keep += 1500) {
    test::spit(db3, good.substr(0, keep));
    EXPECT_NE(open_error(tmp / "bag").find(db3.string()), std::string::npos) << keep;
  }
  test::spit(db3, good);
  EXPECT_NO_THROW(read_all(*open_rosbag2(tmp / "bag", nullptr)));

  sql(db3, "INSERT INTO messages (timestamp, topic_id, data) VALUES (2000, 99, x'00')");
  EXPECT_NE(open_error(tmp / "bag").find("topic_id 99, which is not in the topics table"),
            std::string::npos);
  sql(db3, "DROP TABLE messages");
  EXPECT_NE(open_error(tmp / "bag").find(db3.string() + ": no 'messages' table"),
            std::string::npos);

  const std::string yaml = test::slurp(tmp / "bag/metadata.yaml");
  test::spit(tmp / "bag/metadata.yaml", yaml.substr(0, yaml.find("  message_count")) +
                                            "  message_count: lots\n" +
                                            yaml.substr(yaml.find("  topics_with")));
  EXPECT_NE(
      open_error(tmp / "bag").find("metadata.yaml:8: rosbag2_bagfile_information.message_count"),
      std::string::npos);
  fs::remove(tmp / "bag/metadata.yaml");
  EXPECT_NE(open_error(tmp / "bag").find("no metadata.yaml"), std::string::npos);
  EXPECT_NE(open_error(tmp / "nothing_here").find("no such file"), std::string::npos);
}

TEST(Rosbag2Reader, WarnsWhereMetadataDisagreesWithTheData) {
  testing::TempDir tmp("rosbag2");
  const fs::path db3 = small_bag(tmp / "bag");
  sql(db3, "DELETE FROM messages WHERE id > 40");
  auto reader = open_rosbag2(tmp / "bag", nullptr);
  EXPECT_EQ(reader->summary().message_count, 40u);  // the data, not what metadata.yaml claims
  ASSERT_EQ(reader->warnings().size(), 2u);
  EXPECT_NE(reader->warnings()[0].find("message_count is 50, the files hold 40"), std::string::npos)
      << reader->warnings()[0];
  EXPECT_EQ(read_all(*reader).size(), 40u);
}

}  // namespace
}  // namespace ctxmap::bag
