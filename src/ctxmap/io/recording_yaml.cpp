#include "ctxmap/io/recording_yaml.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <map>
#include <set>
#include <utility>

#include "ctxmap/core/config_fields.hpp"
#include "ctxmap/io/csv.hpp"

namespace ctxmap::io {

namespace {

// ---- Schema: the file layout, one struct per YAML mapping. -----------------------------------

struct YFrames {
  std::string base = "base_link";
  std::string odom = "odom";
};
template <class V>
void visit_fields(V& v, YFrames& c) {
  v.field("base", c.base, "robot body frame (REP-105 base_link)");
  v.field("odom", c.odom, "odometry frame (REP-105 odom)");
}

struct YUnits {
  std::string length = "m", angle = "rad", time = "ns";
};
template <class V>
void visit_fields(V& v, YUnits& c) {
  // Fixed by the format; the keys exist so a file states its units and a converter that assumed
  // degrees or seconds fails loudly instead of producing a silently wrong map.
  v.choice("length", c.length, {"m"}, "always metres");
  v.choice("angle", c.angle, {"rad"}, "always radians");
  v.choice("time", c.time, {"ns"}, "always nanoseconds");
}

struct YRates {
  double laser_hz = 0.0, camera_hz = 0.0;
};
template <class V>
void visit_fields(V& v, YRates& c) {
  v.field("laser_hz", c.laser_hz, "nominal laser rate [Hz], informational");
  v.field("camera_hz", c.camera_hz, "nominal camera rate [Hz], informational");
}

struct YStorage {
  std::string scans = "binary", images = "jpg";
  int jpeg_quality = 92;
};
template <class V>
void visit_fields(V& v, YStorage& c) {
  v.choice("scans", c.scans, {"binary", "csv"}, "how scans were written");
  v.choice("images", c.images, {"jpg", "png"}, "how images were written");
  v.field("jpeg_quality", c.jpeg_quality, "JPEG quality used by the writer, informational");
}

struct YDistortion {
  double k1 = 0, k2 = 0, p1 = 0, p2 = 0, k3 = 0, k4 = 0, k5 = 0, k6 = 0;
};
template <class V>
void visit_fields(V& v, YDistortion& c) {
  v.field("k1", c.k1, "radial");
  v.field("k2", c.k2, "radial");
  v.field("p1", c.p1, "tangential");
  v.field("p2", c.p2, "tangential");
  v.field("k3", c.k3, "radial");
  v.field("k4", c.k4, "rational denominator (format_version 2)");
  v.field("k5", c.k5, "rational denominator (format_version 2)");
  v.field("k6", c.k6, "rational denominator (format_version 2)");
}

struct YCamera {
  std::string name = "camera";
  int width = 0, height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;
  YDistortion distortion;
  core::XyzRpy base_to_camera;
};
template <class V>
void visit_fields(V& v, YCamera& c) {
  v.field("name", c.name, "camera name");
  v.required("width", c.width, "[px]");
  v.required("height", c.height, "[px]");
  v.required("fx", c.fx, "[px]");
  v.required("fy", c.fy, "[px]");
  v.required("cx", c.cx, "[px], pixel centres at integer coordinates");
  v.required("cy", c.cy, "[px]");
  v.section("distortion", c.distortion, "plumb_bob or rational_polynomial coefficients");
  v.required("base_to_camera", c.base_to_camera, "camera body frame in base_link");
}

struct YLaser {
  std::string name;
  core::XyzRpy base_to_laser;
  double angle_min = 0, angle_max = 0, angle_increment = 0, range_min = 0, range_max = 0;
};
template <class V>
void visit_fields(V& v, YLaser& c) {
  v.required("name", c.name, "laser name");
  v.required("base_to_laser", c.base_to_laser, "laser frame in base_link");
  v.required("angle_min", c.angle_min, "[rad]");
  v.required("angle_max", c.angle_max, "[rad]");
  v.required("angle_increment", c.angle_increment, "[rad]");
  v.required("range_min", c.range_min, "[m]");
  v.required("range_max", c.range_max, "[m]");
}

struct YCalibration {
  YCamera camera;
  std::vector<YLaser> lasers;
};
template <class V>
void visit_fields(V& v, YCalibration& c) {
  v.required("camera", c.camera, "the camera");
  v.required("lasers", c.lasers, "the laser scanners");
}

struct YRecording {
  std::string format;
  int format_version = 0;
  std::string name;
  YFrames frames;
  YUnits units;
  YRates rates;
  YStorage storage;
  YCalibration calibration;
};
template <class V>
void visit_fields(V& v, YRecording& c) {
  v.required("format", c.format, "always ctxmap-recording");
  v.required("format_version", c.format_version, "format version");
  v.field("name", c.name, "recording name");
  v.section("frames", c.frames, "frame names");
  v.section("units", c.units, "units");
  v.section("rates", c.rates, "nominal sensor rates");
  v.section("storage", c.storage, "storage formats");
  v.required("calibration", c.calibration, "sensor calibration");
}

struct YPose2 {
  double x = 0, y = 0, theta = 0;
};
template <class V>
void visit_fields(V& v, YPose2& c) {
  v.field("x", c.x, "[m]");
  v.field("y", c.y, "[m]");
  v.field("theta", c.theta, "[rad]");
}

struct YBox {
  std::array<double, 3> center{}, size{};
  double yaw = 0;
};
template <class V>
void visit_fields(V& v, YBox& c) {
  v.required("center", c.center, "[m] world frame");
  v.required("size", c.size, "[m] full extents");
  v.field("yaw", c.yaw, "[rad]");
}

struct YObject {
  int id = 0;
  std::string name, class_name, movability = "unknown";
  std::vector<std::string> aliases;
  int carrier = 0;
  YPose2 pose;
  YBox box;
  std::vector<std::array<double, 2>> footprint;
};
template <class V>
void visit_fields(V& v, YObject& c) {
  v.required("id", c.id, "instance id 1..65535");
  v.field("name", c.name, "instance name");
  v.required("class", c.class_name, "class name");
  v.field("movability", c.movability, "unknown|immovable|movable|mobile");
  v.list("aliases", c.aliases, "other accepted class names");
  v.field("carrier", c.carrier, "id of the object it stands on, 0 = floor");
  v.required("pose", c.pose, "object frame in the world");
  v.required("box", c.box, "oriented bounding box");
  v.list("footprint", c.footprint, "convex polygon, counter-clockwise, world frame");
}

struct YObjects {
  std::vector<YObject> objects;
};
template <class V>
void visit_fields(V& v, YObjects& c) {
  v.required("objects", c.objects, "object instances");
}

// ---- Locating a dotted field path in the parsed document, for validation errors. -------------

int mark_line(const YAML::Node& node) {
  return node.Mark().is_null() ? 0 : node.Mark().line + 1;
}

// Best effort: the line of the deepest node of the path that exists (yaml-cpp nodes are only
// copy-constructed here, never assigned, since assigning a missing-key node throws).
// k4..k6 arrived with format_version 2: in a version 1 file they are errors, even when zero, so a
// converter that writes them without the version bump is told so instead of being half-read.
// Called after the schema check, so the sections are maps where present.
void refuse_rational_keys(const YAML::Node& root, const std::string& file) {
  // const nodes throughout: a missing key then reads as absent instead of throwing.
  const YAML::Node calibration = root["calibration"];
  if (!calibration.IsMap()) return;
  const YAML::Node camera = calibration["camera"];
  if (!camera.IsMap()) return;
  const YAML::Node distortion = camera["distortion"];
  if (!distortion.IsMap()) return;
  for (const char* key : {"k4", "k5", "k6"})
    if (const YAML::Node node = distortion[key])
      core::YamlReader::fail(node, file, std::string("calibration.camera.distortion.") + key,
                             std::string(key) +
                                 " (rational_polynomial) needs format_version 2; this file is "
                                 "format_version 1");
}

int line_of(const YAML::Node& root, const std::string& path) {
  std::vector<YAML::Node> chain{root};
  int line = mark_line(root);
  std::size_t i = 0;
  while (i < path.size()) {
    const YAML::Node& cur = chain.back();
    if (path[i] == '.') {
      ++i;
      continue;
    }
    if (path[i] == '[') {
      const std::size_t close = path.find(']', i);
      if (close == std::string::npos) break;
      const auto idx = parse_int(path.substr(i + 1, close - i - 1));
      if (!idx || *idx < 0 || !cur.IsSequence() || static_cast<std::size_t>(*idx) >= cur.size())
        break;
      YAML::Node next = cur[static_cast<std::size_t>(*idx)];
      chain.push_back(next);
      i = close + 1;
    } else {
      const std::size_t end = std::min(path.find_first_of(".[", i), path.size());
      if (!cur.IsMap()) break;
      YAML::Node next = cur[path.substr(i, end - i)];
      chain.push_back(next);
      i = end;
    }
    if (!chain.back().IsDefined()) break;
    line = mark_line(chain.back());
  }
  return line;
}

// ---- Writing: hand-rolled so the bytes are fixed (key order, number format, quoting). --------

bool is_plain_safe(const std::string& s) {
  if (s.empty()) return false;
  if (!(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.' ||
          c == '/'))
      return false;
  std::string lower;
  for (char c : s) lower += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  // Words YAML would read as null or a boolean.
  static const std::set<std::string> reserved = {"null", "true", "false", "yes", "no",
                                                 "on",   "off",  "y",     "n"};
  return !reserved.count(lower);
}

std::string ystr(const std::string& s) {
  if (is_plain_safe(s)) return s;
  std::string out = "\"";
  for (unsigned char c : s) {
    if (c == '"')
      out += "\\\"";
    else if (c == '\\')
      out += "\\\\";
    else if (c < 0x20 || c == 0x7f)
      out += fmt::format("\\x{:02x}", c);
    else
      out += static_cast<char>(c);
  }
  return out + "\"";
}

std::string ynum(double v) {
  return format_double(v);
}

std::string yxyzrpy(const core::XyzRpy& p) {
  return fmt::format("{{x: {}, y: {}, z: {}, roll: {}, pitch: {}, yaw: {}}}", ynum(p.x), ynum(p.y),
                     ynum(p.z), ynum(p.roll), ynum(p.pitch), ynum(p.yaw));
}

}  // namespace

bool is_valid_laser_name(const std::string& name) {
  if (name.empty() || name[0] == '.') return false;
  for (char c : name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.'))
      return false;
  return true;
}

namespace {

// Every calibration number within kMaxMagnitude: the reader already rejects NaN and inf, and a
// 1e300 would pass every sign check and overflow the stages' arithmetic.
void check_magnitudes(const core::Calibration& cal, const FieldFailure& fail) {
  auto bounded = [&](const std::string& field, double v) {
    if (!(std::abs(v) <= kMaxMagnitude))
      fail(field, fmt::format("{} is beyond the plausible magnitude {:g} (kMaxMagnitude, see "
                              "docs/recording-format.md)",
                              format_double(v), kMaxMagnitude));
  };
  auto pose = [&](const std::string& p, const core::XyzRpy& e) {
    bounded(p + ".x", e.x);
    bounded(p + ".y", e.y);
    bounded(p + ".z", e.z);
    bounded(p + ".roll", e.roll);
    bounded(p + ".pitch", e.pitch);
    bounded(p + ".yaw", e.yaw);
  };
  const auto& cam = cal.camera;
  const std::string c = "calibration.camera";
  bounded(c + ".fx", cam.fx);
  bounded(c + ".fy", cam.fy);
  bounded(c + ".cx", cam.cx);
  bounded(c + ".cy", cam.cy);
  const auto& d = cam.distortion;
  for (const auto& [key, v] :
       {std::pair{"k1", d.k1}, std::pair{"k2", d.k2}, std::pair{"p1", d.p1}, std::pair{"p2", d.p2},
        std::pair{"k3", d.k3}, std::pair{"k4", d.k4}, std::pair{"k5", d.k5}, std::pair{"k6", d.k6}})
    bounded(c + ".distortion." + key, v);
  pose(c + ".base_to_camera", cal.base_to_camera);
  for (std::size_t i = 0; i < cal.lasers.size(); ++i) {
    const auto& l = cal.lasers[i];
    const std::string p = fmt::format("calibration.lasers[{}]", i);
    pose(p + ".base_to_laser", l.extrinsics);
    bounded(p + ".range_min", l.range_min);
    bounded(p + ".range_max", l.range_max);
    // One turn either way covers every scanner; beyond it the beam count would overflow.
    for (const auto& [key, v] :
         {std::pair{"angle_min", l.angle_min}, std::pair{"angle_max", l.angle_max},
          std::pair{"angle_increment", l.angle_increment}})
      if (!(std::abs(v) <= kMaxScanAngle))
        fail(p + "." + key,
             fmt::format("{} is not within one turn (|angle| <= 2 pi)", format_double(v)));
    if (l.angle_increment > 0 && (l.angle_max - l.angle_min) / l.angle_increment > kMaxBeams)
      fail(p + ".angle_increment",
           fmt::format("gives more than {} beams (is it in radians?)", kMaxBeams));
  }
}

}  // namespace

void validate_recording_info(const RecordingInfo& info, const FieldFailure& fail) {
  if (info.scan_format != "binary" && info.scan_format != "csv")
    fail("storage.scans", "'" + info.scan_format + "' is not one of: binary, csv");
  if (info.image_format != "jpg" && info.image_format != "png")
    fail("storage.images", "'" + info.image_format + "' is not one of: jpg, png");
  if (info.jpeg_quality < 1 || info.jpeg_quality > 100)
    fail("storage.jpeg_quality", "must be in 1..100");
  if (info.laser_rate_hz < 0) fail("rates.laser_hz", "must be >= 0");
  if (info.camera_rate_hz < 0) fail("rates.camera_hz", "must be >= 0");
  const auto& cal = info.calibration;
  const auto& cam = cal.camera;
  if (cam.width <= 0) fail("calibration.camera.width", "must be > 0");
  if (cam.height <= 0) fail("calibration.camera.height", "must be > 0");
  if (!(cam.fx > 0)) fail("calibration.camera.fx", "must be > 0");
  if (!(cam.fy > 0)) fail("calibration.camera.fy", "must be > 0");
  // JPEG's limit, far above any robot camera.
  if (cam.width > kMaxImageSide) fail("calibration.camera.width", "must be at most 65535");
  if (cam.height > kMaxImageSide) fail("calibration.camera.height", "must be at most 65535");
  check_magnitudes(cal, fail);
  std::set<std::string> names;
  for (std::size_t i = 0; i < cal.lasers.size(); ++i) {
    const auto& l = cal.lasers[i];
    const std::string p = fmt::format("calibration.lasers[{}]", i);
    if (!is_valid_laser_name(l.name))
      fail(p + ".name", "'" + l.name +
                            "' is not a valid laser name (letters, digits, '_', '-', '.'; not "
                            "starting with '.')");
    if (!names.insert(l.name).second) fail(p + ".name", "duplicate laser name '" + l.name + "'");
    if (!(l.angle_increment > 0)) fail(p + ".angle_increment", "must be > 0");
    if (l.beam_count() <= 0)
      fail(p + ".angle_max", "must be >= angle_min (the laser would have no beams)");
    if (!(l.range_min >= 0)) fail(p + ".range_min", "must be >= 0");
    if (!(l.range_max > l.range_min)) fail(p + ".range_max", "must be > range_min");
  }
}

void validate_objects(const std::vector<GtObject>& objects, const FieldFailure& fail) {
  std::set<int> ids;
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const auto& o = objects[i];
    const std::string p = fmt::format("objects[{}]", i);
    if (o.id < 1 || o.id > 65535) fail(p + ".id", fmt::format("{} is not in 1..65535", o.id));
    if (!ids.insert(o.id).second) fail(p + ".id", fmt::format("duplicate object id {}", o.id));
    for (int k = 0; k < 3; ++k)
      if (!(o.box_size[k] >= 0)) fail(p + ".box.size", "sizes must be >= 0");
    for (const auto& [key, v] : {std::pair{".pose.x", o.pose.x}, std::pair{".pose.y", o.pose.y},
                                 std::pair{".box.center", o.box_center.cwiseAbs().maxCoeff()},
                                 std::pair{".box.size", o.box_size.maxCoeff()}})
      if (!(std::abs(v) <= kMaxMagnitude))
        fail(p + key, fmt::format("{} is beyond the plausible magnitude {:g} (kMaxMagnitude)",
                                  format_double(v), kMaxMagnitude));
  }
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const auto& o = objects[i];
    if (o.carrier_id == 0) continue;
    const std::string p = fmt::format("objects[{}].carrier", i);
    if (o.carrier_id == o.id) fail(p, "an object cannot carry itself");
    if (!ids.count(o.carrier_id)) fail(p, fmt::format("no object with id {}", o.carrier_id));
  }
}

