#include "ctxmap/io/carmen.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <numbers>
#include <optional>
#include <string_view>

#include "ctxmap/core/error.hpp"
#include "ctxmap/io/atomic_write.hpp"
#include "ctxmap/io/csv.hpp"
#include "ctxmap/io/text_fields.hpp"

namespace ctxmap::io {

namespace {

// The fields of one laser record, consumed front to back, so every error can name the field by
// its role in the record ("FLASER.range[42]") rather than by a column number nobody counts.
class Fields {
 public:
  Fields(std::vector<std::string_view> tokens, std::string_view type, const std::string& file,
         int line)
      : tokens_(std::move(tokens)), type_(type), file_(file), line_(line) {}

  std::size_t size() const { return tokens_.size(); }
  bool looks_numeric(std::size_t i) const {
    return i < tokens_.size() && parse_double(tokens_[i]).has_value();
  }

  [[noreturn]] void fail(const std::string& field, const std::string& message) const {
    throw core::Error(message, {file_, line_, std::string(type_) + "." + field});
  }

  std::string_view token(std::size_t i, const std::string& field) const {
    if (i >= tokens_.size())
      fail(field, fmt::format("the line ends after {} fields (truncated record)", tokens_.size()));
    return tokens_[i];
  }

  double number(std::size_t i, const std::string& field) const {
    const std::string_view t = token(i, field);
    const auto v = parse_double(t);
    if (!v) fail(field, "expected a number, got " + quoted_token(t));
    return *v;
  }
  double finite(std::size_t i, const std::string& field) const {
    const double v = number(i, field);
    if (!std::isfinite(v)) fail(field, "must be a finite number, got " + quoted_token(tokens_[i]));
    return v;
  }
  int count(std::size_t i, const std::string& field) const {
    const std::string_view t = token(i, field);
    const auto v = parse_int(t);
    if (!v) fail(field, "expected a count, got " + quoted_token(t));
    // A garbage count would otherwise make us reserve gigabytes before noticing the mismatch.
    if (*v < 0 || static_cast<std::size_t>(*v) > tokens_.size())
      fail(field, fmt::format("count {} does not fit a line of {} fields", *v, tokens_.size()));
    return *v;
  }
  float range(std::size_t i, const std::string& field) const {
    const double v = number(i, field);
    // NaN/inf keep their meaning (dropout / no return) as in core::Scan; a negative distance is
    // corruption, not a reading.
    if (v < 0.0) fail(field, "a range cannot be negative, got " + quoted_token(tokens_[i]));
    return static_cast<float>(v);
  }
  core::Pose2 pose(std::size_t i, const std::string& prefix) const {
    return {finite(i, prefix + "x"), finite(i + 1, prefix + "y"), finite(i + 2, prefix + "theta")};
  }

  // The record must have exactly `needed` fields given its counts. A short line whose end still
  // looks like "... ipc_timestamp hostname logger_timestamp" is complete, so its count is wrong;
  // one that stops amid numbers was cut off.
  void expect_size(std::size_t needed, const std::string& count_field,
                   const std::string& field_at_end) const {
    if (tokens_.size() == needed) return;
    const bool ends_like_record = tokens_.size() >= 3 && !looks_numeric(tokens_.size() - 2) &&
                                  looks_numeric(tokens_.size() - 1);
    if (tokens_.size() < needed && !ends_like_record)
      fail(field_at_end, fmt::format("the line ends after {} of {} fields (truncated record)",
                                     tokens_.size(), needed));
    fail(count_field,
         fmt::format("the counts need {} fields, the line has {}", needed, tokens_.size()));
  }

