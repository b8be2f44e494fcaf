// ctxmap import against an independent writer: tools/bagcheck/write_bag.mjs (@mcap/core,
// @foxglove/rosmsg2-serialization, better-sqlite3) turns a simulated recording into a bag, and the
// recording `ctxmap import` makes of it must equal the direct one: ranges bit-exact, poses within
// 1e-9, images pixel-equal, the calibration, and the ground truth.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "ctxmap/io/recording.hpp"
#include "npm_check.hpp"

namespace {

namespace fs = std::filesystem;
using namespace ctxmap::testing::npm_check;
using ctxmap::io::Recording;

struct Variant {
  std::string storage, compression, images;  // write_bag.mjs options
  std::string image_format;                  // of the simulated recording: jpg or png
};

void PrintTo(const Variant& v, std::ostream* os) {
  *os << v.storage << " " << v.compression << " " << v.images << " from " << v.image_format;
}

std::string variant_name(const testing::TestParamInfo<Variant>& info) {
  const Variant& v = info.param;
  return v.storage + "_" + v.compression + "_" + v.images + "_" + v.image_format;
}

constexpr double kPoseTolerance = 1e-9;

void expect_rotation_near(const ctxmap::core::XyzRpy& a, const ctxmap::core::XyzRpy& b,
                          const std::string& what) {
  EXPECT_NEAR(a.x, b.x, kPoseTolerance) << what;
  EXPECT_NEAR(a.y, b.y, kPoseTolerance) << what;
  EXPECT_NEAR(a.z, b.z, kPoseTolerance) << what;
  // Compared as rotations: roll/pitch/yaw of the same rotation may differ by turns.
  const double err = (a.to_iso3().linear() - b.to_iso3().linear()).cwiseAbs().maxCoeff();
  EXPECT_LT(err, kPoseTolerance) << what;
}

void expect_same_calibration(const Recording& direct, const Recording& imported) {
  const auto& a = direct.calibration();
  const auto& b = imported.calibration();
  EXPECT_EQ(a.camera.width, b.camera.width);
  EXPECT_EQ(a.camera.height, b.camera.height);
  EXPECT_NEAR(a.camera.fx, b.camera.fx, kPoseTolerance);
  EXPECT_NEAR(a.camera.fy, b.camera.fy, kPoseTolerance);
  EXPECT_NEAR(a.camera.cx, b.camera.cx, kPoseTolerance);
  EXPECT_NEAR(a.camera.cy, b.camera.cy, kPoseTolerance);
  const auto& da = a.camera.distortion;
  const auto& db = b.camera.distortion;
  for (auto [x, y] :
       {std::pair{da.k1, db.k1}, {da.k2, db.k2}, {da.p1, db.p1}, {da.p2, db.p2}, {da.k3, db.k3}})
    EXPECT_NEAR(x, y, kPoseTolerance) << "distortion";
  expect_rotation_near(a.base_to_camera, b.base_to_camera, "base_to_camera");
  ASSERT_EQ(a.lasers.size(), b.lasers.size());
  for (std::size_t k = 0; k < a.lasers.size(); ++k) {
    const auto& la = a.lasers[k];
    const auto& lb = b.lasers[k];
    EXPECT_EQ(la.name, lb.name);
    expect_rotation_near(la.extrinsics, lb.extrinsics, "base_to_laser of " + la.name);
    // LaserScan carries float32: the imported values are the direct ones rounded to float.
    EXPECT_EQ(static_cast<float>(la.angle_min), static_cast<float>(lb.angle_min)) << la.name;
    EXPECT_EQ(static_cast<float>(la.angle_max), static_cast<float>(lb.angle_max)) << la.name;
    EXPECT_EQ(static_cast<float>(la.angle_increment), static_cast<float>(lb.angle_increment));
    EXPECT_EQ(static_cast<float>(la.range_min), static_cast<float>(lb.range_min)) << la.name;
    EXPECT_EQ(static_cast<float>(la.range_max), static_cast<float>(lb.range_max)) << la.name;
    EXPECT_EQ(la.beam_count(), lb.beam_count()) << la.name;
  }
}

void expect_same_pose(const ctxmap::core::Pose2& a, const ctxmap::core::Pose2& b,
                      const std::string& what) {
  EXPECT_NEAR(a.x, b.x, kPoseTolerance) << what;
  EXPECT_NEAR(a.y, b.y, kPoseTolerance) << what;
  EXPECT_NEAR(angle_diff(a.theta, b.theta), 0.0, kPoseTolerance) << what;
}

void expect_same_scans(const Recording& direct, const Recording& imported, std::size_t i) {
  const auto& fa = direct.frames()[i];
  const auto& fb = imported.frames()[i];
  ASSERT_EQ(fa.scans.size(), fb.scans.size());
  for (std::size_t k = 0; k < fa.scans.size(); ++k) {
    const std::string what = "frame " + std::to_string(i) + " laser " + std::to_string(k);
    ASSERT_EQ(fa.scans[k].empty(), fb.scans[k].empty()) << what;
    if (fa.scans[k].empty()) continue;
    const fs::path pb = imported.dir() / fb.scans[k];
    if (pb.extension() == ".scan") {
      EXPECT_EQ(read_bytes(direct.dir() / fa.scans[k]), read_bytes(pb)) << what;
    }
    const auto ra = direct.load_scan(i, k).ranges;
    const auto rb = imported.load_scan(i, k).ranges;
    ASSERT_EQ(ra.size(), rb.size()) << what;
    for (std::size_t j = 0; j < ra.size(); ++j)
      ASSERT_EQ(float_bits(ra[j]), float_bits(rb[j])) << what << " beam " << j;
  }
}

void expect_same_image(const Recording& direct, const Recording& imported, std::size_t i) {
  const auto& fa = direct.frames()[i];
  const auto& fb = imported.frames()[i];
  ASSERT_EQ(fa.image.empty(), fb.image.empty()) << "frame " << i;
  if (fa.image.empty()) return;
  const std::string pa = pixel_bytes(direct.dir() / fa.image, cv::IMREAD_COLOR);
  const std::string pb = pixel_bytes(imported.dir() / fb.image, cv::IMREAD_COLOR);
  ASSERT_FALSE(pa.empty());
  EXPECT_TRUE(pa == pb) << "frame " << i << ": pixels differ";
}

void expect_same_ground_truth(const Recording& direct, const Recording& imported) {
  ASSERT_TRUE(direct.ground_truth().has_value());
  ASSERT_TRUE(imported.ground_truth().has_value()) << "the import dropped the ground truth";
  const auto& ga = *direct.ground_truth();
  const auto& gb = *imported.ground_truth();
  ASSERT_EQ(ga.poses.size(), gb.poses.size());
  for (std::size_t i = 0; i < ga.poses.size(); ++i)
    expect_same_pose(ga.poses[i], gb.poses[i], "gt pose " + std::to_string(i));
  EXPECT_EQ(read_bytes(direct.dir() / "gt/objects.yaml"),
            read_bytes(imported.dir() / "gt/objects.yaml"));
  ASSERT_EQ(ga.has_masks, gb.has_masks);
  ASSERT_EQ(ga.has_beams, gb.has_beams);
  for (std::size_t i = 0; i < direct.frames().size(); ++i) {
    if (ga.has_masks && !direct.frames()[i].image.empty()) {
      const cv::Mat a = direct.load_gt_mask(i);
      const cv::Mat b = imported.load_gt_mask(i);
      ASSERT_EQ(a.size(), b.size()) << "mask " << i;
      EXPECT_EQ(cv::countNonZero(a != b), 0) << "mask " << i;
    }
    for (std::size_t k = 0; ga.has_beams && k < direct.calibration().lasers.size(); ++k) {
      if (direct.frames()[i].scans[k].empty()) continue;
      EXPECT_EQ(direct.load_gt_beams(i, k), imported.load_gt_beams(i, k)) << "beams " << i;
    }
  }
}

class NpmCheckImport : public testing::TestWithParam<Variant> {};

TEST_P(NpmCheckImport, ImportOfTheNpmWrittenBagEqualsTheRecording) {
  CTXMAP_SKIP_WITHOUT_NPM_TOOLS();
  const Variant& v = GetParam();
  const fs::path rec = small_recording(v.image_format);
  ctxmap::testing::TempDir tmp("npm-import");
  const fs::path bag = tmp / (v.storage == "mcap" ? "npm.mcap" : "npm_bag");
  const auto w =
      node_script("write_bag.mjs", quoted(rec) + " " + quoted(bag) + " --storage " + v.storage +
                                       " --compression " + v.compression + " --images " + v.images);
  ASSERT_EQ(w.code, 0) << w.out;
  const fs::path out = tmp / "imported";
  const auto r = run_ctxmap("import --bag " + quoted(bag) + " --out " + quoted(out));
  ASSERT_EQ(r.code, 0) << r.out;

  const Recording direct = Recording::open(rec);
  const Recording imported = Recording::open(out);
  expect_same_calibration(direct, imported);
  ASSERT_EQ(direct.frames().size(), imported.frames().size());
  for (std::size_t i = 0; i < direct.frames().size(); ++i) {
    const auto& fa = direct.frames()[i];
    const auto& fb = imported.frames()[i];
    EXPECT_EQ(fa.stamp_ns, fb.stamp_ns) << "frame " << i;
    expect_same_pose(fa.odom, fb.odom, "odom of frame " + std::to_string(i));
    expect_same_scans(direct, imported, i);
    expect_same_image(direct, imported, i);
  }
  expect_same_ground_truth(direct, imported);
}

// Both storages, every compression each has (rosbag2 sqlite3 compresses per message with zstd
// only), the JPEG files as CompressedImage, and PNG pixels as raw bgr8 Image.
INSTANTIATE_TEST_SUITE_P(NpmCheck, NpmCheckImport,
                         testing::Values(Variant{"mcap", "none", "jpeg", "jpg"},
                                         Variant{"mcap", "zstd", "jpeg", "jpg"},
                                         Variant{"mcap", "lz4", "jpeg", "jpg"},
                                         Variant{"sqlite3", "none", "jpeg", "jpg"},
                                         Variant{"sqlite3", "zstd", "jpeg", "jpg"},
                                         Variant{"mcap", "zstd", "raw", "png"},
                                         Variant{"sqlite3", "none", "raw", "png"}),
                         variant_name);

}  // namespace
