#include "ctxmap/perception/mask_io.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <climits>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include "ctxmap/core/error.hpp"
#include "ctxmap/io/atomic_write.hpp"

namespace ctxmap::perception {

Rle encode_rle(const cv::Mat& bitmap) {
  if (bitmap.type() != CV_8UC1) throw core::Error("encode_rle: bitmap must be 8UC1");
  Rle rle;
  rle.width = bitmap.cols;
  rle.height = bitmap.rows;
  // Column-major order is row-major order of the transpose, which is contiguous to walk.
  cv::Mat t = bitmap.t();
  bool value = false;
  std::uint32_t run = 0;
  for (int y = 0; y < t.rows; ++y) {
    const std::uint8_t* p = t.ptr<std::uint8_t>(y);
    for (int x = 0; x < t.cols; ++x) {
      const bool v = p[x] != 0;
      if (v != value) {
        rle.counts.push_back(run);
        run = 0;
        value = v;
      }
      ++run;
    }
  }
  rle.counts.push_back(run);
  return rle;
}

cv::Mat decode_rle(const Rle& rle) {
  if (rle.width < 0 || rle.height < 0) throw core::Error("decode_rle: negative size");
  const std::uint64_t total = static_cast<std::uint64_t>(rle.width) * rle.height;
  std::uint64_t sum = 0;
  for (std::uint32_t c : rle.counts) sum += c;
  if (sum != total)
    throw core::Error("RLE counts add up to " + std::to_string(sum) + " pixels, expected " +
                      std::to_string(total) + " (" + std::to_string(rle.width) + "x" +
                      std::to_string(rle.height) + ")");
  cv::Mat t = cv::Mat::zeros(rle.width, rle.height, CV_8UC1);  // transposed, see encode_rle
  std::uint8_t* p = t.data;                                    // freshly allocated: continuous
  std::uint64_t pos = 0;
  for (std::size_t i = 0; i < rle.counts.size(); ++i) {
    if (i % 2 == 1) std::fill(p + pos, p + pos + rle.counts[i], std::uint8_t{255});
    pos += rle.counts[i];
  }
  return t.t();
}

std::string frame_masks_to_json(const FrameMasks& frame) {
  nlohmann::json masks = nlohmann::json::array();
  for (std::size_t i = 0; i < frame.masks.size(); ++i) {
    const Mask& m = frame.masks[i];
    if (m.bitmap.cols != frame.width || m.bitmap.rows != frame.height)
      throw core::Error("mask " + std::to_string(i) + " of frame " + std::to_string(frame.frame) +
                        " is not the frame's size");
    nlohmann::json j = {{"id", i},
                        {"box", {m.box.x, m.box.y, m.box.width, m.box.height}},
                        {"area", m.area},
                        {"score", m.score}};
    if (m.gt_instance >= 0) j["gt_instance"] = m.gt_instance;
    j["rle"] = {{"counts", encode_rle(m.bitmap).counts}};
    masks.push_back(std::move(j));
  }
  const nlohmann::json doc = {{"frame", frame.frame},
                              {"width", frame.width},
                              {"height", frame.height},
                              {"masks", std::move(masks)}};
  return doc.dump() + "\n";
}

namespace {

[[noreturn]] void fail(const std::string& file, const std::string& field, const std::string& msg) {
  throw core::Error(msg, {.file = file, .line = 0, .field = field});
}

const nlohmann::json& member(const nlohmann::json& obj, const char* key, const std::string& file,
                             const std::string& path) {
  const std::string field = path.empty() ? key : path + "." + key;
  if (!obj.is_object()) fail(file, path, "expected an object");
  const auto it = obj.find(key);
  if (it == obj.end()) fail(file, field, "missing");
  return *it;
}

int get_int(const nlohmann::json& obj, const char* key, const std::string& file,
            const std::string& path, int min_value = 0) {
  const nlohmann::json& v = member(obj, key, file, path);
  const std::string field = path.empty() ? key : path + "." + key;
  if (!v.is_number_integer()) fail(file, field, "expected an integer");
  const auto x = v.get<std::int64_t>();
  if (x < min_value || x > INT32_MAX) fail(file, field, "out of range: " + std::to_string(x));
  return static_cast<int>(x);
}

}  // namespace

FrameMasks frame_masks_from_json(std::string_view text, const std::string& file, bool decode) {
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    fail(file, "", std::string("invalid JSON: ") + e.what());
  }
  FrameMasks f;
  f.frame = get_int(doc, "frame", file, "");
  f.width = get_int(doc, "width", file, "");
  f.height = get_int(doc, "height", file, "");
  const nlohmann::json& masks = member(doc, "masks", file, "");
  if (!masks.is_array()) fail(file, "masks", "expected an array");
  for (std::size_t i = 0; i < masks.size(); ++i) {
    const std::string path = "masks[" + std::to_string(i) + "]";
    const nlohmann::json& j = masks[i];
    Mask m;
    m.area = get_int(j, "area", file, path);
    const nlohmann::json& score = member(j, "score", file, path);
    if (!score.is_number()) fail(file, path + ".score", "expected a number");
    m.score = score.get<double>();
    if (j.is_object() && j.contains("gt_instance"))
      m.gt_instance = get_int(j, "gt_instance", file, path, -1);
    const nlohmann::json& box = member(j, "box", file, path);
    if (!box.is_array() || box.size() != 4 ||
        !std::all_of(box.begin(), box.end(), [](const auto& v) { return v.is_number_integer(); }))
      fail(file, path + ".box", "expected [x, y, width, height] integers");
    m.box = cv::Rect(box[0].get<int>(), box[1].get<int>(), box[2].get<int>(), box[3].get<int>());

    const nlohmann::json& counts =
        member(member(j, "rle", file, path), "counts", file, path + ".rle");
    const std::string cpath = path + ".rle.counts";
    if (!counts.is_array()) fail(file, cpath, "expected an array of run lengths");
    Rle rle{f.width, f.height, {}};
    rle.counts.reserve(counts.size());
    for (const auto& c : counts) {
      if (!c.is_number_unsigned() || c.get<std::uint64_t>() > UINT32_MAX)
        fail(file, cpath, "expected non-negative integer run lengths");
      rle.counts.push_back(c.get<std::uint32_t>());
    }
    if (!decode) {
      std::uint64_t total = 0;
      for (std::uint32_t c : rle.counts) total += c;
      if (total != static_cast<std::uint64_t>(f.width) * f.height)
        fail(file, cpath,
             "run lengths add up to " + std::to_string(total) + ", not width x height");
      f.rles.push_back(std::move(rle));
      f.masks.push_back(std::move(m));
      continue;
    }
    try {
      m.bitmap = decode_rle(rle);
    } catch (const core::Error& e) {
      fail(file, cpath, e.message());
    }
    // A mismatch means the file was edited or corrupted; downstream stages trust area and box.
    const int decoded = cv::countNonZero(m.bitmap);
    if (decoded != m.area)
      fail(file, path + ".area",
           std::to_string(m.area) + " but the RLE has " + std::to_string(decoded) + " pixels");
    if (cv::boundingRect(m.bitmap) != m.box)
      fail(file, path + ".box", "does not match the RLE's bounding box");
    f.masks.push_back(std::move(m));
  }
  return f;
}

void write_frame_masks(const std::filesystem::path& path, const FrameMasks& frame) {
  io::write_file_atomic(path, frame_masks_to_json(frame));
}

FrameMasks read_frame_masks(const std::filesystem::path& path, bool decode) {
  return frame_masks_from_json(io::read_file(path), path.string(), decode);
}

}  // namespace ctxmap::perception
