// `ctxmap export-bag` and `ctxmap simulate --bag` as a user runs them.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "ctxmap/bag/mcap_reader.hpp"
#include "ctxmap/bag/rosbag2_reader.hpp"
#include "run_command.hpp"
#include "small_scene.hpp"
#include "temp_dir.hpp"

namespace {

namespace fs = std::filesystem;
using ctxmap::testing::TempDir;
using Result = ctxmap::testing::CommandResult;

Result run(const std::string& args) {
  return ctxmap::testing::run_command(std::string(CTXMAP_BINARY) + " " + args + " 2>&1");
}

std::size_t entries(const fs::path& dir) {
  return static_cast<std::size_t>(
      std::distance(fs::directory_iterator(dir), fs::directory_iterator()));
}

// A temporary directory with the small scene's file and its recording.
class ExportBagCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir("export-cli");
    std::ofstream(scene()) << ctxmap::testing::kSmallSceneYaml;
    const Result r = run("simulate --scene " + scene().string() + " --out " + rec().string());
    ASSERT_EQ(r.code, 0) << r.out;
  }
  static void TearDownTestSuite() { delete dir_; }
  static fs::path scene() { return dir_->path() / "small.yaml"; }
  static fs::path rec() { return dir_->path() / "rec"; }
  static TempDir* dir_;
};
TempDir* ExportBagCli::dir_ = nullptr;

TEST_F(ExportBagCli, WritesAnMcapBagAndASqliteBag) {
  TempDir out("export-cli-out");
  Result r = run("export-bag --recording " + rec().string() + " --out " +
                 (out / "small.mcap").string() + " --compression zstd");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("export-bag: wrote"), std::string::npos) << r.out;
  const auto mcap = ctxmap::bag::open_mcap(out / "small.mcap");
  EXPECT_GT(mcap->summary().message_count, 0u);
  r = run("export-bag --recording " + rec().string() + " --out " + (out / "small_bag").string() +
          " --storage sqlite3 --images raw");
  ASSERT_EQ(r.code, 0) << r.out;
  const auto sqlite = ctxmap::bag::open_rosbag2(out / "small_bag", ctxmap::bag::open_mcap);
  EXPECT_EQ(sqlite->summary().message_count, mcap->summary().message_count);
  bool raw = false;
  for (const auto& t : sqlite->summary().topics) raw |= t.name == "/camera/image_raw";
  EXPECT_TRUE(raw);
  EXPECT_EQ(entries(out.path()), 2u);
}

TEST_F(ExportBagCli, BadOptionsAreOneLineErrors) {
  TempDir out("export-cli-out");
  const std::string base =
      "export-bag --recording " + rec().string() + " --out " + (out / "b.mcap").string();
  const std::pair<std::string, std::string> cases[] = {
      {" --storage ros1",
       "ctxmap: error: --storage: unknown value 'ros1' (choose mcap or sqlite3)\n"},
      {" --compression gzip",
       "ctxmap: error: --compression: unknown value 'gzip' (choose none, zstd or lz4)\n"},
      {" --images png", "ctxmap: error: --images: unknown value 'png' (choose jpeg or raw)\n"},
      {" --storage sqlite3 --compression lz4",
       "ctxmap: error: --compression: lz4 is not a rosbag2 sqlite3 compression (zstd is); use "
       "zstd or --storage mcap\n"}};
  for (const auto& [args, message] : cases) {
    const Result r = run(base + args);
    EXPECT_EQ(r.code, 1) << args;
    EXPECT_EQ(r.out, message) << args;
  }
  EXPECT_EQ(entries(out.path()), 0u);
  const Result missing = run("export-bag --recording " + (out / "nope").string() + " --out " +
                             (out / "b.mcap").string());
  EXPECT_EQ(missing.code, 1);
  EXPECT_EQ(std::count(missing.out.begin(), missing.out.end(), '\n'), 1) << missing.out;
  EXPECT_EQ(entries(out.path()), 0u);
}

TEST_F(ExportBagCli, AnExistingBagNeedsForce) {
  TempDir out("export-cli-out");
  const fs::path bag = out / "b.mcap";
  std::ofstream(bag) << "old";
  const std::string cmd = "export-bag --recording " + rec().string() + " --out " + bag.string();
  Result r = run(cmd);
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.out,
            "ctxmap: error: " + bag.string() + ": already exists (pass --force to replace it)\n");
  EXPECT_EQ(fs::file_size(bag), 3u);
  r = run(cmd + " --force");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_GT(ctxmap::bag::open_mcap(bag)->summary().message_count, 0u);
  EXPECT_EQ(entries(out.path()), 1u);
}

TEST_F(ExportBagCli, SimulateWritesTheBagDirectly) {
  TempDir out("export-cli-out");
  const fs::path bag = out / "x.mcap";
  Result r = run("simulate --scene " + scene().string() + " --bag " + bag.string());
  ASSERT_EQ(r.code, 0) << r.out;
  // The temporary recording is gone: the bag is all there is.
  EXPECT_EQ(entries(out.path()), 1u);
  const auto direct = ctxmap::bag::open_mcap(bag);
  // The same messages as simulate --out + export-bag (the simulator is deterministic).
  const fs::path via = out / "via.mcap";
  r = run("export-bag --recording " + rec().string() + " --out " + via.string());
  ASSERT_EQ(r.code, 0) << r.out;
  const auto exported = ctxmap::bag::open_mcap(via);
  EXPECT_EQ(direct->summary().message_count, exported->summary().message_count);
  EXPECT_EQ(direct->summary().topics.size(), exported->summary().topics.size());
  // Again without --force: refused before simulating; with --out as well: both are written.
  r = run("simulate --scene " + scene().string() + " --bag " + bag.string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("already exists"), std::string::npos) << r.out;
  r = run("simulate --scene " + scene().string() + " --bag " + bag.string() + " --force --out " +
          (out / "rec").string() + " --storage mcap --compression lz4");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(fs::is_regular_file(out / "rec" / "recording.yaml"));
  EXPECT_EQ(entries(out.path()), 3u);
  r = run("simulate --scene " + scene().string());
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("--bag"), std::string::npos) << r.out;
  r = run("simulate --scene " + scene().string() + " --bag " + (out / "y.mcap").string() +
          " --storage sqlite3 --compression lz4");
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(entries(out.path()), 3u);
}

}  // namespace
