#include "ctxmap/fusion/map_io.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "ctxmap/core/error.hpp"
#include "ctxmap/io/atomic_write.hpp"
#include "temp_dir.hpp"

namespace ctxmap::fusion {
namespace {

namespace fs = std::filesystem;

using ctxmap::testing::TempDir;

SemanticPoint point(double x, double y, const std::string& cls, int inst, core::Movability m) {
  SemanticPoint p;
  p.p = {x, y};
  p.class_name = cls;
  p.instance = inst;
  p.movability = m;
  return p;
}

std::vector<SemanticPoint> sample() {
  return {point(1.25, -0.5, "shelf", 2, core::Movability::kImmovable),
          point(0.1, 0.2, kUnlabeled, 0, core::Movability::kUnknown),
          point(3.0000000001, 4, "pallet jack", 7, core::Movability::kMobile),
          point(-2, 5.5, "box, cardboard", 3, core::Movability::kMovable),
          point(1.3, -0.45, "shelf", 2, core::Movability::kImmovable)};
}

TEST(ClassTable, UnlabeledFirstThenSortedNames) {
  EXPECT_EQ(class_table(sample()),
            (std::vector<std::string>{"unlabeled", "box, cardboard", "pallet jack", "shelf"}));
  EXPECT_EQ(class_table({}), std::vector<std::string>{"unlabeled"});
}

TEST(SemanticPly, HeaderAndRowsParseBack) {
  const TempDir dir("map-io-ply");
  const auto pts = sample();
  const auto table = class_table(pts);
  write_semantic_ply(dir / "semantic_map.ply", pts, table);
  std::istringstream in(io::read_file(dir / "semantic_map.ply"));
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "ply");
  std::getline(in, line);
  EXPECT_EQ(line, "format ascii 1.0");
  std::map<int, std::string> classes, movabilities;
  std::vector<std::string> properties;
  bool version = false;
  std::size_t vertices = 0;
  while (std::getline(in, line) && line != "end_header") {
    std::istringstream ls(line);
    std::string word;
    ls >> word;
    if (word == "comment") {
      std::string kind;
      ls >> kind;
      if (kind == "class" || kind == "movability") {
        int id;
        ls >> id;
        std::string name;
        std::getline(ls, name);
        (kind == "class" ? classes : movabilities)[id] = name.substr(1);
      } else if (line == "comment ctxmap semantic map format_version 1") {
        version = true;
      }
    } else if (word == "element") {
      ls >> word >> vertices;
      EXPECT_EQ(word, "vertex");
    } else if (word == "property") {
      std::string type, name;
      ls >> type >> name;
      properties.push_back(name);
    }
  }
  EXPECT_TRUE(version);
  ASSERT_EQ(classes.size(), table.size());
  for (std::size_t i = 0; i < table.size(); ++i) EXPECT_EQ(classes[int(i)], table[i]);
  EXPECT_EQ(movabilities, (std::map<int, std::string>{
                              {0, "unknown"}, {1, "immovable"}, {2, "movable"}, {3, "mobile"}}));
  EXPECT_EQ(properties, (std::vector<std::string>{"x", "y", "z", "class_id", "instance_id",
                                                  "movability_id", "red", "green", "blue"}));
  ASSERT_EQ(vertices, pts.size());
  for (const SemanticPoint& p : pts) {
    ASSERT_TRUE(std::getline(in, line));
    std::istringstream ls(line);
    double x, y, z;
    int cls, inst, mov, r, g, b;
    ASSERT_TRUE(ls >> x >> y >> z >> cls >> inst >> mov >> r >> g >> b) << line;
    EXPECT_EQ(x, p.p.x());  // shortest round-trip text: exact
    EXPECT_EQ(y, p.p.y());
    EXPECT_EQ(z, 0.0);
    EXPECT_EQ(classes[cls], p.class_name);
    EXPECT_EQ(inst, p.instance);
    EXPECT_EQ(mov, static_cast<int>(p.movability));
    const Rgb c = class_color(p.class_name);
    EXPECT_EQ(r, c.r);
    EXPECT_EQ(g, c.g);
    EXPECT_EQ(b, c.b);
  }
  EXPECT_FALSE(std::getline(in, line) && !line.empty());

