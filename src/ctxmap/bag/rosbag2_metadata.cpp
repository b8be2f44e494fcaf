#include "ctxmap/bag/rosbag2_metadata.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <limits>

#include "ctxmap/core/error.hpp"
#include "ctxmap/io/atomic_write.hpp"

namespace ctxmap::bag {

namespace {

constexpr std::int64_t kInt64Max = std::numeric_limits<std::int64_t>::max();

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

// Text from the file inside a one-line message: control characters escaped, long text cut.
std::string one_line(const std::string& s, std::size_t max = 60) {
  std::string out;
  for (std::size_t i = 0; i < s.size() && i < max; ++i) {
    const unsigned char c = static_cast<unsigned char>(s[i]);
    out += c < 0x20 || c == 0x7f ? fmt::format("\\x{:02x}", c) : std::string(1, s[i]);
  }
  return s.size() > max ? out + "..." : out;
}
std::string quote(const std::string& s) {
  return "'" + one_line(s) + "'";
}

// Reads typed values out of the YAML tree; every error carries the file, the line of the node at
// fault (of its parent for a missing key) and the dotted key.
class Reader {
 public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const YAML::Node& node, const std::string& key,
                         const std::string& message) const {
    const YAML::Mark mark = node.Mark();
    const int line = mark.is_null() ? 0 : mark.line + 1;
    std::string field = key;  // keys come from the file too
    for (char& c : field)
      if (static_cast<unsigned char>(c) < 0x20) c = '?';
    throw core::Error(message, {source_, line, field});
  }

  // node[name], or an undefined node when absent. A required key that is absent is an error.
  YAML::Node child(const YAML::Node& map, const std::string& path, const std::string& name,
                   bool required) const {
    if (!map.IsMap()) fail(map, path, "expected a mapping");
    for (const auto& kv : map) {
      if (kv.first.IsScalar() && kv.first.Scalar() == name) return kv.second;
    }
    if (required) fail(map, join(path, name), "missing key");
    return YAML::Node(YAML::NodeType::Undefined);
  }

  std::int64_t integer(const YAML::Node& node, const std::string& key, std::int64_t min,
                       std::int64_t max) const {
    if (!node.IsScalar()) fail(node, key, "expected an integer");
    const std::string& s = node.Scalar();
    std::int64_t value = 0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
    if (ec == std::errc::result_out_of_range)
      fail(
          node, key,
          quote(s) + " is out of range [" + std::to_string(min) + ", " + std::to_string(max) + "]");
    if (ec != std::errc() || end != s.data() + s.size() || s.empty())
      fail(node, key, "expected an integer, got " + quote(s));
    if (value < min || value > max)
      fail(
          node, key,
          quote(s) + " is out of range [" + std::to_string(min) + ", " + std::to_string(max) + "]");
    return value;
  }

  std::uint64_t count(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar()) fail(node, key, "expected a count");
    const std::string& s = node.Scalar();
    std::uint64_t value = 0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
    if (ec != std::errc() || end != s.data() + s.size() || s.empty())
      fail(node, key, "expected a non-negative integer, got " + quote(s));
    return value;
  }

  // A null value (~) reads as "": rosbag2 writes `custom_data: ~` and tools write `key: ~`.
  std::string string(const YAML::Node& node, const std::string& key) const {
    if (node.IsNull()) return "";
    if (!node.IsScalar()) fail(node, key, "expected a string");
    return node.Scalar();
  }

  // {nanoseconds: N} / {nanoseconds_since_epoch: N}, both >= 0 as rosbag2 stores them unsigned.
  std::int64_t nanoseconds(const YAML::Node& map, const std::string& path, const std::string& name,
                           const char* inner) const {
    const YAML::Node node = child(map, path, name, false);
    if (!node.IsDefined()) return 0;
    const std::string key = join(path, name);
    return integer(child(node, key, inner, true), join(key, inner), 0, kInt64Max);
  }

  static std::string join(const std::string& path, const std::string& name) {
    return path.empty() ? name : path + "." + name;
  }

 private:
  std::string source_;
};

