#pragma once
// Content hashes of the files a stage reads and writes, cached by size and modification time as
// build tools do: a recording's thousands of scans and images are read once, not at every run,
// and a changed file is still noticed (its size or mtime changes with it).
//
// Cache file (JSON, format "ctxmap-file-hashes", format_version 1):
//   {"files": {"<absolute path>": {"size": N, "mtime_ns": T, "sha256": "..."}}}
// A missing or unreadable cache is no error: every file is hashed again.

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>

namespace ctxmap::pipeline {

class FileHashes {
 public:
  explicit FileHashes(std::filesystem::path cache_file);

  // SHA-256 of the file's contents, or "missing" when it is not a regular file.
  std::string hash(const std::filesystem::path& file);
  // Writes the cache (atomically); entries of files not asked for since loading are kept.
  void save() const;

 private:
  struct Entry {
    std::uintmax_t size = 0;
    std::int64_t mtime_ns = 0;
    std::string sha256;
  };
  std::filesystem::path cache_file_;
  std::map<std::string, Entry> entries_;
  bool dirty_ = false;
};

}  // namespace ctxmap::pipeline
