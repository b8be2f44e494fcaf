// ctxmap export-bag against an independent reader: tools/bagcheck/read_bag.mjs (@mcap/core's
// indexed reader, better-sqlite3, @foxglove/rosmsg2-serialization) decodes the bag, and every
// message is checked against the recording it came from: types, stamps, frame ids and values.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "ctxmap/io/recording.hpp"
#include "ctxmap/reasoning/sha256.hpp"
#include "npm_check.hpp"

namespace {

namespace fs = std::filesystem;
using namespace ctxmap::testing::npm_check;
using ctxmap::io::Recording;
using nlohmann::json;

struct Variant {
  std::string storage, compression, images;  // ctxmap export-bag options
};

void PrintTo(const Variant& v, std::ostream* os) {
  *os << v.storage << " " << v.compression << " " << v.images;
}

std::string variant_name(const testing::TestParamInfo<Variant>& info) {
  return info.param.storage + "_" + info.param.compression + "_" + info.param.images;
}

constexpr double kTolerance = 1e-9;

// read_bag.mjs output: the summary line and the messages by topic, in log-time order.
struct ReadBack {
  json summary;
  std::map<std::string, std::vector<json>> topics;
  std::size_t count = 0;
};

ReadBack read_back(const fs::path& jsonl) {
  ReadBack out;
  std::ifstream in(jsonl);
  std::string line;
  std::int64_t last_log_time = 0;
  while (std::getline(in, line)) {
    json j = json::parse(line);
    if (j.contains("bag")) {
      out.summary = j["bag"];
      continue;
    }
    const std::int64_t log_time = std::stoll(j["log_time"].get<std::string>());
    EXPECT_GE(log_time, last_log_time) << "messages out of log-time order: " << line.substr(0, 200);
    last_log_time = log_time;
    EXPECT_FALSE(j.contains("undecoded")) << line.substr(0, 200);
    out.topics[j["topic"].get<std::string>()].push_back(std::move(j));
    ++out.count;
  }
  return out;
}

std::int64_t stamp(const json& m) {
  return std::stoll(m["stamp_ns"].get<std::string>());
}

// A stamped message: its type, header stamp and frame, and log time = header stamp.
void expect_header(const json& m, const std::string& type, std::int64_t stamp_ns,
                   const std::string& frame) {
  EXPECT_EQ(m["type"], type) << m["topic"];
  EXPECT_EQ(stamp(m), stamp_ns) << m["topic"];
  EXPECT_EQ(std::stoll(m["log_time"].get<std::string>()), stamp_ns) << m["topic"];
  EXPECT_EQ(m["frame_id"], frame) << m["topic"];
}

// q and p are the same rotation (q or -q).
void expect_same_rotation(const json& q, const Eigen::Quaterniond& p, const std::string& what) {
  const double dot = q["x"].get<double>() * p.x() + q["y"].get<double>() * p.y() +
                     q["z"].get<double>() * p.z() + q["w"].get<double>() * p.w();
  EXPECT_NEAR(std::abs(dot), 1.0, kTolerance) << what << ": " << q;
}

Eigen::Quaterniond quaternion(const ctxmap::core::XyzRpy& e) {
  return Eigen::Quaterniond(e.to_iso3().linear());
}

void expect_planar_pose(const json& position, const json& orientation,
                        const ctxmap::core::Pose2& pose, const std::string& what) {
  EXPECT_NEAR(position["x"].get<double>(), pose.x, kTolerance) << what;
  EXPECT_NEAR(position["y"].get<double>(), pose.y, kTolerance) << what;
  EXPECT_EQ(position["z"].get<double>(), 0.0) << what;
  const double yaw =
      2.0 * std::atan2(orientation["z"].get<double>(), orientation["w"].get<double>());
  EXPECT_NEAR(angle_diff(yaw, pose.theta), 0.0, kTolerance) << what;
  EXPECT_EQ(orientation["x"].get<double>(), 0.0) << what;
  EXPECT_EQ(orientation["y"].get<double>(), 0.0) << what;
}

void check_static_transforms(const Recording& rec, const ReadBack& bag) {
  ASSERT_EQ(bag.topics.count("/tf_static"), 1u);
  const auto& msgs = bag.topics.at("/tf_static");
  ASSERT_EQ(msgs.size(), 1u) << "one latched /tf_static message";
  std::map<std::string, json> by_child;
  for (const json& t : msgs[0]["transforms"]) by_child[t["child_frame_id"]] = t;
  const auto& cal = rec.calibration();
  EXPECT_EQ(by_child.size(), cal.lasers.size() + 2);
  auto expect_transform = [&](const std::string& parent, const std::string& child,
                              const Eigen::Vector3d& xyz, const Eigen::Quaterniond& q) {
    ASSERT_EQ(by_child.count(child), 1u) << child;
    const json& t = by_child[child];
    EXPECT_EQ(t["frame_id"], parent) << child;
    EXPECT_EQ(stamp(t), rec.frames().front().stamp_ns) << child;
    for (int i = 0; i < 3; ++i)
      EXPECT_NEAR(t["translation"][std::string(1, "xyz"[i])].get<double>(), xyz[i], kTolerance);
    expect_same_rotation(t["rotation"], q, child);
  };
  for (const auto& l : cal.lasers)
    expect_transform("base_link", l.name + "_laser",
                     {l.extrinsics.x, l.extrinsics.y, l.extrinsics.z}, quaternion(l.extrinsics));
  const auto& c = cal.base_to_camera;
  expect_transform("base_link", "camera_link", {c.x, c.y, c.z}, quaternion(c));
  // Optical axes in the body frame: x = -y, y = -z, z = x.
  Eigen::Matrix3d optical;
  optical << 0, 0, 1, -1, 0, 0, 0, -1, 0;
  expect_transform("camera_link", "camera_optical_frame", Eigen::Vector3d::Zero(),
                   Eigen::Quaterniond(optical));
}

void check_odometry(const Recording& rec, const ReadBack& bag) {
  const auto& frames = rec.frames();
  ASSERT_EQ(bag.topics.at("/odom").size(), frames.size());
  ASSERT_EQ(bag.topics.at("/tf").size(), frames.size());
  const auto& gt = rec.ground_truth();
  ASSERT_TRUE(gt.has_value());
  ASSERT_EQ(bag.topics.at("/ground_truth/odom").size(), frames.size());
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const std::string what = "frame " + std::to_string(i);
    const json& o = bag.topics.at("/odom")[i];
    expect_header(o, "nav_msgs/msg/Odometry", frames[i].stamp_ns, "odom");
    EXPECT_EQ(o["child_frame_id"], "base_link");
    expect_planar_pose(o["position"], o["orientation"], frames[i].odom, "/odom " + what);
    const json& tf = bag.topics.at("/tf")[i];
    EXPECT_EQ(tf["type"], "tf2_msgs/msg/TFMessage");
    ASSERT_EQ(tf["transforms"].size(), 1u);
    const json& t = tf["transforms"][0];
    EXPECT_EQ(t["frame_id"], "odom");
    EXPECT_EQ(t["child_frame_id"], "base_link");
    EXPECT_EQ(stamp(t), frames[i].stamp_ns);
    expect_planar_pose(t["translation"], t["rotation"], frames[i].odom, "/tf " + what);
    const json& g = bag.topics.at("/ground_truth/odom")[i];
    expect_header(g, "nav_msgs/msg/Odometry", frames[i].stamp_ns, "ground_truth");
    EXPECT_EQ(g["child_frame_id"], "base_link");
    expect_planar_pose(g["position"], g["orientation"], gt->poses[i], "gt " + what);
  }
}

