// `ctxmap completeness` as a user runs it: on a SLAM-only run, JSON written where asked, and
// one-line errors when the recording has no beam ids or the run no point map.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "run_command.hpp"
#include "small_scene.hpp"
#include "temp_dir.hpp"

namespace {

namespace fs = std::filesystem;

ctxmap::testing::CommandResult run(const std::string& args) {
  return ctxmap::testing::run_command(std::string(CTXMAP_BINARY) + " " + args + " 2>&1");
}

TEST(CompletenessCli, WritesJsonForASlamOnlyRunAndFailsClearly) {
  ctxmap::testing::TempDir tmp("completeness_cli");
  const fs::path scene = tmp / "small.yaml";
  std::ofstream(scene) << ctxmap::testing::kSmallSceneYaml;
  const std::string rec = (tmp / "rec").string(), out = (tmp / "run").string();
  ASSERT_EQ(run("simulate --scene " + scene.string() + " --out " + rec).code, 0);
  auto r = run("slam --recording " + rec + " --oracle --out " + out);
  ASSERT_EQ(r.code, 0) << r.out;

  r = run("completeness --recording " + rec + " --run " + out);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("pallet"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("true poses"), std::string::npos) << r.out;
  std::ifstream in(fs::path(out) / "map_completeness.json");
  ASSERT_TRUE(in);
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j.at("format"), "ctxmap-map-completeness");
  const auto& m = j.at("map_completeness");
  EXPECT_GE(m.at("overall").get<double>(), 0.98);
  EXPECT_GT(m.at("cells").get<long>(), 0);
  EXPECT_EQ(m.at("classes").at(0).at("name"), "pallet");
  EXPECT_EQ(m.at("objects").at(0).at("id"), 1);
  EXPECT_GE(m.at("true_pose_map").at("overall").get<double>(), 0.98);

  const fs::path elsewhere = tmp / "c.json";
  EXPECT_EQ(
      run("completeness --recording " + rec + " --run " + out + " --out " + elsewhere.string())
          .code,
      0);
  EXPECT_TRUE(fs::exists(elsewhere));

  // A run without a point map, and a recording without beam ids: one line each, exit 1, no JSON.
  fs::create_directories(tmp / "empty_run");
  r = run("completeness --recording " + rec + " --run " + (tmp / "empty_run").string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("poses.csv"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(tmp / "empty_run" / "map_completeness.json"));
  fs::remove_all(tmp / "rec" / "gt" / "beams");
  fs::remove(fs::path(out) / "map_completeness.json");
  r = run("completeness --recording " + rec + " --run " + out);
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("gt/beams"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(fs::path(out) / "map_completeness.json"));
}

}  // namespace
