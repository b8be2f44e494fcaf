#include <gtest/gtest.h>

#include "bag/support/fake_bag.hpp"
#include "ctxmap/bag/topic_selection.hpp"

namespace ctxmap::bag {
namespace {

using testing::FakeBag;

bool mentions(const std::vector<std::string>& lines, const std::string& what) {
  for (const auto& l : lines)
    if (l.find(what) != std::string::npos) return true;
  return false;
}

TEST(ImportTopicSelection, OneCandidatePerRoleIsTaken) {
  FakeBag bag;
  bag.topic<LaserScan>("/scan");
  bag.topic<Image>("/cam/image_raw");
  bag.topic<CompressedImage>("/cam/image_raw/compressed");  // the raw image's twin
  bag.topic<CameraInfo>("/cam/camera_info");
  bag.topic<CameraInfo>("/other/camera_info");
  bag.topic<Odometry>("/wheel_odom");
  bag.topic<TfMessage>("/tf_static");
  bag.raw_topic("/diagnostics", "diagnostic_msgs/msg/DiagnosticArray");
  const TopicSelection s = select_topics(bag.summary(), {});
  ASSERT_TRUE(s.errors.empty()) << s.errors.front();
  ASSERT_EQ(s.lasers.size(), 1u);
  EXPECT_EQ(s.lasers[0].name, "scan");
  EXPECT_EQ(s.image, 1u);
  EXPECT_FALSE(s.image_compressed);
  EXPECT_EQ(s.camera_info, 3u);  // the image's namespace
  EXPECT_EQ(s.odom, 5u);
  EXPECT_EQ(s.tf_static, 6u);
  EXPECT_TRUE(mentions(s.skipped, "/diagnostics"));
}

TEST(ImportTopicSelection, SeveralCandidatesNameTheKeyThatPicksOne) {
  FakeBag bag;
  bag.topic<LaserScan>("/scan");
  bag.topic<LaserScan>("/scan_filtered");
  bag.topic<Image>("/left/image_raw");
  bag.topic<Image>("/right/image_raw");
  bag.topic<Odometry>("/odom");
  const TopicSelection s = select_topics(bag.summary(), {});
  EXPECT_TRUE(mentions(s.errors, "import.laser_topics"));
  EXPECT_TRUE(mentions(s.errors, "/scan_filtered"));
  EXPECT_TRUE(mentions(s.errors, "import.image_topic"));
  EXPECT_TRUE(mentions(s.errors, "/right/image_raw"));
  ImportConfig c;
  c.laser_topics = {"/scan_filtered"};
  c.image_topic = "/left/image_raw";
  const TopicSelection picked = select_topics(bag.summary(), c);
  EXPECT_TRUE(picked.errors.empty());
  EXPECT_EQ(picked.lasers[0].topic, 1u);
  EXPECT_EQ(picked.image, 2u);
}

TEST(ImportTopicSelection, ConventionalLasersGoTogetherPrimaryHasMostScans) {
  FakeBag bag;
  LaserScan s;
  bag.add("/front/scan", 1, s);
  bag.add("/rear/scan", 2, s);
  bag.add("/rear/scan", 3, s);
  bag.add("/odom", 1, Odometry{});
  const TopicSelection sel = select_topics(bag.summary(), {});
  ASSERT_TRUE(sel.errors.empty());
  ASSERT_EQ(sel.lasers.size(), 2u);
  EXPECT_EQ(sel.lasers[0].name, "front");
  EXPECT_EQ(sel.primary, 1u);
}

TEST(ImportTopicSelection, MissingRolesAndWrongConfiguredTypes) {
  FakeBag none;
  none.topic<Odometry>("/odom");
  EXPECT_TRUE(mentions(select_topics(none.summary(), {}).errors, "no sensor_msgs/LaserScan"));
  FakeBag bag;
  bag.topic<LaserScan>("/scan");
  EXPECT_TRUE(mentions(select_topics(bag.summary(), {}).errors, "no odometry"));
  bag.topic<TfMessage>("/tf");
  const TopicSelection tf = select_topics(bag.summary(), {});
  EXPECT_TRUE(tf.errors.empty());
  EXPECT_TRUE(tf.odom_from_tf);
  ImportConfig c;
  c.odom_topic = "/scan";
  EXPECT_TRUE(mentions(select_topics(bag.summary(), c).errors, "is not Odometry"));
  c.odom_topic = "/nope";
  EXPECT_TRUE(mentions(select_topics(bag.summary(), c).errors, "no such topic"));
}

TEST(ImportTopicSelection, LaserNames) {
  EXPECT_EQ(laser_name_from_topic("/front/scan"), "front");
  EXPECT_EQ(laser_name_from_topic("/scan"), "scan");
  EXPECT_EQ(laser_name_from_topic("/robot/laser 1/scan"), "robot_laser_1");
}

}  // namespace
}  // namespace ctxmap::bag
