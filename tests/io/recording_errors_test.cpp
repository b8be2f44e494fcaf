// Malformed recordings: each must fail on open with one core::Error naming file, line and field.
#include <gtest/gtest.h>

#include <algorithm>
#include <opencv2/imgcodecs.hpp>

#include "ctxmap/io/recording.hpp"
#include "ctxmap/io/scan_file.hpp"
#include "io_test_util.hpp"

namespace ctxmap::io {
namespace {

namespace fs = std::filesystem;
using test::expect_error;

class RecordingErrors : public ::testing::Test {
 protected:
  void SetUp() override {
    info_ = test::make_info();
    test::write_recording(dir_, info_, /*with_gt=*/true);
    ASSERT_NO_THROW(Recording::open(dir_));
  }

  // Replaces the first occurrence of `from` in a file of the recording.
  void edit(const std::string& file, const std::string& from, const std::string& to) {
    std::string text = test::slurp(dir_ / file);
    const auto pos = text.find(from);
    ASSERT_NE(pos, std::string::npos) << "'" << from << "' not in " << file << ":\n" << text;
    text.replace(pos, from.size(), to);
    test::spit(dir_ / file, text);
  }

  // Opens and checks the error's location; `what` must appear in the message.
  void expect_open_error(const std::string& file, int line, const std::string& field,
                         const std::string& what) {
    const core::Error e = expect_error([&] { Recording::open(dir_); });
    EXPECT_EQ(e.location().file, file.empty() ? dir_.string() : (dir_ / file).string()) << e.what();
    EXPECT_EQ(e.location().line, line) << e.what();
    EXPECT_EQ(e.location().field, field) << e.what();
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
  }

  // 1-based line of the first occurrence of needle in a file of the recording.
  int line_of(const std::string& file, const std::string& needle) {
    const std::string text = test::slurp(dir_ / file);
    const auto pos = text.find(needle);
    EXPECT_NE(pos, std::string::npos) << needle;
    return 1 + static_cast<int>(std::count(text.begin(), text.begin() + pos, '\n'));
  }

  std::string png(int w, int h, int type) {
    std::vector<uchar> buf;
    cv::imencode(".png", cv::Mat(h, w, type, cv::Scalar(0)), buf);
    return std::string(buf.begin(), buf.end());
  }

