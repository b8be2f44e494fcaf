#include "ctxmap/io/recording.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <mutex>
#include <opencv2/imgcodecs.hpp>
#include <set>
#include <sstream>

#include "ctxmap/core/error.hpp"
#include "ctxmap/io/atomic_write.hpp"
#include "ctxmap/io/csv.hpp"
#include "ctxmap/io/image_file.hpp"
#include "ctxmap/io/image_header.hpp"
#include "ctxmap/io/recording_layout.hpp"
#include "ctxmap/io/recording_limits.hpp"
#include "ctxmap/io/recording_yaml.hpp"
#include "ctxmap/io/scan_file.hpp"

namespace fs = std::filesystem;

namespace ctxmap::io {

namespace {

std::vector<std::string> frames_header(const core::Calibration& cal) {
  std::vector<std::string> h = {"index", "stamp_ns", "odom_x", "odom_y", "odom_theta", "image"};
  for (const auto& l : cal.lasers) h.push_back("scan_" + l.name);
  return h;
}

const std::vector<std::string> kPosesHeader = {"index", "stamp_ns", "x", "y", "theta"};

// A referenced file must be inside the recording so the directory can be moved or copied whole.
void check_reference(const CsvReader& csv, std::size_t column, const fs::path& dir,
                     const std::string& rel) {
  const fs::path p(rel);
  if (p.is_absolute())
    csv.fail(column, "'" + rel + "' must be a path relative to the recording directory");
  std::error_code ec;
  if (!fs::is_regular_file(dir / p, ec))
    csv.fail(column, "referenced file not found: " + (dir / p).string());
}

// A pose coordinate: finite (CsvReader) and within kMaxMagnitude.
double coordinate(const CsvReader& csv, std::size_t column) {
  const double v = csv.get_double(column);
  if (std::abs(v) > kMaxMagnitude)
    csv.fail(column, fmt::format("{} is beyond the plausible magnitude {:g} (kMaxMagnitude, see "
                                 "docs/recording-format.md)",
                                 csv.cell(column), kMaxMagnitude));
  return v;
}

core::Pose2 pose_columns(const CsvReader& csv, std::size_t first) {
  return {coordinate(csv, first), coordinate(csv, first + 1), coordinate(csv, first + 2)};
}

std::vector<FrameRecord> read_frames(const fs::path& dir, const RecordingInfo& info) {
  const auto& cal = info.calibration;
  CsvReader csv(dir / layout::kFramesCsv);
  csv.expect_header(frames_header(cal));
  std::vector<FrameRecord> frames;
  while (csv.next()) {
    FrameRecord f;
    f.index = csv.get_int(0);
    if (f.index != static_cast<int>(frames.size()))
      csv.fail(0, fmt::format("expected index {} (rows are frames 0, 1, 2, ... in order)",
                              frames.size()));
    // Stamps may go backwards in real data (clock jumps); they are kept as given.
    f.stamp_ns = csv.get_int64(1);
    f.odom = pose_columns(csv, 2);
    f.image = csv.cell(5);
    if (!f.image.empty()) {
      check_reference(csv, 5, dir, f.image);
      ImageHeader h;
      try {
        h = read_image_header(dir / f.image);
      } catch (const core::Error& e) {
        csv.fail(5, e.what());
      }
      if (h.width != cal.camera.width || h.height != cal.camera.height)
        csv.fail(5, fmt::format("{} is {}x{} but the camera calibration says {}x{}", f.image,
                                h.width, h.height, cal.camera.width, cal.camera.height));
    }
    for (std::size_t k = 0; k < cal.lasers.size(); ++k) {
      const auto& laser = cal.lasers[k];
      std::string scan = csv.cell(6 + k);
      if (!scan.empty()) {
        check_reference(csv, 6 + k, dir, scan);
        std::size_t n = 0;
        try {
          n = read_scan_size(dir / scan);
        } catch (const core::Error& e) {
          csv.fail(6 + k, e.what());
        }
        if (n != static_cast<std::size_t>(laser.beam_count()))
          csv.fail(6 + k, fmt::format("{} has {} beams but laser '{}' has {} (angle_min to "
                                      "angle_max in steps of angle_increment)",
                                      scan, n, laser.name, laser.beam_count()));
      }
      f.scans.push_back(std::move(scan));
    }
    frames.push_back(std::move(f));
  }
  return frames;
}

std::vector<core::Pose2> read_gt_poses(const fs::path& file,
                                       const std::vector<FrameRecord>& frames) {
  CsvReader csv(file);
  csv.expect_header(kPosesHeader);
  std::vector<core::Pose2> poses;
  while (csv.next()) {
    const std::size_t i = poses.size();
    if (i >= frames.size())
      csv.fail_line(fmt::format("more rows than frames.csv has frames ({})", frames.size()));
    if (csv.get_int(0) != static_cast<int>(i))
      csv.fail(0, fmt::format("expected index {} (one row per frame, in order)", i));
    if (csv.get_int64(1) != frames[i].stamp_ns)
      csv.fail(1, fmt::format("differs from frames.csv ({}) for frame {}", frames[i].stamp_ns, i));
    poses.push_back(pose_columns(csv, 2));
  }
  if (poses.size() != frames.size())
    throw core::Error(fmt::format("has {} poses but frames.csv has {} frames (one pose per frame)",
                                  poses.size(), frames.size()),
                      {file.string(), csv.line() + 1, ""});
  return poses;
}

void check_masks(const fs::path& dir, const RecordingInfo& info,
                 const std::vector<FrameRecord>& frames) {
  const auto& cam = info.calibration.camera;
  for (const auto& f : frames) {
    if (f.image.empty()) continue;
    const fs::path p = dir / layout::mask_path(f.index);
    const std::string name = p.string();
    std::error_code ec;
    if (!fs::is_regular_file(p, ec))
      throw core::Error(fmt::format("missing ground-truth mask for frame {} (every frame with an "
                                    "image needs one when gt/masks exists)",
                                    f.index),
                        {name, 0, ""});
    const ImageHeader h = read_image_header(p);
    if (h.format != ImageFormat::kPng || h.bit_depth != 16 || h.channels != 1)
      throw core::Error("a mask must be a 16-bit single-channel PNG", {name, 0, ""});
    if (h.width != cam.width || h.height != cam.height)
      throw core::Error(fmt::format("mask is {}x{}, the image is {}x{}", h.width, h.height,
                                    cam.width, cam.height),
                        {name, 0, ""});
  }
}

void check_beams(const fs::path& dir, const RecordingInfo& info,
                 const std::vector<FrameRecord>& frames) {
  const auto& lasers = info.calibration.lasers;
  for (const auto& f : frames) {
    for (std::size_t k = 0; k < lasers.size(); ++k) {
      if (f.scans[k].empty()) continue;
      const fs::path p = dir / layout::beams_path(lasers[k].name, f.index);
      std::error_code ec;
      if (!fs::is_regular_file(p, ec))
        throw core::Error(fmt::format("missing ground-truth beam ids for frame {}, laser '{}' "
                                      "(every scan needs one when gt/beams exists)",
                                      f.index, lasers[k].name),
                          {p.string(), 0, ""});
      const std::size_t n = read_beam_count(p);
      if (n != static_cast<std::size_t>(lasers[k].beam_count()))
        throw core::Error(fmt::format("has {} beam ids, laser '{}' has {} beams", n, lasers[k].name,
                                      lasers[k].beam_count()),
                          {p.string(), 0, ""});
    }
  }
}

// Encodes with OpenCV into memory so that the file itself is written with our error reporting.
std::string encode_image(const cv::Mat& image, const std::string& ext, std::vector<int> params,
                         const std::string& what) {
  std::vector<uchar> buf;
  bool ok = false;
  try {
    ok = cv::imencode("." + ext, image, buf, params);
  } catch (const cv::Exception& e) {
    throw core::Error("cannot encode " + what + ": " + e.what());
  }
  if (!ok) throw core::Error("cannot encode " + what + " as " + ext);
  return std::string(buf.begin(), buf.end());
}

// What a frame to write carries besides scans and image, after checking it against the
// calibration; `bad` throws.
struct FrameContents {
  bool has_mask = false;
  std::vector<bool> has_beams;
};

FrameContents check_frame_data(const RecordingInfo& info, bool with_gt, int index,
                               const FrameData& frame,
                               const std::function<void(const std::string&)>& bad) {
  const auto& cal = info.calibration;
  const std::size_t nl = cal.lasers.size();
  if (index < 0) bad("negative frame index");
  if (!frame.scans.empty() && frame.scans.size() != nl)
    bad(fmt::format("{} scans given, the calibration has {} lasers", frame.scans.size(), nl));
  for (std::size_t k = 0; k < frame.scans.size(); ++k)
    if (!frame.scans[k].empty() &&
        frame.scans[k].size() != static_cast<std::size_t>(cal.lasers[k].beam_count()))
      bad(fmt::format("scan of laser '{}' has {} beams, expected {}", cal.lasers[k].name,
                      frame.scans[k].size(), cal.lasers[k].beam_count()));
  if (!frame.encoded_image.empty()) {
    if (!frame.image.empty()) bad("give an image or an encoded image, not both");
    std::istringstream in(frame.encoded_image);
    ImageHeader h;
    try {
      h = read_image_header(in, "encoded image");
    } catch (const core::Error& e) {
      bad(e.message());
    }
    if (h.width != cal.camera.width || h.height != cal.camera.height)
      bad(fmt::format("encoded image is {}x{}, the camera is {}x{}", h.width, h.height,
                      cal.camera.width, cal.camera.height));
  }
  if (!frame.image.empty()) {
    if (frame.image.type() != CV_8UC3) bad("image must be BGR 8UC3");
    if (frame.image.cols != cal.camera.width || frame.image.rows != cal.camera.height)
      bad(fmt::format("image is {}x{}, the camera is {}x{}", frame.image.cols, frame.image.rows,
                      cal.camera.width, cal.camera.height));
  }
  const bool has_mask = with_gt && !frame.gt_mask.empty();
  if (has_mask) {
    if (frame.image.empty() && frame.encoded_image.empty())
      bad("a ground-truth mask needs an image in the same frame");
    if (frame.gt_mask.type() != CV_16UC1) bad("ground-truth mask must be 16UC1");
    if (frame.image.empty()
            ? (frame.gt_mask.cols != cal.camera.width || frame.gt_mask.rows != cal.camera.height)
            : frame.gt_mask.size() != frame.image.size())
      bad("ground-truth mask and image differ in size");
  }
  std::vector<bool> has_beams(nl, false);
  if (with_gt) {
    if (!frame.gt_beams.empty() && frame.gt_beams.size() != nl)
      bad(fmt::format("{} beam id lists given, the calibration has {} lasers",
                      frame.gt_beams.size(), nl));
    for (std::size_t k = 0; k < frame.gt_beams.size(); ++k) {
      if (frame.gt_beams[k].empty()) continue;
      const std::size_t scan_size = k < frame.scans.size() ? frame.scans[k].size() : 0;
      if (frame.gt_beams[k].size() != scan_size)
        bad(fmt::format("{} beam ids for laser '{}' whose scan has {} beams",
                        frame.gt_beams[k].size(), cal.lasers[k].name, scan_size));
      has_beams[k] = true;
    }
  }
  return {has_mask, has_beams};
}

}  // namespace

const GtObject* GroundTruth::find(int id) const {
  for (const auto& o : objects)
    if (o.id == id) return &o;
  return nullptr;
}

Recording Recording::open(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw core::Error("not a directory (expected a ctxmap recording)", {dir.string(), 0, ""});
  if (!fs::is_regular_file(dir / layout::kRecordingYaml, ec))
    throw core::Error("not a ctxmap recording: recording.yaml is missing", {dir.string(), 0, ""});
  Recording r;
  r.dir_ = dir;
  r.info_ = read_recording_yaml(dir / layout::kRecordingYaml);
  r.frames_ = read_frames(dir, r.info_);
  const fs::path gt_dir = dir / layout::kGtDir;
  if (fs::is_directory(gt_dir, ec)) {
    GroundTruth gt;
    if (fs::exists(dir / layout::kGtPosesCsv, ec))
      gt.poses = read_gt_poses(dir / layout::kGtPosesCsv, r.frames_);
    if (fs::exists(dir / layout::kGtObjectsYaml, ec))
      gt.objects = read_objects_yaml(dir / layout::kGtObjectsYaml);
    gt.has_masks = fs::is_directory(dir / layout::kGtMasksDir, ec);
    if (gt.has_masks) check_masks(dir, r.info_, r.frames_);
    gt.has_beams = fs::is_directory(dir / layout::kGtBeamsDir, ec);
    if (gt.has_beams) check_beams(dir, r.info_, r.frames_);
    r.gt_ = std::move(gt);
  }
  return r;
}

namespace {

void check_frame(const Recording& r, std::size_t frame) {
  if (frame >= r.frames().size())
    throw core::Error(fmt::format("frame {} out of range (the recording has {} frames)", frame,
                                  r.frames().size()),
                      {r.dir().string(), 0, ""});
}

void check_laser(const Recording& r, std::size_t laser) {
  if (laser >= r.calibration().lasers.size())
    throw core::Error(fmt::format("laser {} out of range (the recording has {} lasers)", laser,
                                  r.calibration().lasers.size()),
                      {r.dir().string(), 0, ""});
}

}  // namespace

core::Scan Recording::load_scan(std::size_t frame, std::size_t laser) const {
  check_frame(*this, frame);
  check_laser(*this, laser);
  const FrameRecord& f = frames_[frame];
  core::Scan scan;
  scan.stamp_ns = f.stamp_ns;
  if (f.scans[laser].empty()) return scan;
  const fs::path p = dir_ / f.scans[laser];
  scan.ranges = read_scan(p);
  const auto expected = static_cast<std::size_t>(info_.calibration.lasers[laser].beam_count());
  if (scan.ranges.size() != expected)  // changed since open()
    throw core::Error(fmt::format("has {} beams, expected {}", scan.ranges.size(), expected),
                      {p.string(), 0, ""});
  return scan;
}

cv::Mat Recording::load_image(std::size_t frame) const {
  check_frame(*this, frame);
  const FrameRecord& f = frames_[frame];
  if (f.image.empty()) return {};
  return read_image_file(dir_ / f.image, cv::IMREAD_COLOR);
}

cv::Mat Recording::load_gt_mask(std::size_t frame) const {
  check_frame(*this, frame);
  if (!gt_ || !gt_->has_masks || frames_[frame].image.empty()) return {};
  const fs::path p = dir_ / layout::mask_path(frames_[frame].index);
  cv::Mat mask = read_image_file(p, cv::IMREAD_UNCHANGED);
  if (mask.type() != CV_16UC1)
    throw core::Error("a mask must be a 16-bit single-channel PNG", {p.string(), 0, ""});
  return mask;
}

std::vector<std::uint16_t> Recording::load_gt_beams(std::size_t frame, std::size_t laser) const {
  check_frame(*this, frame);
  check_laser(*this, laser);
  if (!gt_ || !gt_->has_beams || frames_[frame].scans[laser].empty()) return {};
  return read_beam_ids(
      dir_ / layout::beams_path(info_.calibration.lasers[laser].name, frames_[frame].index));
}

// ---- Writer -----------------------------------------------------------------------------------

struct RecordingWriter::Impl {
  struct Row {
    bool done = false;  // false while write_frame is still writing its files
    FrameRecord record;
    std::optional<core::Pose2> gt_pose;
    bool has_mask = false;
    std::vector<bool> has_beams;
  };

