#include "ctxmap/io/poses_csv.hpp"

#include <fmt/format.h>

#include <cctype>
#include <cmath>
#include <string_view>

#include "ctxmap/core/error.hpp"
#include "ctxmap/io/atomic_write.hpp"
#include "ctxmap/io/csv.hpp"

namespace ctxmap::io {

namespace {

const std::vector<std::string> kColumns = {"index", "stamp_ns", "x", "y", "theta"};

std::vector<std::string_view> split_whitespace(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    const std::size_t start = i;
    while (i < line.size() && !std::isspace(static_cast<unsigned char>(line[i]))) ++i;
    if (i > start) out.push_back(line.substr(start, i - start));
  }
  return out;
}

std::string shown(std::string_view text) {
  std::string out = "'";
  for (std::size_t i = 0; i < text.size() && i < 40; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    out += (c >= 0x20 && c < 0x7f) ? std::string(1, static_cast<char>(c))
                                   : fmt::format("\\x{:02x}", c);
  }
  return out + (text.size() > 40 ? "...'" : "'");
}

core::Trajectory read_poses_csv(const std::filesystem::path& path) {
  CsvReader csv(path);
  csv.expect_header(kColumns);
  core::Trajectory out;
  while (csv.next()) {
    core::StampedPose p;
    p.index = csv.get_int(0);
    p.stamp_ns = csv.get_int64(1);
    p.pose = {csv.get_double(2), csv.get_double(3), csv.get_double(4)};
    out.push_back(p);
  }
  return out;
}

core::Trajectory read_poses_text(const std::string& text, const std::string& file) {
  static const char* const names[] = {"t", "x", "y", "theta"};
  core::Trajectory out;
  std::size_t start = 0;
  int line_no = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    std::string_view line(text.data() + start, end - start);
    start = end + 1;
    ++line_no;
    if (const auto hash = line.find('#'); hash != std::string_view::npos)
      line = line.substr(0, hash);
    const auto tokens = split_whitespace(line);
    if (tokens.empty()) continue;
    if (tokens.size() != 4)
      throw core::Error(fmt::format("expected 4 fields 't x y theta', found {}", tokens.size()),
                        {file, line_no, ""});
    double v[4];
    for (int k = 0; k < 4; ++k) {
      const auto d = parse_double(tokens[k]);
      if (!d)
        throw core::Error("expected a number, got " + shown(tokens[k]), {file, line_no, names[k]});
      // A time of 1e12 s would overflow the nanosecond stamp; no real log is that far from epoch.
      if (!std::isfinite(*d) || (k == 0 && std::abs(*d) > 9.2e9))
        throw core::Error("must be a finite number of plausible size, got " + shown(tokens[k]),
                          {file, line_no, names[k]});
      v[k] = *d;
    }
    core::StampedPose p;
    p.index = static_cast<int>(out.size());
    p.stamp_ns = std::llround(v[0] * 1e9);
    p.pose = {v[1], v[2], v[3]};
    out.push_back(p);
  }
  return out;
}

}  // namespace

void write_poses_csv(const std::filesystem::path& path, const core::Trajectory& trajectory) {
  std::string out = "index,stamp_ns,x,y,theta\n";
  for (const auto& p : trajectory)
    out += fmt::format("{},{},{},{},{}\n", p.index, p.stamp_ns, format_double(p.pose.x),
                       format_double(p.pose.y), format_double(p.pose.theta));
  write_file_atomic(path, out);
}

core::Trajectory read_trajectory(const std::filesystem::path& path) {
  const std::string text = read_file(path);
  // Same BOM tolerance as CsvReader, so a table saved by a spreadsheet is still recognised.
  const std::string_view body =
      std::string_view(text).starts_with("\xEF\xBB\xBF") ? std::string_view(text).substr(3) : text;
  if (body.starts_with("index,")) return read_poses_csv(path);
  return read_poses_text(std::string(body), path.string());
}

}  // namespace ctxmap::io
