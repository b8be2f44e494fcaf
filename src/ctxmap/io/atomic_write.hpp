#pragma once
// Writing files and directories so that readers see either the old version or the complete new
// one, never a half-written state: the data goes to a temporary name beside the target (same file
// system, so the final rename is atomic) and is renamed into place once complete.

#include <filesystem>
#include <string>
#include <string_view>

namespace ctxmap::io {

// Writes `bytes` to `path` via a temporary file in the same directory and a rename. Creates
// missing parent directories. Throws core::Error naming the file.
void write_file_atomic(const std::filesystem::path& path, std::string_view bytes);

// Writes `bytes` to `path` directly (for files inside a StagingDir, which is itself atomic).
// Throws core::Error naming the file.
void write_file(const std::filesystem::path& path, std::string_view bytes);

// Reads a whole file; throws core::Error naming it.
std::string read_file(const std::filesystem::path& path);

// A directory `<target>.tmp-<pid>-<random>` beside `target` that becomes `target` on commit().
// Not committed, it is removed on destruction, so an error or exception half-way through leaves
// nothing behind.
class StagingDir {
 public:
  // Creates the staging directory (and the target's missing parent directories).
  explicit StagingDir(std::filesystem::path target);
  ~StagingDir();
  StagingDir(const StagingDir&) = delete;
  StagingDir& operator=(const StagingDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  const std::filesystem::path& target() const { return target_; }
  bool committed() const { return committed_; }

  // Renames the staging directory to the target. An existing target is an error unless
  // replace_existing, in which case it is moved aside first and deleted after the rename (if the
  // rename fails it is moved back).
  void commit(bool replace_existing = false);

 private:
  std::filesystem::path target_;
  std::filesystem::path path_;
  bool committed_ = false;
};

// "<name>.<tag>-<pid>-<random hex>" beside `path`, unlikely to collide between processes/threads.
std::filesystem::path sibling_temp_path(const std::filesystem::path& path, std::string_view tag);

}  // namespace ctxmap::io
