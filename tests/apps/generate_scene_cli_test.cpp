// ctxmap generate-scene as a user runs it: same arguments, same bytes; bad values fail in one line
// naming the option; an existing file needs --force; --robot FILE takes a robot section.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>

#include "ctxmap/io/atomic_write.hpp"
#include "ctxmap/sim/scene.hpp"
#include "run_command.hpp"
#include "temp_dir.hpp"

namespace {

namespace fs = std::filesystem;
using ctxmap::testing::CommandResult;
using ctxmap::testing::TempDir;

CommandResult generate(const std::string& args) {
  return ctxmap::testing::run_command(std::string("exec ") + CTXMAP_BINARY + " generate-scene " +
                                      args + " 2>&1");
}

void expect_one_line_error(const CommandResult& r, const std::string& needle) {
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
  EXPECT_NE(r.out.find(needle), std::string::npos) << r.out;
}

TEST(GenerateSceneCli, SameArgumentsGiveTheSameBytes) {
  TempDir dir("gen-cli");
  const std::string a = (dir.path() / "a.yaml").string(), b = (dir.path() / "b.yaml").string();
  ASSERT_EQ(generate("--seed 3 --robot random --out " + a).code, 0);
  ASSERT_EQ(generate("--seed 3 --robot random --out " + b).code, 0);
  EXPECT_EQ(ctxmap::io::read_file(a), ctxmap::io::read_file(b));
  const ctxmap::sim::Scene s = ctxmap::sim::load_scene(a);
  EXPECT_EQ(s.hall.size_x, 40.0);
  EXPECT_EQ(s.hall.size_y, 30.0);
  // An existing file stays unless --force.
  expect_one_line_error(generate("--seed 4 --out " + a), "--force");
  EXPECT_EQ(ctxmap::io::read_file(a), ctxmap::io::read_file(b));
  EXPECT_EQ(generate("--seed 4 --out " + a + " --force").code, 0);
  EXPECT_NE(ctxmap::io::read_file(a), ctxmap::io::read_file(b));
}

TEST(GenerateSceneCli, BadValuesNameTheOption) {
  TempDir dir("gen-cli");
  const std::string out = " --out " + (dir.path() / "x.yaml").string();
  expect_one_line_error(generate("--seed 1 --size 40by30" + out), "--size");
  expect_one_line_error(generate("--seed 1 --size 4x3" + out), "--size");
  expect_one_line_error(generate("--seed 1 --style castle" + out), "--style");
  expect_one_line_error(generate("--seed 1 --robot nosuchfile.yaml" + out), "--robot");
  EXPECT_FALSE(fs::exists(dir.path() / "x.yaml"));
  ctxmap::io::write_file(dir.path() / "bad_robot.yaml", "robot:\n  camera: {width: 2}\n");
  const CommandResult r =
      generate("--seed 1 --robot " + (dir.path() / "bad_robot.yaml").string() + out);
  expect_one_line_error(r, "robot.camera.width");
  EXPECT_FALSE(fs::exists(dir.path() / "x.yaml"));
}

TEST(GenerateSceneCli, ARobotFileGoesIntoTheScene) {
  TempDir dir("gen-cli");
  ctxmap::io::write_file(dir.path() / "robot.yaml",
                         "robot:\n  camera: {width: 320, height: 240, hfov_deg: 70}\n  lasers:\n"
                         "    - {name: front, pose: {x: 0.4, z: 0.2}, fov_deg: 200}\n");
  const std::string out = (dir.path() / "s.yaml").string();
  ASSERT_EQ(generate("--seed 2 --size 20x15 --style lab --robot " +
                     (dir.path() / "robot.yaml").string() + " --out " + out)
                .code,
            0);
  const ctxmap::sim::Scene s = ctxmap::sim::load_scene(out);
  EXPECT_EQ(s.robot.camera.width, 320);
  ASSERT_EQ(s.robot.lasers.size(), 1u);
  EXPECT_EQ(s.robot.lasers[0].fov_deg, 200.0);
}

}  // namespace
