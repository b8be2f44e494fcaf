#include "ctxmap/pipeline/file_hashes.hpp"

#include <chrono>
#include <nlohmann/json.hpp>

#include "ctxmap/io/atomic_write.hpp"
#include "ctxmap/reasoning/sha256.hpp"

namespace ctxmap::pipeline {

namespace fs = std::filesystem;
using nlohmann::json;

FileHashes::FileHashes(fs::path cache_file) : cache_file_(std::move(cache_file)) {
  std::error_code ec;
  if (!fs::is_regular_file(cache_file_, ec)) return;
  try {
    const json doc = json::parse(io::read_file(cache_file_));
    if (doc.value("format", "") != "ctxmap-file-hashes" || doc.value("format_version", 0) != 1)
      return;
    for (const auto& [path, e] : doc.at("files").items())
      entries_[path] = {e.at("size").get<std::uintmax_t>(), e.at("mtime_ns").get<std::int64_t>(),
                        e.at("sha256").get<std::string>()};
  } catch (const std::exception&) {
    entries_.clear();  // a damaged cache only costs the hashing it would have saved
  }
}

std::string FileHashes::hash(const fs::path& file) {
  std::error_code ec;
  const fs::path abs = fs::absolute(file, ec).lexically_normal();
  if (ec || !fs::is_regular_file(abs, ec)) return "missing";
  const std::uintmax_t size = fs::file_size(abs, ec);
  const auto mtime = fs::last_write_time(abs, ec);
  if (ec) return "missing";
  const std::int64_t mtime_ns =
      std::chrono::duration_cast<std::chrono::nanoseconds>(mtime.time_since_epoch()).count();
  // A file written within the file system's timestamp granularity of its hashing could change again
  // with the same size and mtime (git's "racily clean" case): such entries are not trusted.
  const auto age = fs::file_time_type::clock::now() - mtime;
  const bool settled = age > std::chrono::seconds(2);
  auto& e = entries_[abs.string()];
  if (e.sha256.empty() || e.size != size || e.mtime_ns != mtime_ns || !settled) {
    e = {size, mtime_ns, reasoning::sha256_hex(io::read_file(abs))};
    dirty_ = true;
  }
  return e.sha256;
}

void FileHashes::save() const {
  if (!dirty_) return;
  json files = json::object();
  for (const auto& [path, e] : entries_)
    files[path] = {{"size", e.size}, {"mtime_ns", e.mtime_ns}, {"sha256", e.sha256}};
  const json doc = {{"format", "ctxmap-file-hashes"}, {"format_version", 1}, {"files", files}};
  io::write_file_atomic(cache_file_, doc.dump() + "\n");
}

}  // namespace ctxmap::pipeline
