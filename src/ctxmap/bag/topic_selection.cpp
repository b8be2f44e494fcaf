#include "ctxmap/bag/topic_selection.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <set>

#include "ctxmap/bag/conventions.hpp"
#include "ctxmap/bag/message_types.hpp"

namespace ctxmap::bag {
namespace {

namespace cv = conventions;

bool is_ground_truth(const std::string& topic) {
  return topic.rfind("/ground_truth/", 0) == 0;
}

bool decodable(const TopicInfo& t) {
  return t.message_encoding == "cdr" || t.message_encoding == "ros1";
}

std::optional<std::size_t> find_topic(const BagSummary& bag, std::string_view name) {
  for (std::size_t i = 0; i < bag.topics.size(); ++i)
    if (bag.topics[i].name == name) return i;
  return std::nullopt;
}

template <class... T>
bool is_any(const std::string& type) {
  return (is_type<T>(type) || ...);
}

// Sensor topics of the given types, ground truth excluded.
template <class... T>
std::vector<std::size_t> candidates(const BagSummary& bag) {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < bag.topics.size(); ++i)
    if (is_any<T...>(bag.topics[i].type) && !is_ground_truth(bag.topics[i].name) &&
        decodable(bag.topics[i]))
      out.push_back(i);
  return out;
}

std::string list_names(const BagSummary& bag, const std::vector<std::size_t>& topics) {
  std::string s;
  for (std::size_t i : topics) s += (s.empty() ? "" : ", ") + bag.topics[i].name;
  return s;
}

// A configured topic: present, of an accepted type, decodable.
template <class... T>
std::optional<std::size_t> configured(const BagSummary& bag, const std::string& name,
                                      const std::string& key, const std::string& what,
                                      TopicSelection& sel) {
  const auto i = find_topic(bag, name);
  if (!i) {
    sel.errors.push_back(fmt::format("{} = {}: the bag has no such topic", key, name));
    return std::nullopt;
  }
  if (!is_any<T...>(bag.topics[*i].type)) {
    sel.errors.push_back(
        fmt::format("{} = {}: type {} is not {}", key, name, bag.topics[*i].type, what));
    return std::nullopt;
  }
  if (!decodable(bag.topics[*i])) {
    sel.errors.push_back(fmt::format("{} = {}: message encoding '{}' is neither cdr nor ros1", key,
                                     name, bag.topics[*i].message_encoding));
    return std::nullopt;
  }
  return i;
}

// One of several candidates by preferred names, else an error naming the key that picks one.
std::optional<std::size_t> pick(const BagSummary& bag, const std::vector<std::size_t>& found,
                                const std::vector<std::string>& preferred, const std::string& role,
                                const std::string& key, TopicSelection& sel, std::string& why) {
  if (found.size() == 1) {
    why = "the only candidate";
    return found[0];
  }
  for (const auto& p : preferred)
    for (std::size_t i : found)
      if (bag.topics[i].name == p) {
        why = fmt::format("preferred name among {}", list_names(bag, found));
        return i;
      }
  sel.errors.push_back(
      fmt::format("several {} topics ({}): pick one with {}", role, list_names(bag, found), key));
  return std::nullopt;
}

void select_lasers(const BagSummary& bag, const ImportConfig& c, TopicSelection& sel) {
  std::vector<std::size_t> topics;
  if (!c.laser_topics.empty()) {
    for (const auto& name : c.laser_topics)
      if (auto i = configured<LaserScan>(bag, name, "import.laser_topics", "LaserScan", sel))
        topics.push_back(*i);
    if (topics.size() == c.laser_topics.size())
      sel.notes.push_back(
          fmt::format("lasers: {} (import.laser_topics, primary first)", list_names(bag, topics)));
  } else {
    const auto found = candidates<LaserScan>(bag);
    if (found.empty()) {
      sel.errors.push_back(
          "the bag has no sensor_msgs/LaserScan topic (a recording needs a laser; name one with "
          "import.laser_topics)");
      return;
    }
    // Several lasers are taken together only when each is named /<laser>/scan, as ctxmap
    // export-bag and most multi-laser drivers name them; anything else (/scan beside
    // /scan_filtered) may be one laser twice and needs import.laser_topics.
    bool all_conventional = true;
    for (std::size_t i : found) {
      const std::string& n = bag.topics[i].name;
      const std::string name = laser_name_from_topic(n);
      if (cv::laser_topic(name) != n || name.find('/') != std::string::npos)
        all_conventional = false;
    }
    if (found.size() > 1 && !all_conventional) {
      sel.errors.push_back(
          fmt::format("several LaserScan topics ({}): list the ones to import, primary first, "
                      "with import.laser_topics",
                      list_names(bag, found)));
      return;
    }
    topics = found;
    // The primary laser (the frame clock) is the one with the most scans; ties: bag order.
    std::size_t best = 0;
    for (std::size_t k = 1; k < topics.size(); ++k)
      if (bag.topics[topics[k]].message_count > bag.topics[topics[best]].message_count) best = k;
    sel.primary = best;
    sel.notes.push_back(
        fmt::format("lasers: {} ({}), primary {} (most scans)", list_names(bag, topics),
                    found.size() == 1 ? "the only LaserScan topic" : "every /<laser>/scan topic",
                    bag.topics[topics[best]].name));
  }
  std::set<std::string> names;
  for (std::size_t k = 0; k < topics.size(); ++k) {
    SelectedLaser l;
    l.topic = topics[k];
    l.name = k < c.laser_names.size() && c.laser_names.size() == topics.size()
                 ? c.laser_names[k]
                 : laser_name_from_topic(bag.topics[topics[k]].name);
    if (!names.insert(l.name).second)
      sel.errors.push_back(
          fmt::format("two lasers would both be named '{}': name them with "
                      "import.laser_names",
                      l.name));
    sel.lasers.push_back(l);
  }
}

void select_camera(const BagSummary& bag, const ImportConfig& c, TopicSelection& sel) {
  std::string why = "import.image_topic";
  if (!c.image_topic.empty()) {
    sel.image = configured<Image, CompressedImage>(bag, c.image_topic, "import.image_topic",
                                                   "Image or CompressedImage", sel);
  } else {
    auto found = candidates<Image, CompressedImage>(bag);
    // A raw image and its image_transport /compressed twin are one camera: the raw is lossless.
    std::vector<std::size_t> cameras;
    for (std::size_t i : found) {
      const std::string& n = bag.topics[i].name;
      const bool twin =
          n.size() > 11 && n.compare(n.size() - 11, 11, "/compressed") == 0 &&
          find_topic(bag, n.substr(0, n.size() - 11)).has_value() &&
          std::count(found.begin(), found.end(), *find_topic(bag, n.substr(0, n.size() - 11)));
      if (!twin) cameras.push_back(i);
    }
    if (cameras.empty()) {
      sel.notes.push_back("image: none (no Image or CompressedImage topic): frames without images");
    } else {
      sel.image =
          pick(bag, cameras, {std::string(cv::kCameraImage), std::string(cv::kCameraCompressed)},
               "camera image", "import.image_topic", sel, why);
      if (cameras.size() < found.size()) why += "; raw preferred over its /compressed twin";
    }
  }
  if (sel.image) {
    sel.image_compressed = is_type<CompressedImage>(bag.topics[*sel.image].type);
    sel.notes.push_back(fmt::format("image: {} ({})", bag.topics[*sel.image].name, why));
  }

  why = "import.camera_info_topic";
  if (!c.camera_info_topic.empty()) {
    sel.camera_info = configured<CameraInfo>(bag, c.camera_info_topic, "import.camera_info_topic",
                                             "CameraInfo", sel);
  } else {
    const auto found = candidates<CameraInfo>(bag);
    if (found.empty()) {
      if (sel.image)
        sel.notes.push_back("camera_info: none (intrinsics must come from import.camera)");
      return;
    }
    std::vector<std::string> preferred;
    if (sel.image) {  // the image's namespace: /cam/image_raw[/compressed] -> /cam/camera_info
      std::string ns = bag.topics[*sel.image].name;
      if (sel.image_compressed && ns.size() > 11) ns = ns.substr(0, ns.size() - 11);
      preferred.push_back(ns.substr(0, ns.rfind('/')) + "/camera_info");
    }
    preferred.emplace_back(cv::kCameraInfo);
    sel.camera_info =
        pick(bag, found, preferred, "CameraInfo", "import.camera_info_topic", sel, why);
  }
  if (sel.camera_info)
    sel.notes.push_back(
        fmt::format("camera_info: {} ({})", bag.topics[*sel.camera_info].name, why));
}

void select_odometry(const BagSummary& bag, const ImportConfig& c, TopicSelection& sel) {
  if (c.odom_topic == std::string(cv::kTf)) {
    sel.odom_from_tf = true;
    if (!sel.tf) sel.errors.push_back("import.odom_topic = /tf: the bag has no /tf topic");
    sel.notes.push_back(
        fmt::format("odometry: /tf {} -> {} (import.odom_topic)", c.odom_frame, c.base_frame));
    return;
  }
  std::string why = "import.odom_topic";
  if (!c.odom_topic.empty()) {
    sel.odom = configured<Odometry>(bag, c.odom_topic, "import.odom_topic", "Odometry", sel);
  } else {
    const auto found = candidates<Odometry>(bag);
    if (found.empty()) {
      if (sel.tf) {
        sel.odom_from_tf = true;
        sel.notes.push_back(fmt::format("odometry: /tf {} -> {} (no nav_msgs/Odometry topic)",
                                        c.odom_frame, c.base_frame));
      } else {
        sel.errors.push_back(
            "no odometry: the bag has neither a nav_msgs/Odometry topic nor /tf (name one with "
            "import.odom_topic)");
      }
      return;
    }
    sel.odom =
        pick(bag, found, {std::string(cv::kOdom)}, "Odometry", "import.odom_topic", sel, why);
  }
  if (sel.odom)
    sel.notes.push_back(fmt::format("odometry: {} ({})", bag.topics[*sel.odom].name, why));
}

template <class T>
std::optional<std::size_t> typed(const BagSummary& bag, std::string_view name) {
  const auto i = find_topic(bag, name);
  if (i && is_type<T>(bag.topics[*i].type) && decodable(bag.topics[*i])) return i;
  return std::nullopt;
}

void select_ground_truth(const BagSummary& bag, const ImportConfig& c, TopicSelection& sel) {
  sel.gt_beams.assign(sel.lasers.size(), std::nullopt);
  if (!c.ground_truth) return;
  sel.gt_odom = typed<Odometry>(bag, cv::kGtOdom);
  sel.gt_objects = typed<StringMessage>(bag, cv::kGtObjects);
  sel.gt_scene = typed<StringMessage>(bag, cv::kGtScene);
  if (sel.image) sel.gt_mask = typed<Image>(bag, cv::kGtMask);
  for (std::size_t k = 0; k < sel.lasers.size(); ++k) {
    const std::string laser = laser_name_from_topic(bag.topics[sel.lasers[k].topic].name);
    sel.gt_beams[k] = typed<LaserScan>(bag, cv::gt_beams_topic(laser));
  }
  std::vector<std::size_t> gt;
  for (auto t : {sel.gt_odom, sel.gt_objects, sel.gt_scene, sel.gt_mask})
    if (t) gt.push_back(*t);
  for (auto t : sel.gt_beams)
    if (t) gt.push_back(*t);
  if (!gt.empty()) sel.notes.push_back("ground truth: " + list_names(bag, gt));
}

void list_skipped(const BagSummary& bag, TopicSelection& sel) {
  std::set<std::size_t> used;
  for (const auto& l : sel.lasers) used.insert(l.topic);
  for (auto t : {sel.image, sel.camera_info, sel.odom, sel.tf, sel.tf_static, sel.gt_odom,
                 sel.gt_objects, sel.gt_scene, sel.gt_mask})
    if (t) used.insert(*t);
  for (auto t : sel.gt_beams)
    if (t) used.insert(*t);
  for (std::size_t i = 0; i < bag.topics.size(); ++i) {
    if (used.count(i)) continue;
    const TopicInfo& t = bag.topics[i];
    const bool known =
        is_any<LaserScan, Image, CompressedImage, CameraInfo, Odometry, TfMessage, StringMessage>(
            t.type);
    std::string why = known ? "not selected" : "type not read by ctxmap";
    if (known && !decodable(t)) why = "message encoding '" + t.message_encoding + "' not read";
    sel.skipped.push_back(fmt::format("{} ({}): {}", t.name, t.type, why));
  }
}

}  // namespace

std::string laser_name_from_topic(const std::string& topic) {
  std::string s = topic;
  while (!s.empty() && s.front() == '/') s.erase(s.begin());
  if (s.size() > 5 && s.compare(s.size() - 5, 5, "/scan") == 0) s.resize(s.size() - 5);
  std::string out;
  for (char ch : s) {
    const bool ok =
        std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-' || ch == '.';
    out += ok ? ch : '_';
  }
  while (!out.empty() && out.front() == '.') out.erase(out.begin());
  return out.empty() ? "laser" : out;
}

TopicSelection select_topics(const BagSummary& bag, const ImportConfig& config) {
  TopicSelection sel;
  sel.tf = typed<TfMessage>(bag, cv::kTf);
  sel.tf_static = typed<TfMessage>(bag, cv::kTfStatic);
  select_lasers(bag, config, sel);
  select_camera(bag, config, sel);
  select_odometry(bag, config, sel);
  select_ground_truth(bag, config, sel);
  if (sel.tf_static)
    sel.notes.push_back("robot model: /tf_static");
  else
    sel.notes.push_back("robot model: no /tf_static (extrinsics from import.extrinsics)");
  list_skipped(bag, sel);
  return sel;
}

}  // namespace ctxmap::bag
