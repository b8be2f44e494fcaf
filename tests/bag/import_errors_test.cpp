// Bad input: each gets one line (or a warning with counts where the rest imports), never a crash
// and never a half-written recording.
#include <gtest/gtest.h>

#include "bag/support/recording_bag.hpp"
#include "ctxmap/bag/import.hpp"
#include "io/mutation.hpp"
#include "temp_dir.hpp"

namespace ctxmap::bag {
namespace {

using testing::FakeBag;

core::LaserSpec spec() {
  core::LaserSpec l;
  l.name = "front";
  l.angle_min = -1.0;
  l.angle_max = 1.0;
  l.angle_increment = 0.5;
  l.range_min = 0.1;
  l.range_max = 10.0;
  return l;
}

// 20 frames at 10 Hz: /front/scan, /odom, /tf_static; no camera.
void fill(FakeBag& bag, int frames = 20) {
  const std::int64_t t0 = 1'700'000'000'000'000'000;
  for (int i = 0; i < frames; ++i) {
    const std::int64_t t = t0 + i * 100'000'000LL;
    bag.add("/odom", t, testing::odometry(t, "odom", {0.1 * i, 0, 0}));
    bag.add("/front/scan", t, testing::laser_scan(spec(), t, std::vector<float>(5, 2.0f)));
  }
  TfMessage tf;
  tf.transforms.push_back(testing::static_tf("base_link", "front_laser", core::Iso3::Identity()));
  bag.add("/tf_static", t0, tf);
}

std::string import_error(FakeBag& bag, const testing::TempDir& dir) {
  try {
    import_bag(bag, dir / "out", {}, false);
  } catch (const core::Error& e) {
    EXPECT_FALSE(std::filesystem::exists(dir / "out"));
    return e.what();
  }
  ADD_FAILURE() << "no error";
  return "";
}

TEST(ImportBadInput, ShortCdrPayloadIsSkippedAndCounted) {
  testing::TempDir dir("import-bad");
  FakeBag bag;
  fill(bag);
  bag.add_raw(bag.topic<LaserScan>("/front/scan"), 1'700'000'000'050'000'000, {0, 1, 0, 0, 7});
  const ImportReport r = import_bag(bag, dir / "out", {}, false);
  EXPECT_EQ(r.frames, 20u);
  for (const auto& t : r.topics)
    if (t.topic == "/front/scan") EXPECT_EQ(t.dropped.at("undecodable"), 1u);
  EXPECT_NE(r.text().find("undecodable"), std::string::npos);
  bool named = false;
  for (const auto& w : r.warnings) named |= w.find("/front/scan: message at log time") == 0;
  EXPECT_TRUE(named);
}

TEST(ImportBadInput, StampsGoingBackwardsAreDroppedAndCounted) {
  testing::TempDir dir("import-bad");
  FakeBag bag;
  fill(bag);
  const std::int64_t t = 1'700'000'000'000'000'000 + 5 * 100'000'000LL;
  bag.add("/front/scan", t + 150'000'000, testing::laser_scan(spec(), t, std::vector<float>(5, 2)));
  const ImportReport r = import_bag(bag, dir / "out", {}, false);
  EXPECT_EQ(r.frames, 20u);
  EXPECT_EQ(r.frames_dropped.begin()->second, 1u);
  EXPECT_NE(r.text().find("backwards"), std::string::npos);
}

TEST(ImportBadInput, NoLaserNoOdometryZeroFocalLength) {
  testing::TempDir dir("import-bad");
  FakeBag odom_only;
  odom_only.add("/odom", 1, Odometry{});
  EXPECT_NE(import_error(odom_only, dir).find("LaserScan"), std::string::npos);
  FakeBag no_odom;
  no_odom.add("/front/scan", 1, testing::laser_scan(spec(), 1, std::vector<float>(5, 2)));
  EXPECT_NE(import_error(no_odom, dir).find("no odometry"), std::string::npos);
  FakeBag cam;
  fill(cam);
  CameraInfo ci;
  ci.header.frame_id = "base_link";
  ci.width = 4;
  ci.height = 4;
  cam.add("/cam/camera_info", 1'700'000'000'000'000'000, ci);
  const std::string e = import_error(cam, dir);
  EXPECT_NE(e.find("/cam/camera_info"), std::string::npos) << e;
  EXPECT_NE(e.find("focal length"), std::string::npos) << e;
}

TEST(ImportBadInput, TfLoopAndOdometryOutsideTheFrames) {
  testing::TempDir dir("import-bad");
  FakeBag loop;
  fill(loop);
  TfMessage tf;
  tf.transforms.push_back(testing::static_tf("front_laser", "mid", core::Iso3::Identity()));
  tf.transforms.push_back(testing::static_tf("mid", "base_link", core::Iso3::Identity()));
  loop.add("/tf_static", 1'700'000'000'100'000'000, tf);
  // tf2 refuses the second parent of base_link's chain or reports the loop: either way an error
  // or a warning, never a hang or a crash.
  try {
    const ImportReport r = import_bag(loop, dir / "loop", {}, false);
    EXPECT_FALSE(r.warnings.empty());
  } catch (const core::Error& e) {
    EXPECT_FALSE(std::filesystem::exists(dir / "loop"));
  }
  FakeBag late_odom;
  const std::int64_t t0 = 1'700'000'000'000'000'000;
  for (int i = 0; i < 10; ++i) {
    const std::int64_t t = t0 + i * 100'000'000LL;
    if (i >= 5) late_odom.add("/odom", t, testing::odometry(t, "odom", {0.1 * i, 0, 0}));
    late_odom.add("/front/scan", t, testing::laser_scan(spec(), t, std::vector<float>(5, 2)));
  }
  ImportConfig c;
  c.extrinsics.push_back({"front_laser", {}});
  const ImportReport r = import_bag(late_odom, dir / "late", c, false);
  EXPECT_EQ(r.frames, 5u);
  EXPECT_EQ(r.frames_dropped.begin()->second, 5u);
}

TEST(ImportBadInput, NothingUsableLeavesNoRecording) {
  testing::TempDir dir("import-bad");
  FakeBag bag;
  const std::int64_t t0 = 1'700'000'000'000'000'000;
  bag.add("/odom", t0, testing::odometry(t0, "odom", {}));
  for (int i = 1; i < 5; ++i)
    bag.add("/front/scan", t0 + i * 1'000'000'000LL,
            testing::laser_scan(spec(), t0 + i * 1'000'000'000LL, std::vector<float>(5, 2)));
  ImportConfig c;
  c.extrinsics.push_back({"front_laser", {}});
  try {
    import_bag(bag, dir / "out", c, false);
    FAIL();
  } catch (const core::Error& e) {
    EXPECT_NE(std::string(e.what()).find("nothing usable"), std::string::npos);
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "out"));
  for (const auto& entry : std::filesystem::directory_iterator(dir.path()))
    ADD_FAILURE() << "left behind: " << entry.path();
}

// Bounded: random corruptions of the payloads of a small bag with a camera; only core::Error
// may escape, and a failed import leaves nothing behind.
TEST(ImportFuzz, CorruptPayloadsOnlyRaiseErrors) {
  testing::TempDir dir("import-fuzz");
  core::Rng rng(13);
  int imported = 0;
  for (int round = 0; round < 60; ++round) {
    FakeBag bag;
    fill(bag, 8);
    const std::int64_t t0 = 1'700'000'000'000'000'000;
    core::Calibration cal;
    cal.camera.width = 4;
    cal.camera.height = 3;
    cal.camera.fx = cal.camera.fy = 5;
    for (int i = 0; i < 8; i += 2) {
      const std::int64_t t = t0 + i * 100'000'000LL;
      Image im = testing::bgr_image(t, cv::Mat(3, 4, CV_8UC3, cv::Scalar(1, 2, 3)), "bgr8");
      im.header.frame_id = "base_link";
      bag.add("/camera/image_raw", t, im);
      CameraInfo ci = testing::camera_info(cal, t);
      ci.header.frame_id = "base_link";
      bag.add("/camera/camera_info", t, ci);
    }
    bag.for_each_payload([&](const std::string&, std::vector<std::uint8_t>& p) {
      if (rng.next_u64() % 4 != 0) return;
      const std::string m = io::test::mutate(std::string(p.begin(), p.end()), rng);
      p.assign(m.begin(), m.end());
    });
    const auto out = dir / ("out" + std::to_string(round));
    try {
      import_bag(bag, out, {}, false);
      ++imported;
      EXPECT_NO_THROW(io::Recording::open(out));
    } catch (const core::Error&) {
      EXPECT_FALSE(std::filesystem::exists(out));
    }
  }
  EXPECT_GT(imported, 0);
}

}  // namespace
}  // namespace ctxmap::bag
