#include "ctxmap/io/poses_csv.hpp"

#include <fmt/format.h>

#include <cctype>
#include <cmath>
#include <string_view>

#include "ctxmap/core/error.hpp"
#include "ctxmap/io/atomic_write.hpp"
#include "ctxmap/io/csv.hpp"
#include "ctxmap/io/text_fields.hpp"

namespace ctxmap::io {

namespace {

const std::vector<std::string> kColumns = {"index", "stamp_ns", "x", "y", "theta"};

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
  for_each_token_line(text, [&](int line_no, const std::vector<std::string_view>& tokens) {
    if (tokens.size() != 4)
      throw core::Error(fmt::format("expected 4 fields 't x y theta', found {}", tokens.size()),
                        {file, line_no, ""});
    double v[4];
    for (int k = 0; k < 4; ++k) {
      const auto d = parse_double(tokens[k]);
      if (!d)
        throw core::Error("expected a number, got " + quoted_token(tokens[k]),
                          {file, line_no, names[k]});
      // A time of 1e12 s would overflow the nanosecond stamp; no real log is that far from epoch.
      if (!std::isfinite(*d) || (k == 0 && std::abs(*d) > 9.2e9))
        throw core::Error(
            "must be a finite number of plausible size, got " + quoted_token(tokens[k]),
            {file, line_no, names[k]});
      v[k] = *d;
    }
    core::StampedPose p;
    p.index = static_cast<int>(out.size());
    p.stamp_ns = std::llround(v[0] * 1e9);
    p.pose = {v[1], v[2], v[3]};
    out.push_back(p);
  });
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