RecordingInfo read_recording_yaml(const std::filesystem::path& path) {
  const std::string file = path.string();
  try {
    const YAML::Node root = core::load_yaml_file(file);
    if (!root.IsMap()) core::YamlReader::fail(root, file, "", "expected a mapping of fields");
    // Format and version first: a newer file may use keys this reader does not know, and "unknown
    // key" would hide the real problem.
    const YAML::Node format = root["format"];
    if (!format || !format.IsScalar() || format.Scalar() != kRecordingFormatName)
      core::YamlReader::fail(
          format ? format : root, file, "format",
          std::string("not a ctxmap recording (expected 'format: ") + kRecordingFormatName + "')");
    const YAML::Node version = root["format_version"];
    if (!version) core::YamlReader::fail(root, file, "format_version", "required field is missing");
    int v = 0;
    core::YamlReader::parse(version, v, file, "format_version");
    if (v < kRecordingFormatVersion || v > kRecordingFormatVersionMax)
      core::YamlReader::fail(version, file, "format_version",
                             fmt::format("unsupported format_version {}: this ctxmap reads "
                                         "format_version {} to {} (see docs/recording-format.md)",
                                         v, kRecordingFormatVersion, kRecordingFormatVersionMax));

    YRecording y;
    core::read_yaml(root, y, file);
    if (v < 2) refuse_rational_keys(root, file);
    RecordingInfo info;
    info.format_version = y.format_version;
    info.name = y.name;
    info.base_frame = y.frames.base;
    info.odom_frame = y.frames.odom;
    info.laser_rate_hz = y.rates.laser_hz;
    info.camera_rate_hz = y.rates.camera_hz;
    info.scan_format = y.storage.scans;
    info.image_format = y.storage.images;
    info.jpeg_quality = y.storage.jpeg_quality;
    auto& cal = info.calibration;
    const auto& yc = y.calibration.camera;
    cal.camera_name = yc.name;
    cal.camera.width = yc.width;
    cal.camera.height = yc.height;
    cal.camera.fx = yc.fx;
    cal.camera.fy = yc.fy;
    cal.camera.cx = yc.cx;
    cal.camera.cy = yc.cy;
    const YDistortion& yd = yc.distortion;
    cal.camera.distortion = {yd.k1, yd.k2, yd.p1, yd.p2, yd.k3, yd.k4, yd.k5, yd.k6};
    cal.base_to_camera = yc.base_to_camera;
    for (const auto& yl : y.calibration.lasers) {
      core::LaserSpec l;
      l.name = yl.name;
      l.extrinsics = yl.base_to_laser;
      l.angle_min = yl.angle_min;
      l.angle_max = yl.angle_max;
      l.angle_increment = yl.angle_increment;
      l.range_min = yl.range_min;
      l.range_max = yl.range_max;
      cal.lasers.push_back(std::move(l));
    }
    validate_recording_info(info, [&](const std::string& field, const std::string& message) {
      throw core::Error(message, {file, line_of(root, field), field});
    });
    return info;
  } catch (const YAML::Exception& e) {
    // Anything yaml-cpp throws beyond what the schema reader converts still gets file and line.
    throw core::Error("YAML error: " + e.msg, {file, e.mark.is_null() ? 0 : e.mark.line + 1, ""});
  }
}