 private:
  std::vector<std::string_view> tokens_;
  std::string_view type_;
  const std::string& file_;
  int line_;
};

std::string range_field(std::size_t k) {
  return "range[" + std::to_string(k) + "]";
}

// Names the field at position `i` of a FLASER record with n beams, for truncation messages.
std::string flaser_field(std::size_t i, std::size_t n) {
  static const char* const tail[] = {"x",
                                     "y",
                                     "theta",
                                     "odom_x",
                                     "odom_y",
                                     "odom_theta",
                                     "ipc_timestamp",
                                     "hostname",
                                     "logger_timestamp"};
  if (i < 2) return "n";
  if (i < 2 + n) return range_field(i - 2);
  const std::size_t k = i - 2 - n;
  return k < 9 ? tail[k] : "logger_timestamp";
}

CarmenLaserRecord parse_flaser(const Fields& f, const CarmenReadOptions& options, int line) {
  CarmenLaserRecord r;
  r.line = line;
  const int n = f.count(1, "n");
  const std::size_t needed = static_cast<std::size_t>(n) + 11;
  f.expect_size(needed, "n", flaser_field(f.size(), n));
  r.ranges.resize(n);
  for (int k = 0; k < n; ++k) r.ranges[k] = f.range(2 + k, range_field(k));
  // GMapping's convention for FLASER, which carries no angles: n beams spread over 180 degrees
  // from the right, so 180 beams are 1 degree apart and the last one is at +89 degrees.
  r.angle_min = -std::numbers::pi / 2.0;
  r.angle_increment = n > 0 ? std::numbers::pi / n : 0.0;
  r.range_max = options.max_range;
  r.laser_pose = f.pose(2 + n, "");
  r.odom = f.pose(5 + n, "odom_");
  f.finite(8 + n, "ipc_timestamp");
  r.stamp_s = f.finite(10 + n, "logger_timestamp");
  return r;
}

CarmenLaserRecord parse_robotlaser1(const Fields& f, int line) {
  CarmenLaserRecord r;
  r.line = line;
  f.finite(1, "type");
  r.angle_min = f.finite(2, "start_angle");
  f.finite(3, "fov");
  r.angle_increment = f.finite(4, "resolution");
  r.range_max = f.finite(5, "max_range");
  f.finite(6, "accuracy");
  f.finite(7, "remission_mode");
  const int n = f.count(8, "n");
  const std::size_t m_at = 9 + static_cast<std::size_t>(n);
  // The remission count sits after the ranges; a line that stops before it has to be diagnosed
  // first, or a range or the end of the line would be misread as the count.
  if (f.size() <= m_at)
    f.expect_size(m_at + 15, "n", f.size() < m_at ? range_field(f.size() - 9) : "m");
  const int m = f.count(m_at, "m");
  const std::size_t tail = m_at + 1 + static_cast<std::size_t>(m);
  static const char* const tail_names[] = {
      "laser_x",        "laser_y",         "laser_theta", "robot_x",
      "robot_y",        "robot_theta",     "tv",          "rv",
      "forward_safety", "side_safety",     "turn_axis",   "ipc_timestamp",
      "hostname",       "logger_timestamp"};
  const std::string at_end = f.size() < tail
                                 ? "remission[" + std::to_string(f.size() - m_at - 1) + "]"
                                 : tail_names[std::min<std::size_t>(f.size() - tail, 13)];
  f.expect_size(tail + 14, "n", at_end);
  r.ranges.resize(n);
  for (int k = 0; k < n; ++k) r.ranges[k] = f.range(9 + k, range_field(k));
  for (int k = 0; k < m; ++k) f.number(m_at + 1 + k, "remission[" + std::to_string(k) + "]");
  r.laser_pose = f.pose(tail, "laser_");
  r.odom = f.pose(tail + 3, "robot_");
  for (std::size_t k = 6; k < 11; ++k) f.finite(tail + k, tail_names[k]);
  f.finite(tail + 11, "ipc_timestamp");
  r.stamp_s = f.finite(tail + 13, "logger_timestamp");
  return r;
}

}  // namespace

namespace {

// CARMEN message names are upper-case identifiers (FLASER, ODOM, PARAM, RAWLASER1, ...); a line
// that starts otherwise is not a record of any type (binary garbage, a broken line break).
bool is_record_type(std::string_view t) {
  if (t.empty() || !std::isupper(static_cast<unsigned char>(t[0]))) return false;
  return std::all_of(t.begin(), t.end(), [](char c) {
    return std::isupper(static_cast<unsigned char>(c)) ||
           std::isdigit(static_cast<unsigned char>(c)) || c == '_';
  });
}

// Kept, not rejected: real logs (Intel has 4) contain hiccups of the logging clock, and the scan
// itself is fine. The warnings let a consumer decide to sort or drop.
void warn_gaps(const CarmenLaserRecord& prev, const CarmenLaserRecord& r, const std::string& name,
               const CarmenReadOptions& options, std::vector<std::string>& warnings) {
  const double dt = r.stamp_s - prev.stamp_s;
  const std::string where = fmt::format("{}:{}: ", name, r.line);
  if (dt < 0.0) warnings.push_back(where + fmt::format("timestamp goes back by {:.6g} s", -dt));
  if (dt > options.max_gap_s)
    warnings.push_back(
        where +
        fmt::format("gap of {:.6g} s since the previous laser record (line {})", dt, prev.line));
  const double moved = std::hypot(r.odom.x - prev.odom.x, r.odom.y - prev.odom.y);
  if (moved > options.max_gap_m)
    warnings.push_back(where + fmt::format("odometry moved {:.6g} m since the previous laser "
                                           "record (line {})",
                                           moved, prev.line));
}

}  // namespace

CarmenLog parse_carmen(const std::string& text, const std::string& name,
                       const CarmenReadOptions& options) {
  CarmenLog log;
  int garbage = 0, first_garbage = 0;
  for_each_token_line(text, [&](int line_no, const std::vector<std::string_view>& tokens) {
    const std::string_view type = tokens[0];
    if (!is_record_type(type)) {
      if (garbage++ == 0) first_garbage = line_no;
      return;
    }
    if (type != "FLASER" && type != "ROBOTLASER1") return;  // ODOM, PARAM, RAWLASER, ...
    const Fields fields(tokens, type, name, line_no);
    CarmenLaserRecord r = type == "FLASER" ? parse_flaser(fields, options, line_no)
                                           : parse_robotlaser1(fields, line_no);
    if (!log.lasers.empty()) warn_gaps(log.lasers.back(), r, name, options, log.warnings);
    log.lasers.push_back(std::move(r));
  });
  const std::string skipped =
      garbage == 0
          ? ""
          : fmt::format("{} line{} that {} not a CARMEN record (the first at line {})", garbage,
                        garbage == 1 ? "" : "s", garbage == 1 ? "is" : "are", first_garbage);
  if (log.lasers.empty())
    throw core::Error("no laser records (FLASER or ROBOTLASER1) in the file" +
                          (skipped.empty() ? std::string() : "; skipped " + skipped),
                      {name, 0, ""});
  // First, so a consumer that shows only the first few warnings still shows this one.
  if (garbage > 0)
    log.warnings.insert(log.warnings.begin(),
                        fmt::format("{}:{}: skipped {}", name, first_garbage, skipped));
  return log;
}

CarmenLog read_carmen(const std::filesystem::path& path, const CarmenReadOptions& options) {
  return parse_carmen(read_file(path), path.string(), options);
}

core::Trajectory odometry_trajectory(const CarmenLog& log) {
  core::Trajectory out;
  out.reserve(log.lasers.size());
  for (std::size_t i = 0; i < log.lasers.size(); ++i)
    out.push_back(
        {static_cast<int>(i), std::llround(log.lasers[i].stamp_s * 1e9), log.lasers[i].odom});
  return out;
}

}  // namespace ctxmap::io