  fs::path target;
  RecordingInfo info;
  bool with_gt = false;
  bool overwrite = false;
  std::unique_ptr<StagingDir> staging;

  std::mutex mutex;
  std::map<int, Row> rows;  // ordered by index: commit() writes rows in this order
  std::vector<GtObject> objects;
  bool masks_dir = false;
  std::vector<bool> beams_dirs;
  bool committed = false;

  [[noreturn]] void fail(const std::string& message) const {
    throw core::Error(message, {target.string(), 0, ""});
  }
};

RecordingWriter::RecordingWriter(fs::path target, RecordingInfo info, bool with_ground_truth,
                                 bool overwrite)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.target = std::move(target);
  m.info = std::move(info);
  m.with_gt = with_ground_truth;
  m.overwrite = overwrite;
  if (m.info.format_version != kRecordingFormatVersion)
    m.fail(fmt::format("this ctxmap writes format_version {}, not {}", kRecordingFormatVersion,
                       m.info.format_version));
  validate_recording_info(m.info, [&](const std::string& field, const std::string& message) {
    throw core::Error("invalid recording info: " + message, {m.target.string(), 0, field});
  });
  std::error_code ec;
  if (!overwrite && fs::exists(fs::symlink_status(m.target, ec)))
    m.fail("output directory already exists (choose another or allow overwriting)");
  m.staging = std::make_unique<StagingDir>(m.target);
  const fs::path& s = m.staging->path();
  std::vector<fs::path> dirs = {s / "images"};
  for (const auto& l : m.info.calibration.lasers) dirs.push_back(s / "scans" / l.name);
  if (m.with_gt) dirs.push_back(s / layout::kGtDir);
  for (const auto& d : dirs) {
    fs::create_directories(d, ec);
    if (ec) throw core::Error("cannot create directory: " + ec.message(), {d.string(), 0, ""});
  }
  m.beams_dirs.assign(m.info.calibration.lasers.size(), false);
}

