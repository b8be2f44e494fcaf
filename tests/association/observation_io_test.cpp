#include "ctxmap/association/observation_io.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "ctxmap/core/error.hpp"
#include "temp_dir.hpp"

namespace ctxmap::association {
namespace {

namespace fs = std::filesystem;

using ctxmap::testing::TempDir;

// The error's text, or a failure when nothing was thrown.
std::string error_of(const fs::path& path) {
  try {
    read_observations(path);
  } catch (const core::Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "no error for " << path;
  return {};
}

TEST(ObservationIo, RoundTripsEveryField) {
  TempDir t("obs-io");
  Observation whole, piece;
  whole.frame = 7;
  whole.mask = 2;
  whole.gt_instance = 4;
  whole.viewpoint = core::Vec2(0.5, -1.25);
  whole.points = {{1.0, 2.0}, {-3.5, 0.125}};
  piece.id = 1;
  piece.columns = {40, 90};
  piece.points = {{3.0, 4.0}};
  write_observations(t.path() / "observations.json", {whole, piece});
  const auto back = read_observations(t.path() / "observations.json");
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].id, 0);
  EXPECT_EQ(back[0].frame, 7);
  EXPECT_EQ(back[0].mask, 2);
  EXPECT_EQ(back[0].gt_instance, 4);
  EXPECT_EQ(back[0].viewpoint, whole.viewpoint);
  EXPECT_EQ(back[0].points, whole.points);
  EXPECT_EQ(back[0].columns, (std::array<int, 2>{-1, -1}));
  EXPECT_EQ(back[1].id, 1);
  EXPECT_FALSE(back[1].viewpoint.allFinite());  // unknown stays unknown
  EXPECT_EQ(back[1].columns, (std::array<int, 2>{40, 90}));
  std::ifstream in(t.path() / "observations.json");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("\"format_version\":" + std::to_string(kObservationsFormatVersion)),
            std::string::npos);
}

// Version 1 (no viewpoints) and 2 (no pieces) files are still read.
TEST(ObservationIo, ReadsOlderVersions) {
  TempDir t("obs-io");
  for (int version : {1, 2}) {
    std::ofstream(t.path() / "old.json")
        << "{\"format\": \"ctxmap-observations\", \"format_version\": " << version
        << ", \"observations\": [{\"id\": 0, \"frame\": 3, \"mask\": 1, \"gt_instance\": -1, "
           "\"points\": [[1, 2]]}]}";
    const auto back = read_observations(t.path() / "old.json");
    ASSERT_EQ(back.size(), 1u) << version;
    EXPECT_EQ(back[0].frame, 3);
    EXPECT_EQ(back[0].points, (std::vector<core::Vec2>{{1.0, 2.0}}));
  }
}

TEST(ObservationIo, BadInputNamesFileAndEntry) {
  TempDir t("obs-io");
  const fs::path path = t.path() / "observations.json";
  std::ofstream(path) << "{\"format\": \"ctxmap-observations\", \"format_version\": 3, "
                         "\"observations\": [{\"id\": 0, \"frame\": 0, \"mask\": 0, "
                         "\"gt_instance\": -1, \"points\": []}, {\"id\": 1}]}";
  std::string what = error_of(path);
  EXPECT_NE(what.find("observations.json"), std::string::npos) << what;
  EXPECT_NE(what.find("observations[1]"), std::string::npos) << what;

  std::ofstream(path) << "{\"format\": \"ctxmap-observations\", \"format_version\": 3, "
                         "\"observations\": [{\"id\": 0, \"frame\": 0, \"mask\": 0, "
                         "\"gt_instance\": -1, \"columns\": [9, 3], \"points\": []}]}";
  what = error_of(path);
  EXPECT_NE(what.find("columns"), std::string::npos) << what;
  EXPECT_NE(what.find("observations[0]"), std::string::npos) << what;

  std::ofstream(path) << "{\"format\": \"ctxmap-observations\", \"format_version\": 4, "
                         "\"observations\": []}";
  what = error_of(path);
  EXPECT_NE(what.find("format_version 1 to 3"), std::string::npos) << what;

  std::ofstream(path) << "{\"format\": ";
  what = error_of(path);
  EXPECT_NE(what.find("not valid JSON"), std::string::npos) << what;
  EXPECT_NE(what.find("observations.json"), std::string::npos) << what;
}

}  // namespace
}  // namespace ctxmap::association