Rosbag2TopicMetadata parse_topic(const Reader& r, const YAML::Node& entry, const std::string& key) {
  Rosbag2TopicMetadata t;
  const YAML::Node meta = r.child(entry, key, "topic_metadata", true);
  const std::string mk = key + ".topic_metadata";
  t.name = r.string(r.child(meta, mk, "name", true), mk + ".name");
  if (t.name.empty()) r.fail(meta, mk + ".name", "empty topic name");
  t.type = r.string(r.child(meta, mk, "type", true), mk + ".type");
  const YAML::Node format = r.child(meta, mk, "serialization_format", false);
  t.serialization_format =
      format.IsDefined() ? r.string(format, mk + ".serialization_format") : "cdr";
  const YAML::Node qos = r.child(meta, mk, "offered_qos_profiles", false);
  if (qos.IsDefined() && (qos.IsSequence() || qos.IsMap())) {
    t.offered_qos_profiles = YAML::Dump(qos);  // some tools write the profiles inline
  } else if (qos.IsDefined()) {
    t.offered_qos_profiles = r.string(qos, mk + ".offered_qos_profiles");
  }
  const YAML::Node hash = r.child(meta, mk, "type_description_hash", false);
  if (hash.IsDefined()) t.type_description_hash = r.string(hash, mk + ".type_description_hash");
  const YAML::Node n = r.child(entry, key, "message_count", false);
  if (n.IsDefined()) t.message_count = r.count(n, key + ".message_count");
  return t;
}

Rosbag2FileInfo parse_file(const Reader& r, const YAML::Node& entry, const std::string& key) {
  Rosbag2FileInfo f;
  f.path = r.string(r.child(entry, key, "path", true), key + ".path");
  if (f.path.empty()) r.fail(entry, key + ".path", "empty path");
  f.starting_time_ns = r.nanoseconds(entry, key, "starting_time", "nanoseconds_since_epoch");
  f.duration_ns = r.nanoseconds(entry, key, "duration", "nanoseconds");
  const YAML::Node n = r.child(entry, key, "message_count", false);
  if (n.IsDefined()) f.message_count = r.count(n, key + ".message_count");
  return f;
}

// Calls each(entry, "key[i]") for a sequence; an absent or null key is an empty sequence.
template <class F>
void for_each_entry(const Reader& r, const YAML::Node& info, const std::string& key, bool required,
                    F&& each) {
  const std::string path = "rosbag2_bagfile_information." + key;
  const YAML::Node seq = r.child(info, "rosbag2_bagfile_information", key, required);
  if (!seq.IsDefined() || seq.IsNull()) return;
  if (!seq.IsSequence()) r.fail(seq, path, "expected a list");
  std::size_t i = 0;
  for (const auto& entry : seq) each(entry, path + "[" + std::to_string(i++) + "]");
}

void parse_compression(const Reader& r, const YAML::Node& info, Rosbag2Metadata& m) {
  const std::string root = "rosbag2_bagfile_information";
  const YAML::Node format = r.child(info, root, "compression_format", false);
  const YAML::Node mode = r.child(info, root, "compression_mode", false);
  if (mode.IsDefined()) m.compression_mode = r.string(mode, root + ".compression_mode");
  if (format.IsDefined()) m.compression_format = r.string(format, root + ".compression_format");
  const std::string lmode = lower(m.compression_mode);
  if (lmode != "" && lmode != "none" && lmode != "message" && lmode != "file")
    r.fail(mode, root + ".compression_mode",
           "unknown compression mode " + quote(m.compression_mode) + " (none, message or file)");
  if (lmode == "message" || lmode == "file") {
    if (lower(m.compression_format) != "zstd")
      r.fail(format.IsDefined() ? format : info, root + ".compression_format",
             "unsupported compression format " + quote(m.compression_format) +
                 " (rosbag2 compresses with zstd)");
  }
}

