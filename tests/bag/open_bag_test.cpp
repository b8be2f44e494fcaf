// open_bag tells the storage from the content, never from the name.
#include <gtest/gtest.h>

#include <fstream>

#include "ctxmap/bag/bag.hpp"
#include "ctxmap/core/error.hpp"
#include "temp_dir.hpp"

namespace ctxmap::bag {
namespace {

namespace fs = std::filesystem;

void write_one_message(const fs::path& out, Storage storage) {
  WriterOptions o;
  o.storage = storage;
  const auto w = create_bag(out, o);
  const std::size_t t = w->add_topic("/chatter", "std_msgs/msg/String", "string data\n", "");
  const std::vector<std::uint8_t> cdr = {0, 1, 0, 0, 3, 0, 0, 0, 'h', 'i', 0};
  w->write(t, 1000, cdr);
  w->close();
}

std::string error_of(const fs::path& p) {
  try {
    open_bag(p);
  } catch (const core::Error& e) {
    return e.what();
  }
  return "";
}

TEST(OpenBag, StorageComesFromTheContent) {
  ctxmap::testing::TempDir tmp("open_bag");
  write_one_message(tmp / "renamed.db3", Storage::kMcap);  // an MCAP file with a .db3 name
  EXPECT_EQ(open_bag(tmp / "renamed.db3")->summary().storage, Storage::kMcap);
  write_one_message(tmp / "dir_bag", Storage::kSqlite3);
  const auto dir = open_bag(tmp / "dir_bag");
  EXPECT_EQ(dir->summary().storage, Storage::kSqlite3);
  EXPECT_EQ(dir->summary().message_count, 1u);
  // The directory's .db3 alone, without its metadata.yaml, is still a bag.
  fs::copy_file(tmp / "dir_bag" / "dir_bag_0.db3", tmp / "lone.mcap");
  EXPECT_EQ(open_bag(tmp / "lone.mcap")->summary().storage, Storage::kSqlite3);
}

TEST(OpenBag, WhatIsNoBagIsOneLineNamingIt) {
  ctxmap::testing::TempDir tmp("open_bag");
  std::ofstream(tmp / "text.mcap") << "hello";
  EXPECT_NE(error_of(tmp / "text.mcap").find("not a bag"), std::string::npos);
  EXPECT_NE(error_of(tmp / "text.mcap").find("text.mcap"), std::string::npos);
  std::ofstream(tmp / "old.bag") << "#ROSBAG V1.2\n";
  EXPECT_NE(error_of(tmp / "old.bag").find("2.0"), std::string::npos);
  fs::create_directory(tmp / "empty");
  EXPECT_NE(error_of(tmp / "empty").find("metadata.yaml"), std::string::npos);
  EXPECT_NE(error_of(tmp / "missing.mcap").find("missing.mcap"), std::string::npos);
  WriterOptions ros1;
  ros1.storage = Storage::kRos1;
  EXPECT_THROW(create_bag(tmp / "x.bag", ros1), core::Error);
}

}  // namespace
}  // namespace ctxmap::bag
