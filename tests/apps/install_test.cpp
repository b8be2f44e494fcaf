// `cmake --install` gives a ctxmap that works on its own: the installed tree is moved away from
// where it was installed, run with the environment cleared of CTXMAP_SHARE_DIR and from an
// unrelated working directory, and `ctxmap reason` then asks the loopback fake VLM with the
// installed prompts. Taking the installed prompts away must fail naming the installed path, never
// fall back to the checkout this test was built from.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "reasoning/fake_vlm_server.hpp"
#include "run_command.hpp"
#include "temp_dir.hpp"

namespace {

namespace fs = std::filesystem;
using ctxmap::reasoning::testing::FakeStep;
using ctxmap::reasoning::testing::FakeVlmServer;

using ctxmap::testing::TempDir;
using Result = ctxmap::testing::CommandResult;  // out: stdout and stderr together

// Runs a shell command line in `cwd`.
Result sh(const fs::path& cwd, const std::string& command) {
  return ctxmap::testing::run_command("cd '" + cwd.string() + "' && " + command + " 2>&1");
}

// The cmake this build was configured with, else the one on PATH; empty when there is none.
std::string find_cmake() {
  if (fs::exists(CTXMAP_CMAKE_COMMAND)) return CTXMAP_CMAKE_COMMAND;
  return sh(fs::temp_directory_path(), "command -v cmake >/dev/null").code == 0 ? "cmake" : "";
}

bool inside(const fs::path& file, const fs::path& dir) {
  const std::string f = fs::weakly_canonical(file).string();
  const std::string d = fs::weakly_canonical(dir).string() + "/";
  return f.rfind(d, 0) == 0;
}

std::string answer(const std::string& cls, const std::string& movability) {
  return nlohmann::json{
      {"object_class", cls}, {"movability", movability}, {"short_explanation", "a fake answer"}}
      .dump();
}

TEST(Install, InstalledBinaryReasonsWithItsOwnPrompts) {
  const std::string cmake = find_cmake();
  if (cmake.empty()) GTEST_SKIP() << "cmake not found";
  const TempDir tmp("install");
  ASSERT_FALSE(inside(tmp.path(), CTXMAP_BUILD_TREE))
      << "the prefix must lie outside the build tree";
  const fs::path staged = tmp.path() / "staged";
  Result r = sh(tmp.path(), "'" + cmake + "' --install '" CTXMAP_BUILD_TREE "' --prefix '" +
                                staged.string() + "'");
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* f :
       {"bin/ctxmap", "share/ctxmap/prompts/ontology.yaml", "share/ctxmap/prompts/direct_json.txt",
        "share/ctxmap/prompts/cot_json.txt", "share/ctxmap/scenes/demo_hall.yaml",
        "share/ctxmap/docs/architecture.md", "share/doc/ctxmap/LICENSE"})
    EXPECT_TRUE(fs::exists(staged / f)) << f;
  // A relocated tree: nothing may depend on the prefix it was installed to.
  const fs::path prefix = tmp.path() / "moved";
  fs::rename(staged, prefix);
  const std::string ctxmap = (prefix / "bin" / "ctxmap").string();
  ::unsetenv("CTXMAP_SHARE_DIR");
  const fs::path work = tmp.path() / "elsewhere";
  fs::create_directories(work);

  std::ofstream(work / "small.yaml") << R"(name: small
hall: {size_x: 8, size_y: 6, height: 3}
objects:
  - {id: 1, class: pallet, movability: movable, prefab: euro_pallet, pose: {x: 5, y: 3}}
robot: {camera: {width: 160, height: 120}}
route: {waypoints: [{x: 1, y: 3}, {x: 2.5, y: 3}]}
)";
  FakeVlmServer server;
  server.expect_schema = true;  // structured output is the default
  for (int k = 0; k < 100; ++k) server.push({200, answer("pallet", "movable")});
  std::ofstream(work / "config.yaml")
      << "perception:\n  segmentation:\n    backend: oracle\n"
      << "reasoning:\n  max_in_flight: 1\n  cache_dir: none\n  backend:\n"
      << "    backend: openai\n    model: gpt-test\n    base_url: " << server.openai_base_url()
      << "\n    timeout_s: 10\n";
  for (const std::string step :
       {" simulate --scene small.yaml --out rec", " slam --recording rec --out run --oracle",
        " segment --recording rec --run run --config config.yaml",
        " cluster --run run --config config.yaml"}) {
    r = sh(work, ctxmap + step);
    ASSERT_EQ(r.code, 0) << step << "\n" << r.out;
  }
  fs::copy(work / "run", work / "run_without_prompts", fs::copy_options::recursive);

  r = sh(work, ctxmap + " reason --recording rec --run run --config config.yaml");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_GE(server.request_count(), 1);
  EXPECT_TRUE(server.violations().empty()) << server.violations().front();
  std::istringstream records(
      (std::stringstream() << std::ifstream(work / "run" / "reasoning.jsonl").rdbuf()).str());
  int ok = 0;
  for (std::string line; std::getline(records, line);) {
    const auto j = nlohmann::json::parse(line);
    if (j.value("status", "") == "ok" && j.value("object_class", "") == "pallet") ++ok;
  }
  EXPECT_GE(ok, 1) << "no answered object in reasoning.jsonl";

  // Without its prompts the installed binary fails, naming where it looked, and does not reach
  // back into the checkout it was built from.
  fs::remove_all(prefix / "share" / "ctxmap" / "prompts");
  r = sh(work, ctxmap + " reason --recording rec --run run_without_prompts --config config.yaml");
  EXPECT_NE(r.code, 0) << r.out;
  EXPECT_NE(r.out.find((prefix / "share" / "ctxmap" / "prompts").string()), std::string::npos)
      << r.out;
  EXPECT_EQ(r.out.find(CTXMAP_SOURCE_DIR "/prompts"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(work / "run_without_prompts" / "reasoning.jsonl"));
}

}  // namespace
