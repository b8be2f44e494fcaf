#include "ctxmap/io/map_server.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "ctxmap/core/config_fields.hpp"
#include "ctxmap/core/error.hpp"
#include "ctxmap/io/atomic_write.hpp"
#include "ctxmap/io/csv.hpp"

namespace ctxmap::io {
namespace fs = std::filesystem;
namespace {

bool valid_mode(const std::string& m) {
  return m == "trinary" || m == "scale" || m == "raw";
}

void check_map(const MapServerMap& m, const std::string& file) {
  auto fail = [&](const std::string& field, const std::string& msg) {
    throw core::Error(msg, {file, 0, field});
  };
  if (m.image.empty() || m.image.type() != CV_8UC1) fail("image", "the image must be 8-bit grey");
  if (!(m.resolution > 0.0) || !std::isfinite(m.resolution))
    fail("resolution", "must be a positive number");
  if (!m.origin.allFinite()) fail("origin", "must be three finite numbers");
  if (!(m.occupied_thresh >= 0.0 && m.occupied_thresh <= 1.0))
    fail("occupied_thresh", "must lie in [0, 1]");
  if (!(m.free_thresh >= 0.0 && m.free_thresh <= 1.0)) fail("free_thresh", "must lie in [0, 1]");
  if (!valid_mode(m.mode)) fail("mode", "must be trinary, scale or raw");
}

// A YAML scalar for the image name: quoted only when the name needs it.
std::string yaml_scalar(const std::string& s) {
  YAML::Emitter e;
  e << s;
  return e.c_str();
}

double number(const YAML::Node& root, const char* key, const std::string& file) {
  const YAML::Node n = root[key];
  if (!n || n.IsNull()) core::YamlReader::fail(root, file, key, "required field is missing");
  double v = 0.0;
  core::YamlReader::parse(n, v, file, key);
  return v;
}

}  // namespace

std::string encode_pgm(const cv::Mat& image) {
  if (image.empty() || image.type() != CV_8UC1)
    throw core::Error("PGM encoding needs an 8-bit grey image");
  std::string out =
      "P5\n" + std::to_string(image.cols) + " " + std::to_string(image.rows) + "\n255\n";
  const std::size_t header = out.size();
  out.resize(header + static_cast<std::size_t>(image.rows) * image.cols);
  for (int r = 0; r < image.rows; ++r)
    std::copy_n(image.ptr<char>(r), image.cols,
                out.data() + header + static_cast<std::size_t>(r) * image.cols);
  return out;
}

cv::Mat decode_pgm(const std::string& bytes, const std::string& file) {
  std::size_t pos = 0;
  auto fail = [&](const std::string& field, const std::string& msg) -> void {
    throw core::Error(msg, {file, 0, field});
  };
  // Header tokens are separated by whitespace, with '#' comments running to the end of the line.
  auto token = [&](const std::string& field) {
    for (;;) {
      while (pos < bytes.size() && std::isspace(static_cast<unsigned char>(bytes[pos]))) ++pos;
      if (pos < bytes.size() && bytes[pos] == '#') {
        while (pos < bytes.size() && bytes[pos] != '\n') ++pos;
        continue;
      }
      break;
    }
    const std::size_t start = pos;
    while (pos < bytes.size() && !std::isspace(static_cast<unsigned char>(bytes[pos])) &&
           bytes[pos] != '#')
      ++pos;
    if (start == pos) fail(field, "truncated PGM header");
    return bytes.substr(start, pos - start);
  };
  auto integer = [&](const std::string& field) {
    const std::string t = token(field);
    const auto v = parse_int(t);
    if (!v || *v <= 0) fail(field, "expected a positive integer, got '" + t + "'");
    return *v;
  };
  const std::string magic = token("magic");
  if (magic != "P5" && magic != "P2")
    fail("magic", "not a PGM image (expected P5 or P2, got '" + magic.substr(0, 8) + "')");
  const int width = integer("width");
  const int height = integer("height");
  const int maxval = integer("maxval");
  if (maxval > 255)
    fail("maxval", "16-bit PGM is not supported (maxval " + std::to_string(maxval) + ")");
  if (static_cast<long long>(width) * height > (1LL << 30)) fail("width", "image too large");
  cv::Mat img(height, width, CV_8UC1);
  if (magic == "P5") {
    // Exactly one whitespace byte separates maxval from the raster.
    if (pos >= bytes.size()) fail("data", "no pixel data after the header");
    ++pos;
    const std::size_t need = static_cast<std::size_t>(width) * height;
    if (bytes.size() - pos < need)
      fail("data", "expected " + std::to_string(need) + " pixel bytes, found " +
                       std::to_string(bytes.size() - pos));
    for (int r = 0; r < height; ++r)
      std::copy_n(bytes.data() + pos + static_cast<std::size_t>(r) * width, width,
                  img.ptr<char>(r));
  } else {
    for (int r = 0; r < height; ++r)
      for (int c = 0; c < width; ++c) {
        const std::string t = token("data");
        const auto v = parse_int(t);
        if (!v || *v < 0 || *v > maxval) fail("data", "invalid pixel value '" + t + "'");
        img.at<std::uint8_t>(r, c) = static_cast<std::uint8_t>(*v);
      }
  }
  if (maxval != 255) {
    // Rescale so that grey levels mean the same as in a 255 image.
    img.forEach<std::uint8_t>([&](std::uint8_t& v, const int*) {
      v = static_cast<std::uint8_t>(std::lround(v * 255.0 / maxval));
    });
  }
  return img;
}

void write_map_server(const fs::path& yaml_path, const fs::path& pgm_path,
                      const MapServerMap& map) {
  check_map(map, yaml_path.string());
  const fs::path yaml_dir = fs::absolute(yaml_path).parent_path();
  fs::path rel = fs::absolute(pgm_path).lexically_relative(yaml_dir);
  if (rel.empty()) rel = fs::absolute(pgm_path);
  write_file_atomic(pgm_path, encode_pgm(map.image));
  const auto& o = map.origin;
  std::string y;
  y += "image: " + yaml_scalar(rel.generic_string()) + "\n";
  y += "mode: " + map.mode + "\n";
  y += "resolution: " + format_double(map.resolution) + "\n";
  y += "origin: [" + format_double(o.x()) + ", " + format_double(o.y()) + ", " +
       format_double(o.z()) + "]\n";
  y += std::string("negate: ") + (map.negate ? "1" : "0") + "\n";
  y += "occupied_thresh: " + format_double(map.occupied_thresh) + "\n";
  y += "free_thresh: " + format_double(map.free_thresh) + "\n";
  write_file_atomic(yaml_path, y);
}

namespace {

// The map image as map_server reads it: PGM by its magic, anything else through OpenCV; colour
// averaged to grey, a grey-alpha image's alpha dropped.
cv::Mat read_map_image(const fs::path& image_path) {
  const std::string bytes = read_file(image_path);
  // Any netpbm magic goes to the PGM decoder, which names what it got.
  if (bytes.size() >= 2 && bytes[0] == 'P' && bytes[1] >= '1' && bytes[1] <= '7')
    return decode_pgm(bytes, image_path.string());
  const std::vector<std::uint8_t> buf(bytes.begin(), bytes.end());
  cv::Mat img = cv::imdecode(buf, cv::IMREAD_UNCHANGED);
  if (img.empty())
    throw core::Error("cannot decode the image (expected PGM or PNG)",
                      {image_path.string(), 0, "image"});
  if (img.depth() != CV_8U)
    throw core::Error("only 8-bit images are supported", {image_path.string(), 0, "image"});
  if (img.channels() >= 3) {
    // map_server averages the colour channels (alpha ignored), unlike a luminance conversion.
    cv::Mat grey(img.rows, img.cols, CV_8UC1);
    for (int r = 0; r < img.rows; ++r) {
      const std::uint8_t* src = img.ptr<std::uint8_t>(r);
      std::uint8_t* dst = grey.ptr<std::uint8_t>(r);
      for (int c = 0; c < img.cols; ++c, src += img.channels())
        dst[c] = static_cast<std::uint8_t>((src[0] + src[1] + src[2]) / 3);
    }
    return grey;
  }
  if (img.channels() == 2) cv::extractChannel(img, img, 0);
  return img;
}

// map_server writes negate as 0/1; true/false are accepted too.
bool parse_negate(const YAML::Node& n, const std::string& file) {
  int v = 0;
  bool b = false;
  if (n.IsScalar() && YAML::convert<int>::decode(n, v) && (v == 0 || v == 1)) return v == 1;
  if (n.IsScalar() && YAML::convert<bool>::decode(n, b)) return b;
  core::YamlReader::fail(n, file, "negate", "expected 0 or 1");
}

}  // namespace

MapServerMap read_map_server(const fs::path& yaml_path) {
  const std::string file = yaml_path.string();
  const YAML::Node root = core::load_yaml_file(file);
  if (!root.IsMap()) throw core::Error("a map_server map must be a YAML mapping", {file, 1, ""});
  // Keys other tools may add are ignored, as map_server does.
  MapServerMap m;
  const YAML::Node image = root["image"];
  if (!image || image.IsNull())
    core::YamlReader::fail(root, file, "image", "required field is missing");
  core::YamlReader::parse(image, m.image_file, file, "image");
  if (m.image_file.empty())
    core::YamlReader::fail(image, file, "image", "must name the image file");

  m.resolution = number(root, "resolution", file);
  if (!(m.resolution > 0.0))
    core::YamlReader::fail(root["resolution"], file, "resolution", "must be positive");

  const YAML::Node origin = root["origin"];
  if (!origin || origin.IsNull())
    core::YamlReader::fail(root, file, "origin", "required field is missing");
  std::array<double, 3> o{};
  core::YamlReader::parse(origin, o, file, "origin");
  m.origin = core::Vec3(o[0], o[1], o[2]);

  if (const YAML::Node n = root["negate"]; n && !n.IsNull()) m.negate = parse_negate(n, file);
  m.occupied_thresh = number(root, "occupied_thresh", file);
  m.free_thresh = number(root, "free_thresh", file);
  for (const char* key : {"occupied_thresh", "free_thresh"}) {
    const double v = std::string(key) == "free_thresh" ? m.free_thresh : m.occupied_thresh;
    if (v < 0.0 || v > 1.0) core::YamlReader::fail(root[key], file, key, "must lie in [0, 1]");
  }
  if (const YAML::Node n = root["mode"]; n && !n.IsNull()) {
    core::YamlReader::parse(n, m.mode, file, "mode");
    if (!valid_mode(m.mode))
      core::YamlReader::fail(n, file, "mode", "must be trinary, scale or raw");
  }

  fs::path image_path(m.image_file);
  if (image_path.is_relative()) image_path = yaml_path.parent_path() / image_path;
  if (!fs::exists(image_path))
    core::YamlReader::fail(image, file, "image",
                           "image file '" + image_path.string() + "' does not exist");
  m.image = read_map_image(image_path);
  return m;
}

}  // namespace ctxmap::io
