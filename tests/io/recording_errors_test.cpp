// Malformed recordings: each must fail on open with one core::Error naming file, line and field.
#include <gtest/gtest.h>

#include <algorithm>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "ctxmap/io/csv.hpp"
#include "ctxmap/io/recording.hpp"
#include "ctxmap/io/recording_check.hpp"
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

  // Sets one cell of a CSV table of the recording; row 0 is the first data row.
  void set_cell(const std::string& file, std::size_t row, std::size_t column,
                const std::string& value) {
    std::vector<std::string> lines;
    std::istringstream in(test::slurp(dir_ / file));
    for (std::string l; std::getline(in, l);) lines.push_back(l);
    auto cells = split_csv_line(lines.at(row + 1), {});
    cells.at(column) = value;
    std::string joined, text;
    for (std::size_t i = 0; i < cells.size(); ++i) joined += (i ? "," : "") + cells[i];
    lines[row + 1] = joined;
    for (const auto& l : lines) text += l + "\n";
    test::spit(dir_ / file, text);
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
  edit("recording.yaml", "format_version: 1", "format_version: 3");
  expect_open_error("recording.yaml", 3, "format_version", "unsupported format_version 3");
}

TEST_F(RecordingErrors, RationalKeyInAVersion1File) {
  // k4..k6 arrived with format_version 2; a version 1 file with one is refused, even with k4: 0.
  edit("recording.yaml", "k3: 0.0001}", "k3: 0.0001, k4: 0}");
  expect_open_error("recording.yaml", line_of("recording.yaml", "k4"),
                    "calibration.camera.distortion.k4", "needs format_version 2");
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

TEST_F(RecordingErrors, OdometryBeyondThePlausibleMagnitude) {
  set_cell("frames.csv", 1, 2, "1e300");
  expect_open_error("frames.csv", 3, "odom_x", "beyond the plausible magnitude");
  set_cell("frames.csv", 1, 2, "-2e6");
  expect_open_error("frames.csv", 3, "odom_x", "-2e6");
  set_cell("frames.csv", 1, 2, "-999999");  // negative and within the bound: valid
  ASSERT_NO_THROW(Recording::open(dir_));
  set_cell("frames.csv", 2, 4, "nan");
  expect_open_error("frames.csv", 4, "odom_theta", "finite");
}

TEST_F(RecordingErrors, GroundTruthPoseBeyondThePlausibleMagnitude) {
  set_cell("gt/poses.csv", 3, 3, "1e300");
  expect_open_error("gt/poses.csv", 5, "y", "magnitude");
  set_cell("gt/poses.csv", 3, 3, "inf");
  expect_open_error("gt/poses.csv", 5, "y", "finite");
}

TEST_F(RecordingErrors, CalibrationBeyondThePlausibleMagnitude) {
  edit("recording.yaml", "      range_max: 20\n", "      range_max: 1e300\n");
  expect_open_error("recording.yaml", line_of("recording.yaml", "range_max: 1e300"),
                    "calibration.lasers[0].range_max", "magnitude");
  edit("recording.yaml", "      range_max: 1e300\n", "      range_max: 20\n");
  edit("recording.yaml", "angle_increment: 0.1\n", "angle_increment: 1e-300\n");
  expect_open_error("recording.yaml", line_of("recording.yaml", "1e-300"),
                    "calibration.lasers[0].angle_increment", "beams");
  edit("recording.yaml", "angle_increment: 1e-300\n", "angle_increment: 0.1\n");
  edit("recording.yaml", "    fx: 30.1\n", "    fx: -30.1\n");
  expect_open_error("recording.yaml", line_of("recording.yaml", "fx: -30.1"),
                    "calibration.camera.fx", "must be > 0");
}

TEST_F(RecordingErrors, DirectoryInPlaceOfFramesCsv) {
  fs::remove(dir_ / "frames.csv");
  fs::create_directory(dir_ / "frames.csv");
  expect_open_error("frames.csv", 0, "", "is a directory");
}

TEST_F(RecordingErrors, TruncatedImageFailsOnLoadNamingTheFile) {
  // The header survives, so open() passes; decoding would give a partly grey image.
  const auto p = dir_ / "images/000002.png";
  const std::string bytes = test::slurp(p);
  test::spit(p, bytes.substr(0, bytes.size() - 20));
  const Recording rec = Recording::open(dir_);
  const core::Error e = expect_error([&] { rec.load_image(2); });
  EXPECT_EQ(e.location().file, p.string());
  EXPECT_NE(std::string(e.what()).find("truncated PNG"), std::string::npos) << e.what();
  const core::Error v = expect_error([&] { verify_recording_data(rec); });
  EXPECT_EQ(v.location().file, p.string());
}

TEST_F(RecordingErrors, TruncatedMaskFailsTheDataCheck) {
  const auto p = dir_ / "gt/masks/000004.png";
  const std::string bytes = test::slurp(p);
  test::spit(p, bytes.substr(0, bytes.size() / 2));
  const Recording rec = Recording::open(dir_);
  const core::Error e = expect_error([&] { verify_recording_data(rec); });
  EXPECT_EQ(e.location().file, p.string());
}

TEST_F(RecordingErrors, DataCheckOfAGoodRecordingReadsEverything) {
  const Recording rec = Recording::open(dir_);
  std::size_t calls = 0;
  const RecordingCheckSummary s =
      verify_recording_data(rec, [&](std::size_t, std::size_t) { ++calls; });
  EXPECT_EQ(calls, rec.frames().size());
  EXPECT_EQ(s.images, 3u);  // frames 0, 2, 4
  EXPECT_EQ(s.masks, 3u);
  EXPECT_EQ(s.scans, 9u);  // two lasers, frame 2 without the rear scan
  EXPECT_EQ(s.beam_files, 9u);
}

}  // namespace
}  // namespace ctxmap::io
