// export_bag to a file: the MCAP and rosbag2 sqlite3 writers, read back with the readers.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>

#include "ctxmap/bag/export.hpp"
#include "ctxmap/bag/mcap_reader.hpp"
#include "ctxmap/bag/rosbag2_reader.hpp"
#include "ctxmap/core/error.hpp"
#include "ctxmap/io/atomic_write.hpp"
#include "ctxmap/io/recording.hpp"
#include "export_support.hpp"

namespace ctxmap::bag {
namespace {

namespace fs = std::filesystem;
using testing::CapturingWriter;

const io::Recording& small() {
  static const io::Recording rec = io::Recording::open(testing::small_recording());
  return rec;
}

std::unique_ptr<BagReader> reopen(const fs::path& bag, Storage storage) {
  if (storage == Storage::kMcap) return open_mcap(bag);
  return open_rosbag2(bag, open_mcap);
}

struct Case {
  Storage storage;
  Compression compression;
};

class ExportFile : public ::testing::TestWithParam<Case> {};

TEST_P(ExportFile, ReadsBackTheSameTopicsAndMessages) {
  const Case c = GetParam();
  ExportOptions options;
  options.storage = c.storage;
  options.compression = c.compression;
  options.chunk_bytes = 64 << 10;  // several chunks
  CapturingWriter expected;
  export_bag(small(), expected, options);
  testing::TempDir dir("export-file");
  const fs::path out = dir / (c.storage == Storage::kMcap ? "small.mcap" : "small_bag");
  export_bag(small(), out, options, false);
  ASSERT_TRUE(fs::exists(out));
  const auto reader = reopen(out, c.storage);
  const BagSummary& summary = reader->summary();
  EXPECT_EQ(summary.storage, c.storage);
  EXPECT_EQ(summary.message_count, expected.messages.size());
  std::map<std::string, std::size_t> counts;
  for (const TopicInfo& t : summary.topics) {
    const auto* e = expected.find(t.name);
    ASSERT_NE(e, nullptr) << t.name;
    EXPECT_EQ(t.type, e->type) << t.name;
    EXPECT_EQ(t.message_encoding, "cdr") << t.name;
    counts[t.name] = t.message_count;
  }
  EXPECT_EQ(counts, expected.counts());
  // Message by message: same topic, log time and payload, in the order written (log-time order
  // with equal times in file order).
  std::size_t n = 0;
  reader->read({}, [&](const MessageView& m) {
    if (n >= expected.messages.size()) return false;
    const CapturingWriter::Message& e = expected.messages[n++];
    EXPECT_EQ(summary.topics[m.topic].name, expected.topics[e.topic].name) << "message " << n;
    EXPECT_EQ(m.log_time_ns, e.log_time_ns) << "message " << n;
    EXPECT_TRUE(std::equal(m.data.begin(), m.data.end(), e.data.begin(), e.data.end()))
        << "message " << n;
    return true;
  });
  EXPECT_EQ(n, expected.messages.size());
  EXPECT_TRUE(reader->warnings().empty());
}

INSTANTIATE_TEST_SUITE_P(Export, ExportFile,
                         ::testing::Values(Case{Storage::kMcap, Compression::kNone},
                                           Case{Storage::kMcap, Compression::kZstd},
                                           Case{Storage::kMcap, Compression::kLz4},
                                           Case{Storage::kSqlite3, Compression::kNone},
                                           Case{Storage::kSqlite3, Compression::kZstd}),
                         [](const auto& info) {
                           return to_string(info.param.storage) + "_" +
                                  (info.param.compression == Compression::kNone
                                       ? std::string("none")
                                       : to_string(info.param.compression));
                         });

TEST(ExportFileOut, AnExistingOutIsRefusedUnlessOverwrite) {
  testing::TempDir dir("export-file");
  const fs::path out = dir / "x.mcap";
  io::write_file(out, "keep me");
  try {
    export_bag(small(), out, ExportOptions{}, false);
    FAIL() << "an existing bag was replaced";
  } catch (const core::Error& e) {
    EXPECT_EQ(std::string(e.what()),
              out.string() + ": already exists (pass --force to replace it)");
  }
  EXPECT_EQ(io::read_file(out), "keep me");
  export_bag(small(), out, ExportOptions{}, true);
  EXPECT_EQ(open_mcap(out)->summary().message_count, [] {
    CapturingWriter w;
    export_bag(small(), w, ExportOptions{});
    return w.messages.size();
  }());
}

TEST(ExportFileOut, NothingIsLeftBehindWhenTheExportFails) {
  testing::TempDir dir("export-file");
  const fs::path rec_dir = dir / "rec";
  fs::copy(testing::small_recording(), rec_dir, fs::copy_options::recursive);
  const io::Recording rec = io::Recording::open(rec_dir);
  // The last image cut in half after open: the export fails near its end.
  std::string last;
  for (const auto& f : rec.frames())
    if (!f.image.empty()) last = f.image;
  const std::string bytes = io::read_file(rec_dir / last);
  io::write_file(rec_dir / last, bytes.substr(0, bytes.size() / 2));
  const fs::path bags = dir / "bags";
  fs::create_directories(bags);
  for (const Storage storage : {Storage::kMcap, Storage::kSqlite3}) {
    ExportOptions options;
    options.storage = storage;
    EXPECT_THROW(export_bag(rec, bags / "out", options, false), core::Error);
    EXPECT_TRUE(fs::is_empty(bags))
        << to_string(storage) << ": " << fs::directory_iterator(bags)->path();
  }
  // Replacing an existing bag: the old one stays when the new one fails.
  io::write_file(bags / "out", "old");
  EXPECT_THROW(export_bag(rec, bags / "out", ExportOptions{}, true), core::Error);
  EXPECT_EQ(io::read_file(bags / "out"), "old");
  EXPECT_EQ(std::distance(fs::directory_iterator(bags), fs::directory_iterator()), 1);
}

TEST(ExportFileOut, BadOptionsFailBeforeAnythingIsWritten) {
  testing::TempDir dir("export-file");
  ExportOptions options;
  options.storage = Storage::kSqlite3;
  options.compression = Compression::kLz4;
  EXPECT_THROW(export_bag(small(), dir / "out", options, false), core::Error);
  options.storage = Storage::kRos1;
  options.compression = Compression::kNone;
  EXPECT_THROW(export_bag(small(), dir / "out.bag", options, false), core::Error);
  EXPECT_TRUE(fs::is_empty(dir.path()));
}

}  // namespace
}  // namespace ctxmap::bag
