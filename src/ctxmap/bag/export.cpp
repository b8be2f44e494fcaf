#include "ctxmap/bag/export.hpp"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <numeric>
#include <optional>
#include <string_view>

#include "ctxmap/bag/cdr_messages.hpp"
#include "ctxmap/bag/conventions.hpp"
#include "ctxmap/bag/export_messages.hpp"
#include "ctxmap/bag/message_types.hpp"
#include "ctxmap/core/error.hpp"
#include "ctxmap/io/atomic_write.hpp"
#include "ctxmap/io/image_file.hpp"
#include "ctxmap/io/recording_layout.hpp"

namespace ctxmap::bag {
namespace {

namespace fs = std::filesystem;
using Topic = std::optional<std::size_t>;  // empty: the recording has nothing for this topic
// Written by `ctxmap simulate` (RecordingWriter::write_gt_file), not part of io::layout.
constexpr const char* kGtSceneYaml = "gt/scene.yaml";

struct Topics {
  std::size_t tf_static = 0, tf = 0, odom = 0;
  std::vector<Topic> scans;  // per laser
  Topic image, camera_info;
  Topic gt_odom, gt_objects, gt_scene, gt_mask;
  std::vector<Topic> gt_beams;  // per laser
};

template <class T>
std::size_t add_topic(BagWriter& writer, std::string_view name, std::string_view qos = "") {
  return writer.add_topic(std::string(name), std::string(MessageType<T>::ros2_name),
                          MessageType<T>::definition(), std::string(qos));
}

template <class T>
void put(BagWriter& writer, std::size_t topic, std::int64_t stamp_ns, const T& message) {
  const std::vector<std::uint8_t> payload = cdr::encode(message);
  writer.write(topic, stamp_ns, payload);
}

Topics add_topics(const io::Recording& rec, BagWriter& writer, const ExportOptions& options) {
  namespace c = conventions;
  const auto& lasers = rec.calibration().lasers;
  const auto& frames = rec.frames();
  const bool any_image = std::any_of(frames.begin(), frames.end(),
                                     [](const io::FrameRecord& f) { return !f.image.empty(); });
  Topics t;
  t.tf_static = add_topic<TfMessage>(writer, c::kTfStatic, c::kTransientLocalQos);
  t.tf = add_topic<TfMessage>(writer, c::kTf);
  t.odom = add_topic<Odometry>(writer, c::kOdom);
  const auto& gt = rec.ground_truth();
  for (std::size_t k = 0; k < lasers.size(); ++k) {
    const bool any = std::any_of(frames.begin(), frames.end(),
                                 [k](const io::FrameRecord& f) { return !f.scans[k].empty(); });
    t.scans.push_back(any ? Topic(add_topic<LaserScan>(writer, c::laser_topic(lasers[k].name)))
                          : std::nullopt);
  }
  if (any_image) {
    t.image = options.jpeg_images ? add_topic<CompressedImage>(writer, c::kCameraCompressed)
                                  : add_topic<Image>(writer, c::kCameraImage);
    t.camera_info = add_topic<CameraInfo>(writer, c::kCameraInfo);
  }
  if (!gt) return t;
  std::error_code ec;
  if (!gt->poses.empty()) t.gt_odom = add_topic<Odometry>(writer, c::kGtOdom);
  if (fs::is_regular_file(rec.dir() / io::layout::kGtObjectsYaml, ec))
    t.gt_objects = add_topic<StringMessage>(writer, c::kGtObjects, c::kTransientLocalQos);
  if (fs::is_regular_file(rec.dir() / kGtSceneYaml, ec))
    t.gt_scene = add_topic<StringMessage>(writer, c::kGtScene, c::kTransientLocalQos);
  if (gt->has_masks && any_image) t.gt_mask = add_topic<Image>(writer, c::kGtMask);
  for (std::size_t k = 0; k < lasers.size(); ++k)
    t.gt_beams.push_back(
        gt->has_beams && t.scans[k]
            ? Topic(add_topic<LaserScan>(writer, c::gt_beams_topic(lasers[k].name)))
            : std::nullopt);
  return t;
}

void write_latched(const io::Recording& rec, BagWriter& writer, const Topics& t,
                   std::int64_t stamp_ns) {
  put(writer, t.tf_static, stamp_ns, exported::static_transforms(rec.calibration(), stamp_ns));
  if (t.gt_objects)
    put(writer, *t.gt_objects, stamp_ns,
        StringMessage{io::read_file(rec.dir() / io::layout::kGtObjectsYaml)});
  if (t.gt_scene)
    put(writer, *t.gt_scene, stamp_ns, StringMessage{io::read_file(rec.dir() / kGtSceneYaml)});
}

void write_scans(const io::Recording& rec, BagWriter& writer, const Topics& t, std::size_t i) {
  const io::FrameRecord& frame = rec.frames()[i];
  const auto& lasers = rec.calibration().lasers;
  for (std::size_t k = 0; k < lasers.size(); ++k) {
    if (frame.scans[k].empty() || !t.scans[k]) continue;
    LaserScan scan = exported::laser_scan(lasers[k], rec.info().laser_rate_hz, frame.stamp_ns,
                                          rec.load_scan(i, k).ranges);
    put(writer, *t.scans[k], frame.stamp_ns, scan);
    if (k < t.gt_beams.size() && t.gt_beams[k])
      put(writer, *t.gt_beams[k], frame.stamp_ns,
          exported::beam_ids_scan(std::move(scan), rec.load_gt_beams(i, k)));
  }
}

void write_image(const io::Recording& rec, BagWriter& writer, const Topics& t, std::size_t i,
                 bool jpeg_images) {
  const io::FrameRecord& frame = rec.frames()[i];
  if (frame.image.empty() || !t.image) return;
  if (jpeg_images) {
    const fs::path file = rec.dir() / frame.image;
    const std::string bytes = io::read_file(file);
    io::check_image_complete(bytes, file.string());
    put(writer, *t.image, frame.stamp_ns,
        exported::compressed_image({bytes.begin(), bytes.end()}, file.string(), frame.stamp_ns));
  } else {
    put(writer, *t.image, frame.stamp_ns, exported::bgr8_image(rec.load_image(i), frame.stamp_ns));
  }
  put(writer, *t.camera_info, frame.stamp_ns,
      exported::camera_info(rec.calibration().camera, frame.stamp_ns));
  if (t.gt_mask)
    put(writer, *t.gt_mask, frame.stamp_ns,
        exported::mono16_image(rec.load_gt_mask(i), frame.stamp_ns));
}

void write_frame(const io::Recording& rec, BagWriter& writer, const Topics& t, std::size_t i,
                 const ExportOptions& options) {
  namespace c = conventions;
  const io::FrameRecord& frame = rec.frames()[i];
  const std::int64_t stamp = frame.stamp_ns;
  put(writer, t.tf, stamp, exported::odom_transform(frame.odom, stamp));
  put(writer, t.odom, stamp,
      exported::odometry(frame.odom, std::string(c::kOdomFrame), std::string(c::kBaseFrame),
                         stamp));
  if (t.gt_odom)
    put(writer, *t.gt_odom, stamp,
        exported::odometry(rec.ground_truth()->poses[i], std::string(c::kGtWorldFrame),
                           std::string(c::kBaseFrame), stamp));
  write_scans(rec, writer, t, i);
  write_image(rec, writer, t, i, options.jpeg_images);
}

}  // namespace

Storage export_storage_from_string(const std::string& name) {
  if (name == "mcap") return Storage::kMcap;
  if (name == "sqlite3") return Storage::kSqlite3;
  throw core::Error("unknown value '" + name + "' (choose mcap or sqlite3)", {"", 0, "--storage"});
}

Compression export_compression_from_string(const std::string& name) {
  if (name == "none") return Compression::kNone;
  if (name == "zstd") return Compression::kZstd;
  if (name == "lz4") return Compression::kLz4;
  throw core::Error("unknown value '" + name + "' (choose none, zstd or lz4)",
                    {"", 0, "--compression"});
}

bool jpeg_images_from_string(const std::string& name) {
  if (name == "jpeg") return true;
  if (name == "raw") return false;
  throw core::Error("unknown value '" + name + "' (choose jpeg or raw)", {"", 0, "--images"});
}

void validate(const ExportOptions& options) {
  if (options.storage != Storage::kMcap && options.storage != Storage::kSqlite3)
    throw core::Error("cannot write " + to_string(options.storage) +
                          " bags (ROS 1 bags are only read); choose mcap or sqlite3",
                      {"", 0, "--storage"});
  if (options.storage == Storage::kSqlite3 && options.compression == Compression::kLz4)
    throw core::Error(
        "lz4 is not a rosbag2 sqlite3 compression (zstd is); use zstd or --storage mcap",
        {"", 0, "--compression"});
  if (options.chunk_bytes == 0)
    throw core::Error("chunk size must be above 0", {"", 0, "chunk_bytes"});
}

WriterOptions writer_options(const ExportOptions& options) {
  WriterOptions w;
  w.storage = options.storage;
  w.compression = options.compression;
  w.chunk_bytes = options.chunk_bytes;
  return w;
}

void export_bag(const io::Recording& recording, BagWriter& writer, const ExportOptions& options) {
  validate(options);
  const auto& frames = recording.frames();
  // Rows whose stamps go backwards stay rows in the recording; the bag is in stamp order.
  std::vector<std::size_t> order(frames.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return frames[a].stamp_ns < frames[b].stamp_ns;
  });
  const Topics topics = add_topics(recording, writer, options);
  write_latched(recording, writer, topics, order.empty() ? 0 : frames[order.front()].stamp_ns);
  for (const std::size_t i : order) write_frame(recording, writer, topics, i, options);
}

}  // namespace ctxmap::bag
