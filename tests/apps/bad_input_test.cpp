// Bad input as a user meets it on the command line: every case exits non-zero with one line that
// names the file and the field (or succeeds), never dies of a signal, and leaves no half-written
// output. Each test mutates its own copy of one small simulated recording.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "ctxmap/io/atomic_write.hpp"
#include "ctxmap/io/scan_file.hpp"
#include "run_command.hpp"
#include "small_scene.hpp"
#include "temp_dir.hpp"

namespace {

namespace fs = std::filesystem;
using ctxmap::testing::TempDir;

using Result = ctxmap::testing::CommandResult;  // out: stdout and stderr together

// `shell_prefix` runs in the same shell first (e.g. "ulimit -f 1;"); exec keeps the shell from
// turning a signal into an exit code.
Result run(const std::string& args, const std::string& shell_prefix = "") {
  return ctxmap::testing::run_command(shell_prefix + " exec " + CTXMAP_BINARY + " " + args +
                                      " 2>&1");
}

// Exit 1, exactly one line, and every needle in it.
void expect_one_line_error(const Result& r, const std::vector<std::string>& needles) {
  EXPECT_FALSE(r.signaled) << r.out;
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << "one line: " << r.out;
  for (const auto& n : needles) EXPECT_NE(r.out.find(n), std::string::npos) << n << " in " << r.out;
}

std::vector<std::string> lines_of(const fs::path& file) {
  std::vector<std::string> lines;
  std::istringstream in(ctxmap::io::read_file(file));
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

void write_lines(const fs::path& file, const std::vector<std::string>& lines) {
  std::string text;
  for (const auto& l : lines) text += l + "\n";
  ctxmap::io::write_file(file, text);
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream ss(line);
  for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
  if (!line.empty() && line.back() == ',') cells.emplace_back();
  return cells;
}

std::string join(const std::vector<std::string>& cells) {
  std::string out;
  for (std::size_t i = 0; i < cells.size(); ++i) out += (i ? "," : "") + cells[i];
  return out;
}

class BadInput : public ::testing::Test {
 protected:
  // One small recording per test program (under a second to simulate), copied by each test.
  static void SetUpTestSuite() {
    base_dir_ = std::make_unique<TempDir>("bad-input-base");
    const fs::path scene = *base_dir_ / "small.yaml";
    std::ofstream(scene) << ctxmap::testing::kSmallSceneYaml;
    const Result r =
        run("simulate --scene " + scene.string() + " --out " + (*base_dir_ / "rec").string());
    ASSERT_EQ(r.code, 0) << r.out;
  }
  static void TearDownTestSuite() { base_dir_.reset(); }

  void SetUp() override { fresh(); }

  // A new copy of the recording and no run directory.
  void fresh() {
    ASSERT_TRUE(base_dir_);
    fs::remove_all(rec_);
    fs::remove_all(out_);
    fs::copy(*base_dir_ / "rec", rec_, fs::copy_options::recursive);
  }

  // Sets one cell of a CSV table of the recording; row 0 is the first data row.
  void set_cell(const std::string& file, std::size_t row, const std::string& column,
                const std::string& value) {
    auto lines = lines_of(rec_ / file);
    const auto header = split(lines.at(0));
    const auto col = std::find(header.begin(), header.end(), column) - header.begin();
    ASSERT_LT(static_cast<std::size_t>(col), header.size()) << column;
    auto cells = split(lines.at(row + 1));
    cells.at(col) = value;
    lines[row + 1] = join(cells);
    write_lines(rec_ / file, lines);
  }
  std::string cell(const std::string& file, std::size_t row, std::size_t column) {
    const auto lines = lines_of(rec_ / file);
    return split(lines.at(row + 1)).at(column);
  }
  std::string header_cell(const std::string& file, std::size_t column) {
    return split(lines_of(rec_ / file).at(0)).at(column);
  }

  // Replaces the value of the first line of recording.yaml that starts with `key_prefix` (e.g.
  // "    fx:") and returns its 1-based line number.
  int set_yaml(const std::string& key_prefix, const std::string& value) {
    auto lines = lines_of(rec_ / "recording.yaml");
    for (std::size_t i = 0; i < lines.size(); ++i)
      if (lines[i].starts_with(key_prefix)) {
        lines[i] = key_prefix + " " + value;
        write_lines(rec_ / "recording.yaml", lines);
        return static_cast<int>(i) + 1;
      }
    ADD_FAILURE() << key_prefix << " not in recording.yaml";
    return 0;
  }

  void truncate_to_half(const fs::path& file) {
    const std::string bytes = ctxmap::io::read_file(file);
    ctxmap::io::write_file(file, bytes.substr(0, bytes.size() / 2));
  }

  Result check() { return run("check --recording " + rec_.string()); }
  Result slam(const std::string& extra = "") {
    return run("slam --recording " + rec_.string() + " --out " + out_.string() + " " + extra);
  }

  // The run directory holds none of slam's outputs and no temporary file.
  void expect_no_output() {
    if (!fs::exists(out_)) return;
    for (const auto& e : fs::directory_iterator(out_)) ADD_FAILURE() << "left behind: " << e.path();
  }

  static std::unique_ptr<TempDir> base_dir_;
  TempDir tmp_{"bad-input"};
  fs::path rec_ = tmp_ / "rec";
  fs::path out_ = tmp_ / "run";
};

std::unique_ptr<TempDir> BadInput::base_dir_;

TEST_F(BadInput, TheUntouchedRecordingPassesCheck) {
  const Result r = check();
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("images"), std::string::npos) << r.out;
}

TEST_F(BadInput, HugeOdometryFailsCheckAndSlamNamingFileRowAndColumn) {
  set_cell("frames.csv", 1, "odom_x", "1e300");
  const std::string where = (rec_ / "frames.csv").string() + ":3: odom_x";
  expect_one_line_error(check(), {where, "1e300", "magnitude"});
  expect_one_line_error(slam(), {where});
  EXPECT_FALSE(fs::exists(out_));
}

TEST_F(BadInput, NanOdometryFailsNamingTheColumn) {
  set_cell("frames.csv", 2, "odom_theta", "nan");
  expect_one_line_error(check(), {(rec_ / "frames.csv").string() + ":4: odom_theta", "finite"});
}

TEST_F(BadInput, NegativeOdometryIsValid) {
  set_cell("frames.csv", 1, "odom_x", "-3.5");
  set_cell("frames.csv", 1, "odom_y", "-1000");
  const Result r = check();
  EXPECT_EQ(r.code, 0) << r.out;
  const Result s = slam("--oracle");
  EXPECT_EQ(s.code, 0) << s.out;
  EXPECT_TRUE(fs::exists(out_ / "poses.csv"));
}

TEST_F(BadInput, BadGroundTruthPosesFailNamingTheColumn) {
  for (const char* value : {"nan", "1e300", "-1e300"}) {
    fresh();
    set_cell("gt/poses.csv", 1, "y", value);
    expect_one_line_error(check(), {(rec_ / "gt/poses.csv").string() + ":3: y"});
  }
  // The stages open the recording as check does (one case: each command takes a while).
  expect_one_line_error(slam("--oracle"), {(rec_ / "gt/poses.csv").string() + ":3: y"});
  expect_no_output();
}

TEST_F(BadInput, BadCalibrationFailsNamingTheField) {
  struct Case {
    std::string key, value, field, what;
  };
  const std::vector<Case> cases = {
      {"    fx:", "-500", "calibration.camera.fx", "must be > 0"},
      {"    fy:", "1e300", "calibration.camera.fy", "magnitude"},
      {"    cx:", ".nan", "calibration.camera.cx", "finite"},
      {"      range_max:", "-30", "calibration.lasers[0].range_max", "must be > range_min"},
      {"      range_min:", "-0.1", "calibration.lasers[0].range_min", "must be >= 0"},
      {"      angle_increment:", "1e-300", "calibration.lasers[0].angle_increment", "beams"},
  };
  for (const Case& c : cases) {
    fresh();
    const int line = set_yaml(c.key, c.value);
    const std::string where =
        (rec_ / "recording.yaml").string() + ":" + std::to_string(line) + ": " + c.field;
    expect_one_line_error(check(), {where, c.what});
    if (&c == &cases.front()) {
      expect_one_line_error(slam("--oracle"), {where});
      expect_no_output();
    }
  }
}

TEST_F(BadInput, MissingScanNamesTheRowAndColumn) {
  const std::string column = header_cell("frames.csv", 6);  // the first laser's scan column
  set_cell("frames.csv", 1, column, "scans/none/999999.scan");
  expect_one_line_error(
      check(), {(rec_ / "frames.csv").string() + ":3: " + column, "referenced file not found"});
  expect_one_line_error(slam(), {(rec_ / "frames.csv").string() + ":3: " + column});
  expect_no_output();
}

TEST_F(BadInput, ScanOfTheWrongLengthNamesTheFile) {
  const std::string scan = cell("frames.csv", 1, 6);
  truncate_to_half(rec_ / scan);
  expect_one_line_error(check(), {(rec_ / scan).string(), "truncated"});
  // A well-formed file with fewer beams than the laser has.
  fresh();
  const std::string other = cell("frames.csv", 2, 6);
  ctxmap::io::write_scan_binary(tmp_ / "short.scan", std::vector<float>(7, 1.0f));
  fs::copy_file(tmp_ / "short.scan", rec_ / other, fs::copy_options::overwrite_existing);
  expect_one_line_error(check(), {(rec_ / "frames.csv").string() + ":4:", "has 7 beams"});
  expect_one_line_error(slam(), {"has 7 beams"});
  expect_no_output();
}

TEST_F(BadInput, TruncatedJpegFailsCheckNamingTheFile) {
  const std::string image = cell("frames.csv", 0, 5);
  ASSERT_TRUE(image.ends_with(".jpg")) << image;
  truncate_to_half(rec_ / image);
  const Result r = check();
  expect_one_line_error(r, {(rec_ / image).string(), "truncated JPEG"});
  EXPECT_EQ(r.out.find("Premature end"), std::string::npos) << r.out;
}

TEST_F(BadInput, TruncatedMaskFailsCheckNamingTheFile) {
  const fs::path mask = rec_ / "gt" / "masks" / "000000.png";
  ASSERT_TRUE(fs::exists(mask));
  truncate_to_half(mask);
  expect_one_line_error(check(), {mask.string(), "truncated PNG"});
}

TEST_F(BadInput, DirectoryInPlaceOfFramesCsvIsNamed) {
  fs::remove(rec_ / "frames.csv");
  fs::create_directory(rec_ / "frames.csv");
  expect_one_line_error(check(), {(rec_ / "frames.csv").string(), "is a directory"});
}

TEST_F(BadInput, ConfigErrorsNameFileLineAndKey) {
  struct Case {
    std::string yaml, where, what;
  };
  const std::vector<Case> cases = {
      {"slam:\n  particles: many\n", "c.yaml:2: slam.particles", "expected an integer"},
      {"slam:\n  particles: 0\n", "c.yaml:2: slam.particles", "must be >= 1"},
      {"slam:\n  sigma: -0.1\n", "c.yaml:2: slam.sigma", "must be > 0"},
      {"map:\n  resolution: 0\n", "c.yaml:2: map.resolution", "must be > 0"},
      {"map:\n  free_threshold: 0.7\n", "c.yaml:2: map.occupied_threshold",
       "must be > free_threshold"},
      {"simulate:\n  jpeg_quality: 101\n", "c.yaml:2: simulate.jpeg_quality", "[1, 100]"},
      {"simulate:\n  threads: -2\n", "c.yaml:2: simulate.threads", "must be >= 0"},
  };
  for (const Case& c : cases) {
    std::ofstream(tmp_ / "c.yaml") << c.yaml;
    expect_one_line_error(run("config check " + (tmp_ / "c.yaml").string()), {c.where, c.what});
    if (c.yaml.starts_with("map")) {  // the command that reads the section fails the same way
      expect_one_line_error(slam("--oracle --config " + (tmp_ / "c.yaml").string()), {c.where});
      expect_no_output();
    }
  }
}

TEST_F(BadInput, UnwritableRunDirectoryIsOneLine) {
  // Root ignores permission bits, so the run directory goes under a regular file (ENOTDIR).
  std::ofstream(tmp_ / "file") << "x";
  const fs::path out = tmp_ / "file" / "run";
  const Result r = run("slam --recording " + rec_.string() + " --oracle --out " + out.string());
  expect_one_line_error(r, {out.string(), "Not a directory"});
}

TEST_F(BadInput, DiskFullWriteFailsInOneLineAndLeavesNothing) {
  // ulimit -f: past the limit the kernel sends SIGXFSZ; ctxmap ignores it, so the write fails with
  // EFBIG and is reported like any other failed write.
  const Result r =
      run("slam --recording " + rec_.string() + " --oracle --out " + out_.string(), "ulimit -f 1;");
  expect_one_line_error(r, {out_.string(), "File too large"});
  expect_no_output();
}

TEST_F(BadInput, CarmenGarbageIsCountedAndAnEmptyLogNamed) {
  const fs::path empty = tmp_ / "empty.log";
  std::ofstream(empty) << "# nothing\n";
  expect_one_line_error(run("slam --carmen " + empty.string() + " --out " + out_.string()),
                        {empty.string(), "no laser records"});
  expect_no_output();
  const fs::path log = tmp_ / "garbage.log";
  std::ofstream(log) << "FLASER 4 1 2 3 4 0.1 0.2 0.3 0.15 0.25 0.35 10.5 host 10.5\n"
                        "\x01\x02 garbage\n"
                        "1.0 2.0\n"
                        "FLASER 4 1 2 3 4 0.1 0.2 0.3 0.15 0.25 0.35 10.6 host 10.6\n";
  const Result r = run("slam --carmen " + log.string() + " --particles 2 --out " + out_.string());
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find(log.string() + ":2: skipped 2 lines that are not a CARMEN record"),
            std::string::npos)
      << r.out;
}

}  // namespace