void parse_info(const Reader& r, const YAML::Node& info, Rosbag2Metadata& m) {
  const std::string root = "rosbag2_bagfile_information";
  m.version = static_cast<int>(r.integer(r.child(info, root, "version", true), root + ".version", 1,
                                         kRosbag2MaxMetadataVersion));
  const YAML::Node storage = r.child(info, root, "storage_identifier", true);
  m.storage_identifier = r.string(storage, root + ".storage_identifier");
  if (m.storage_identifier != "sqlite3" && m.storage_identifier != "mcap")
    r.fail(storage, root + ".storage_identifier",
           "unsupported storage " + quote(m.storage_identifier) + " (sqlite3 or mcap)");
  m.duration_ns = r.nanoseconds(info, root, "duration", "nanoseconds");
  m.starting_time_ns = r.nanoseconds(info, root, "starting_time", "nanoseconds_since_epoch");
  const YAML::Node count = r.child(info, root, "message_count", false);
  if (count.IsDefined()) m.message_count = r.count(count, root + ".message_count");
  for_each_entry(
      r, info, "topics_with_message_count", false,
      [&](const YAML::Node& e, const std::string& k) { m.topics.push_back(parse_topic(r, e, k)); });
  parse_compression(r, info, m);
  for_each_entry(r, info, "relative_file_paths", true,
                 [&](const YAML::Node& e, const std::string& k) {
                   m.relative_file_paths.push_back(r.string(e, k));
                   if (m.relative_file_paths.back().empty()) r.fail(e, k, "empty path");
                 });
  for_each_entry(r, info, "files", false, [&](const YAML::Node& e, const std::string& k) {
    m.files.push_back(parse_file(r, e, k));
  });
  const YAML::Node custom = r.child(info, root, "custom_data", false);
  if (custom.IsDefined() && !custom.IsNull()) {
    if (!custom.IsMap()) r.fail(custom, root + ".custom_data", "expected a mapping");
    for (const auto& kv : custom) {
      const std::string key = r.string(kv.first, root + ".custom_data");
      m.custom_data[key] = r.string(kv.second, root + ".custom_data." + key);
    }
  }
  const YAML::Node distro = r.child(info, root, "ros_distro", false);
  if (distro.IsDefined()) m.ros_distro = r.string(distro, root + ".ros_distro");
}

}  // namespace

Rosbag2Metadata parse_rosbag2_metadata(const std::string& text, const std::string& source) {
  const Reader r(source);
  YAML::Node doc;
  try {
    doc = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw core::Error("YAML: " + one_line(e.msg, 200),
                      {source, e.mark.is_null() ? 0 : e.mark.line + 1, ""});
  }
  Rosbag2Metadata m;
  try {
    if (!doc.IsMap()) r.fail(doc, "", "expected a mapping with rosbag2_bagfile_information");
    parse_info(r, r.child(doc, "", "rosbag2_bagfile_information", true), m);
  } catch (const YAML::Exception& e) {
    // The tree walk above checks node types first; this only keeps a yaml-cpp surprise one line.
    throw core::Error("YAML: " + one_line(e.msg, 200),
                      {source, e.mark.is_null() ? 0 : e.mark.line + 1, ""});
  }
  return m;
}

Rosbag2Metadata read_rosbag2_metadata(const std::filesystem::path& file) {
  return parse_rosbag2_metadata(io::read_file(file), file.string());
}

std::string format_rosbag2_metadata(const Rosbag2Metadata& m, bool root_key) {
  YAML::Node info;
  info["version"] = kRosbag2MetadataVersion;
  info["storage_identifier"] = m.storage_identifier;
  info["duration"]["nanoseconds"] = m.duration_ns;
  info["starting_time"]["nanoseconds_since_epoch"] = m.starting_time_ns;
  info["message_count"] = m.message_count;
  YAML::Node topics(YAML::NodeType::Sequence);
  for (const auto& t : m.topics) {
    YAML::Node entry;
    entry["topic_metadata"]["name"] = t.name;
    entry["topic_metadata"]["type"] = t.type;
    entry["topic_metadata"]["serialization_format"] = t.serialization_format;
    entry["topic_metadata"]["offered_qos_profiles"] = t.offered_qos_profiles;
    entry["topic_metadata"]["type_description_hash"] = t.type_description_hash;
    entry["message_count"] = t.message_count;
    topics.push_back(entry);
  }
  info["topics_with_message_count"] = topics;
  info["compression_format"] = m.compression_format;
  info["compression_mode"] = m.compression_mode;
  YAML::Node paths(YAML::NodeType::Sequence);
  for (const auto& p : m.relative_file_paths) paths.push_back(p);
  info["relative_file_paths"] = paths;
  YAML::Node files(YAML::NodeType::Sequence);
  for (const auto& f : m.files) {
    YAML::Node entry;
    entry["path"] = f.path;
    entry["starting_time"]["nanoseconds_since_epoch"] = f.starting_time_ns;
    entry["duration"]["nanoseconds"] = f.duration_ns;
    entry["message_count"] = f.message_count;
    files.push_back(entry);
  }
  info["files"] = files;
  YAML::Node custom(YAML::NodeType::Null);
  for (const auto& [k, v] : m.custom_data) custom[k] = v;
  info["custom_data"] = custom;
  info["ros_distro"] = m.ros_distro;
  YAML::Node doc;
  doc["rosbag2_bagfile_information"] = info;
  YAML::Emitter out;
  out << (root_key ? doc : info);
  return std::string(out.c_str()) + "\n";
}

}  // namespace ctxmap::bag