  // A class missing from the table is an error naming the file, and nothing is written.
  EXPECT_THROW(write_semantic_ply(dir / "bad.ply", pts, {"unlabeled", "shelf"}), core::Error);
  EXPECT_FALSE(fs::exists(dir / "bad.ply"));
}

TEST(SemanticCsv, RoundTripWithCommaInClassName) {
  const TempDir dir("map-io-csv");
  const auto pts = sample();
  write_semantic_csv(dir / "semantic_map.csv", pts);
  const std::string text = io::read_file(dir / "semantic_map.csv");
  EXPECT_EQ(text.substr(0, text.find('\n')), "x,y,class,instance,movability");
  EXPECT_NE(text.find("\"box, cardboard\""), std::string::npos);
  const auto back = read_semantic_csv(dir / "semantic_map.csv");
  ASSERT_EQ(back.size(), pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    EXPECT_EQ(back[i].p, pts[i].p);
    EXPECT_EQ(back[i].class_name, pts[i].class_name);
    EXPECT_EQ(back[i].instance, pts[i].instance);
    EXPECT_EQ(back[i].movability, pts[i].movability);
  }
  io::write_file_atomic(dir / "bad.csv", "x,y,class,instance,movability\n1,2,box,3,flying\n");
  try {
    read_semantic_csv(dir / "bad.csv");
    FAIL() << "no error";
  } catch (const core::Error& e) {
    EXPECT_EQ(e.location().line, 2);
    EXPECT_NE(std::string(e.what()).find("flying"), std::string::npos) << e.what();
  }
}

TEST(ObjectsJson, RoundTrip) {
  const TempDir dir("map-io-json");
  ObjectSummary a;
  a.instance = 4;
  a.class_name = "pallet \"euro\"";
  a.movability = core::Movability::kMovable;
  a.explanation = "stands on the floor,\nno carrier";
  a.views = 3;
  a.points = 42;
  a.centroid = {1.5, -2.25};
  a.footprint_polygon = {{1, -3}, {2, -3}, {2, -1.5}, {1, -1.5}};
  a.box = {{1.5, -2.25}, {1.5, 1.0}, 0.1};
  ObjectSummary b;
  b.instance = 9;
  b.class_name = "person";
  b.movability = core::Movability::kMobile;
  write_objects_json(dir / "objects.json", {a, b});
  const std::string text = io::read_file(dir / "objects.json");
  EXPECT_NE(text.find("\"format\": \"ctxmap-objects\""), std::string::npos);
  EXPECT_NE(text.find("\"format_version\": 1"), std::string::npos);
  const auto back = read_objects_json(dir / "objects.json");
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].instance, 4);
  EXPECT_EQ(back[0].class_name, a.class_name);
  EXPECT_EQ(back[0].movability, a.movability);
  EXPECT_EQ(back[0].explanation, a.explanation);
  EXPECT_EQ(back[0].views, 3);
  EXPECT_EQ(back[0].points, 42);
  EXPECT_EQ(back[0].centroid, a.centroid);
  EXPECT_EQ(back[0].footprint_polygon, a.footprint_polygon);
  EXPECT_EQ(back[0].box.center, a.box.center);
  EXPECT_EQ(back[0].box.size, a.box.size);
  EXPECT_EQ(back[0].box.yaw, a.box.yaw);
  EXPECT_EQ(back[1].instance, 9);
  EXPECT_TRUE(back[1].footprint_polygon.empty());

  io::write_file_atomic(dir / "v2.json",
                        R"({"format": "ctxmap-objects", "format_version": 2, "objects": []})");
  EXPECT_THROW(read_objects_json(dir / "v2.json"), core::Error);
  io::write_file_atomic(dir / "missing.json",
                        R"({"format": "ctxmap-objects", "format_version": 1, "objects": [{}]})");
  try {
    read_objects_json(dir / "missing.json");
    FAIL() << "no error";
  } catch (const core::Error& e) {
    EXPECT_EQ(e.location().field, "objects[0]");
  }
  io::write_file_atomic(dir / "garbage.json", "{not json");
  EXPECT_THROW(read_objects_json(dir / "garbage.json"), core::Error);
}

}  // namespace
}  // namespace ctxmap::fusion