std::string write_recording_yaml(const RecordingInfo& info) {
  const auto& cal = info.calibration;
  const auto& cam = cal.camera;
  const auto& d = cam.distortion;
  std::string out;
  auto line = [&](const std::string& s) { out += s + "\n"; };
  line("# ctxmap recording; format described in docs/recording-format.md");
  line(fmt::format("format: {}", kRecordingFormatName));
  // The version follows the content (docs/recording-format.md, Versioning), whatever info says.
  const int version = required_format_version(cal);
  line(fmt::format("format_version: {}", version));
  line("name: " + ystr(info.name));
  line("frames:");
  line("  base: " + ystr(info.base_frame));
  line("  odom: " + ystr(info.odom_frame));
  line("units:");
  line("  length: m");
  line("  angle: rad");
  line("  time: ns");
  line("rates:");
  line("  laser_hz: " + ynum(info.laser_rate_hz));
  line("  camera_hz: " + ynum(info.camera_rate_hz));
  line("storage:");
  line("  scans: " + ystr(info.scan_format));
  line("  images: " + ystr(info.image_format));
  line(fmt::format("  jpeg_quality: {}", info.jpeg_quality));
  line("calibration:");
  line("  camera:");
  line("    name: " + ystr(cal.camera_name));
  line(fmt::format("    width: {}", cam.width));
  line(fmt::format("    height: {}", cam.height));
  line("    fx: " + ynum(cam.fx));
  line("    fy: " + ynum(cam.fy));
  line("    cx: " + ynum(cam.cx));
  line("    cy: " + ynum(cam.cy));
  const std::string rational =
      version < 2 ? ""
                  : fmt::format(", k4: {}, k5: {}, k6: {}", ynum(d.k4), ynum(d.k5), ynum(d.k6));
  line(fmt::format("    distortion: {{k1: {}, k2: {}, p1: {}, p2: {}, k3: {}{}}}", ynum(d.k1),
                   ynum(d.k2), ynum(d.p1), ynum(d.p2), ynum(d.k3), rational));
  line("    base_to_camera: " + yxyzrpy(cal.base_to_camera));
  if (cal.lasers.empty())
    line("  lasers: []");
  else
    line("  lasers:");
  for (const auto& l : cal.lasers) {
    line("    - name: " + ystr(l.name));
    line("      base_to_laser: " + yxyzrpy(l.extrinsics));
    line("      angle_min: " + ynum(l.angle_min));
    line("      angle_max: " + ynum(l.angle_max));
    line("      angle_increment: " + ynum(l.angle_increment));
    line("      range_min: " + ynum(l.range_min));
    line("      range_max: " + ynum(l.range_max));
  }
  return out;
}

