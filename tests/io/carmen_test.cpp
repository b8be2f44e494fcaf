#include "ctxmap/io/carmen.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <string>

#include "ctxmap/core/error.hpp"
#include "io_test_util.hpp"

namespace ctxmap::io {
namespace {

using test::expect_error;

// Lines 296 and 297 of intel-noisy-odom.log (../shared/data/slam/intel/): the second one is
// one of the four records whose logger timestamp goes back (940.654 -> 940.54).
constexpr const char* kIntelLines =
    "FLASER 180 1.64 1.62 1.62 1.56 1.55 1.57 1.56 1.48 1.47 1.48 1.47 1.43 1.43 1.51 1.56 "
    "1.63 1.7 1.76 1.85 1.92 1.96 1.94 1.94 1.93 1.92 1.91 1.05 1.03 1.3 1.88 1.84 1.85 "
    "0.91 0.91 0.91 1.04 1.02 1 1.01 1.01 1.04 1.04 1.09 1.1 1.23 1.86 1.87 1.87 1.87 1.89 "
    "1.89 1.9 1.04 1.02 1.01 1.93 1.94 1.95 1.96 1.97 1.97 1.97 1.88 1.8 1.74 1.67 1.62 "
    "1.56 1.49 1.45 1.41 1.35 1.32 0.81 0.79 0.79 0.8 0.82 0.83 0.85 0.86 0.87 0.89 0.9 "
    "0.92 0.93 0.95 0.97 0.99 1.01 1.04 1.02 0.99 1 1.01 1.04 1.06 1.09 1.13 1.15 1.2 2.56 "
    "2.6 2.67 10.64 10.55 9.71 9.64 9.59 81.83 8.82 10.23 10.18 10.12 10.04 9.99 9.95 9.91 "
    "9.28 9.27 9.79 9.78 7.35 6.98 6.97 5.3 5.22 5.22 5.23 4.88 4.85 4.81 4.79 4.77 4.73 "
    "4.72 4.67 4.67 4.65 2.3 2.28 2.27 2.25 2.24 2.5 4.51 4.5 4.49 4.47 4.46 4.44 4.43 4.3 "
    "4.25 4.42 4.41 4.4 4.4 4.4 4.39 4.36 4.32 4.19 4.22 6.22 9.43 7.59 9.38 2.11 2.14 "
    "9.31 1.52 1.5 1.53 9.52 9.52 81.83 4.52 4.32 4.32 2.241670 -0.379464 0.673366 "
    "2.241670 -0.379464 0.673366 940.654 pippo 940.654\n"
    "FLASER 180 0.96 0.96 1.1 1.02 1.01 1.02 1.04 1.07 1.11 1.13 1.14 1.19 1.46 1.92 1.91 "
    "1.92 1.92 1.93 1.87 1.08 1.07 1.95 1.95 1.95 1.97 1.98 1.99 2.01 2.02 1.92 1.84 1.76 "
    "1.69 1.63 1.57 1.52 1.47 1.42 0.86 0.82 0.82 0.84 0.85 0.85 0.87 0.88 0.9 0.91 0.91 "
    "0.94 0.95 0.97 0.99 1.01 1.02 1.04 1.05 1.03 1.01 1.02 1.04 1.07 1.09 1.12 1.15 1.19 "
    "1.24 2.53 2.58 2.62 2.67 10.72 10.64 10.55 9.7 9.6 9.61 8.83 10.25 10.22 9.98 10.11 "
    "10.02 9.97 9.92 9.9 9.26 9.26 9.78 8.74 7.33 6.95 6.94 5.2 5.2 5.2 5.22 4.83 4.8 4.79 "
    "4.74 4.72 4.7 4.67 4.65 4.64 4.61 4.57 4.57 4.55 2.23 2.21 2.21 2.2 2.19 4.45 4.44 "
    "2.49 2.46 2.47 2.5 2.52 4.37 4.37 4.36 4.36 4.35 4.35 4.34 4.33 4.14 4.19 4.16 9.37 "
    "7.55 2.12 2.11 2.13 9.28 1.47 1.45 1.5 9.44 9.45 9.45 4.44 4.27 1.9 1.84 1.78 1.72 "
    "1.71 1.72 1.74 1.75 1.76 1.78 1.81 1.83 1.84 1.87 1.9 1.92 1.94 1.98 2.01 2.04 2.07 "
    "2.09 2.1 2.05 2 1.95 1.9 1.86 1.83 1.79 1.75 1.72 1.69 2.226350 -0.375552 1.219367 "
    "2.226350 -0.375552 1.219367 940.54 pippo 940.54\n";

// Header lines, a record type we do not read and a blank line, so the laser records sit at lines
// 4 and 5 and line numbers in errors are checked for real.
constexpr const char* kPrefix =
    "# CARMEN log\n"
    "PARAM robot_front_laser_max 50 host 0.0\n"
    "ODOM 0.1 0.2 0.3 0 0 0 1.0 host 1.0\n";

std::string with_prefix(const std::string& record) {
  return std::string(kPrefix) + "\n" + record + "\n";
}

// 4 beams, 15 fields: a small valid FLASER to corrupt one field at a time.
constexpr const char* kSmallFlaser = "FLASER 4 1 2 3 4 0.1 0.2 0.3 0.15 0.25 0.35 10.5 host 10.5";

TEST(Carmen, ParsesRealIntelFlaserLines) {
  const CarmenLog log = parse_carmen(kIntelLines, "intel.log");
  ASSERT_EQ(log.lasers.size(), 2u);
  const auto& a = log.lasers[0];
  EXPECT_EQ(a.line, 1);
  ASSERT_EQ(a.ranges.size(), 180u);
  EXPECT_FLOAT_EQ(a.ranges[0], 1.64f);
  EXPECT_FLOAT_EQ(a.ranges[179], 4.32f);
  EXPECT_DOUBLE_EQ(a.angle_min, -std::numbers::pi / 2);
  EXPECT_DOUBLE_EQ(a.angle_increment, std::numbers::pi / 180);
  EXPECT_DOUBLE_EQ(a.range_max, 81.0);
  EXPECT_DOUBLE_EQ(a.laser_pose.x, 2.241670);
  EXPECT_DOUBLE_EQ(a.laser_pose.y, -0.379464);
  EXPECT_DOUBLE_EQ(a.laser_pose.theta, 0.673366);
  EXPECT_EQ(a.odom, a.laser_pose);  // this log stores the same pose twice
  EXPECT_DOUBLE_EQ(a.stamp_s, 940.654);
  EXPECT_DOUBLE_EQ(log.lasers[1].stamp_s, 940.54);
  EXPECT_EQ(log.lasers[1].line, 2);
}

TEST(Carmen, BackwardTimestampIsKeptWithAWarning) {
  const CarmenLog log = parse_carmen(kIntelLines, "intel.log");
  ASSERT_EQ(log.lasers.size(), 2u);  // the record stays
  ASSERT_EQ(log.warnings.size(), 1u);
  EXPECT_EQ(log.warnings[0], "intel.log:2: timestamp goes back by 0.114 s");
}

TEST(Carmen, GapsInTimeAndOdometryWarn) {
  const std::string text =
      "FLASER 1 1 0 0 0 0 0 0 1.0 h 1.0\n"
      "FLASER 1 1 0 0 0 0 0 0 4.0 h 4.0\n"     // 3 s later
      "FLASER 1 1 0 0 0 1.5 0 0 4.5 h 4.5\n";  // 1.5 m further
  const CarmenLog log = parse_carmen(text, "g.log");
  ASSERT_EQ(log.warnings.size(), 2u);
  EXPECT_TRUE(log.warnings[0].starts_with("g.log:2: gap of 3 s")) << log.warnings[0];
  EXPECT_TRUE(log.warnings[1].starts_with("g.log:3: odometry moved 1.5 m")) << log.warnings[1];
}

TEST(Carmen, SkipsCommentsOtherRecordsAndBlankLines) {
  const CarmenLog log = parse_carmen(with_prefix(kSmallFlaser) + "\r\nRAWLASER1 x y z\n", "s.log");
  ASSERT_EQ(log.lasers.size(), 1u);
  EXPECT_EQ(log.lasers[0].line, 5);
  EXPECT_EQ(log.lasers[0].ranges, (std::vector<float>{1, 2, 3, 4}));
  EXPECT_DOUBLE_EQ(log.lasers[0].angle_increment, std::numbers::pi / 4);
  EXPECT_EQ(log.lasers[0].odom, (core::Pose2{0.15, 0.25, 0.35}));
  EXPECT_TRUE(log.warnings.empty());
}

TEST(Carmen, ParsesRobotLaser1) {
  // 5 ranges, 2 remissions: 5 + 2 + 24 fields.
  const std::string line =
      "ROBOTLASER1 0 -1.5 3.0 0.75 50 0.01 0 5 1 2 3 4 inf 2 0.5 0.6 "
      "0.3 0.1 0.2 1.0 1.1 1.2 0.5 0.1 1 0.5 0.3 100.5 host 100.75";
  const CarmenLog log = parse_carmen(with_prefix(line), "r.log", {.max_range = 20.0});
  ASSERT_EQ(log.lasers.size(), 1u);
  const auto& r = log.lasers[0];
  EXPECT_DOUBLE_EQ(r.angle_min, -1.5);
  EXPECT_DOUBLE_EQ(r.angle_increment, 0.75);
  EXPECT_DOUBLE_EQ(r.range_max, 50.0);  // its own, not the option
  ASSERT_EQ(r.ranges.size(), 5u);
  EXPECT_FLOAT_EQ(r.ranges[3], 4.0f);
  EXPECT_TRUE(std::isinf(r.ranges[4]));
  EXPECT_EQ(r.laser_pose, (core::Pose2{0.3, 0.1, 0.2}));
  EXPECT_EQ(r.odom, (core::Pose2{1.0, 1.1, 1.2}));
  EXPECT_DOUBLE_EQ(r.stamp_s, 100.75);
}

struct Malformed {
  const char* record;
  const char* field;
  const char* message_part;
};

TEST(Carmen, MalformedRecordsNameFileLineAndField) {
  const Malformed cases[] = {
      {"FLASER 4 1 2 3", "FLASER.range[3]", "truncated"},
      {"FLASER 4 1 2 3 4 0.1 0.2 0.3", "FLASER.odom_x", "truncated"},
      {"FLASER 5 1 2 3 4 0.1 0.2 0.3 0.15 0.25 0.35 10.5 host 10.5", "FLASER.n",
       "need 16 fields, the line has 15"},
      {"FLASER 3 1 2 3 4 0.1 0.2 0.3 0.15 0.25 0.35 10.5 host 10.5", "FLASER.n", "need 14"},
      {"FLASER 4 1 x 3 4 0.1 0.2 0.3 0.15 0.25 0.35 10.5 host 10.5", "FLASER.range[1]",
       "expected a number, got 'x'"},
      {"FLASER 4 1 2 3 4 nan 0.2 0.3 0.15 0.25 0.35 10.5 host 10.5", "FLASER.x", "finite"},
      {"FLASER 4 1 2 3 4 0.1 0.2 0.3 0.15 0.25 0.35 10.5 host 1O.5", "FLASER.logger_timestamp",
       "expected a number"},
      {"FLASER four 1 2 3 4", "FLASER.n", "expected a count"},
      {"FLASER 4 1 -2 3 4 0.1 0.2 0.3 0.15 0.25 0.35 10.5 host 10.5", "FLASER.range[1]",
       "negative"},
      {"ROBOTLASER1 0 -1.5 3.0 0.75 50 0.01 0 5 1 2", "ROBOTLASER1.range[2]", "truncated"},
      {"ROBOTLASER1 0 -1.5 3.0 0.75 50 0.01 0 2 1 2 1 0.5 0.3 0.1 0.2 1.0 1.1 1.2 0.5 0.1 1 0.5 "
       "0.3 100.5 host",
       "ROBOTLASER1.logger_timestamp", "truncated"},
      {"ROBOTLASER1 0 -1.5 3.0 0.75 50 0.01 0 2 1 2 1 0.5 0.3 0.1 0.2 1.0 1.1 nan 0.5 0.1 1 0.5 "
       "0.3 100.5 host 100.5",
       "ROBOTLASER1.robot_theta", "finite"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.record);
    const core::Error e = expect_error([&] { parse_carmen(with_prefix(c.record), "bad.log"); });
    EXPECT_EQ(e.location().file, "bad.log");
    EXPECT_EQ(e.location().line, 5);
    EXPECT_EQ(e.location().field, c.field);
    EXPECT_NE(e.message().find(c.message_part), std::string::npos) << e.what();
  }
}

TEST(Carmen, ErrorTextReadsAsOneLine) {
  const core::Error e = expect_error([] {
    parse_carmen(with_prefix("FLASER 4 1 2 3 x 0.1 0.2 0.3 0.15 0.25 0.35 10.5 host 10.5"),
                 "intel.log");
  });
  EXPECT_STREQ(e.what(), "intel.log:5: FLASER.range[3]: expected a number, got 'x'");
}

TEST(Carmen, OdometryTrajectory) {
  const auto traj = odometry_trajectory(parse_carmen(kIntelLines, "intel.log"));
  ASSERT_EQ(traj.size(), 2u);
  EXPECT_EQ(traj[0].index, 0);
  EXPECT_EQ(traj[0].stamp_ns, 940'654'000'000LL);
  EXPECT_EQ(traj[1].index, 1);
  EXPECT_EQ(traj[1].pose, (core::Pose2{2.226350, -0.375552, 1.219367}));
}

TEST(Carmen, RealIntelLog) {
  const std::filesystem::path path =
      std::filesystem::path(CTXMAP_SHARED_DATA_DIR) / "slam/intel/intel-noisy-odom.log";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "real data not found: " << path;
  const CarmenLog log = read_carmen(path);
  EXPECT_EQ(log.lasers.size(), 910u);
  int backwards = 0;
  for (const auto& w : log.warnings) backwards += w.find("goes back") != std::string::npos;
  EXPECT_EQ(backwards, 4);
  for (const auto& r : log.lasers) ASSERT_EQ(r.ranges.size(), 180u) << "line " << r.line;
  EXPECT_EQ(log.lasers.front().line, 2);  // after the comment line
}

TEST(Carmen, MissingFileIsAnError) {
  const core::Error e = expect_error([] { read_carmen("/nonexistent/ctxmap/x.log"); });
  EXPECT_NE(std::string(e.what()).find("x.log"), std::string::npos);
}

TEST(Carmen, GarbageLinesAreCountedInOneWarning) {
  const std::string text = with_prefix(kSmallFlaser) + "\x7f\x01 binary junk\n0.5 0.6 0.7\n" +
                           "flaser 4 1 2 3 4\n" + kSmallFlaser + "\n";
  const CarmenLog log = parse_carmen(text, "junk.log");
  EXPECT_EQ(log.lasers.size(), 2u);
  ASSERT_FALSE(log.warnings.empty());
  EXPECT_EQ(log.warnings[0],
            "junk.log:6: skipped 3 lines that are not a CARMEN record (the first at line 6)");
  EXPECT_EQ(std::count_if(log.warnings.begin(), log.warnings.end(),
                          [](const std::string& w) { return w.find("skipped") != w.npos; }),
            1);
}

TEST(Carmen, ALogWithoutLaserRecordsNamesTheFile) {
  test::TempDir tmp;
  test::spit(tmp / "empty.log", "");
  core::Error e = expect_error([&] { read_carmen(tmp / "empty.log"); });
  EXPECT_EQ(e.location().file, (tmp / "empty.log").string());
  EXPECT_NE(std::string(e.what()).find("no laser records"), std::string::npos) << e.what();
  e = expect_error([&] { parse_carmen(std::string(kPrefix) + "garbage\n", "odom-only.log"); });
  EXPECT_EQ(e.location().file, "odom-only.log");
  EXPECT_NE(std::string(e.what()).find("skipped 1 line that is not a CARMEN record"),
            std::string::npos)
      << e.what();
}

}  // namespace
}  // namespace ctxmap::io
