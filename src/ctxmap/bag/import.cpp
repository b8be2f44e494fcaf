#include "ctxmap/bag/import.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <fstream>
#include <limits>
#include <optional>

#include "ctxmap/bag/frame_sync.hpp"
#include "ctxmap/bag/image_convert.hpp"
#include "ctxmap/bag/message_decode.hpp"
#include "ctxmap/bag/message_types.hpp"
#include "ctxmap/bag/msg_schema.hpp"
#include "ctxmap/bag/odometry_track.hpp"
#include "ctxmap/bag/parallel_frame_writer.hpp"
#include "ctxmap/bag/robot_model.hpp"
#include "ctxmap/bag/topic_selection.hpp"
#include "ctxmap/bag/transform_tree.hpp"
#include "ctxmap/core/error.hpp"
#include "ctxmap/core/progress.hpp"
#include "ctxmap/io/recording.hpp"
#include "ctxmap/io/recording_layout.hpp"
#include "ctxmap/io/recording_limits.hpp"
#include "ctxmap/io/recording_yaml.hpp"

namespace ctxmap::bag {
namespace {

namespace fs = std::filesystem;

// One message waiting for its frame: a scan (ranges, or ground-truth beam ids) or an image.
struct Item {
  std::vector<float> ranges;
  std::vector<std::uint16_t> ids;
  cv::Mat image;
  std::string encoded;
  cv::Mat mask;
};

core::Pose2 planar(const Pose& p) {
  const auto& q = p.orientation;
  const double yaw = std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
  return {p.position.x, p.position.y, yaw};
}

std::string seconds(std::int64_t ns) {
  return fmt::format("{:.3f}", static_cast<double>(ns) * 1e-9);
}

class Importer {
 public:
  Importer(BagReader& bag, const ImportConfig& config)
      : bag_(bag), sum_(bag.summary()), c_(config) {}

  ImportReport run(const fs::path& out, bool overwrite);

 private:
  // Decoded message, or empty with the failure counted on the topic (skipping it is right: the
  // rest of the bag still imports).
  template <class T>
  std::optional<T> decode(const MessageView& m) {
    try {
      return decode_message<T>(sum_.topics[m.topic], m.data);
    } catch (const core::Error& e) {
      TopicUse& use = use_of(m.topic);
      if (use.dropped["undecodable"]++ == 0) {
        std::string line = fmt::format("{}: message at log time {} s: {}",
                                       sum_.topics[m.topic].name, seconds(m.log_time_ns), e.what());
        if (std::find(first_errors_.begin(), first_errors_.end(), line) == first_errors_.end())
          first_errors_.push_back(std::move(line));
      }
      return std::nullopt;
    }
  }
  // The header stamp, the log time when the header has none (counted).
  std::int64_t stamp(const Header& h, const MessageView& m) {
    if (h.stamp_ns != 0) return h.stamp_ns;
    ++use_of(m.topic).log_time_stamps;
    return m.log_time_ns;
  }
  TopicUse& use_of(std::size_t topic) { return report_.topic(sum_.topics[topic].name); }
  void set_role(std::optional<std::size_t> topic, const std::string& role) {
    if (!topic) return;
    TopicUse& u = use_of(*topic);
    u.type = sum_.topics[*topic].type;
    u.role = role;
  }

  void set_roles();
  template <class T>
  void check_schema(std::optional<std::size_t> topic) const;
  void check_schemas() const;
  void select();
  void pass1();
  void pass1_message(const MessageView& m);
  void build_odometry_from_tf();
  void build_model();
  void pass2(io::RecordingWriter& writer);
  bool pass2_message(const MessageView& m, FrameSync<Item>& sync);
  std::optional<Item> image_item(const MessageView& m, std::int64_t& stamp_ns);
  void write_frame(ParallelFrameWriter& writer, FrameSync<Item>::Frame&& f);
  void write_ground_truth_files(io::RecordingWriter& writer);
  io::RecordingInfo recording_info(const fs::path& out) const;