std::vector<GtObject> read_objects_yaml(const std::filesystem::path& path) {
  const std::string file = path.string();
  try {
    const YAML::Node root = core::load_yaml_file(file);
    YObjects y;
    core::read_yaml(root, y, file);
    std::vector<GtObject> objects;
    for (std::size_t i = 0; i < y.objects.size(); ++i) {
      const auto& yo = y.objects[i];
      GtObject o;
      o.id = yo.id;
      o.name = yo.name;
      o.class_name = yo.class_name;
      const auto m = core::parse_movability(yo.movability);
      if (!m) {
        const std::string field = fmt::format("objects[{}].movability", i);
        throw core::Error(
            "'" + yo.movability + "' is not one of: unknown, immovable, movable, mobile",
            {file, line_of(root, field), field});
      }
      o.movability = *m;
      o.aliases = yo.aliases;
      o.carrier_id = yo.carrier;
      o.pose = {yo.pose.x, yo.pose.y, yo.pose.theta};
      o.box_center = {yo.box.center[0], yo.box.center[1], yo.box.center[2]};
      o.box_size = {yo.box.size[0], yo.box.size[1], yo.box.size[2]};
      o.box_yaw = yo.box.yaw;
      for (const auto& p : yo.footprint) o.footprint.emplace_back(p[0], p[1]);
      objects.push_back(std::move(o));
    }
    validate_objects(objects, [&](const std::string& field, const std::string& message) {
      throw core::Error(message, {file, line_of(root, field), field});
    });
    return objects;
  } catch (const YAML::Exception& e) {
    throw core::Error("YAML error: " + e.msg, {file, e.mark.is_null() ? 0 : e.mark.line + 1, ""});
  }
}