RecordingWriter::~RecordingWriter() = default;

const fs::path& RecordingWriter::staging_dir() const {
  return impl_->staging->path();
}

void RecordingWriter::write_frame(int index, const FrameData& frame) {
  Impl& m = *impl_;
  const auto& cal = m.info.calibration;
  const std::size_t nl = cal.lasers.size();
  auto bad = [&](const std::string& message) {
    m.fail(fmt::format("frame {}: {}", index, message));
  };
  // Validate everything before touching the disk or the row table.
  const FrameContents contents = check_frame_data(m.info, m.with_gt, index, frame, bad);
  const bool has_mask = contents.has_mask;
  const std::vector<bool>& has_beams = contents.has_beams;

  {
    std::lock_guard lock(m.mutex);
    if (m.committed) bad("the recording was already committed");
    if (m.rows.count(index)) bad("written twice");
    m.rows[index];  // reserves the index while the files are written outside the lock
    std::error_code ec;
    if (has_mask && !m.masks_dir) {
      fs::create_directories(m.staging->path() / layout::kGtMasksDir, ec);
      m.masks_dir = true;
    }
    for (std::size_t k = 0; k < nl; ++k)
      if (has_beams[k] && !m.beams_dirs[k]) {
        fs::create_directories(m.staging->path() / layout::kGtBeamsDir / cal.lasers[k].name, ec);
        m.beams_dirs[k] = true;
      }
  }

  Impl::Row row;
  try {
    const fs::path& s = m.staging->path();
    row.record.index = index;
    row.record.stamp_ns = frame.stamp_ns;
    row.record.odom = frame.odom;
    if (!frame.encoded_image.empty()) {
      const bool png = frame.encoded_image.rfind("\x89PNG", 0) == 0;
      row.record.image = layout::image_path(index, png ? "png" : "jpg");
      write_file(s / row.record.image, frame.encoded_image);
    }
    if (!frame.image.empty()) {
      row.record.image = layout::image_path(index, m.info.image_format);
      std::vector<int> params;
      if (m.info.image_format == "jpg")
        params = {cv::IMWRITE_JPEG_QUALITY, m.info.jpeg_quality};
      else
        params = {cv::IMWRITE_PNG_COMPRESSION, 3};
      write_file(s / row.record.image,
                 encode_image(frame.image, m.info.image_format, params, "image"));
    }
    row.record.scans.resize(nl);
    for (std::size_t k = 0; k < frame.scans.size(); ++k) {
      if (frame.scans[k].empty()) continue;
      row.record.scans[k] = layout::scan_path(cal.lasers[k].name, index, m.info.scan_format);
      if (m.info.scan_format == "csv")
        write_scan_csv(s / row.record.scans[k], frame.scans[k]);
      else
        write_scan_binary(s / row.record.scans[k], frame.scans[k]);
    }
    if (m.with_gt) {
      row.gt_pose = frame.gt_pose;
      row.has_mask = has_mask;
      row.has_beams = has_beams;
      if (has_mask)
        write_file(s / layout::mask_path(index),
                   encode_image(frame.gt_mask, "png", {cv::IMWRITE_PNG_COMPRESSION, 3}, "mask"));
      for (std::size_t k = 0; k < nl; ++k)
        if (has_beams[k])
          write_beam_ids(s / layout::beams_path(cal.lasers[k].name, index), frame.gt_beams[k]);
    }
  } catch (...) {
    std::lock_guard lock(m.mutex);
    m.rows.erase(index);
    throw;
  }
  row.done = true;
  std::lock_guard lock(m.mutex);
  m.rows[index] = std::move(row);
}

