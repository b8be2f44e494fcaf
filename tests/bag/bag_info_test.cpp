#include "ctxmap/bag/bag_info.hpp"

#include <gtest/gtest.h>

#include "bag/support/fake_bag.hpp"

namespace ctxmap::bag {
namespace {

TEST(BagInfo, ListsTopicsAndWhatAnImportWouldUse) {
  testing::FakeBag bag;
  LaserScan s;
  for (int i = 0; i < 11; ++i)
    bag.add("/front/scan", 1'700'000'000'000'000'000 + i * 100'000'000LL, s);
  bag.add("/odom", 1'700'000'000'000'000'000, Odometry{});
  bag.raw_topic("/rosout", "rcl_interfaces/msg/Log");
  const std::string text = bag_info_text(bag.summary(), {"a warning"}, {});
  EXPECT_NE(text.find("Storage id:        mcap"), std::string::npos) << text;
  EXPECT_NE(text.find("Duration:          1.000 s"), std::string::npos) << text;
  EXPECT_NE(text.find("Start:             2023-11-14T22:13:20.000000000Z (1700000000.000000000)"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("End:               2023-11-14T22:13:21.000000000Z (1700000001.000000000)"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("Messages:          12"), std::string::npos);
  EXPECT_NE(text.find("Topic: /front/scan | Type: sensor_msgs/msg/LaserScan | Count: 11 | Rate: "
                      "10.00 Hz"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("ctxmap would use:"), std::string::npos);
  EXPECT_NE(text.find("lasers: /front/scan"), std::string::npos);
  EXPECT_NE(text.find("odometry: /odom"), std::string::npos);
  EXPECT_NE(text.find("skipped /rosout"), std::string::npos);
  EXPECT_NE(text.find("Warning: a warning"), std::string::npos);
}

TEST(BagInfo, StampsPrintWithAllNineDecimals) {
  // 1700000093.7 s is not a double: printed from one it would end in ...700000048.
  testing::FakeBag bag;
  bag.add("/odom", 1'700'000'000'000'000'000, Odometry{});
  bag.add("/odom", 1'700'000'093'700'000'000, Odometry{});
  const std::string text = bag_info_text(bag.summary(), {}, {});
  EXPECT_NE(text.find("(1700000093.700000000)"), std::string::npos) << text;
}

TEST(BagInfo, SaysWhatStopsAnImport) {
  testing::FakeBag bag;
  bag.add("/odom", 1, Odometry{});
  const std::string text = bag_info_text(bag.summary(), {}, {});
  EXPECT_NE(text.find("cannot import: the bag has no sensor_msgs/LaserScan"), std::string::npos)
      << text;
}

TEST(BagInfo, TimesAndSizes) {
  EXPECT_EQ(iso_time(0), "1970-01-01T00:00:00.000000000Z");
  EXPECT_EQ(iso_time(-1), "1969-12-31T23:59:59.999999999Z");
  EXPECT_EQ(human_bytes(512), "512 B");
  EXPECT_EQ(human_bytes(1536), "1.5 KiB");
}

}  // namespace
}  // namespace ctxmap::bag
