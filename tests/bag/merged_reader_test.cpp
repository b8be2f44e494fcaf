// merge_readers: the order across files, unified topics, and errors from a file or from the
// visitor while several files are being read at once.
#include "ctxmap/bag/merged_reader.hpp"

#include <gtest/gtest.h>

#include "ctxmap/core/error.hpp"
#include "rosbag2_test_util.hpp"

namespace ctxmap::bag {
namespace {

using test::Message;

// A file of messages on "/a" (and "/b" for odd times), tagged with the file's name.
std::unique_ptr<BagReader> part(const std::string& name, std::vector<std::int64_t> times) {
  std::vector<TopicInfo> topics(2);
  topics[0].name = "/a";
  topics[0].type = "std_msgs/msg/String";
  topics[1].name = "/b";
  topics[1].type = "std_msgs/msg/String";
  if (name == "second") std::swap(topics[0], topics[1]);  // another topic order per file
  std::vector<std::pair<std::size_t, Message>> messages;
  for (const std::int64_t t : times) {
    const std::string topic = t % 2 ? "/b" : "/a";
    messages.push_back({topics[0].name == topic ? 0u : 1u, {topic, t, test::bytes_of(name)}});
  }
  return std::make_unique<test::VectorReader>(topics, messages, name);
}

// A file that fails after its first message.
class FailingReader final : public BagReader {
 public:
  FailingReader() {
    summary_.files = {"bad.db3"};
    summary_.topics.resize(1);
    summary_.topics[0].name = "/a";
    summary_.topics[0].type = "std_msgs/msg/String";
    summary_.message_count = 2;
    summary_.start_ns = 0;
    summary_.end_ns = 100;
  }
  const BagSummary& summary() const override { return summary_; }
  std::vector<std::string> warnings() const override { return {"bad.db3: a warning"}; }
  void read(const std::vector<std::size_t>&,
            const std::function<bool(const MessageView&)>& visit) override {
    visit({0, 0, 0, {}});
    throw core::Error("database disk image is malformed", {"bad.db3", 0, ""});
  }

 private:
  BagSummary summary_;
};

std::vector<std::string> tags(BagReader& r, const std::vector<std::size_t>& topics = {}) {
  std::vector<std::string> out;
  for (const Message& m : test::read_all(r, topics))
    out.push_back(m.topic + "@" + std::to_string(m.log_time_ns) + ":" +
                  std::string(m.data.begin(), m.data.end()));
  return out;
}

TEST(Rosbag2MergedReader, UnifiesTopicsAndOrdersByLogTimeThenFile) {
  std::vector<std::unique_ptr<BagReader>> parts;
  parts.push_back(part("first", {2, 3, 6, 8}));
  parts.push_back(part("second", {1, 2, 7}));
  auto merged = merge_readers(std::move(parts), {});
  const BagSummary& s = merged->summary();
  ASSERT_EQ(s.topics.size(), 2u);
  EXPECT_EQ(s.topics[0].name, "/a");
  EXPECT_EQ(s.topics[0].message_count, 4u);
  EXPECT_EQ(s.topics[1].message_count, 3u);
  EXPECT_EQ(s.message_count, 7u);
  EXPECT_EQ(s.start_ns, 1);
  EXPECT_EQ(s.end_ns, 8);
  EXPECT_EQ(s.files, (std::vector<std::filesystem::path>{"first", "second"}));
  EXPECT_EQ(tags(*merged),
            (std::vector<std::string>{"/b@1:second", "/a@2:first", "/a@2:second", "/b@3:first",
                                      "/a@6:first", "/b@7:second", "/a@8:first"}));
  EXPECT_EQ(tags(*merged, {1}),
            (std::vector<std::string>{"/b@1:second", "/b@3:first", "/b@7:second"}));
}

TEST(Rosbag2MergedReader, ConsecutiveFilesAreReadOneAfterTheOther) {
  std::vector<std::unique_ptr<BagReader>> parts;
  parts.push_back(part("first", {1, 2, 4}));
  parts.push_back(part("empty", {}));
  parts.push_back(part("second", {4, 5}));
  auto merged = merge_readers(std::move(parts), {});
  EXPECT_EQ(tags(*merged), (std::vector<std::string>{"/b@1:first", "/a@2:first", "/a@4:first",
                                                     "/a@4:second", "/b@5:second"}));
}

TEST(Rosbag2MergedReader, ErrorsOfAFileOrOfTheVisitorStopEveryFile) {
  for (int round = 0; round < 20; ++round) {  // threads: give a race a few chances to show
    std::vector<std::unique_ptr<BagReader>> parts;
    parts.push_back(part("first", {0, 1, 2, 3, 4, 5, 6}));
    parts.push_back(std::make_unique<FailingReader>());
    auto merged = merge_readers(std::move(parts), {});
    EXPECT_EQ(merged->warnings(), std::vector<std::string>{"bad.db3: a warning"});
    try {
      test::read_all(*merged);
      ADD_FAILURE() << "the failing file went unnoticed";
    } catch (const core::Error& e) {
      EXPECT_EQ(std::string(e.what()), "bad.db3: database disk image is malformed");
    }
    int seen = 0;
    EXPECT_THROW(merged->read({},
                              [&](const MessageView&) -> bool {
                                if (++seen == 2) throw std::runtime_error("visitor gave up");
                                return true;
                              }),
                 std::runtime_error);
  }
}

TEST(Rosbag2MergedReader, DecompressesZstdMessages) {
  const std::vector<std::uint8_t> payload = test::bytes_of(std::string(1000, 'q'));
  const auto z = compress(Compression::kZstd, payload);
  std::vector<TopicInfo> topics(1);
  topics[0].name = "/a";
  std::vector<std::unique_ptr<BagReader>> parts;
  parts.push_back(std::make_unique<test::VectorReader>(
      topics, std::vector<std::pair<std::size_t, Message>>{{0, {"/a", 5, z}}}, "z.db3"));
  auto merged = merge_readers(std::move(parts), {Storage::kSqlite3, true});
  const auto all = test::read_all(*merged);
  ASSERT_EQ(all.size(), 1u);
  EXPECT_EQ(all[0].data, payload);
}

}  // namespace
}  // namespace ctxmap::bag