std::string write_objects_yaml(const std::vector<GtObject>& objects) {
  std::string out = "# ctxmap ground-truth objects; see docs/recording-format.md\n";
  if (objects.empty()) return out + "objects: []\n";
  out += "objects:\n";
  for (const auto& o : objects) {
    out += fmt::format("  - id: {}\n", o.id);
    out += "    name: " + ystr(o.name) + "\n";
    out += "    class: " + ystr(o.class_name) + "\n";
    out += "    movability: " + std::string(core::to_string(o.movability)) + "\n";
    std::string aliases;
    for (const auto& a : o.aliases) aliases += (aliases.empty() ? "" : ", ") + ystr(a);
    out += "    aliases: [" + aliases + "]\n";
    out += fmt::format("    carrier: {}\n", o.carrier_id);
    out += fmt::format("    pose: {{x: {}, y: {}, theta: {}}}\n", ynum(o.pose.x), ynum(o.pose.y),
                       ynum(o.pose.theta));
    out += fmt::format("    box: {{center: [{}, {}, {}], size: [{}, {}, {}], yaw: {}}}\n",
                       ynum(o.box_center.x()), ynum(o.box_center.y()), ynum(o.box_center.z()),
                       ynum(o.box_size.x()), ynum(o.box_size.y()), ynum(o.box_size.z()),
                       ynum(o.box_yaw));
    std::string fp;
    for (const auto& p : o.footprint)
      fp += (fp.empty() ? "" : ", ") + fmt::format("[{}, {}]", ynum(p.x()), ynum(p.y()));
    out += "    footprint: [" + fp + "]\n";
  }
  return out;
}

}  // namespace ctxmap::io
