#include "ctxmap/bag/bag_info.hpp"

#include <fmt/format.h>

#include <ctime>
#include <filesystem>

#include "ctxmap/bag/topic_selection.hpp"

namespace ctxmap::bag {

namespace {

// Seconds with all nine decimals, from the integer: a double has only ~16 digits.
std::string exact_seconds(std::int64_t ns) {
  std::int64_t sec = ns / 1'000'000'000;
  std::int64_t frac = ns % 1'000'000'000;
  if (frac < 0) frac += 1'000'000'000, --sec;
  return fmt::format("{}.{:09}", sec, frac);
}

}  // namespace

std::string iso_time(std::int64_t ns) {
  std::int64_t sec = ns / 1'000'000'000;
  std::int64_t frac = ns % 1'000'000'000;
  if (frac < 0) frac += 1'000'000'000, --sec;
  const std::time_t t = static_cast<std::time_t>(sec);
  std::tm tm{};
  gmtime_r(&t, &tm);
  return fmt::format("{:04}-{:02}-{:02}T{:02}:{:02}:{:02}.{:09}Z", tm.tm_year + 1900, tm.tm_mon + 1,
                     tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec, frac);
}

std::string human_bytes(std::uint64_t bytes) {
  const char* units[] = {"B", "KiB", "MiB", "GiB", "TiB"};
  double v = static_cast<double>(bytes);
  int u = 0;
  while (v >= 1024.0 && u < 4) v /= 1024.0, ++u;
  return u == 0 ? fmt::format("{} B", bytes) : fmt::format("{:.1f} {}", v, units[u]);
}

std::string bag_info_text(const BagSummary& bag, const std::vector<std::string>& warnings,
                          const ImportConfig& config) {
  std::uint64_t size = 0;
  std::string files;
  for (const auto& f : bag.files) {
    std::error_code ec;
    const auto n = std::filesystem::file_size(f, ec);
    if (!ec) size += n;
    files += (files.empty() ? "" : "\n                   ") + f.string();
  }
  const double duration = static_cast<double>(bag.end_ns - bag.start_ns) * 1e-9;
  std::string s;
  s += fmt::format("Files:             {}\n", files);
  s += fmt::format("Bag size:          {}\n", human_bytes(size));
  s += fmt::format("Storage id:        {}{}\n", to_string(bag.storage),
                   bag.indexed ? "" : " (no index: counts from a sequential scan)");
  s += fmt::format("Duration:          {:.3f} s\n", duration);
  s += fmt::format("Start:             {} ({})\n", iso_time(bag.start_ns),
                   exact_seconds(bag.start_ns));
  s += fmt::format("End:               {} ({})\n", iso_time(bag.end_ns), exact_seconds(bag.end_ns));
  s += fmt::format("Messages:          {}\n", bag.message_count);
  s += "Topic information:\n";
  for (const auto& t : bag.topics) {
    // n messages over the bag's span are n - 1 intervals: a 10 Hz laser over the whole bag
    // shows 10.00 Hz. (The span is the bag's, so a topic that starts late shows a lower rate.)
    const double rate = duration > 0 && t.message_count > 1
                            ? static_cast<double>(t.message_count - 1) / duration
                            : 0.0;
    s += fmt::format(
        "  Topic: {} | Type: {} | Count: {} | Rate: {:.2f} Hz | Size: {} | Serialization "
        "Format: {}\n",
        t.name, t.type, t.message_count, rate, human_bytes(t.bytes), t.message_encoding);
  }
  const TopicSelection sel = select_topics(bag, config);
  s += "ctxmap would use:\n";
  for (const auto& n : sel.notes) s += "  " + n + "\n";
  for (const auto& n : sel.skipped) s += "  skipped " + n + "\n";
  for (const auto& e : sel.errors) s += "  cannot import: " + e + "\n";
  if (sel.errors.empty())
    s += "  (the robot model is checked when importing: extrinsics from /tf_static, "
         "intrinsics from CameraInfo)\n";
  for (const auto& w : warnings) s += "Warning: " + w + "\n";
  return s;
}

}  // namespace ctxmap::bag