void expect_scan_geometry(const json& m, const ctxmap::core::LaserSpec& l) {
  EXPECT_EQ(m["angle_min"].get<double>(), static_cast<float>(l.angle_min));
  EXPECT_EQ(m["angle_max"].get<double>(), static_cast<float>(l.angle_max));
  EXPECT_EQ(m["angle_increment"].get<double>(), static_cast<float>(l.angle_increment));
  EXPECT_EQ(m["range_min"].get<double>(), static_cast<float>(l.range_min));
  EXPECT_EQ(m["range_max"].get<double>(), static_cast<float>(l.range_max));
}

void check_scans(const Recording& rec, const ReadBack& bag) {
  const auto& frames = rec.frames();
  for (std::size_t k = 0; k < rec.calibration().lasers.size(); ++k) {
    const auto& l = rec.calibration().lasers[k];
    const auto& scans = bag.topics.at("/" + l.name + "/scan");
    const auto& beams = bag.topics.at("/ground_truth/" + l.name + "/beam_ids");
    std::size_t n = 0;
    for (std::size_t i = 0; i < frames.size(); ++i) {
      if (frames[i].scans[k].empty()) continue;
      ASSERT_LT(n, scans.size()) << l.name;
      ASSERT_LT(n, beams.size()) << l.name;
      const json& s = scans[n];
      const json& b = beams[n++];
      expect_header(s, "sensor_msgs/msg/LaserScan", frames[i].stamp_ns, l.name + "_laser");
      expect_header(b, "sensor_msgs/msg/LaserScan", frames[i].stamp_ns, l.name + "_laser");
      expect_scan_geometry(s, l);
      const auto bits = scan_bits(rec.dir() / frames[i].scans[k]);
      EXPECT_EQ(s["ranges_bits"].get<std::vector<std::uint32_t>>(), bits) << l.name << " " << i;
      EXPECT_TRUE(s["intensities_bits"].empty());
      std::vector<std::uint32_t> ids;
      for (std::uint16_t id : rec.load_gt_beams(i, k)) ids.push_back(float_bits(id));
      EXPECT_EQ(b["intensities_bits"].get<std::vector<std::uint32_t>>(), ids) << l.name << " " << i;
    }
    EXPECT_EQ(n, scans.size()) << l.name;
    EXPECT_EQ(n, beams.size()) << l.name;
  }
}