void RecordingWriter::set_objects(std::vector<GtObject> objects) {
  Impl& m = *impl_;
  if (!m.with_gt) return;  // like the ground truth in FrameData: ignored without ground truth
  validate_objects(objects, [&](const std::string& field, const std::string& message) {
    throw core::Error("invalid ground-truth object: " + message, {m.target.string(), 0, field});
  });
  std::lock_guard lock(m.mutex);
  m.objects = std::move(objects);
}

void RecordingWriter::write_gt_file(const std::string& name, const std::string& content) {
  Impl& m = *impl_;
  if (!m.with_gt) return;
  const fs::path rel(name);
  bool ok = !name.empty() && rel.is_relative() && rel.has_filename();
  for (const auto& part : rel)
    if (part == ".." || part == ".") ok = false;
  const std::string first = rel.begin() != rel.end() ? rel.begin()->string() : "";
  if (!ok || name == "poses.csv" || name == "objects.yaml" || first == "masks" || first == "beams")
    m.fail("'" + name + "' is not a valid extra ground-truth file name");
  std::lock_guard lock(m.mutex);
  if (m.committed) m.fail("the recording was already committed");
  const fs::path p = m.staging->path() / layout::kGtDir / rel;
  std::error_code ec;
  fs::create_directories(p.parent_path(), ec);
  write_file(p, content);
}

