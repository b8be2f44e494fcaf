#include "ctxmap/association/cluster_io.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "ctxmap/association/free_space.hpp"
#include "ctxmap/core/error.hpp"
#include "ctxmap/io/map_server.hpp"
#include "temp_dir.hpp"

namespace ctxmap::association {
namespace {

namespace fs = std::filesystem;

using ctxmap::testing::TempDir;

template <class F>
std::string error_of(F&& read) {
  try {
    read();
  } catch (const core::Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "no error";
  return {};
}

const char* kHeader =
    "{\"format\": \"ctxmap-clusters\", \"format_version\": 1, \"backend\": \"iou\", "
    "\"iou_threshold\": 0.3, ";

TEST(ClusterIo, RoundTripsClustersAndHeader) {
  TempDir t("cluster-io");
  std::vector<Observation> obs(3);
  obs[0].frame = 4, obs[0].mask = 1, obs[0].points = {{1.0, 1.0}, {3.0, 1.0}};
  obs[1].id = 1, obs[1].frame = 5, obs[1].points = {{2.0, 4.0}};
  obs[2].id = 2;
  Cluster a;
  a.id = 1;
  a.observations = {0, 1};
  a.gt_instance = 7;
  a.footprint = {cell_key(-2, 5), cell_key(0, 0), cell_key(3, -1)};
  std::sort(a.footprint.begin(), a.footprint.end());
  Cluster b;
  b.id = 2;
  b.observations = {2};
  write_clusters(t.path() / "clusters.json", {a, b}, obs, {"iou", 0.3, 0.05});
  ClusterFileInfo info;
  const auto back = read_clusters(t.path() / "clusters.json", &info);
  EXPECT_EQ(info.backend, "iou");
  EXPECT_DOUBLE_EQ(info.iou_threshold, 0.3);
  EXPECT_DOUBLE_EQ(info.resolution, 0.05);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].id, 1);
  EXPECT_EQ(back[0].observations, a.observations);
  EXPECT_EQ(back[0].gt_instance, 7);
  EXPECT_EQ(back[0].footprint, a.footprint);
  EXPECT_EQ(back[1].observations, b.observations);
  EXPECT_TRUE(back[1].footprint.empty());
  // The centroid is the mean of the members' points.
  std::ifstream in(t.path() / "clusters.json");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("\"centroid\": [\n        2.0,\n        2.0\n      ]"), std::string::npos)
      << text;
}

TEST(ClusterIo, BadInputNamesFileAndEntry) {
  TempDir t("cluster-io");
  const fs::path path = t.path() / "clusters.json";
  std::ofstream(path) << kHeader
                      << "\"resolution\": 0.05, \"clusters\": [{\"id\": 1, \"members\": []}, "
                         "{\"id\": 2, \"members\": [{\"frame\": 1}]}]}";
  std::string what = error_of([&] { read_clusters(path); });
  EXPECT_NE(what.find("clusters.json"), std::string::npos) << what;
  EXPECT_NE(what.find("clusters[1]"), std::string::npos) << what;
  // A cell size of 0 (or none) is an error, not a silent default.
  for (const char* res : {"\"resolution\": 0, ", ""}) {
    std::ofstream(path) << kHeader << res << "\"clusters\": []}";
    what = error_of([&] {
      ClusterFileInfo info;
      read_clusters(path, &info);
    });
    EXPECT_NE(what.find("clusters.json"), std::string::npos) << what;
    EXPECT_NE(what.find("resolution"), std::string::npos) << what;
  }
  std::ofstream(path) << "{\"format\": \"ctxmap-clusters\", \"format_version\": 2}";
  what = error_of([&] { read_clusters(path); });
  EXPECT_NE(what.find("format_version 1"), std::string::npos) << what;
}

TEST(ClusterIo, MetricsRoundTripAndBadKeyIsNamed) {
  TempDir t("cluster-io");
  ClusterMetrics m;
  m.purity = 0.875;
  m.completeness = 0.5;
  m.clusters = 9;
  m.true_instances = 8;
  m.instances_recovered = 7;
  m.instances_exactly_one_cluster = 6;
  m.instances_seen_twice = 5;
  write_cluster_metrics(t.path() / "cluster_metrics.json", "iou", m);
  const ClusterMetrics back = read_cluster_metrics(t.path() / "cluster_metrics.json");
  EXPECT_DOUBLE_EQ(back.purity, 0.875);
  EXPECT_DOUBLE_EQ(back.completeness, 0.5);
  EXPECT_EQ(back.clusters, 9);
  EXPECT_EQ(back.true_instances, 8);
  EXPECT_EQ(back.instances_recovered, 7);
  EXPECT_EQ(back.instances_exactly_one_cluster, 6);
  EXPECT_EQ(back.instances_seen_twice, 5);
  std::ofstream(t.path() / "cluster_metrics.json")
      << "{\"format\": \"ctxmap-cluster-metrics\", \"format_version\": 1, \"purity\": 1, "
         "\"completeness\": \"x\"}";
  const std::string what =
      error_of([&] { read_cluster_metrics(t.path() / "cluster_metrics.json"); });
  EXPECT_NE(what.find("cluster_metrics.json"), std::string::npos) << what;
  EXPECT_NE(what.find("completeness"), std::string::npos) << what;
}

// map_server's reading: the image's top row is the grid's highest y; free below free_thresh.
TEST(FreeSpace, FromAnOccupancyGrid) {
  io::MapServerMap map;
  map.resolution = 0.5;
  map.origin = core::Vec3(-1.0, 2.0, 0.0);
  map.image = cv::Mat(2, 3, CV_8UC1, cv::Scalar(0));  // occupied
  map.image.at<std::uint8_t>(0, 2) = 254;             // top right: free
  const FreeSpaceGrid g = free_space_of(map);
  EXPECT_EQ(g.width, 3);
  EXPECT_EQ(g.height, 2);
  EXPECT_TRUE(g.is_free(core::Vec2(-1.0 + 1.25, 2.0 + 0.75)));
  EXPECT_FALSE(g.is_free(core::Vec2(-1.0 + 1.25, 2.0 + 0.25)));
  EXPECT_FALSE(g.is_free(core::Vec2(-1.0 + 0.25, 2.0 + 0.75)));
}

}  // namespace
}  // namespace ctxmap::association