void expect_camera_info(const json& m, const ctxmap::core::CameraModel& c) {
  EXPECT_EQ(m["width"], c.width);
  EXPECT_EQ(m["height"], c.height);
  EXPECT_EQ(m["distortion_model"], "plumb_bob");
  const auto& d = c.distortion;
  const std::vector<double> want_d{d.k1, d.k2, d.p1, d.p2, d.k3};
  const std::vector<double> want_k{c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1};
  const std::vector<double> want_p{c.fx, 0, c.cx, 0, 0, c.fy, c.cy, 0, 0, 0, 1, 0};
  EXPECT_EQ(m["d"].get<std::vector<double>>(), want_d);
  EXPECT_EQ(m["k"].get<std::vector<double>>(), want_k);
  EXPECT_EQ(m["r"].get<std::vector<double>>(), (std::vector<double>{1, 0, 0, 0, 1, 0, 0, 0, 1}));
  EXPECT_EQ(m["p"].get<std::vector<double>>(), want_p);
}

void check_camera(const Recording& rec, const ReadBack& bag, bool jpeg) {
  const auto& frames = rec.frames();
  const auto& images = bag.topics.at(jpeg ? "/camera/image_raw/compressed" : "/camera/image_raw");
  const auto& infos = bag.topics.at("/camera/camera_info");
  const auto& masks = bag.topics.at("/ground_truth/instance_mask");
  const auto& cam = rec.calibration().camera;
  std::size_t n = 0;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    if (frames[i].image.empty()) continue;
    ASSERT_LT(n, std::min({images.size(), infos.size(), masks.size()})) << "frame " << i;
    const json& img = images[n];
    const json& info = infos[n];
    const json& mask = masks[n++];
    const fs::path file = rec.dir() / frames[i].image;
    const std::int64_t t = frames[i].stamp_ns;
    if (jpeg) {
      expect_header(img, "sensor_msgs/msg/CompressedImage", t, "camera_optical_frame");
      EXPECT_EQ(img["format"], "jpeg");
      const std::string bytes = read_bytes(file);
      EXPECT_EQ(img["data_length"], bytes.size());
      EXPECT_EQ(img["data_sha256"], ctxmap::reasoning::sha256_hex(bytes)) << file;
    } else {
      expect_header(img, "sensor_msgs/msg/Image", t, "camera_optical_frame");
      EXPECT_EQ(img["encoding"], "bgr8");
      EXPECT_EQ(img["width"], cam.width);
      EXPECT_EQ(img["height"], cam.height);
      EXPECT_EQ(img["step"], 3 * cam.width);
      const std::string pixels = pixel_bytes(file, cv::IMREAD_COLOR);
      EXPECT_EQ(img["data_sha256"], ctxmap::reasoning::sha256_hex(pixels)) << file;
    }
    expect_header(info, "sensor_msgs/msg/CameraInfo", t, "camera_optical_frame");
    expect_camera_info(info, cam);
    expect_header(mask, "sensor_msgs/msg/Image", t, "camera_optical_frame");
    EXPECT_EQ(mask["encoding"], "mono16");
    EXPECT_EQ(mask["is_bigendian"], 0);
    EXPECT_EQ(mask["step"], 2 * cam.width);
    char mask_name[32];
    std::snprintf(mask_name, sizeof mask_name, "gt/masks/%06d.png", frames[i].index);
    EXPECT_EQ(mask["data_sha256"], ctxmap::reasoning::sha256_hex(
                                       pixel_bytes(rec.dir() / mask_name, cv::IMREAD_UNCHANGED)));
  }
  EXPECT_GT(n, 0u);
  EXPECT_EQ(n, images.size());
  EXPECT_EQ(n, infos.size());
  EXPECT_EQ(n, masks.size());
}

