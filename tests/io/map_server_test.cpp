#include "ctxmap/io/map_server.hpp"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "ctxmap/core/error.hpp"
#include "ctxmap/io/atomic_write.hpp"
#include "io_test_util.hpp"

namespace ctxmap::io {
namespace {

using test::TempDir;

MapServerMap sample_map() {
  MapServerMap m;
  m.resolution = 0.05;
  m.origin = core::Vec3(-3.25, 1.5, 0.125);
  m.negate = true;
  m.occupied_thresh = 0.7;
  m.free_thresh = 0.2;
  m.image = cv::Mat(37, 53, CV_8UC1);
  // Every grey level, not only the trinary ones: the round trip must not quantise.
  for (int r = 0; r < m.image.rows; ++r)
    for (int c = 0; c < m.image.cols; ++c) m.image.at<std::uint8_t>(r, c) = (r * 53 + c * 7) % 256;
  return m;
}

void expect_same(const MapServerMap& a, const MapServerMap& b) {
  EXPECT_EQ(a.resolution, b.resolution);
  EXPECT_EQ(a.origin, b.origin);
  EXPECT_EQ(a.negate, b.negate);
  EXPECT_EQ(a.occupied_thresh, b.occupied_thresh);
  EXPECT_EQ(a.free_thresh, b.free_thresh);
  EXPECT_EQ(a.mode, b.mode);
  ASSERT_EQ(a.image.size(), b.image.size());
  ASSERT_EQ(b.image.type(), CV_8UC1);
  EXPECT_EQ(cv::countNonZero(a.image != b.image), 0);
}

core::ErrorLocation error_of(const std::filesystem::path& yaml) {
  try {
    read_map_server(yaml);
  } catch (const core::Error& e) {
    return e.location();
  }
  ADD_FAILURE() << "no error for " << yaml;
  return {};
}

TEST(MapServer, RoundTripIsIdentical) {
  TempDir dir;
  const MapServerMap m = sample_map();
  const auto yaml = dir.path() / "map.yaml";
  write_map_server(yaml, dir.path() / "maps" / "hall.pgm", m);
  const MapServerMap back = read_map_server(yaml);
  EXPECT_EQ(back.image_file, "maps/hall.pgm");
  expect_same(m, back);
  // Writing what was read gives the same bytes again.
  const std::string yaml_text = read_file(yaml), pgm = read_file(dir.path() / "maps" / "hall.pgm");
  write_map_server(yaml, dir.path() / "maps" / "hall.pgm", back);
  EXPECT_EQ(read_file(yaml), yaml_text);
  EXPECT_EQ(read_file(dir.path() / "maps" / "hall.pgm"), pgm);
  EXPECT_EQ(pgm.substr(0, 3), "P5\n");
  EXPECT_NE(yaml_text.find("image: maps/hall.pgm\n"), std::string::npos);
  EXPECT_NE(yaml_text.find("negate: 1\n"), std::string::npos);
  // OpenCV reads the PGM as the same image: the file is a standard P5.
  const cv::Mat cv_read =
      cv::imread((dir.path() / "maps" / "hall.pgm").string(), cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(cv_read.empty());
  EXPECT_EQ(cv::countNonZero(cv_read != m.image), 0);
}

TEST(MapServer, ReadsPngAndCommentedPgm) {
  TempDir dir;
  const MapServerMap m = sample_map();
  cv::imwrite((dir.path() / "map.png").string(), m.image);
  write_file(dir.path() / "a.yaml",
             "image: map.png\nresolution: 0.05\norigin: [-3.25, 1.5, 0.125]\nnegate: 1\n"
             "occupied_thresh: 0.7\nfree_thresh: 0.2\n");
  expect_same(m, read_map_server(dir.path() / "a.yaml"));

  write_file(dir.path() / "c.pgm",
             std::string("P5\n# made by hand\n2 1\n# max\n255\n") + std::string{'\x01', '\xfe'});
  write_file(dir.path() / "c.yaml",
             "image: c.pgm\nmode: trinary\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: false\n"
             "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
  const MapServerMap c = read_map_server(dir.path() / "c.yaml");
  ASSERT_EQ(c.image.size(), cv::Size(2, 1));
  EXPECT_EQ(c.image.at<std::uint8_t>(0, 0), 1);
  EXPECT_EQ(c.image.at<std::uint8_t>(0, 1), 254);
  EXPECT_FALSE(c.negate);
}

TEST(MapServer, MalformedYamlNamesFileLineAndField) {
  TempDir dir;
  write_map_server(dir.path() / "ok.yaml", dir.path() / "ok.pgm", sample_map());
  const std::string good = read_file(dir.path() / "ok.yaml");
  struct Case {
    std::string from, to, field;
  };
  const std::vector<Case> cases{
      {"resolution: 0.05\n", "", "resolution"},
      {"resolution: 0.05\n", "resolution: fine\n", "resolution"},
      {"resolution: 0.05\n", "resolution: -0.05\n", "resolution"},
      {"origin: [-3.25, 1.5, 0.125]\n", "origin: [-3.25, 1.5]\n", "origin"},
      {"negate: 1\n", "negate: 2\n", "negate"},
      {"free_thresh: 0.2\n", "free_thresh: 1.5\n", "free_thresh"},
      {"mode: trinary\n", "mode: colour\n", "mode"},
      {"image: ok.pgm\n", "image: missing.pgm\n", "image"},
      {"image: ok.pgm\n", "", "image"},
  };
  for (const Case& c : cases) {
    std::string text = good;
    const auto at = text.find(c.from);
    ASSERT_NE(at, std::string::npos) << c.from;
    text.replace(at, c.from.size(), c.to);
    const auto yaml = dir.path() / "bad.yaml";
    write_file(yaml, text);
    const core::ErrorLocation loc = error_of(yaml);
    EXPECT_EQ(loc.file, yaml.string()) << c.to;
    EXPECT_EQ(loc.field, c.field) << c.to;
    EXPECT_GT(loc.line, 0) << c.to;
  }
  write_file(dir.path() / "syntax.yaml", "image: ok.pgm\nresolution: [0.05\n");
  const core::ErrorLocation loc = error_of(dir.path() / "syntax.yaml");
  EXPECT_EQ(loc.file, (dir.path() / "syntax.yaml").string());
  EXPECT_GT(loc.line, 0);
}

TEST(MapServer, MalformedPgmNamesImageAndField) {
  TempDir dir;
  write_map_server(dir.path() / "m.yaml", dir.path() / "m.pgm", sample_map());
  const std::string pgm = read_file(dir.path() / "m.pgm");
  const std::vector<std::pair<std::string, std::string>> cases{
      {pgm.substr(0, pgm.size() - 10), "data"},
      {"P6\n53 37\n255\n" + pgm.substr(13), "magic"},
      {"P5\n53 x\n255\n", "height"},
      {"P5\n53 37\n65535\n", "maxval"},
      {"P5\n53", "height"},
  };
  for (const auto& [bytes, field] : cases) {
    write_file(dir.path() / "m.pgm", bytes);
    const core::ErrorLocation loc = error_of(dir.path() / "m.yaml");
    EXPECT_EQ(loc.file, (dir.path() / "m.pgm").string()) << field;
    EXPECT_EQ(loc.field, field);
  }
  write_file(dir.path() / "m.pgm", "not an image at all");
  EXPECT_EQ(error_of(dir.path() / "m.yaml").field, "image");
}

TEST(MapServer, WriteRejectsInvalidMaps) {
  TempDir dir;
  MapServerMap m = sample_map();
  m.image = cv::Mat(3, 3, CV_8UC3);
  EXPECT_THROW(write_map_server(dir.path() / "x.yaml", dir.path() / "x.pgm", m), core::Error);
  m = sample_map();
  m.resolution = 0;
  EXPECT_THROW(write_map_server(dir.path() / "x.yaml", dir.path() / "x.pgm", m), core::Error);
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "x.yaml"));
}

}  // namespace
}  // namespace ctxmap::io