  test::TempDir tmp_;
  fs::path dir_ = tmp_ / "rec";
  RecordingInfo info_;
};

TEST_F(RecordingErrors, BadNumberInFramesCsv) {
  edit("frames.csv", "\n1,1700000000100000000,0.1,", "\n1,1700000000100000000,0.1x,");
  expect_open_error("frames.csv", 3, "odom_x", "'0.1x'");
}

TEST_F(RecordingErrors, BadStampInFramesCsv) {
  edit("frames.csv", "\n2,1700000000200000000,", "\n2,17000000002000000000000,");
  expect_open_error("frames.csv", 4, "stamp_ns", "integer");
}

TEST_F(RecordingErrors, IndexNotContiguous) {
  edit("frames.csv", "\n2,", "\n7,");
  expect_open_error("frames.csv", 4, "index", "expected index 2");
}

TEST_F(RecordingErrors, MissingColumn) {
  edit("frames.csv", ",scan_rear\n", "\n");
  expect_open_error("frames.csv", 1, "scan_rear", "missing column");
}

TEST_F(RecordingErrors, RowWithTooFewFields) {
  edit("frames.csv", ",scans/rear/000001.scan\n", "\n");
  expect_open_error("frames.csv", 3, "", "expected 8 fields");
}

TEST_F(RecordingErrors, UnknownKeyInRecordingYaml) {
  edit("recording.yaml", "    name: front_cam\n", "    name: front_cam\n    colour: red\n");
  expect_open_error("recording.yaml", line_of("recording.yaml", "colour"),
                    "calibration.camera.colour", "unknown key");
}

TEST_F(RecordingErrors, WrongFormatVersion) {
  edit("recording.yaml", "format_version: 1", "format_version: 2");
  expect_open_error("recording.yaml", 3, "format_version", "unsupported format_version 2");
}

TEST_F(RecordingErrors, NotARecording) {
  edit("recording.yaml", "format: ctxmap-recording", "format: something-else");
  expect_open_error("recording.yaml", 2, "format", "not a ctxmap recording");
  fs::remove(dir_ / "recording.yaml");
  expect_open_error("", 0, "", "recording.yaml is missing");  // names the directory
}

TEST_F(RecordingErrors, InvalidCalibrationValue) {
  edit("recording.yaml", "      range_max: 20\n", "      range_max: 0.01\n");
  expect_open_error("recording.yaml", line_of("recording.yaml", "range_max: 0.01"),
                    "calibration.lasers[0].range_max", "range_min");
}

TEST_F(RecordingErrors, DuplicateLaserName) {
  edit("recording.yaml", "- name: rear", "- name: front");
  expect_open_error("recording.yaml",
                    line_of("recording.yaml", "- name: front\n      base_to_laser: {x: -0.3"),
                    "calibration.lasers[1].name", "duplicate");
}

TEST_F(RecordingErrors, MissingReferencedScanFile) {
  fs::remove(dir_ / "scans/front/000003.scan");
  expect_open_error("frames.csv", 5, "scan_front", "not found");
}

TEST_F(RecordingErrors, ScanWithWrongBeamCount) {
  write_scan_binary(dir_ / "scans/front/000001.scan", std::vector<float>(20, 1.0f));
  expect_open_error("frames.csv", 3, "scan_front", "has 20 beams but laser 'front' has 21");
}

TEST_F(RecordingErrors, TruncatedBinaryScan) {
  const auto p = dir_ / "scans/rear/000000.scan";
  const std::string bytes = test::slurp(p);
  test::spit(p, bytes.substr(0, bytes.size() - 2));
  expect_open_error("frames.csv", 2, "scan_rear", "truncated");
  expect_open_error("frames.csv", 2, "scan_rear", p.string());
}

TEST_F(RecordingErrors, ImageOfWrongSize) {
  test::spit(dir_ / "images/000002.png", png(10, 8, CV_8UC3));
  expect_open_error("frames.csv", 4, "image", "10x8 but the camera calibration says 32x24");
}

TEST_F(RecordingErrors, GarbagePng) {
  const auto p = dir_ / "images/000000.png";
  test::spit(p, "this is not an image at all");
  expect_open_error("frames.csv", 2, "image", p.string());
  test::spit(p, png(32, 24, CV_8UC3).substr(0, 20));
  expect_open_error("frames.csv", 2, "image", "truncated");
}

TEST_F(RecordingErrors, GtPoseCountAndStamp) {
  edit("gt/poses.csv", "\n4,", "\n4x,");
  expect_open_error("gt/poses.csv", 6, "index", "integer");
  std::string text = test::slurp(dir_ / "gt/poses.csv");
  text = text.substr(0, text.find("\n4x,") + 1);
  test::spit(dir_ / "gt/poses.csv", text);
  expect_open_error("gt/poses.csv", 6, "", "has 4 poses but frames.csv has 5 frames");
  edit("gt/poses.csv", "\n1,1700000000100000000,", "\n1,1700000000100000001,");
  expect_open_error("gt/poses.csv", 3, "stamp_ns", "differs from frames.csv");
}

TEST_F(RecordingErrors, GtMaskWrongSizeOrDepthOrMissing) {
  const auto p = dir_ / "gt/masks/000004.png";
  test::spit(p, png(32, 20, CV_16UC1));
  expect_open_error("gt/masks/000004.png", 0, "", "mask is 32x20");
  test::spit(p, png(32, 24, CV_8UC1));
  expect_open_error("gt/masks/000004.png", 0, "", "16-bit");
  fs::remove(p);
  expect_open_error("gt/masks/000004.png", 0, "", "missing ground-truth mask for frame 4");
}

TEST_F(RecordingErrors, GtBeamsWrongLength) {
  write_beam_ids(dir_ / "gt/beams/front/000002.beams", std::vector<std::uint16_t>(3, 1));
  expect_open_error("gt/beams/front/000002.beams", 0, "", "has 3 beam ids");
}

TEST_F(RecordingErrors, GtObjects) {
  edit("gt/objects.yaml", "id: 65535", "id: 65536");
  expect_open_error("gt/objects.yaml", line_of("gt/objects.yaml", "id: 65536"), "objects[1].id",
                    "1..65535");
  edit("gt/objects.yaml", "id: 65536", "id: 1");
  expect_open_error("gt/objects.yaml", line_of("gt/objects.yaml", "id: 1\n    name: shelf"),
                    "objects[1].id", "duplicate");
  edit("gt/objects.yaml", "id: 1\n    name: shelf", "id: 2\n    name: shelf");
  edit("gt/objects.yaml", "movability: movable", "movability: rolling");
  expect_open_error("gt/objects.yaml", line_of("gt/objects.yaml", "rolling"),
                    "objects[0].movability", "'rolling'");
  edit("gt/objects.yaml", "movability: rolling", "movability: MOVABLE");  // any case is fine
  ASSERT_NO_THROW(Recording::open(dir_));
  edit("gt/objects.yaml", "carrier: 1", "carrier: 9");
  expect_open_error("gt/objects.yaml", line_of("gt/objects.yaml", "carrier: 9"),
                    "objects[1].carrier", "no object with id 9");
}

}  // namespace
}  // namespace ctxmap::io
