#include "ctxmap/core/resources.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>

#include "ctxmap/core/error.hpp"
#include "temp_dir.hpp"

namespace ctxmap::core {
namespace {

namespace fs = std::filesystem;

// A fake filesystem layout per test: an install prefix, a build tree and a source tree.
class ResourcesTest : public ::testing::Test {
 protected:
  fs::path make_dir(const fs::path& rel) {
    fs::create_directories(root_ / rel);
    return root_ / rel;
  }
  fs::path make_exe(const fs::path& rel) {
    fs::create_directories((root_ / rel).parent_path());
    std::ofstream(root_ / rel) << "#!/bin/sh\n";
    return root_ / rel;
  }

  ctxmap::testing::TempDir tmp_{"resources"};
  const fs::path root_ = tmp_.path();
};

TEST_F(ResourcesTest, InstalledLayoutIsFoundNextToTheExecutable) {
  const auto prompts = make_dir("usr/share/ctxmap/prompts");
  ResourceSearch s{std::nullopt, make_exe("usr/bin/ctxmap"), root_ / "build", root_ / "src"};
  EXPECT_EQ(fs::weakly_canonical(resource_dir("prompts", s)), fs::weakly_canonical(prompts));
}

TEST_F(ResourcesTest, ShareDirFromTheEnvironmentWinsOverTheInstalledTree) {
  make_dir("usr/share/ctxmap/prompts");
  const auto mine = make_dir("mine/prompts");
  ResourceSearch s{root_ / "mine", make_exe("usr/bin/ctxmap"), {}, {}};
  EXPECT_EQ(resource_dir("prompts", s), mine);
}

TEST_F(ResourcesTest, ShareDirFromTheEnvironmentIsNotSilentlyIgnoredWhenWrong) {
  make_dir("usr/share/ctxmap/prompts");
  ResourceSearch s{root_ / "typo", make_exe("usr/bin/ctxmap"), {}, {}};
  try {
    resource_dir("prompts", s);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find((root_ / "typo" / "prompts").string()), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("CTXMAP_SHARE_DIR"), std::string::npos) << e.what();
  }
}

TEST_F(ResourcesTest, SourceTreeIsTheFallbackOnlyForABinaryInsideItsBuildTree) {
  const auto source_prompts = make_dir("checkout/prompts");
  ResourceSearch in_build{std::nullopt, make_exe("checkout/build/bin/ctxmap"),
                          root_ / "checkout/build", root_ / "checkout"};
  EXPECT_EQ(resource_dir("prompts", in_build), source_prompts);

  // The same binary copied out of its build tree must not reach back into the checkout.
  ResourceSearch copied = in_build;
  copied.executable = make_exe("elsewhere/bin/ctxmap");
  EXPECT_THROW(resource_dir("prompts", copied), Error);
  for (const auto& c : resource_candidates("prompts", copied))
    EXPECT_NE(c, source_prompts) << "source tree offered to a binary outside the build tree";
}

TEST_F(ResourcesTest, ABuildDirectoryThatOnlySharesAPrefixIsNotTheBuildTree) {
  make_dir("checkout/prompts");
  ResourceSearch s{std::nullopt, make_exe("checkout/build2/bin/ctxmap"), root_ / "checkout/build",
                   root_ / "checkout"};
  EXPECT_THROW(resource_dir("prompts", s), Error);
}

TEST_F(ResourcesTest, InstalledTreeComesBeforeTheSourceTree) {
  const auto installed = make_dir("checkout/build/share/ctxmap/prompts");
  make_dir("checkout/prompts");
  ResourceSearch s{std::nullopt, make_exe("checkout/build/bin/ctxmap"), root_ / "checkout/build",
                   root_ / "checkout"};
  EXPECT_EQ(fs::weakly_canonical(resource_dir("prompts", s)), fs::weakly_canonical(installed));
}

TEST_F(ResourcesTest, ErrorNamesEveryPathTried) {
  ResourceSearch s{std::nullopt, make_exe("checkout/build/bin/ctxmap"), root_ / "checkout/build",
                   root_ / "checkout"};
  try {
    resource_dir("scenes", s);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    const std::string what = e.what();
    for (const auto& c : resource_candidates("scenes", s))
      EXPECT_NE(what.find(c.string()), std::string::npos) << what;
    EXPECT_EQ(resource_candidates("scenes", s).size(), 2u);
  }
}

TEST(ProcessResourceSearch, ThisTestBinaryFindsTheSourcePromptsFromItsBuildTree) {
  // Test binaries run from the build tree, so without CTXMAP_SHARE_DIR they see the checkout.
  auto s = process_resource_search();
  s.share_dir.reset();
  EXPECT_FALSE(s.executable.empty());
  EXPECT_TRUE(fs::exists(resource_dir("prompts", s) / "ontology.yaml"));
}

}  // namespace
}  // namespace ctxmap::core