void check_texts(const Recording& rec, const ReadBack& bag) {
  for (auto [topic, file] : {std::pair{"/ground_truth/objects", "gt/objects.yaml"},
                             {"/ground_truth/scene", "gt/scene.yaml"}}) {
    ASSERT_EQ(bag.topics.at(topic).size(), 1u) << topic;
    const json& m = bag.topics.at(topic)[0];
    EXPECT_EQ(m["type"], "std_msgs/msg/String");
    EXPECT_EQ(m["data"], read_bytes(rec.dir() / file)) << topic;
  }
}

void check_summary(const Variant& v, const ReadBack& bag) {
  const json& s = bag.summary;
  ASSERT_TRUE(s.is_object()) << "read_bag printed no summary";
  EXPECT_EQ(s["storage"], v.storage);
  const std::string compression = v.compression == "none" ? "" : v.compression;
  if (v.storage == "mcap") {
    // The indexed reader found the summary; each chunk is indexed and compressed as asked.
    EXPECT_GT(s["chunks"].get<int>(), 0);
    EXPECT_EQ(s["chunks_with_message_index"], s["chunks"]);
    EXPECT_EQ(s["chunk_compressions"], json::array({compression}));
    EXPECT_EQ(s["has_statistics"], true);
    EXPECT_EQ(s["message_count"], std::to_string(bag.count));
  } else {
    EXPECT_EQ(s["compression_format"], compression);
    EXPECT_EQ(s["compression_mode"], compression.empty() ? "" : "MESSAGE");
    EXPECT_EQ(s["message_count"], std::to_string(bag.count));
  }
}

class NpmCheckExport : public testing::TestWithParam<Variant> {};

TEST_P(NpmCheckExport, NpmReaderFindsEveryMessageOfTheRecording) {
  CTXMAP_SKIP_WITHOUT_NPM_TOOLS();
  const Variant& v = GetParam();
  const fs::path rec_dir = small_recording("jpg");
  ctxmap::testing::TempDir tmp("npm-export");
  const fs::path bag = tmp / (v.storage == "mcap" ? "export.mcap" : "export_bag");
  const auto e = run_ctxmap("export-bag --recording " + quoted(rec_dir) + " --out " + quoted(bag) +
                            " --storage " + v.storage + " --compression " + v.compression +
                            " --images " + v.images);
  ASSERT_EQ(e.code, 0) << e.out;
  const fs::path jsonl = tmp / "read.jsonl";
  const auto r = node_script("read_bag.mjs", quoted(bag), jsonl);
  ASSERT_EQ(r.code, 0) << r.out;

  const Recording rec = Recording::open(rec_dir);
  const ReadBack back = read_back(jsonl);
  check_summary(v, back);
  std::set<std::string> topics;
  for (const auto& [name, msgs] : back.topics) topics.insert(name);
  const bool jpeg = v.images == "jpeg";
  std::set<std::string> want{"/tf_static",
                             "/tf",
                             "/odom",
                             "/camera/camera_info",
                             jpeg ? "/camera/image_raw/compressed" : "/camera/image_raw",
                             "/ground_truth/odom",
                             "/ground_truth/objects",
                             "/ground_truth/scene",
                             "/ground_truth/instance_mask"};
  for (const auto& l : rec.calibration().lasers) {
    want.insert("/" + l.name + "/scan");
    want.insert("/ground_truth/" + l.name + "/beam_ids");
  }
  ASSERT_EQ(topics, want);
  check_static_transforms(rec, back);
  check_odometry(rec, back);
  check_scans(rec, back);
  check_camera(rec, back, jpeg);
  check_texts(rec, back);
}

// Both storages, all compressions each has, and both image encodings.
INSTANTIATE_TEST_SUITE_P(
    NpmCheck, NpmCheckExport,
    testing::Values(Variant{"mcap", "none", "jpeg"}, Variant{"mcap", "zstd", "jpeg"},
                    Variant{"mcap", "lz4", "jpeg"}, Variant{"sqlite3", "none", "jpeg"},
                    Variant{"sqlite3", "zstd", "jpeg"}, Variant{"mcap", "zstd", "raw"},
                    Variant{"sqlite3", "none", "raw"}),
    variant_name);

}  // namespace