  BagReader& bag_;
  const BagSummary& sum_;
  ImportConfig c_;
  TopicSelection sel_;
  ImportReport report_;
  TransformTree tree_;
  OdometryTrack odom_, gt_;
  std::vector<std::int64_t> tf_stamps_;
  std::vector<std::optional<LaserScan>> first_scan_;
  std::vector<std::int64_t> primary_stamps_;
  std::optional<CameraInfo> info_;
  std::optional<std::string> image_frame_;
  std::optional<std::string> objects_text_, scene_text_;
  std::vector<std::string> first_errors_;
  RobotModel model_;
  bool with_beams_ = false;
  std::size_t nl_ = 0;
  int next_index_ = 0;
  std::int64_t first_stamp_ = 0, last_stamp_ = 0;
  std::unique_ptr<core::Progress> progress_;
};

// A topic whose schema is not the one the typed decoder reads would decode into garbage: refused
// in one line naming the topic. ROS 1 topics are decoded by the ROS 1 libraries, which check the
// md5sum themselves; a topic without a schema is trusted by its type name.
template <class T>
void Importer::check_schema(std::optional<std::size_t> topic) const {
  if (!topic) return;
  const TopicInfo& t = sum_.topics[*topic];
  if (t.schema.empty() || t.encoding != Encoding::kCdr || t.schema_encoding != "ros2msg") return;
  std::string diff;
  try {
    diff = schema_difference(t.schema, MessageType<T>::definition(), t.type, t.name);
  } catch (const core::Error& e) {
    throw core::Error(
        fmt::format("{}: the bag's schema of {} does not parse: {}", t.name, t.type, e.what()));
  }
  if (!diff.empty())
    throw core::Error(fmt::format("{}: the bag's schema of {} is not the one ctxmap reads ({})",
                                  t.name, t.type, diff));
}

void Importer::check_schemas() const {
  for (const auto& l : sel_.lasers) check_schema<LaserScan>(l.topic);
  if (sel_.image_compressed)
    check_schema<CompressedImage>(sel_.image);
  else
    check_schema<Image>(sel_.image);
  check_schema<CameraInfo>(sel_.camera_info);
  check_schema<Odometry>(sel_.odom);
  check_schema<TfMessage>(sel_.tf);
  check_schema<TfMessage>(sel_.tf_static);
  check_schema<Odometry>(sel_.gt_odom);
  check_schema<StringMessage>(sel_.gt_objects);
  check_schema<StringMessage>(sel_.gt_scene);
  check_schema<Image>(sel_.gt_mask);
  for (const auto& b : sel_.gt_beams) check_schema<LaserScan>(b);
}

void Importer::set_roles() {
  for (std::size_t k = 0; k < nl_; ++k)
    set_role(sel_.lasers[k].topic,
             "laser " + sel_.lasers[k].name + (k == sel_.primary ? " (primary)" : ""));
  set_role(sel_.image, "image");
  set_role(sel_.camera_info, "camera_info");
  set_role(sel_.odom, "odometry");
  set_role(sel_.tf, sel_.odom_from_tf ? "tf (odometry)" : "tf");
  set_role(sel_.tf_static, "tf_static");
  set_role(sel_.gt_odom, "ground-truth poses");
  set_role(sel_.gt_objects, "ground-truth objects");
  set_role(sel_.gt_scene, "ground-truth scene");
  set_role(sel_.gt_mask, "ground-truth masks");
  for (std::size_t k = 0; k < nl_; ++k)
    set_role(sel_.gt_beams[k], "ground-truth beam ids " + sel_.lasers[k].name);
}

void Importer::select() {
  sel_ = select_topics(sum_, c_);
  if (!sel_.errors.empty()) throw core::Error(sel_.errors.front());
  nl_ = sel_.lasers.size();
  check_schemas();
  set_roles();
  std::size_t beams = 0;
  for (std::size_t k = 0; k < nl_; ++k) {
    beams += sel_.gt_beams[k].has_value();
  }
  // Beam ids are all-or-nothing across lasers in a recording.
  with_beams_ = beams == nl_ && nl_ > 0;
  if (beams > 0 && !with_beams_)
    report_.warnings.push_back("ground-truth beam ids exist for some lasers only: not imported");
  report_.selection = sel_.notes;
  report_.skipped = sel_.skipped;
}

void Importer::pass1_message(const MessageView& m) {
  const std::size_t t = m.topic;
  TopicUse& use = use_of(t);
  ++use.messages;
  if (t == sel_.tf_static || t == sel_.tf) {
    const bool is_static = t == sel_.tf_static;
    const auto tf = decode<TfMessage>(m);
    if (!tf) return;
    for (const auto& tr : tf->transforms) {
      std::string error;
      if (!tree_.add(tr, is_static, &error)) {
        if (use.dropped["transforms refused by tf2"]++ == 0)
          report_.warnings.push_back(fmt::format("{}: {}", sum_.topics[t].name, error));
        continue;
      }
      if (!is_static) tf_stamps_.push_back(tr.header.stamp_ns);
    }
    ++use.used;
  } else if (t == sel_.camera_info) {
    if (info_) return;
    if (auto ci = decode<CameraInfo>(m)) info_ = std::move(*ci), ++use.used;
  } else if (t == sel_.odom || t == sel_.gt_odom) {
    const auto o = decode<Odometry>(m);
    if (!o) return;
    const core::Pose2 p = planar(o->pose);
    // The recording's plausibility bound (io::kMaxMagnitude): a NaN or 1e300 pose is not a pose.
    if (!(std::abs(p.x) <= io::kMaxMagnitude && std::abs(p.y) <= io::kMaxMagnitude &&
          std::abs(p.theta) <= io::kMaxMagnitude)) {
      ++use.dropped["non-finite or implausible pose"];
      return;
    }
    (t == sel_.odom ? odom_ : gt_).add(stamp(o->header, m), p);
    ++use.used;
  } else if (t == sel_.gt_objects || t == sel_.gt_scene) {
    auto& text = t == sel_.gt_objects ? objects_text_ : scene_text_;
    if (text) return;
    if (auto s = decode<StringMessage>(m)) text = std::move(s->data), ++use.used;
  } else if (t == sel_.image) {
    if (image_frame_) return;
    if (sel_.image_compressed) {
      if (auto i = decode<CompressedImage>(m)) image_frame_ = i->header.frame_id;
    } else if (auto i = decode<Image>(m)) {
      image_frame_ = i->header.frame_id;
    }
  } else {
    for (std::size_t k = 0; k < nl_; ++k) {
      if (t != sel_.lasers[k].topic || (first_scan_[k] && k != sel_.primary)) continue;
      auto scan = decode<LaserScan>(m);
      if (!scan) return;
      if (k == sel_.primary) primary_stamps_.push_back(stamp(scan->header, m));
      if (!first_scan_[k]) first_scan_[k] = std::move(*scan);
    }
  }
}

void Importer::pass1() {
  std::vector<std::size_t> topics;
  for (auto t : {sel_.tf_static, sel_.tf, sel_.camera_info, sel_.odom, sel_.gt_odom,
                 sel_.gt_objects, sel_.gt_scene, sel_.image})
    if (t) topics.push_back(*t);
  for (const auto& l : sel_.lasers) topics.push_back(l.topic);
  first_scan_.assign(nl_, std::nullopt);
  bag_.read(topics, [&](const MessageView& m) {
    pass1_message(m);
    return true;
  });
  // Pass 2 counts these topics' messages again.
  auto reset = [&](std::size_t topic) {
    TopicUse& u = use_of(topic);
    u.messages = u.used = u.log_time_stamps = 0;
    u.dropped.clear();
  };
  for (std::size_t k = 0; k < nl_; ++k) reset(sel_.lasers[k].topic);
  if (sel_.image) reset(*sel_.image);
}

void Importer::build_odometry_from_tf() {
  std::sort(tf_stamps_.begin(), tf_stamps_.end());
  tf_stamps_.erase(std::unique(tf_stamps_.begin(), tf_stamps_.end()), tf_stamps_.end());
  std::string error;
  for (std::int64_t s : tf_stamps_)
    if (auto t = tree_.lookup(c_.odom_frame, c_.base_frame, s,
                              s == tf_stamps_.front() ? &error : nullptr))
      odom_.add(s, core::to_pose2(*t));
  if (odom_.empty())
    throw core::Error(
        fmt::format("no odometry: /tf never gives {} -> {} ({}); set "
                    "import.odom_frame and import.base_frame, or import.odom_topic",
                    c_.odom_frame, c_.base_frame, error.empty() ? "no dynamic transforms" : error));
  tf_stamps_.clear();
  tf_stamps_.shrink_to_fit();
}

void Importer::build_model() {
  std::vector<LaserInput> lasers;
  for (std::size_t k = 0; k < nl_; ++k) {
    const std::string& topic = sum_.topics[sel_.lasers[k].topic].name;
    if (!first_scan_[k])
      throw core::Error(fmt::format("laser {}: no decodable scan in the bag", topic));
    lasers.push_back({topic, sel_.lasers[k].name, *first_scan_[k]});
  }
  CameraInput cam;
  if (sel_.image) cam.image_topic = sum_.topics[*sel_.image].name;
  if (sel_.camera_info) cam.info_topic = sum_.topics[*sel_.camera_info].name;
  cam.info = info_;
  cam.image_frame = image_frame_.value_or("");
  if (sel_.camera_info && !info_ && !c_.camera.given())
    throw core::Error(
        fmt::format("CameraInfo {}: no decodable message (give import.camera)", cam.info_topic));
  model_ = build_robot_model(lasers, cam, tree_, c_);
  report_.model = model_.notes;
  if (!sel_.odom_from_tf && odom_.empty())
    throw core::Error(
        fmt::format("odometry {}: no decodable message", sum_.topics[*sel_.odom].name));
}

io::RecordingInfo Importer::recording_info(const fs::path& out) const {
  io::RecordingInfo info;
  info.name = !c_.name.empty()     ? c_.name
              : sum_.files.empty() ? out.filename().string()
                                   : sum_.files.front().stem().string();
  info.base_frame = c_.base_frame;
  info.odom_frame = c_.odom_frame;
  info.calibration = model_.calibration;
  const std::int64_t half = half_median_period_ns(primary_stamps_);
  info.laser_rate_hz = half > 0 ? 0.5e9 / static_cast<double>(half) : 0.0;
  if (sel_.image && sum_.end_ns > sum_.start_ns)
    info.camera_rate_hz =
        static_cast<double>(std::max<std::uint64_t>(sum_.topics[*sel_.image].message_count, 1) -
                            1) /
        (static_cast<double>(sum_.end_ns - sum_.start_ns) * 1e-9);
  info.scan_format = "binary";
  // Informational (readers go by each file's content): compressed images are kept as they came,
  // nearly always JPEG; raw images are stored lossless.
  info.image_format =
      sel_.image && is_type<CompressedImage>(sum_.topics[*sel_.image].type) ? "jpg" : "png";
  return info;
}

std::optional<Item> Importer::image_item(const MessageView& m, std::int64_t& stamp_ns) {
  TopicUse& use = use_of(m.topic);
  const std::string& topic = sum_.topics[m.topic].name;
  const auto& cam = model_.calibration.camera;
  Item item;
  int w = 0, h = 0;
  try {
    if (sel_.image_compressed) {
      auto ci = decode<CompressedImage>(m);
      if (!ci) return std::nullopt;
      stamp_ns = stamp(ci->header, m);
      ConvertedImage conv = convert_compressed(*ci);
      item.encoded = std::move(conv.encoded);
      item.image = std::move(conv.bgr);
      w = conv.width, h = conv.height;
    } else {
      auto im = decode<Image>(m);
      if (!im) return std::nullopt;
      stamp_ns = stamp(im->header, m);
      item.image = image_to_bgr(*im);
      w = item.image.cols, h = item.image.rows;
    }
  } catch (const core::Error& e) {
    // A zero-sized or unreadable image: this one is dropped, the rest still imports.
    const std::string why =
        std::string(e.what()).find("zero-sized") != std::string::npos ? "zero-sized" : "unreadable";
    if (use.dropped[why]++ == 0)
      report_.warnings.push_back(
          fmt::format("{}: image at log time {} s: {}", topic, seconds(m.log_time_ns), e.what()));
    return std::nullopt;
  }
  if (w != cam.width || h != cam.height)
    throw core::Error(fmt::format("{}: image at log time {} s is {}x{}, the CameraInfo says {}x{}",
                                  topic, seconds(m.log_time_ns), w, h, cam.width, cam.height));
  return item;
}

bool Importer::pass2_message(const MessageView& m, FrameSync<Item>& sync) {
  const std::size_t t = m.topic;
  TopicUse& use = use_of(t);
  ++use.messages;
  if (t == sel_.image) {
    std::int64_t s = 0;
    if (auto item = image_item(m, s)) sync.add(nl_, s, std::move(*item));
    return true;
  }
  if (t == sel_.gt_mask) {
    auto im = decode<Image>(m);
    if (!im) return true;
    Item item;
    try {
      item.mask = image_to_mono16(*im);
    } catch (const core::Error& e) {
      if (use.dropped["unreadable"]++ == 0)
        report_.warnings.push_back(fmt::format("{}: {}", sum_.topics[t].name, e.what()));
      return true;
    }
    sync.add(nl_ + 1, stamp(im->header, m), std::move(item));
    return true;
  }
  for (std::size_t k = 0; k < nl_; ++k) {
    const bool is_scan = t == sel_.lasers[k].topic;
    if (!is_scan && !(with_beams_ && t == sel_.gt_beams[k])) continue;
    auto scan = decode<LaserScan>(m);
    if (!scan) return true;
    Item item;
    try {
      if (is_scan) {
        item.ranges = model_.lasers[k].apply(scan->ranges);
      } else {
        std::vector<std::uint16_t> ids(scan->intensities.size());
        for (std::size_t i = 0; i < ids.size(); ++i)
          ids[i] = static_cast<std::uint16_t>(std::clamp(scan->intensities[i], 0.0f, 65535.0f));
        item.ids = model_.lasers[k].apply(ids);
      }
    } catch (const core::Error&) {
      ++use.dropped["beam count differs from the first scan"];
      return true;
    }
    const std::int64_t s = stamp(scan->header, m);
    if (!is_scan) {
      sync.add(nl_ + 2 + k, s, std::move(item));
    } else if (k != sel_.primary) {
      sync.add(k, s, std::move(item));
    } else {
      if (progress_) progress_->tick();
      if (!sync.add_frame(s, std::move(item)))
        ++report_.frames_dropped["stamp not after the previous frame's (clock went backwards)"];
    }
    return true;
  }
  return true;
}

void Importer::write_frame(ParallelFrameWriter& writer, FrameSync<Item>::Frame&& f) {
  const auto tol = static_cast<std::int64_t>(c_.odom_extrapolation_s * 1e9);
  const auto pose = odom_.at(f.stamp_ns, tol);
  if (!pose) {
    ++report_.frames_dropped["outside the odometry (beyond import.odom_extrapolation_s)"];
    return;
  }
  io::FrameData fd;
  fd.stamp_ns = f.stamp_ns;
  fd.odom = *pose;
  if (sel_.gt_odom) {
    fd.gt_pose = gt_.at(f.stamp_ns, tol);
    if (!fd.gt_pose) {
      ++report_.frames_dropped["no ground-truth pose at the frame's stamp"];
      return;
    }
  }
  if (with_beams_ && !f.items[nl_ + 2 + sel_.primary]) {
    ++report_.frames_dropped["primary scan without its ground-truth beam ids"];
    return;
  }
  fd.scans.assign(nl_, {});
  if (with_beams_) fd.gt_beams.assign(nl_, {});
  for (std::size_t k = 0; k < nl_; ++k) {
    Item* it = k == sel_.primary ? &f.primary : (f.items[k] ? &*f.items[k] : nullptr);
    if (!it) continue;
    if (with_beams_) {
      auto& ids = f.items[nl_ + 2 + k];
      if (!ids) {
        ++use_of(sel_.lasers[k].topic).dropped["scan without its ground-truth beam ids"];
        continue;
      }
      fd.gt_beams[k] = std::move(ids->ids);
      ++use_of(*sel_.gt_beams[k]).used;
    }
    fd.scans[k] = std::move(it->ranges);
    ++use_of(sel_.lasers[k].topic).used;
  }
  if (auto& im = f.items[nl_]) {
    auto& mask = f.items[nl_ + 1];
    if (sel_.gt_mask && !mask) {
      ++use_of(*sel_.image).dropped["image without its ground-truth mask"];
    } else {
      fd.image = std::move(im->image);
      fd.encoded_image = std::move(im->encoded);
      ++use_of(*sel_.image).used;
      ++report_.images;
      if (mask) fd.gt_mask = std::move(mask->mask), ++use_of(*sel_.gt_mask).used;
    }
  }
  if (next_index_ == 0) first_stamp_ = f.stamp_ns;
  last_stamp_ = f.stamp_ns;
  writer.push(next_index_++, std::move(fd));
}

void Importer::pass2(io::RecordingWriter& recording) {
  ParallelFrameWriter writer(recording, 0);  // all hardware threads
  const std::int64_t half = half_median_period_ns(primary_stamps_);
  const std::int64_t fallback = half > 0 ? half : 50'000'000;
  const auto ns = [](double s) { return static_cast<std::int64_t>(std::llround(s * 1e9)); };
  const std::int64_t laser_tol =
      c_.laser_sync_tolerance_s > 0 ? ns(c_.laser_sync_tolerance_s) : fallback;
  const std::int64_t image_tol =
      c_.image_sync_tolerance_s > 0 ? ns(c_.image_sync_tolerance_s) : fallback;
  std::vector<std::int64_t> tol(nl_ + 2 + nl_, laser_tol);
  tol[nl_] = tol[nl_ + 1] = image_tol;
  const std::int64_t window = std::max(laser_tol, image_tol) + ns(c_.sync_window_s);
  FrameSync<Item> sync(tol, window,
                       [&](FrameSync<Item>::Frame&& f) { write_frame(writer, std::move(f)); });
  std::vector<std::size_t> topics;
  for (std::size_t k = 0; k < nl_; ++k) {
    topics.push_back(sel_.lasers[k].topic);
    if (with_beams_) topics.push_back(*sel_.gt_beams[k]);
  }
  if (sel_.image) topics.push_back(*sel_.image);
  if (sel_.image && sel_.gt_mask) topics.push_back(*sel_.gt_mask);
  progress_ = std::make_unique<core::Progress>("import", primary_stamps_.size(), "scans");
  bag_.read(topics, [&](const MessageView& m) { return pass2_message(m, sync); });
  sync.finish();
  writer.finish();
  progress_->finish();
  const auto count = [&](std::size_t sensor, std::size_t topic) {
    const SyncCounts& s = sync.counts(sensor);
    TopicUse& u = use_of(topic);
    if (s.unmatched) u.dropped["no frame within the sync tolerance"] += s.unmatched;
    if (s.late) u.dropped["late (its frame was already written)"] += s.late;
    if (s.superseded) u.dropped["another message nearer to the same frame"] += s.superseded;
  };
  for (std::size_t k = 0; k < nl_; ++k) {
    if (k != sel_.primary) count(k, sel_.lasers[k].topic);
    if (with_beams_) count(nl_ + 2 + k, *sel_.gt_beams[k]);
  }
  if (sel_.image) count(nl_, *sel_.image);
  if (sel_.image && sel_.gt_mask) count(nl_ + 1, *sel_.gt_mask);
  if (sync.backwards())
    report_.warnings.push_back(fmt::format(
        "{} scans of the primary laser with a stamp not after the previous one (dropped)",
        sync.backwards()));
}

void Importer::write_ground_truth_files(io::RecordingWriter& writer) {
  if (objects_text_) {
    // Parsed by the recording's own reader, so that the objects are validated as on open.
    const fs::path tmp = writer.staging_dir() / io::layout::kGtObjectsYaml;
    {
      std::ofstream f(tmp, std::ios::binary);
      f << *objects_text_;
    }
    try {
      writer.set_objects(io::read_objects_yaml(tmp));
    } catch (const core::Error& e) {
      throw core::Error(
          fmt::format("{}: {}", sum_.topics[*sel_.gt_objects].name,
                      core::format_error(e.message(),
                                         {"objects.yaml", e.location().line, e.location().field})));
    }
  }
  if (scene_text_) writer.write_gt_file("scene.yaml", *scene_text_);
}

ImportReport Importer::run(const fs::path& out, bool overwrite) {
  core::validate(c_, "import");
  std::error_code ec;
  // Refused before the bag is read (the writer checks again when it starts).
  if (!overwrite && fs::exists(fs::symlink_status(out, ec)))
    throw core::Error("output directory already exists (choose another or allow overwriting)",
                      {out.string(), 0, ""});
  report_.recording = out.string();
  report_.storage = to_string(sum_.storage);
  report_.bag = sum_.files.empty() ? "" : sum_.files.front().string();
  select();
  pass1();
  if (sel_.odom_from_tf) build_odometry_from_tf();
  build_model();
  const bool with_gt =
      sel_.gt_odom || sel_.gt_objects || (sel_.image && sel_.gt_mask) || with_beams_;
  report_.ground_truth = with_gt;
  io::RecordingWriter writer(out, recording_info(out), with_gt, overwrite);
  pass2(writer);
  for (const auto& e : first_errors_) report_.warnings.push_back(e);
  for (const auto& w : bag_.warnings()) report_.warnings.push_back(w);
  if (next_index_ == 0)
    throw core::Error(
        fmt::format("nothing usable: no frame could be written ({} primary scans; "
                    "see the odometry and stamps)",
                    primary_stamps_.size()));
  if (with_gt) write_ground_truth_files(writer);
  writer.commit();
  report_.frames = static_cast<std::uint64_t>(next_index_);
  report_.duration_s = static_cast<double>(last_stamp_ - first_stamp_) * 1e-9;
  return report_;
}

}  // namespace

ImportReport import_bag(BagReader& bag, const std::filesystem::path& recording_out,
                        const ImportConfig& config, bool overwrite) {
  Importer importer(bag, config);
  return importer.run(recording_out, overwrite);
}

std::filesystem::path import_report_path(const std::filesystem::path& recording_out) {
  fs::path p = recording_out;
  if (!p.has_filename()) p = p.parent_path();
  return p.parent_path() / (p.filename().string() + ".import_report.json");
}

}  // namespace ctxmap::bag
