// metadata.yaml as rosbag2 writes it: the real bags' files, every version rosbag2 has written, the
// errors a user sees for a bad file, our writer's layout, and a bounded fuzz of the parser.
#include "ctxmap/bag/rosbag2_metadata.hpp"

#include <gtest/gtest.h>

#include "ctxmap/core/error.hpp"
#include "ctxmap/core/rng.hpp"
#include "io/mutation.hpp"
#include "rosbag2_test_util.hpp"

namespace ctxmap::bag {
namespace {

using test::shared_rosbag2_dir;

// The smallest metadata.yaml of a given version with one topic; line numbers matter below.
std::string minimal(int version, const std::string& extra = "") {
  return "rosbag2_bagfile_information:\n"  // 1
         "  version: " +
         std::to_string(version) +
         "\n"                                         // 2
         "  storage_identifier: sqlite3\n"            // 3
         "  duration:\n"                              // 4
         "    nanoseconds: 5\n"                       // 5
         "  starting_time:\n"                         // 6
         "    nanoseconds_since_epoch: 100\n"         // 7
         "  message_count: 3\n"                       // 8
         "  topics_with_message_count:\n"             // 9
         "    - topic_metadata:\n"                    // 10
         "        name: /scan\n"                      // 11
         "        type: sensor_msgs/msg/LaserScan\n"  // 12
         "        serialization_format: cdr\n"        // 13
         "      message_count: 3\n"                   // 14
         "  relative_file_paths:\n"                   // 15
         "    - bag_0.db3\n" +                        // 16
         extra;
}

core::Error parse_error(const std::string& text) {
  try {
    parse_rosbag2_metadata(text, "bag/metadata.yaml");
  } catch (const core::Error& e) {
    return e;
  }
  ADD_FAILURE() << "accepted:\n" << text;
  return core::Error("accepted");
}

TEST(Rosbag2Metadata, ReadsTheRealBagsOfEveryStorage) {
  CTXMAP_REQUIRE_SHARED_ROSBAG2();
  const auto talker = read_rosbag2_metadata(shared_rosbag2_dir() / "talker_db3/metadata.yaml");
  EXPECT_EQ(talker.version, 4);
  EXPECT_EQ(talker.storage_identifier, "sqlite3");
  EXPECT_EQ(talker.duration_ns, 4531096768);
  EXPECT_EQ(talker.starting_time_ns, 1585866235112411371);
  EXPECT_EQ(talker.message_count, 20u);
  ASSERT_EQ(talker.topics.size(), 3u);
  EXPECT_EQ(talker.topics[0].name, "/topic");
  EXPECT_EQ(talker.topics[0].type, "std_msgs/msg/String");
  EXPECT_EQ(talker.topics[0].serialization_format, "cdr");
  EXPECT_EQ(talker.topics[0].message_count, 10u);
  EXPECT_TRUE(talker.topics[0].offered_qos_profiles.starts_with("- history: 3\n  depth: 0\n"));
  EXPECT_EQ(talker.topics[2].name, "/parameter_events");
  EXPECT_EQ(talker.topics[2].message_count, 0u);
  EXPECT_EQ(talker.relative_file_paths, std::vector<std::string>{"talker.db3"});
  EXPECT_TRUE(talker.files.empty());  // version 4 had no files list

  // The MCAP twin was written by another YAML emitter: keys sorted, '' quotes, folded strings.
  const auto talker_mcap =
      read_rosbag2_metadata(shared_rosbag2_dir() / "talker_mcap/metadata.yaml");
  EXPECT_EQ(talker_mcap.storage_identifier, "mcap");
  EXPECT_EQ(talker_mcap.compression_format, "");
  ASSERT_EQ(talker_mcap.topics.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(talker_mcap.topics[i].name, talker.topics[i].name);
    EXPECT_EQ(talker_mcap.topics[i].message_count, talker.topics[i].message_count);
  }
  EXPECT_EQ(talker_mcap.topics[1].offered_qos_profiles, talker.topics[1].offered_qos_profiles);

  for (const char* dir : {"cdr_test_db3", "cdr_test_mcap"}) {
    SCOPED_TRACE(dir);
    const auto cdr = read_rosbag2_metadata(shared_rosbag2_dir() / dir / "metadata.yaml");
    EXPECT_EQ(cdr.version, 7);
    EXPECT_EQ(cdr.message_count, 7u);
    EXPECT_EQ(cdr.duration_ns, 151137181);
    ASSERT_EQ(cdr.topics.size(), 2u);
    EXPECT_EQ(cdr.topics[0].name, "/array_topic");
    EXPECT_EQ(cdr.topics[0].type, "test_msgs/msg/Arrays");
    EXPECT_EQ(cdr.topics[0].message_count, 4u);
    EXPECT_EQ(cdr.topics[1].type, "test_msgs/msg/BasicTypes");
    ASSERT_EQ(cdr.files.size(), 1u);
    EXPECT_EQ(cdr.files[0].path, cdr.relative_file_paths.at(0));
    EXPECT_EQ(cdr.files[0].starting_time_ns, 1586406456763032325);
    EXPECT_EQ(cdr.files[0].duration_ns, 151137181);
    EXPECT_EQ(cdr.files[0].message_count, 7u);
    EXPECT_TRUE(cdr.custom_data.empty());  // custom_data: ~
  }
}

TEST(Rosbag2Metadata, AcceptsEveryVersionRosbag2WroteAndNoOther) {
  for (int v = 1; v <= 9; ++v) {
    const auto m = parse_rosbag2_metadata(minimal(v), "metadata.yaml");
    EXPECT_EQ(m.version, v);
    EXPECT_EQ(m.topics.at(0).message_count, 3u);
  }
  for (int v : {0, 10, -1}) {
    const core::Error e = parse_error(minimal(v));
    EXPECT_EQ(e.location().line, 2) << e.what();
    EXPECT_EQ(e.location().field, "rosbag2_bagfile_information.version");
  }
}

TEST(Rosbag2Metadata, ToleratesKeysOfLaterRosbag2Versions) {
  std::string text = minimal(9, "  some_future_key:\n    nested: [1, 2]\n  ros_distro: kilted\n");
  text.insert(text.find("        serialization_format"), "        future_topic_key: 7\n");
  const auto m = parse_rosbag2_metadata(text, "metadata.yaml");
  EXPECT_EQ(m.ros_distro, "kilted");
  EXPECT_EQ(m.topics.at(0).serialization_format, "cdr");
}

TEST(Rosbag2Metadata, BadValuesNameFileLineAndKey) {
  struct Case {
    std::string from, to;
    int line;
    std::string field;
  };
  const std::vector<Case> cases = {
      {"message_count: 3\n  topics", "message_count: many\n  topics", 8,
       "rosbag2_bagfile_information.message_count"},
      {"nanoseconds: 5", "nanoseconds: -5", 5, "rosbag2_bagfile_information.duration.nanoseconds"},
      {"nanoseconds_since_epoch: 100", "nanoseconds_since_epoch: 1.5e9", 7,
       "rosbag2_bagfile_information.starting_time.nanoseconds_since_epoch"},
      {"        name: /scan", "        name: [a, b]", 11,
       "rosbag2_bagfile_information.topics_with_message_count[0].topic_metadata.name"},
      {"      message_count: 3", "      message_count: -3", 14,
       "rosbag2_bagfile_information.topics_with_message_count[0].message_count"},
      {"    - bag_0.db3", "    bag_0.db3", 16, "rosbag2_bagfile_information.relative_file_paths"},
      // A missing key: the line where its mapping starts.
      {"  storage_identifier: sqlite3\n", "", 2, "rosbag2_bagfile_information.storage_identifier"},
      {"storage_identifier: sqlite3", "storage_identifier: hdf5", 3,
       "rosbag2_bagfile_information.storage_identifier"},
      {"  version: 8\n", "  version: 8\n  compression_mode: message\n  compression_format: lz4\n",
       4, "rosbag2_bagfile_information.compression_format"},
      {"  version: 8\n", "  version: 8\n  compression_mode: sometimes\n", 3,
       "rosbag2_bagfile_information.compression_mode"},
      {"  version: 8\n", "  version: 8\n  custom_data: [1]\n", 3,
       "rosbag2_bagfile_information.custom_data"},
  };
  for (const Case& c : cases) {
    std::string text = minimal(8);
    const auto at = text.find(c.from);
    ASSERT_NE(at, std::string::npos) << c.from;
    text.replace(at, c.from.size(), c.to);
    const core::Error e = parse_error(text);
    SCOPED_TRACE(e.what());
    EXPECT_EQ(e.location().file, "bag/metadata.yaml");
    EXPECT_EQ(e.location().line, c.line);
    EXPECT_EQ(e.location().field, c.field);
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);  // one line
  }
  const core::Error syntax = parse_error(minimal(8) + "  files: [unclosed\n");
  EXPECT_GT(syntax.location().line, 16) << syntax.what();
  EXPECT_EQ(parse_error("just text").location().field, "");
}

Rosbag2Metadata rich_metadata() {
  Rosbag2Metadata m;
  m.storage_identifier = "sqlite3";
  m.duration_ns = 2'000'000'001;
  m.starting_time_ns = 1'700'000'000'123'456'789;
  m.message_count = 12;
  m.topics = {{"/scan", "sensor_msgs/msg/LaserScan", "cdr", "- history: 3\n  depth: 0\n", "", 10},
              {"/tf_static", "tf2_msgs/msg/TFMessage", "cdr", "", "RIHS01_ab", 2}};
  m.compression_format = "zstd";
  m.compression_mode = "MESSAGE";
  m.relative_file_paths = {"run_0.db3", "run_1.db3"};
  m.files = {{"run_0.db3", 1'700'000'000'123'456'789, 1'000'000'000, 7},
             {"run_1.db3", 1'700'000'001'123'456'789, 1'000'000'001, 5}};
  m.custom_data = {{"by", "ctxmap"}, {"scene", "demo hall: 1"}};
  m.ros_distro = "jazzy";
  return m;
}

TEST(Rosbag2Metadata, FormatParsesBackToTheSameMetadata) {
  const Rosbag2Metadata m = rich_metadata();
  const std::string text = format_rosbag2_metadata(m);
  EXPECT_TRUE(text.starts_with("rosbag2_bagfile_information:\n  version: 8\n")) << text;
  EXPECT_EQ(format_rosbag2_metadata(m), text);  // deterministic
  const Rosbag2Metadata back = parse_rosbag2_metadata(text, "metadata.yaml");
  EXPECT_EQ(back.version, kRosbag2MetadataVersion);
  EXPECT_EQ(back.storage_identifier, m.storage_identifier);
  EXPECT_EQ(back.duration_ns, m.duration_ns);
  EXPECT_EQ(back.starting_time_ns, m.starting_time_ns);
  EXPECT_EQ(back.message_count, m.message_count);
  ASSERT_EQ(back.topics.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(back.topics[i].name, m.topics[i].name);
    EXPECT_EQ(back.topics[i].type, m.topics[i].type);
    EXPECT_EQ(back.topics[i].offered_qos_profiles, m.topics[i].offered_qos_profiles);
    EXPECT_EQ(back.topics[i].type_description_hash, m.topics[i].type_description_hash);
    EXPECT_EQ(back.topics[i].message_count, m.topics[i].message_count);
  }
  EXPECT_EQ(back.compression_format, "zstd");
  EXPECT_EQ(back.compression_mode, "MESSAGE");
  EXPECT_EQ(back.relative_file_paths, m.relative_file_paths);
  ASSERT_EQ(back.files.size(), 2u);
  EXPECT_EQ(back.files[1].path, "run_1.db3");
  EXPECT_EQ(back.files[1].starting_time_ns, m.files[1].starting_time_ns);
  EXPECT_EQ(back.files[1].duration_ns, m.files[1].duration_ns);
  EXPECT_EQ(back.files[1].message_count, 5u);
  EXPECT_EQ(back.custom_data, m.custom_data);
  EXPECT_EQ(back.ros_distro, "jazzy");
}

// rosbag2's own emitter wrote cdr_test_db3/metadata.yaml (version 7): ours must lay the same keys
// out identically, differing only in the version and the ros_distro key version 8 added.
TEST(Rosbag2Metadata, FormatLaysOutKeysAsRosbag2Does) {
  CTXMAP_REQUIRE_SHARED_ROSBAG2();
  const auto file = shared_rosbag2_dir() / "cdr_test_db3/metadata.yaml";
  std::string expected = test::slurp(file);
  expected.replace(expected.find("version: 7"), 10, "version: 8");
  expected += "\n  ros_distro: \"\"\n";
  EXPECT_EQ(format_rosbag2_metadata(read_rosbag2_metadata(file)), expected);
}

TEST(Rosbag2Metadata, FuzzedFilesOnlyThrowCoreError) {
  std::vector<std::string> seeds = {format_rosbag2_metadata(rich_metadata()), minimal(3)};
  if (std::filesystem::is_directory(shared_rosbag2_dir()))
    seeds.push_back(test::slurp(shared_rosbag2_dir() / "talker_mcap/metadata.yaml"));
  core::Rng rng(20261216);
  int rejected = 0;
  const int iterations = 3000;
  for (int it = 0; it < iterations; ++it) {
    const std::string text = io::test::mutate(seeds[it % seeds.size()], rng);
    try {
      parse_rosbag2_metadata(text, "metadata.yaml");
    } catch (const core::Error& e) {
      ++rejected;
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
    } catch (const std::exception& e) {
      ADD_FAILURE() << "iteration " << it << ": non-core exception " << e.what() << "\n" << text;
    }
  }
  // The mutations must reach the parser's error paths, not only harmless whitespace.
  EXPECT_GT(rejected, iterations / 10);
}

}  // namespace
}  // namespace ctxmap::bag