void RecordingWriter::commit() {
  Impl& m = *impl_;
  std::lock_guard lock(m.mutex);
  if (m.committed) m.fail("the recording was already committed");
  const auto& cal = m.info.calibration;
  const std::size_t nl = cal.lasers.size();
  int expected = 0;
  std::size_t with_pose = 0;
  for (const auto& [index, row] : m.rows) {
    if (index != expected)
      m.fail(
          fmt::format("frame {} was never written (frames must be 0..N-1 without gaps)", expected));
    if (!row.done) m.fail(fmt::format("frame {} is still being written", index));
    if (row.gt_pose) ++with_pose;
    ++expected;
  }
  // Readers treat masks and beam ids as all-or-nothing, so a partial set is a writer-side error.
  if (m.with_gt) {
    for (const auto& [index, row] : m.rows) {
      if (with_pose > 0 && !row.gt_pose)
        m.fail(fmt::format("frame {} has no ground-truth pose (give one for every frame or none)",
                           index));
      if (m.masks_dir && !row.record.image.empty() && !row.has_mask)
        m.fail(
            fmt::format("frame {} has an image but no ground-truth mask (give one with every "
                        "image or none)",
                        index));
      for (std::size_t k = 0; k < nl; ++k)
        if (m.beams_dirs[k] && !row.record.scans[k].empty() && !row.has_beams[k])
          m.fail(
              fmt::format("frame {} has a scan of laser '{}' but no ground-truth beam ids "
                          "(give them with every scan or none)",
                          index, cal.lasers[k].name));
    }
    // Beam ids are looked up for every laser once gt/beams exists.
    if (std::find(m.beams_dirs.begin(), m.beams_dirs.end(), true) != m.beams_dirs.end())
      for (std::size_t k = 0; k < nl; ++k)
        for (const auto& [index, row] : m.rows)
          if (!m.beams_dirs[k] && !row.record.scans[k].empty())
            m.fail(
                fmt::format("frame {} has a scan of laser '{}' but no ground-truth beam ids "
                            "(give them for every laser or none)",
                            index, cal.lasers[k].name));
  }

  const fs::path& s = m.staging->path();
  write_file(s / layout::kRecordingYaml, write_recording_yaml(m.info));

  const auto header = frames_header(cal);
  std::string frames;
  for (std::size_t i = 0; i < header.size(); ++i) frames += (i ? "," : "") + csv_escape(header[i]);
  frames += "\n";
  for (const auto& [index, row] : m.rows) {
    const FrameRecord& f = row.record;
    frames +=
        fmt::format("{},{},{},{},{},{}", f.index, f.stamp_ns, format_double(f.odom.x),
                    format_double(f.odom.y), format_double(f.odom.theta), csv_escape(f.image));
    for (const auto& scan : f.scans) frames += "," + csv_escape(scan);
    frames += "\n";
  }
  write_file(s / layout::kFramesCsv, frames);

  if (m.with_gt) {
    if (with_pose > 0 || m.rows.empty()) {
      std::string poses = "index,stamp_ns,x,y,theta\n";
      for (const auto& [index, row] : m.rows)
        poses += fmt::format("{},{},{},{},{}\n", index, row.record.stamp_ns,
                             format_double(row.gt_pose->x), format_double(row.gt_pose->y),
                             format_double(row.gt_pose->theta));
      write_file(s / layout::kGtPosesCsv, poses);
    }
    write_file(s / layout::kGtObjectsYaml, write_objects_yaml(m.objects));
  }
  m.staging->commit(m.overwrite);
  m.committed = true;
}

}  // namespace ctxmap::io
