#pragma once
// Shared by the NpmCheck* suites: the independent ROS 2 bag writer and reader of tools/bagcheck
// (node + the npm packages scripts/setup installs) run against the ctxmap CLI on a small
// simulated recording. docs/ros2.md "Independent checks" describes them.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <numbers>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "run_command.hpp"
#include "small_scene.hpp"
#include "temp_dir.hpp"

namespace ctxmap::testing::npm_check {

namespace fs = std::filesystem;

inline fs::path bagcheck_dir() {
  return fs::path(CTXMAP_SOURCE_DIR) / "tools" / "bagcheck";
}

inline std::string quoted(const fs::path& p) {
  return "'" + p.string() + "'";
}

// Empty when node and the installed npm packages are there; otherwise why the checks cannot run.
inline std::string missing_tools() {
  if (run_command("command -v node >/dev/null 2>&1").code != 0)
    return "node is not installed (scripts/setup installs it)";
  for (const char* module : {"@mcap/core", "@foxglove/rosmsg2-serialization", "better-sqlite3"})
    if (!fs::exists(bagcheck_dir() / "node_modules" / module / "package.json"))
      return (bagcheck_dir() / "node_modules" / module).string() +
             " is missing (run scripts/setup: npm ci in tools/bagcheck)";
  return "";
}

#define CTXMAP_SKIP_WITHOUT_NPM_TOOLS()                                    \
  do {                                                                     \
    const std::string why = ::ctxmap::testing::npm_check::missing_tools(); \
    if (!why.empty()) GTEST_SKIP() << why;                                 \
  } while (0)

inline CommandResult run_ctxmap(const std::string& args) {
  return run_command(std::string(CTXMAP_BINARY) + " " + args + " 2>&1");
}

inline CommandResult node_script(const std::string& script, const std::string& args,
                                 const fs::path& stdout_file = {}) {
  const std::string out = stdout_file.empty() ? " 2>&1" : " >" + quoted(stdout_file);
  return run_command("node " + quoted(bagcheck_dir() / script) + " " + args + out);
}

// The small CLI test scene, recorded once per process for each image format (jpg or png).
inline fs::path small_recording(const std::string& image_format) {
  static TempDir dir("npm-check");
  const fs::path rec = dir / ("rec_" + image_format);
  if (fs::exists(rec / "recording.yaml")) return rec;
  const fs::path scene = dir / "small.yaml";
  std::ofstream(scene) << kSmallSceneYaml;
  const fs::path config = dir / ("sim_" + image_format + ".yaml");
  std::ofstream(config) << "simulate:\n  image_format: " << image_format << "\n";
  const CommandResult r = run_ctxmap("simulate --scene " + quoted(scene) + " --config " +
                                     quoted(config) + " --out " + quoted(rec) + " --force");
  EXPECT_EQ(r.code, 0) << r.out;
  return rec;
}

inline std::string read_bytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The IEEE bits of the ranges of a binary .scan file (CTXSCAN1, uint32 N, N float32 LE).
inline std::vector<std::uint32_t> scan_bits(const fs::path& file) {
  const std::string bytes = read_bytes(file);
  std::vector<std::uint32_t> bits;
  if (bytes.size() < 12 || bytes.compare(0, 8, "CTXSCAN1") != 0) {
    ADD_FAILURE() << file << ": not a binary scan file";
    return bits;
  }
  bits.resize((bytes.size() - 12) / 4);
  for (std::size_t i = 0; i < bits.size(); ++i) {
    const auto* b = reinterpret_cast<const unsigned char*>(bytes.data() + 12 + 4 * i);
    bits[i] = b[0] | (b[1] << 8) | (b[2] << 16) | (std::uint32_t{b[3]} << 24);
  }
  return bits;
}

inline std::uint32_t float_bits(float f) {
  std::uint32_t u = 0;
  std::memcpy(&u, &f, sizeof u);
  return u;
}

// The pixel bytes of an image, row after row, as OpenCV decodes the file (BGR or 16-bit as is).
inline std::string pixel_bytes(const fs::path& file, int flags) {
  const cv::Mat m = cv::imread(file.string(), flags);
  if (m.empty()) {
    ADD_FAILURE() << file << ": OpenCV cannot decode it";
    return "";
  }
  const cv::Mat c = m.isContinuous() ? m : m.clone();
  return std::string(reinterpret_cast<const char*>(c.data), c.total() * c.elemSize());
}

// The difference of two angles, wrapped into [-pi, pi].
inline double angle_diff(double a, double b) {
  return std::remainder(a - b, 2.0 * std::numbers::pi);
}

}  // namespace ctxmap::testing::npm_check
